//! Time integration of M a = F(t, q, v).
//!
//! [`newmark`] is the paper's linear acceleration method; [`adaptive`] the error-controlled
//! Dormand-Prince 5(4) pair with its dense output, and [`dop853`] the 8th-order pair of the
//! same authors in the same step loop. Integrators report every accepted step to
//! a [`StepObserver`] as a [`Step`], which carries the step's own interpolant; the observer
//! samples the output with it, accumulates metrics and may stop the run.

pub mod adaptive;
pub mod dop853;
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
    /// An error naming `what` and the time if any coordinate, velocity or acceleration is not
    /// a finite number.
    pub fn check_finite(&self, what: &str) -> Result<(), crate::error::SimulationError> {
        let finite = self
            .q
            .iter()
            .chain(self.v.iter())
            .chain(self.a.iter())
            .all(|x| x.is_finite());
        if finite {
            Ok(())
        } else {
            Err(crate::error::SimulationError::NonFinite {
                time: self.t,
                what: what.to_string(),
            })
        }
    }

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

/// The dense output of one step.
#[derive(Debug, Clone, Copy)]
pub enum Dense<'a, const N: usize> {
    /// The linear acceleration method's cubic ([`StepState::interpolate`]).
    Cubic,
    /// A polynomial in theta = (t - t0) / dt per coordinate and velocity, in the form of
    /// Hairer's DOPRI5 continuous extension:
    /// y(theta) = r0 + theta (r1 + (1 - theta) (r2 + theta (r3 + (1 - theta) r4))).
    Quartic {
        /// Coefficients r0..r4 of the coordinates.
        q: &'a [SVector<f64, N>; 5],
        /// Coefficients r0..r4 of the velocities.
        v: &'a [SVector<f64, N>; 5],
    },
    /// The same alternating form with eight coefficients, Hairer's DOP853 extension:
    /// y(theta) = r0 + theta (r1 + (1 - theta) (r2 + theta (r3 + (1 - theta) (r4 + theta (r5
    /// + (1 - theta) (r6 + theta r7)))))).
    Septic {
        /// Coefficients r0..r7 of the coordinates.
        q: &'a [SVector<f64, N>; 8],
        /// Coefficients r0..r7 of the velocities.
        v: &'a [SVector<f64, N>; 8],
    },
}

/// The alternating form of [`Dense`] at theta: r0 + theta (r1 + (1 - theta) (r2 + ...)),
/// with its derivative in theta.
fn alternating<const N: usize>(
    r: &[SVector<f64, N>],
    th: f64,
) -> (SVector<f64, N>, SVector<f64, N>) {
    let n = r.len();
    let (mut p, mut dp) = (r[n - 1], SVector::zeros());
    for i in (0..n - 1).rev() {
        // Even positions multiply by theta, odd ones by 1 - theta.
        let (f, df) = if i % 2 == 0 {
            (th, 1.0)
        } else {
            (1.0 - th, -1.0)
        };
        dp = p * df + dp * f;
        p = r[i] + p * f;
    }
    (p, dp)
}

/// One accepted step with its interpolant.
#[derive(Debug, Clone, Copy)]
pub struct Step<'a, const N: usize> {
    /// The state at the start.
    pub prev: &'a StepState<N>,
    /// The state at the end.
    pub next: &'a StepState<N>,
    /// The dense output between them.
    pub dense: Dense<'a, N>,
}

impl<const N: usize> Step<'_, N> {
    /// The step's own interpolant at time t inside it: (q, v, a). For the polynomials of the
    /// explicit pairs, a is the derivative of the velocity polynomial.
    pub fn interpolate(&self, t: f64) -> (SVector<f64, N>, SVector<f64, N>, SVector<f64, N>) {
        let (q, v): (&[SVector<f64, N>], &[SVector<f64, N>]) = match self.dense {
            Dense::Cubic => return self.prev.interpolate(self.next, t),
            Dense::Quartic { q, v } => (q, v),
            Dense::Septic { q, v } => (q, v),
        };
        let dt = self.next.t - self.prev.t;
        let th = ((t - self.prev.t) / dt).clamp(0.0, 1.0);
        let (v, dv) = alternating(v, th);
        (alternating(q, th).0, v, dv / dt)
    }
}

/// Receives every accepted step.
pub trait StepObserver<const N: usize> {
    /// Called by the integrators after each accepted step, from `step.prev` to `step.next`
    /// with the step's interpolant; `eval` holds the films and forces at `step.next`.
    /// Returning `Break` stops the run (cancellation).
    fn accepted_step(&mut self, step: &Step<'_, N>, eval: &Evaluation<N>) -> ControlFlow<()>;
}

/// What both integrators do with an accepted step of length `dt`: check that its end state is
/// finite, count it (with the films at its end below the film floor), and report it to the
/// observer; an observer's `Break` becomes [`SimulationError::Cancelled`].
///
/// [`SimulationError::Cancelled`]: crate::error::SimulationError::Cancelled
fn accept_step<const N: usize, O: StepObserver<N>>(
    step: &Step<'_, N>,
    dt: f64,
    eval: &Evaluation<N>,
    film_floor: f64,
    stats: &mut SolverStats,
    observer: &mut O,
) -> Result<(), crate::error::SimulationError> {
    step.next.check_finite("the state")?;
    stats.steps += 1;
    stats.smallest_step_s = stats.smallest_step_s.min(dt);
    stats.largest_step_s = stats.largest_step_s.max(dt);
    if eval.films[..eval.film_count]
        .iter()
        .any(|f| f.h < film_floor)
    {
        stats.film_floor_steps += 1;
    }
    match observer.accepted_step(step, eval) {
        ControlFlow::Continue(()) => Ok(()),
        ControlFlow::Break(()) => {
            Err(crate::error::SimulationError::Cancelled { time: step.next.t })
        }
    }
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
    /// Accepted steps of the explicit adaptive method at which its stiffness estimate
    /// (Hairer's dt * rho > 3.25, rho estimated from the last two stages) says the step was
    /// limited by stability rather than accuracy. Always 0 for the linear acceleration method.
    #[serde(default)]
    pub stiff_steps: u64,
}
