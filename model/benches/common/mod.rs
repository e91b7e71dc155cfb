//! What the criterion bench (`benches/reference.rs`) and the side-by-side timing example
//! (`examples/eval_cost.rs`) share: the accepted states of a run of the reference gearbox.

use model::integrate::adaptive::{self, AdaptiveSettings};
use model::integrate::{Step, StepObserver};
use model::system::{Evaluation, GEARBOX_DOF, System};
use nalgebra::SVector;
use std::ops::ControlFlow;

/// One state (t, q, v).
pub type State = (f64, SVector<f64, GEARBOX_DOF>, SVector<f64, GEARBOX_DOF>);

/// The (t, q, v) at the end of every accepted step.
struct States(Vec<State>);

impl StepObserver<GEARBOX_DOF> for States {
    fn accepted_step(
        &mut self,
        step: &Step<'_, GEARBOX_DOF>,
        _: &Evaluation<GEARBOX_DOF>,
    ) -> ControlFlow<()> {
        self.0.push((step.next.t, step.next.q, step.next.v));
        ControlFlow::Continue(())
    }
}

/// The states at the end of every accepted step of the first `duration` seconds of `system`
/// from its initial state, with the default integrator at tolerance 1e-6.
pub fn accepted_states(system: &System<GEARBOX_DOF>, duration: f64) -> Vec<State> {
    let (q0, v0) = system.initial_state();
    let mut states = States(Vec::new());
    adaptive::integrate(
        system,
        0.0,
        duration,
        q0,
        v0,
        &AdaptiveSettings::new(1e-6),
        &mut states,
    )
    .expect("reference run");
    states.0
}
