//! The adaptive integrator (Dormand-Prince 5(4), `integrate::adaptive`): its order and dense
//! output on a closed form, its agreement with a converged reference of the reference
//! gearbox over the first 20 ms (issue 4: within 1 nm along every line of action and 0.1 nm
//! laterally at the default tolerance), the linear acceleration method's agreement with the
//! same reference, and the parallel batch.

use model::batch::simulate_batch;
use model::config::IntegratorKind;
use model::integrate::adaptive::{self, AdaptiveSettings, PairKind};
use model::integrate::{Dense, Step, StepObserver, StepState};
use model::math::{cos, exp, powf, sin};
use model::system::{Dynamics, Evaluation};
use model::{Gearbox, SimulationResult, reference_config, simulate};
use nalgebra::SVector;
use std::ops::ControlFlow;

/// A damped linear oscillator m x'' = -k x - c x', with its closed-form solution.
struct Oscillator {
    m: f64,
    k: f64,
    c: f64,
}

impl Dynamics<1> for Oscillator {
    fn mass(&self) -> SVector<f64, 1> {
        SVector::repeat(self.m)
    }
    fn length_scale(&self) -> SVector<f64, 1> {
        SVector::repeat(1.0)
    }
    fn evaluate(
        &self,
        _t: f64,
        q: &SVector<f64, 1>,
        v: &SVector<f64, 1>,
        _jacobian: bool,
        out: &mut Evaluation<1>,
    ) {
        out.force[0] = -self.k * q[0] - self.c * v[0];
    }
}

impl Oscillator {
    /// x(t) for x(0) = x0, x'(0) = 0 (underdamped).
    fn exact(&self, x0: f64, t: f64) -> f64 {
        let zeta_w = self.c / (2.0 * self.m);
        let wd = (self.k / self.m - zeta_w * zeta_w).sqrt();
        x0 * exp(-zeta_w * t) * (cos(wd * t) + zeta_w / wd * sin(wd * t))
    }
}

/// Largest error at the step ends and at the interpolated midpoints.
struct Checker<'a> {
    system: &'a Oscillator,
    x0: f64,
    worst_end: f64,
    worst_dense: f64,
    steps: usize,
}

impl StepObserver<1> for Checker<'_> {
    fn accepted_step(&mut self, step: &Step<'_, 1>, _: &Evaluation<1>) -> ControlFlow<()> {
        let next = step.next;
        self.worst_end = self
            .worst_end
            .max((next.q[0] - self.system.exact(self.x0, next.t)).abs());
        // The interpolant reproduces the step ends exactly ...
        let (q1, v1, _) = step.interpolate(next.t);
        assert!((q1[0] - next.q[0]).abs() <= 1e-15 * self.x0 && (v1[0] - next.v[0]).abs() < 1e-12);
        // ... and the solution inside the step.
        for f in [0.25, 0.5, 0.75] {
            let t = step.prev.t + f * (next.t - step.prev.t);
            let (q, _, _) = step.interpolate(t);
            self.worst_dense = self
                .worst_dense
                .max((q[0] - self.system.exact(self.x0, t)).abs());
        }
        self.steps += 1;
        ControlFlow::Continue(())
    }
}

/// The pair follows an oscillator of `hz` with 2 % damping over 10 ms (x0 = 10 um; the
/// displacement scale of the error norm is 50 um): global error within 100 x the per-step
/// tolerance (5e-5 m x tol) and dense output within 1000 x; 100x tighter, the error falls by
/// more than 10 and the steps grow by less than 1.27 x 100^(1/order) (DOPRI5: 3.2).
fn follows_a_damped_oscillator(pair: PairKind, order: i32, hz: f64) {
    let w = 2.0 * std::f64::consts::PI * hz;
    let sys = Oscillator {
        m: 1.0,
        k: w * w,
        c: 2.0 * 0.02 * w,
    };
    let x0 = 1e-5;
    let growth = 1.27 * powf(100.0, 1.0 / f64::from(order));
    let mut previous = (f64::INFINITY, usize::MAX);
    for tol in [1e-5, 1e-7, 1e-9] {
        let mut check = Checker {
            system: &sys,
            x0,
            worst_end: 0.0,
            worst_dense: 0.0,
            steps: 0,
        };
        let stats = adaptive::integrate(
            &sys,
            0.0,
            0.01,
            SVector::repeat(x0),
            SVector::zeros(),
            &AdaptiveSettings::new(tol).with_pair(pair),
            &mut check,
        )
        .unwrap();
        assert_eq!(stats.steps as usize, check.steps);
        assert!(
            check.worst_end < 100.0 * 5e-5 * tol,
            "tol {tol}: {}",
            check.worst_end
        );
        assert!(
            check.worst_dense < 1000.0 * 5e-5 * tol,
            "tol {tol}: {}",
            check.worst_dense
        );
        assert!(check.worst_end < previous.0 / 10.0);
        if previous.1 != usize::MAX {
            assert!(
                check.steps as f64 <= growth * previous.1 as f64,
                "{} steps after {}",
                check.steps,
                previous.1
            );
        }
        previous = (check.worst_end, check.steps);
    }
}

#[test]
fn dopri5_follows_a_damped_oscillator_and_its_error_falls_with_the_tolerance() {
    follows_a_damped_oscillator(PairKind::Dopri5, 5, 1000.0);
}

#[test]
fn dop853_follows_a_damped_oscillator_and_its_error_falls_with_the_tolerance() {
    // At 1 kHz its steps would reach the largest step (0.1 ms) already at 1e-5.
    follows_a_damped_oscillator(PairKind::Dop853, 8, 5000.0);
}

fn first_20_ms(integrator: IntegratorKind, tolerance: f64, step: f64) -> Gearbox {
    let mut c = reference_config();
    c.simulation.duration_s = 0.02;
    c.simulation.discard_s = 0.0;
    c.simulation.sample_rate_hz = 48_000.0;
    c.simulation.integrator = integrator;
    c.simulation.tolerance = tolerance;
    c.simulation.step_s = step;
    c.simulation.max_film_change = (0.1 * step / 1e-6).min(0.1);
    c.validate().unwrap()
}

/// Largest differences (line of action: the 14 films; lateral: x1, y1, x2, y2), m, over
/// channels that must have the same samples in both runs.
fn max_difference(a: &SimulationResult, b: &SimulationResult) -> (f64, f64) {
    for (name, x) in &a.time_histories.channels {
        assert_eq!(x.len(), b.time_histories.channels[name].len(), "{name}");
    }
    a.max_trajectory_difference(b)
}

/// The converged reference: Dormand-Prince at tol 1e-11.
fn reference() -> SimulationResult {
    simulate(&first_20_ms(IntegratorKind::Dopri5, 1e-11, 1e-6)).unwrap()
}

#[test]
fn converged_reference_default_integrator_and_newmark_agree_over_the_first_20_ms() {
    let reference = reference();
    // Converged: ten times tighter changes it by well under a nanometre (measured 0.0005 nm
    // and 0.00003 nm; bound 0.01 nm, 0.001 nm).
    let tighter = simulate(&first_20_ms(IntegratorKind::Dopri5, 1e-12, 1e-6)).unwrap();
    let (l, x) = max_difference(&tighter, &reference);
    assert!(
        l < 0.01e-9 && x < 0.001e-9,
        "reference not converged: {l:e} m, {x:e} m"
    );
    // The default integrator at the default tolerance: within 1 nm along every line of
    // action and 0.1 nm laterally (issue 4; measured 0.35 nm and 0.013 nm).
    let defaults = reference_config().simulation;
    assert_eq!(IntegratorKind::default(), IntegratorKind::Dopri5);
    assert_eq!(defaults.tolerance, 1e-6);
    let default = simulate(&first_20_ms(
        IntegratorKind::default(),
        defaults.tolerance,
        1e-6,
    ))
    .unwrap();
    let (l, x) = max_difference(&default, &reference);
    assert!(
        l < 1e-9 && x < 0.1e-9,
        "default integrator: {l:e} m, {x:e} m"
    );
    // An independent method converges to the same answer: the linear acceleration method at
    // 0.25 us is within 0.5 nm / 0.05 nm (measured 0.21 nm / 0.016 nm; second order: 3.0 nm
    // at 1 us, see `docs/performance.md`).
    let newmark = simulate(&first_20_ms(IntegratorKind::Newmark, 1e-6, 0.25e-6)).unwrap();
    let (l, x) = max_difference(&newmark, &reference);
    assert!(
        l < 0.5e-9 && x < 0.05e-9,
        "newmark 0.25 us: {l:e} m, {x:e} m"
    );
    // And so does the 8th-order pair with its own error estimate and continuous extension:
    // at 1e-11 within 0.01 nm / 0.001 nm (measured 0.0005 nm / 0.0001 nm), at 1e-7 inside
    // the accuracy targets (measured 0.11 nm / 0.0024 nm).
    for (tol, bound) in [(1e-11, (0.01e-9, 0.001e-9)), (1e-7, (1e-9, 0.1e-9))] {
        let dop853 = simulate(&first_20_ms(IntegratorKind::Dop853, tol, 1e-6)).unwrap();
        let (l, x) = max_difference(&dop853, &reference);
        assert!(
            l < bound.0 && x < bound.1,
            "dop853 {tol:e}: {l:e} m, {x:e} m"
        );
    }
}

#[test]
fn a_batch_gives_the_results_of_single_runs_in_input_order() {
    let gearboxes: Vec<Gearbox> = [90.0, 110.0, 130.0]
        .iter()
        .map(|&backlash| {
            let mut c = reference_config();
            c.simulation.duration_s = 0.01;
            c.simulation.discard_s = 0.0;
            c.simulation.integrator = IntegratorKind::Dopri5;
            c.gear_pairs.third.backlash_um = backlash;
            c.validate().unwrap()
        })
        .collect();
    let batch = simulate_batch(&gearboxes, 2);
    assert_eq!(batch.len(), 3);
    for (g, r) in gearboxes.iter().zip(batch) {
        assert_eq!(r.unwrap(), simulate(g).unwrap());
    }
}

/// The dense output's acceleration is the derivative of its velocity polynomial, for both
/// explicit pairs' forms (one evaluation of the alternating form serves both): against a
/// central difference of the velocity, and the form's end values r0 and r0 + r1.
#[test]
fn the_dense_outputs_acceleration_is_the_derivative_of_its_velocity() {
    let coefficients = |n: usize, seed: f64| -> Vec<SVector<f64, 2>> {
        (0..n)
            .map(|i| SVector::from([sin(seed + 1.3 * i as f64), cos(seed + 0.7 * i as f64)]))
            .collect()
    };
    let state = |t: f64| StepState {
        t,
        q: SVector::zeros(),
        v: SVector::zeros(),
        a: SVector::zeros(),
    };
    let (prev, next) = (state(0.3), state(0.3 + 2e-5));
    let dt = next.t - prev.t;
    let (q5, v5): ([SVector<f64, 2>; 5], [SVector<f64, 2>; 5]) = (
        coefficients(5, 0.1).try_into().unwrap(),
        coefficients(5, 2.0).try_into().unwrap(),
    );
    let (q8, v8): ([SVector<f64, 2>; 8], [SVector<f64, 2>; 8]) = (
        coefficients(8, 0.4).try_into().unwrap(),
        coefficients(8, 3.0).try_into().unwrap(),
    );
    for (dense, q, v) in [
        (Dense::Quartic { q: &q5, v: &v5 }, &q5[..], &v5[..]),
        (Dense::Septic { q: &q8, v: &v8 }, &q8[..], &v8[..]),
    ] {
        let step = Step {
            prev: &prev,
            next: &next,
            dense,
        };
        let at = |th: f64| step.interpolate(prev.t + th * dt);
        for (th, q_end, v_end) in [(0.0, q[0], v[0]), (1.0, q[0] + q[1], v[0] + v[1])] {
            let (qe, ve, _) = at(th);
            assert!((qe - q_end).norm() < 1e-15 && (ve - v_end).norm() < 1e-15);
        }
        // The central difference is off by h^2 / 6 times the third derivative in theta, a
        // few tens of the coefficients here: about 1e-7 of them per dt at h = 1e-4.
        let h = 1e-4;
        for th in [0.05, 0.3, 0.5, 0.77, 0.95] {
            let (_, _, a) = at(th);
            let difference = (at(th + h).1 - at(th - h).1) / (2.0 * h * dt);
            assert!(
                (a - difference).norm() < 1e-6 / dt,
                "theta {th}: {a:?} against {difference:?}"
            );
        }
    }
}
