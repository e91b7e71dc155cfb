//! Time integration of M a = F(t, q, v).
//!
//! [`newmark`] is the paper's linear acceleration method. Integrators report every accepted
//! step to a [`StepObserver`], which samples the output (using the step's own interpolant),
//! accumulates metrics and may stop the run.

pub mod newmark;

use crate::system::Evaluation;
use nalgebra::SVector;
use serde::{Deserialize, Serialize};
use std::ops::ControlFlow;

/// The state at the end of a step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepState<const N: usize> {
    /// Time, s.
    pub t: f64,
    /// Coordinates.
    pub q: SVector<f64, N>,
    /// Velocities.
    pub v: SVector<f64, N>,
    /// Accelerations.
    pub a: SVector<f64, N>,
}

impl<const N: usize> StepState<N> {
    /// Dense output inside the step from `self` to `next` at time t: the linear acceleration
    /// method's own cubic, a(t) linear between the step ends. Returns (q, v, a).
    pub fn interpolate(
        &self,
        next: &StepState<N>,
        t: f64,
    ) -> (SVector<f64, N>, SVector<f64, N>, SVector<f64, N>) {
        let dt = next.t - self.t;
        let tau = t - self.t;
        let jerk = (next.a - self.a) / dt;
        let q = self.q + self.v * tau + self.a * (0.5 * tau * tau) + jerk * (tau * tau * tau / 6.0);
        let v = self.v + self.a * tau + jerk * (0.5 * tau * tau);
        let a = self.a + jerk * tau;
        (q, v, a)
    }
}

/// Receives every accepted step.
pub trait StepObserver<const N: usize> {
    /// Called after each accepted step from `prev` to `next`; `eval` holds the films and
    /// forces at `next`. Returning `Break` stops the run (cancellation).
    fn accepted(
        &mut self,
        prev: &StepState<N>,
        next: &StepState<N>,
        eval: &Evaluation<N>,
    ) -> ControlFlow<()>;
}

/// Counters of one integration, for benchmarks and snapshot tests.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct SolverStats {
    /// Accepted steps.
    pub steps: u64,
    /// Rejected step attempts.
    pub rejected_steps: u64,
    /// Newton iterations over all attempts.
    pub newton_iterations: u64,
    /// Evaluations of the equations of motion (with or without tangents).
    pub force_evaluations: u64,
    /// Accepted steps that ended with some film below the film floor.
    pub film_floor_steps: u64,
    /// Smallest accepted step, s.
    pub smallest_step_s: f64,
    /// Largest accepted step, s.
    pub largest_step_s: f64,
}
