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
use crate::math::powf;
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
    /// The embedded pair.
    pub pair: PairKind,
}

/// Which embedded pair [`integrate`] runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum PairKind {
    /// Dormand-Prince 5(4), this module's pair.
    #[default]
    Dopri5,
    /// Dormand-Prince 8(5,3), [`super::dop853`].
    Dop853,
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
            pair: PairKind::Dopri5,
        }
    }

    /// The same settings with the pair `pair`.
    pub fn with_pair(self, pair: PairKind) -> AdaptiveSettings {
        AdaptiveSettings { pair, ..self }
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

/// A state of the first-order form, (q, v), or its derivative, (v, a).
pub(super) type Pair<const N: usize> = (SVector<f64, N>, SVector<f64, N>);

/// The right-hand side y' = (v, M^-1 F(t, q, v)) of the first-order form, counting its
/// evaluations.
pub(super) struct Rhs<'s, const N: usize, S: Dynamics<N>> {
    system: &'s S,
    inv_mass: SVector<f64, N>,
    evaluations: u64,
    /// Receives the films and forces of the inner stages.
    scratch: Evaluation<N>,
}

impl<const N: usize, S: Dynamics<N>> Rhs<'_, N, S> {
    /// y' at (t, y), with the evaluation's films and forces left in `out`.
    #[inline]
    pub(super) fn at(&mut self, t: f64, y: &Pair<N>, out: &mut Evaluation<N>) -> Pair<N> {
        derivative(
            self.system,
            &self.inv_mass,
            &mut self.evaluations,
            (t, y),
            out,
        )
    }

    /// y' at (t, y) of an inner stage, whose films nobody reads.
    #[inline]
    pub(super) fn stage(&mut self, t: f64, y: &Pair<N>) -> Pair<N> {
        let scratch = &mut self.scratch;
        derivative(
            self.system,
            &self.inv_mass,
            &mut self.evaluations,
            (t, y),
            scratch,
        )
    }
}

/// y' = (v, M^-1 F(t, q, v)) at (t, y), counted in `evaluations`, with the evaluation left
/// in `out`: the one body of [`Rhs::at`] and [`Rhs::stage`].
#[inline]
fn derivative<const N: usize, S: Dynamics<N>>(
    system: &S,
    inv_mass: &SVector<f64, N>,
    evaluations: &mut u64,
    (t, y): (f64, &Pair<N>),
    out: &mut Evaluation<N>,
) -> Pair<N> {
    system.evaluate(t, &y.0, &y.1, false, out);
    *evaluations += 1;
    (y.1, out.force.component_mul(inv_mass))
}

/// `y0 + dt sum_i a_i k_i`: a stage's state from the earlier stages' derivatives.
#[inline]
pub(super) fn combine<const N: usize>(y0: &Pair<N>, dt: f64, terms: &[(f64, &Pair<N>)]) -> Pair<N> {
    let mut y = *y0;
    for (a, k) in terms {
        y.0.axpy(dt * a, &k.0, 1.0);
        y.1.axpy(dt * a, &k.1, 1.0);
    }
    y
}

/// The error norm of the module docs before the division by tol L: lengths through the
/// system's length scale, velocities times tau.
pub(super) struct Norm<const N: usize> {
    scale: SVector<f64, N>,
    tau: f64,
}

impl<const N: usize> Norm<N> {
    /// The largest scaled component of a difference of states.
    pub(super) fn max(&self, e: &Pair<N>) -> f64 {
        let mut err: f64 = 0.0;
        for i in 0..N {
            err = err
                .max((e.0[i] * self.scale[i]).abs())
                .max((self.tau * e.1[i] * self.scale[i]).abs());
        }
        err
    }

    /// Hairer's estimate of the spectral radius rho = |k_b - k_a| / |y_b - y_a| from two
    /// stages at one point in time, in the scaled norm; 0 when the two states coincide.
    pub(super) fn spectral_radius(
        &self,
        (ka, kb): (&Pair<N>, &Pair<N>),
        (ya, yb): (&Pair<N>, &Pair<N>),
    ) -> f64 {
        let (mut num, mut den) = (0.0, 0.0);
        for i in 0..N {
            let s = self.scale[i];
            let dq = (kb.0[i] - ka.0[i]) * s;
            let dv = (kb.1[i] - ka.1[i]) * s * self.tau;
            num += dq * dq + dv * dv;
            let yq = (yb.0[i] - ya.0[i]) * s;
            let yv = (yb.1[i] - ya.1[i]) * s * self.tau;
            den += yq * yq + yv * yv;
        }
        if den > 0.0 { (num / den).sqrt() } else { 0.0 }
    }
}

/// One trial step of an embedded pair.
pub(super) struct Trial<const N: usize> {
    /// The state at the step's end.
    pub(super) y1: Pair<N>,
    /// y' there: the first stage of the next step (both pairs are "first same as last").
    pub(super) k_end: Pair<N>,
    /// The error norm ([`Norm`]) of the step.
    pub(super) error: f64,
    /// dt times the pair's estimate of the spectral radius.
    pub(super) stiffness: f64,
}

impl<const N: usize> Trial<N> {
    /// The trial step of length `dt` that ends at `y1` with y' = `k_end` there and the error
    /// norm `error`. Its stiffness is estimated ([`Norm::spectral_radius`]) from the end and
    /// `last`, the pair's last inner stage (its state and y'), taken at the same time.
    pub(super) fn new(
        norm: &Norm<N>,
        dt: f64,
        (y1, k_end): (Pair<N>, Pair<N>),
        error: f64,
        last: (&Pair<N>, &Pair<N>),
    ) -> Trial<N> {
        let stiffness = dt * norm.spectral_radius((last.1, &k_end), (last.0, &y1));
        Trial {
            y1,
            k_end,
            error,
            stiffness,
        }
    }
}

/// An embedded explicit Runge-Kutta pair, as [`drive`] runs it.
pub(super) trait EmbeddedPair<const N: usize> {
    /// The step-size controller's constants.
    const CONTROL: ControlConstants;
    /// Where the method's stability region meets the negative real axis: a step with
    /// dt rho beyond it counts as [`SolverStats::stiff_steps`].
    const STABILITY_BOUNDARY: f64;

    /// A trial step of length `dt` from (t, y0) with y'(t) = `k1`, ending at `t1` (`times`
    /// = (t, dt, t1)); the
    /// films and forces of the end state are left in `end`.
    fn attempt<S: Dynamics<N>>(
        &mut self,
        rhs: &mut Rhs<'_, N, S>,
        norm: &Norm<N>,
        times: (f64, f64, f64),
        y0: &Pair<N>,
        k1: &Pair<N>,
        end: &mut Evaluation<N>,
    ) -> Trial<N>;

    /// The continuous extension of the step just accepted, from the stages of the last
    /// attempt and any further evaluations the pair's extension needs.
    fn dense<S: Dynamics<N>>(
        &mut self,
        rhs: &mut Rhs<'_, N, S>,
        times: (f64, f64),
        y0: &Pair<N>,
        trial: &Trial<N>,
    ) -> Dense<'_, N>;
}

/// Integrates from (t0, q0, v0) to t_end with the embedded pair of `settings` (Dormand-Prince
/// 5(4) unless told otherwise), reporting each accepted step with its continuous extension
/// to `observer`.
pub fn integrate<const N: usize, S: Dynamics<N>, O: StepObserver<N>>(
    system: &S,
    t0: f64,
    t_end: f64,
    q0: SVector<f64, N>,
    v0: SVector<f64, N>,
    settings: &AdaptiveSettings,
    observer: &mut O,
) -> Result<SolverStats, SimulationError> {
    let span = (t0, t_end);
    match settings.pair {
        PairKind::Dopri5 => drive(
            &mut Dopri5::default(),
            system,
            span,
            (q0, v0),
            settings,
            observer,
        ),
        PairKind::Dop853 => {
            let mut pair = super::dop853::Dop853::default();
            drive(&mut pair, system, span, (q0, v0), settings, observer)
        }
    }
}

/// The step loop of the embedded pairs: trial steps; rejections (an error above 1, or a
/// negative film or non-finite error, then the step is quartered); the PI controller; the
/// stiffness count; and the report of each accepted step with the pair's continuous
/// extension.
pub(super) fn drive<const N: usize, S, O, P>(
    pair: &mut P,
    system: &S,
    (t0, t_end): (f64, f64),
    (q0, v0): Pair<N>,
    settings: &AdaptiveSettings,
    observer: &mut O,
) -> Result<SolverStats, SimulationError>
where
    S: Dynamics<N>,
    O: StepObserver<N>,
    P: EmbeddedPair<N>,
{
    let norm = Norm {
        scale: system.length_scale(),
        tau: settings.velocity_time,
    };
    let floor = system.film_floor();
    let inv_tol = 1.0 / (settings.tolerance * settings.displacement_scale);
    let mut stats = SolverStats {
        smallest_step_s: f64::INFINITY,
        ..SolverStats::default()
    };
    let mut rhs = Rhs {
        system,
        inv_mass: system.mass().map(|m| 1.0 / m),
        evaluations: 0,
        scratch: Evaluation::default(),
    };
    let mut end_eval = Evaluation::<N>::default();
    // k1 = (v, a), the first stage's derivative.
    let mut k1 = rhs.at(t0, &(q0, v0), &mut end_eval);
    let mut state = StepState {
        t: t0,
        q: q0,
        v: v0,
        a: k1.1,
    };
    state.check_finite("the initial acceleration")?;
    let film_count = end_eval.film_count;
    let mut dt = settings.initial_step.min(settings.max_step);
    let mut controller = Controller::new(P::CONTROL);
    while t_end - state.t > 1e-15 * t_end.abs().max(1.0) {
        dt = dt.clamp(settings.min_step, settings.max_step);
        let last = dt >= t_end - state.t;
        if last {
            dt = t_end - state.t;
        }
        let t = state.t;
        let y0 = (state.q, state.v);
        let t1 = if last { t_end } else { t + dt };
        let trial = pair.attempt(&mut rhs, &norm, (t, dt, t1), &y0, &k1, &mut end_eval);
        let err = trial.error * inv_tol;
        let negative_film = end_eval.films[..film_count].iter().position(|f| f.h <= 0.0);
        if negative_film.is_some() || !err.is_finite() {
            stats.rejected_steps += 1;
            controller.last_rejected = true;
            dt *= 0.25;
            if dt < settings.min_step {
                let reason = match negative_film {
                    Some(i) => format!(
                        "film {i} would become negative (h = {:.3e} m) at t = {t1:.6e} s",
                        end_eval.films[i].h
                    ),
                    None => format!("non-finite error estimate at t = {t1:.6e} s"),
                };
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
        if trial.stiffness > P::STABILITY_BOUNDARY {
            stats.stiff_steps += 1;
        }
        let next = StepState {
            t: t1,
            q: trial.y1.0,
            v: trial.y1.1,
            a: trial.k_end.1,
        };
        let dense = pair.dense(&mut rhs, (t, dt), &y0, &trial);
        let step = Step {
            prev: &state,
            next: &next,
            dense,
        };
        accept_step(&step, dt, &end_eval, floor, &mut stats, observer)?;
        state = next;
        k1 = trial.k_end;
        dt /= controller.accepted(err);
    }
    stats.force_evaluations = rhs.evaluations;
    if stats.steps == 0 {
        stats.smallest_step_s = 0.0;
    }
    Ok(stats)
}

/// The constants of a pair's PI step-size controller (Hairer's DOPRI5 and DOP853 codes):
/// the next step is dt / fac with fac = err^expo / err_old^beta / 0.9, kept within
/// [smallest_divisor, largest_divisor].
pub(super) struct ControlConstants {
    /// The exponent of the last error.
    pub(super) expo: f64,
    /// The exponent of the last accepted error (0: a pure I controller).
    pub(super) beta: f64,
    /// The largest divisor (the step shrinks at most by this factor).
    pub(super) largest_divisor: f64,
    /// The smallest divisor (the step grows at most by its inverse).
    pub(super) smallest_divisor: f64,
}

/// The PI step-size controller.
struct Controller {
    constants: ControlConstants,
    /// The error of the last accepted step (at least 1e-4).
    fac_old: f64,
    /// Whether the last attempt was rejected (then the step may not grow).
    last_rejected: bool,
}

impl Controller {
    const SAFETY: f64 = 0.9;

    fn new(constants: ControlConstants) -> Controller {
        Controller {
            constants,
            fac_old: 1e-4,
            last_rejected: false,
        }
    }

    /// The divisor of the step after a rejection with error `err` > 1.
    fn rejected(&mut self, err: f64) -> f64 {
        self.last_rejected = true;
        (powf(err, self.constants.expo) / Self::SAFETY).min(self.constants.largest_divisor)
    }

    /// The divisor of the step after an accepted step with error `err` <= 1 (no growth right
    /// after a rejection).
    fn accepted(&mut self, err: f64) -> f64 {
        let c = &self.constants;
        let fac = (powf(err, c.expo) / powf(self.fac_old, c.beta) / Self::SAFETY)
            .clamp(c.smallest_divisor, c.largest_divisor);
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

/// What a pair keeps between its attempt and its continuous extension: the K stage
/// derivatives of the last attempt (k[i] is stage i + 1) and the R coefficients of the
/// extension of the coordinates and of the velocities over the last accepted step.
pub(super) struct Stages<const N: usize, const K: usize, const R: usize> {
    pub(super) k: [Pair<N>; K],
    pub(super) r: ([SVector<f64, N>; R], [SVector<f64, N>; R]),
}

impl<const N: usize, const K: usize, const R: usize> Default for Stages<N, K, R> {
    fn default() -> Self {
        let zero = SVector::zeros();
        Stages {
            k: [(zero, zero); K],
            r: ([zero; R], [zero; R]),
        }
    }
}

/// Dormand-Prince 5(4): six stages and Hairer's five coefficients of its extension.
#[derive(Default)]
struct Dopri5<const N: usize>(Stages<N, 6, 5>);

impl<const N: usize> EmbeddedPair<N> for Dopri5<N> {
    const CONTROL: ControlConstants = ControlConstants {
        expo: 0.2 - 0.04 * 0.75,
        beta: 0.04,
        largest_divisor: 5.0,
        smallest_divisor: 0.1,
    };
    const STABILITY_BOUNDARY: f64 = 3.25;

    fn attempt<S: Dynamics<N>>(
        &mut self,
        rhs: &mut Rhs<'_, N, S>,
        norm: &Norm<N>,
        (t, dt, t1): (f64, f64, f64),
        y0: &Pair<N>,
        k1: &Pair<N>,
        end: &mut Evaluation<N>,
    ) -> Trial<N> {
        let k1 = *k1;
        let stage = |c: &[(f64, &Pair<N>)]| combine(y0, dt, c);
        let k2 = rhs.stage(t + C2 * dt, &stage(&[(A21, &k1)]));
        let k3 = rhs.stage(t + C3 * dt, &stage(&[(A31, &k1), (A32, &k2)]));
        let k4 = rhs.stage(t + C4 * dt, &stage(&[(A41, &k1), (A42, &k2), (A43, &k3)]));
        let y5 = stage(&[(A51, &k1), (A52, &k2), (A53, &k3), (A54, &k4)]);
        let k5 = rhs.stage(t + C5 * dt, &y5);
        let y6 = stage(&[(A61, &k1), (A62, &k2), (A63, &k3), (A64, &k4), (A65, &k5)]);
        let k6 = rhs.stage(t1, &y6);
        let y1 = stage(&[(A71, &k1), (A73, &k3), (A74, &k4), (A75, &k5), (A76, &k6)]);
        let k7 = rhs.at(t1, &y1, end);
        // The difference of the 5th- and embedded 4th-order solutions, dt sum_i E_i k_i.
        let e = [
            (E1, &k1),
            (E3, &k3),
            (E4, &k4),
            (E5, &k5),
            (E6, &k6),
            (E7, &k7),
        ];
        let zero = SVector::zeros();
        let error = norm.max(&combine(&(zero, zero), dt, &e));
        self.0.k = [k1, k2, k3, k4, k5, k6];
        Trial::new(norm, dt, (y1, k7), error, (&y6, &k6))
    }

    fn dense<S: Dynamics<N>>(
        &mut self,
        _rhs: &mut Rhs<'_, N, S>,
        (_, dt): (f64, f64),
        y0: &Pair<N>,
        trial: &Trial<N>,
    ) -> Dense<'_, N> {
        let Stages { k, r } = &mut self.0;
        let [k1, k2, k3, k4, k5, k6] = k;
        let k7 = &trial.k_end;
        r.0 = dense_coefficients(
            &y0.0,
            &trial.y1.0,
            [&k1.0, &k2.0, &k3.0, &k4.0, &k5.0, &k6.0, &k7.0],
            dt,
        );
        r.1 = dense_coefficients(
            &y0.1,
            &trial.y1.1,
            [&k1.1, &k2.1, &k3.1, &k4.1, &k5.1, &k6.1, &k7.1],
            dt,
        );
        Dense::Quartic { q: &r.0, v: &r.1 }
    }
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
