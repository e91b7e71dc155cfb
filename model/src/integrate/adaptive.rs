//! The error-controlled explicit Runge-Kutta method of Dormand and Prince, 5th order with an
//! embedded 4th-order error estimate and Hairer's 4th-order continuous extension (Hairer,
//! Norsett and Wanner, "Solving ODEs I", section II.5 and code DOPRI5), applied to the
//! first-order form y = (q, v), y' = (v, M^-1 F(t, q, v)).
//!
//! **Error norm.** Coordinates are compared as lengths through the system's length scale
//! (angles times their base radius), so that a wheel's growing angle does not loosen the
//! tolerance: the error of a step is
//!
//! ```text
//! err = max_i max(|e_q,i| s_i, tau |e_v,i| s_i) / (tol * L)
//! ```
//!
//! with `L = 50 um` (half the smallest backlash: the scale of the film gaps) and
//! `tau = 10 ms` (a wheel's speed error becomes a displacement error over its free flight
//! between impacts, so a velocity error of L tol / tau counts like a displacement error of
//! L tol; weighting the shafts' velocities with their 0.1 ms period instead made the
//! line-of-action error five times larger at equal cost). At the default `tol = 1e-6` this
//! asks for 0.05 nm per step and gives about 0.5 nm over the first 20 ms of the reference
//! gearbox (`docs/performance.md`). The step is accepted when err <= 1 and the next one is
//! chosen by the PI controller of DOPRI5 (exponents 0.2 - 0.75 beta and beta = 0.04, safety
//! 0.9, change limited to a factor 0.2..10 per step, no growth right after a rejection).
//! The step is at most 0.1 ms; the output samples come from the continuous extension
//! ([`super::Dense::Quartic`]), so they never shorten it.
//!
//! **Films.** A step whose end state has a negative film gap is rejected and quartered, as in
//! the linear acceleration method; loads inside a step are evaluated at the film floor when
//! a trial state undershoots it, which the error estimate then rejects.
//!
//! **Stiffness.** The squeeze term makes the films stiff near an impact. DOPRI5's stiffness
//! estimate (dt * rho with rho = |k7 - k6| / |y7 - y6|, in the same scaled norm) is counted
//! as [`SolverStats::stiff_steps`] when it exceeds 3.25, the edge of the method's stability
//! region on the negative real axis: it measures how often stability rather than accuracy
//! limits the step.

use super::{Dense, SolverStats, Step, StepObserver, StepState, accept_step};
use crate::error::SimulationError;
use crate::system::{Dynamics, Evaluation};
use nalgebra::SVector;

/// Settings of the adaptive method.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AdaptiveSettings {
    /// Relative tolerance `tol` (`simulation.tolerance`).
    pub tolerance: f64,
    /// Displacement scale L of the error norm, m.
    pub displacement_scale: f64,
    /// Time scale tau that turns velocity errors into displacements, s.
    pub velocity_time: f64,
    /// Largest step, s.
    pub max_step: f64,
    /// Smallest step before the run fails, s.
    pub min_step: f64,
    /// First step tried, s.
    pub initial_step: f64,
}

impl AdaptiveSettings {
    /// Settings with the given tolerance and defaults otherwise.
    pub fn new(tolerance: f64) -> AdaptiveSettings {
        AdaptiveSettings {
            tolerance,
            displacement_scale: 5e-5,
            velocity_time: 1e-2,
            max_step: 1e-4,
            min_step: 1e-14,
            initial_step: 1e-7,
        }
    }
}

// Dormand-Prince 5(4) coefficients.
const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const A71: f64 = 35.0 / 384.0;
const A73: f64 = 500.0 / 1113.0;
const A74: f64 = 125.0 / 192.0;
const A75: f64 = -2187.0 / 6784.0;
const A76: f64 = 11.0 / 84.0;
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;
const D1: f64 = -12715105075.0 / 11282082432.0;
const D3: f64 = 87487479700.0 / 32700410799.0;
const D4: f64 = -10690763975.0 / 1880347072.0;
const D5: f64 = 701980252875.0 / 199316789632.0;
const D6: f64 = -1453857185.0 / 822651844.0;
const D7: f64 = 69997945.0 / 29380423.0;

/// A state of the first-order form: (q, v).
type Pair<const N: usize> = (SVector<f64, N>, SVector<f64, N>);

/// Integrates from (t0, q0, v0) to t_end with Dormand-Prince 5(4), reporting each accepted
/// step with its continuous extension to `observer`.
pub fn integrate<const N: usize, S: Dynamics<N>, O: StepObserver<N>>(
    system: &S,
    t0: f64,
    t_end: f64,
    q0: SVector<f64, N>,
    v0: SVector<f64, N>,
    settings: &AdaptiveSettings,
    observer: &mut O,
) -> Result<SolverStats, SimulationError> {
    let inv_mass = system.mass().map(|m| 1.0 / m);
    let scale = system.length_scale();
    let floor = system.film_floor();
    let tau = settings.velocity_time;
    let inv_tol = 1.0 / (settings.tolerance * settings.displacement_scale);
    let mut stats = SolverStats {
        smallest_step_s: f64::INFINITY,
        ..SolverStats::default()
    };
    let mut eval = Evaluation::<N>::default();
    let accel = |t: f64, y: &Pair<N>, out: &mut Evaluation<N>, stats: &mut SolverStats| {
        system.evaluate(t, &y.0, &y.1, false, out);
        stats.force_evaluations += 1;
        out.force.component_mul(&inv_mass)
    };
    let mut state = StepState {
        t: t0,
        q: q0,
        v: v0,
        a: accel(t0, &(q0, v0), &mut eval, &mut stats),
    };
    state.check_finite("the initial acceleration")?;
    let film_count = eval.film_count;
    let mut dt = settings.initial_step.min(settings.max_step);
    let mut controller = Controller {
        fac_old: 1e-4,
        last_rejected: false,
    };
    let mut end_eval = Evaluation::<N>::default();
    let mut scratch = Evaluation::<N>::default();
    let mut reason = String::new();
    // k_i = (v_i, a_i), the stage derivatives.
    let mut k1: Pair<N> = (state.v, state.a);
    while t_end - state.t > 1e-15 * t_end.abs().max(1.0) {
        dt = dt.clamp(settings.min_step, settings.max_step);
        let last = dt >= t_end - state.t;
        if last {
            dt = t_end - state.t;
        }
        let t = state.t;
        let y0 = (state.q, state.v);
        let stage = |c: &[(f64, &Pair<N>)]| -> Pair<N> {
            let mut y = y0;
            for (a, k) in c {
                y.0.axpy(dt * a, &k.0, 1.0);
                y.1.axpy(dt * a, &k.1, 1.0);
            }
            y
        };
        let y2 = stage(&[(A21, &k1)]);
        let k2 = (y2.1, accel(t + C2 * dt, &y2, &mut scratch, &mut stats));
        let y3 = stage(&[(A31, &k1), (A32, &k2)]);
        let k3 = (y3.1, accel(t + C3 * dt, &y3, &mut scratch, &mut stats));
        let y4 = stage(&[(A41, &k1), (A42, &k2), (A43, &k3)]);
        let k4 = (y4.1, accel(t + C4 * dt, &y4, &mut scratch, &mut stats));
        let y5 = stage(&[(A51, &k1), (A52, &k2), (A53, &k3), (A54, &k4)]);
        let k5 = (y5.1, accel(t + C5 * dt, &y5, &mut scratch, &mut stats));
        let y6 = stage(&[(A61, &k1), (A62, &k2), (A63, &k3), (A64, &k4), (A65, &k5)]);
        let t1 = if last { t_end } else { t + dt };
        let k6 = (y6.1, accel(t1, &y6, &mut scratch, &mut stats));
        let y1 = stage(&[(A71, &k1), (A73, &k3), (A74, &k4), (A75, &k5), (A76, &k6)]);
        let k7 = (y1.1, accel(t1, &y1, &mut end_eval, &mut stats));
        let err = scaled_error(&[&k1, &k3, &k4, &k5, &k6, &k7], dt, &scale, tau) * inv_tol;
        let negative_film = end_eval.films[..film_count].iter().position(|f| f.h <= 0.0);
        if let Some(i) = negative_film {
            reason = format!(
                "film {i} would become negative (h = {:.3e} m) at t = {t1:.6e} s",
                end_eval.films[i].h
            );
        } else if !err.is_finite() {
            reason = format!("non-finite error estimate at t = {t1:.6e} s");
        }
        if negative_film.is_some() || !err.is_finite() {
            stats.rejected_steps += 1;
            controller.last_rejected = true;
            dt *= 0.25;
            if dt < settings.min_step {
                return Err(SimulationError::StepSizeTooSmall {
                    time: t,
                    step: dt,
                    min_step: settings.min_step,
                    reason,
                });
            }
            continue;
        }
        if err > 1.0 {
            stats.rejected_steps += 1;
            dt /= controller.rejected(err);
            if dt < settings.min_step {
                return Err(SimulationError::StepSizeTooSmall {
                    time: t,
                    step: dt,
                    min_step: settings.min_step,
                    reason: format!("error estimate {err:.3e} at t = {t1:.6e} s"),
                });
            }
            continue;
        }
        if stiffness_estimate((&k6, &k7), (&y6, &y1), &scale, tau) * dt > 3.25 {
            stats.stiff_steps += 1;
        }
        let rq = dense_coefficients(
            &y0.0,
            &y1.0,
            [&k1.0, &k2.0, &k3.0, &k4.0, &k5.0, &k6.0, &k7.0],
            dt,
        );
        let rv = dense_coefficients(
            &y0.1,
            &y1.1,
            [&k1.1, &k2.1, &k3.1, &k4.1, &k5.1, &k6.1, &k7.1],
            dt,
        );
        let next = StepState {
            t: t1,
            q: y1.0,
            v: y1.1,
            a: k7.1,
        };
        let step = Step {
            prev: &state,
            next: &next,
            dense: Dense::Quartic { q: &rq, v: &rv },
        };
        accept_step(&step, dt, &end_eval, floor, &mut stats, observer)?;
        state = next;
        k1 = k7;
        dt /= controller.accepted(err);
        reason.clear();
    }
    if stats.steps == 0 {
        stats.smallest_step_s = 0.0;
    }
    Ok(stats)
}

/// The PI step-size controller of DOPRI5 (exponents 0.2 - 0.75 beta and beta, safety 0.9).
struct Controller {
    /// The error of the last accepted step (at least 1e-4).
    fac_old: f64,
    /// Whether the last attempt was rejected (then the step may not grow).
    last_rejected: bool,
}

impl Controller {
    const BETA: f64 = 0.04;
    const EXPO: f64 = 0.2 - Self::BETA * 0.75;
    const SAFETY: f64 = 0.9;

    /// The divisor of the step after a rejection with error `err` > 1 (at most 5).
    fn rejected(&mut self, err: f64) -> f64 {
        self.last_rejected = true;
        (err.powf(Self::EXPO) / Self::SAFETY).min(5.0)
    }

    /// The divisor of the step after an accepted step with error `err` <= 1 (0.2 to 10 x
    /// growth, no growth right after a rejection).
    fn accepted(&mut self, err: f64) -> f64 {
        let fac =
            (err.powf(Self::EXPO) / self.fac_old.powf(Self::BETA) / Self::SAFETY).clamp(0.1, 5.0);
        self.fac_old = err.max(1e-4);
        let grow = if self.last_rejected {
            fac.max(1.0)
        } else {
            fac
        };
        self.last_rejected = false;
        grow
    }
}

/// The error norm of the module docs before the division by tol L: the largest scaled
/// component of the difference between the 5th- and embedded 4th-order solutions,
/// dt sum_i E_i k_i over the stages `k` = k1, k3, k4, k5, k6, k7.
fn scaled_error<const N: usize>(
    k: &[&Pair<N>; 6],
    dt: f64,
    scale: &SVector<f64, N>,
    tau: f64,
) -> f64 {
    let mut e = (SVector::<f64, N>::zeros(), SVector::<f64, N>::zeros());
    for (c, k) in [E1, E3, E4, E5, E6, E7].into_iter().zip(k) {
        e.0.axpy(dt * c, &k.0, 1.0);
        e.1.axpy(dt * c, &k.1, 1.0);
    }
    let mut err: f64 = 0.0;
    for i in 0..N {
        err = err
            .max((e.0[i] * scale[i]).abs())
            .max((tau * e.1[i] * scale[i]).abs());
    }
    err
}

/// DOPRI5's estimate of the spectral radius rho = |k7 - k6| / |y7 - y6| from the last two
/// stages (same point in time), in the scaled norm; 0 when the two states coincide.
fn stiffness_estimate<const N: usize>(
    (k6, k7): (&Pair<N>, &Pair<N>),
    (y6, y7): (&Pair<N>, &Pair<N>),
    scale: &SVector<f64, N>,
    tau: f64,
) -> f64 {
    let (mut num, mut den) = (0.0, 0.0);
    for i in 0..N {
        let s = scale[i];
        let dq = (k7.0[i] - k6.0[i]) * s;
        let dv = (k7.1[i] - k6.1[i]) * s * tau;
        num += dq * dq + dv * dv;
        let yq = (y7.0[i] - y6.0[i]) * s;
        let yv = (y7.1[i] - y6.1[i]) * s * tau;
        den += yq * yq + yv * yv;
    }
    if den > 0.0 { (num / den).sqrt() } else { 0.0 }
}

/// Coefficients r0..r4 of Hairer's continuous extension (contd5) of one component block over
/// a step of length `dt` from `y0` to `y1` with stage derivatives `k`.
fn dense_coefficients<const N: usize>(
    y0: &SVector<f64, N>,
    y1: &SVector<f64, N>,
    k: [&SVector<f64, N>; 7],
    dt: f64,
) -> [SVector<f64, N>; 5] {
    let ydiff = y1 - y0;
    let bspl = k[0] * dt - ydiff;
    [
        *y0,
        ydiff,
        bspl,
        ydiff - k[6] * dt - bspl,
        (k[0] * D1 + k[2] * D3 + k[3] * D4 + k[4] * D5 + k[5] * D6 + k[6] * D7) * dt,
    ]
}
