//! The linear acceleration method (Newmark, gamma = 1/2, beta = 1/6), implicit in the
//! nonlinear forces, as the paper uses it (its ref. 29).
//!
//! Per step, with a_{n+1} unknown:
//!
//! ```text
//! q_{n+1} = q_n + dt v_n + dt^2 ((1/2 - beta) a_n + beta a_{n+1})
//! v_{n+1} = v_n + dt ((1 - gamma) a_n + gamma a_{n+1})
//! M a_{n+1} = F(t_{n+1}, q_{n+1}, v_{n+1})
//! ```
//!
//! solved by Newton's method with the tangent M + beta dt^2 K + gamma dt C (K = -dF/dq,
//! C = -dF/dv). The step is at most `max_step`, and is cut so that no film changes by more
//! than the fraction `max_film_change` of itself in one step; a step whose Newton iterations
//! fail, or whose film change turns out too large, is rejected and retried with a smaller one.

use super::{Dense, SolverStats, Step, StepObserver, StepState, accept_step};
use crate::error::SimulationError;
use crate::system::{Dynamics, Evaluation};
use nalgebra::{Const, DimMin};

const BETA: f64 = 1.0 / 6.0;
const GAMMA: f64 = 0.5;

/// Settings of the linear acceleration method.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NewmarkSettings {
    /// Largest step, s.
    pub max_step: f64,
    /// Smallest step before the run fails, s.
    pub min_step: f64,
    /// Largest relative change of any film in one step.
    pub max_film_change: f64,
    /// Newton converges when the displacement correction, expressed as a length through the
    /// system's length scale, is below this, m.
    pub newton_tolerance: f64,
    /// Newton iterations before the step is rejected.
    pub max_newton_iterations: u32,
}

impl NewmarkSettings {
    /// Settings with the given largest step and film-change limit, and defaults otherwise.
    pub fn new(max_step: f64, max_film_change: f64) -> NewmarkSettings {
        NewmarkSettings {
            max_step,
            min_step: 1e-13,
            max_film_change,
            newton_tolerance: 1e-16,
            max_newton_iterations: 12,
        }
    }
}

/// Integrates from (t0, q0, v0) to t_end, reporting each accepted step to `observer`.
pub fn integrate<const N: usize, S: Dynamics<N>, O: StepObserver<N>>(
    system: &S,
    t0: f64,
    t_end: f64,
    q0: nalgebra::SVector<f64, N>,
    v0: nalgebra::SVector<f64, N>,
    settings: &NewmarkSettings,
    observer: &mut O,
) -> Result<SolverStats, SimulationError>
where
    Const<N>: DimMin<Const<N>, Output = Const<N>>,
{
    let mass = system.mass();
    let scale = system.length_scale();
    let floor = system.film_floor();
    let mut stats = SolverStats {
        smallest_step_s: f64::INFINITY,
        ..SolverStats::default()
    };
    let mut eval = Evaluation::<N>::default();
    system.evaluate(t0, &q0, &v0, false, &mut eval);
    stats.force_evaluations += 1;
    let mut state = StepState {
        t: t0,
        q: q0,
        v: v0,
        a: eval.force.component_div(&mass),
    };
    state.check_finite("the initial acceleration")?;
    let mut films = eval.films;
    let film_count = eval.film_count;
    let mut dt_next = settings.max_step;
    let mut trial = Evaluation::<N>::default();
    let mut reason = String::new();
    while t_end - state.t > 1e-15 * t_end.abs().max(1.0) {
        let mut dt = dt_next.min(settings.max_step);
        for f in &films[..film_count] {
            let rate = f.h_dot.abs() / f.h.max(floor);
            if rate * dt > settings.max_film_change {
                dt = settings.max_film_change / rate;
            }
        }
        dt = dt.max(settings.min_step);
        let last = dt >= t_end - state.t;
        if last {
            dt = t_end - state.t;
        }
        let t1 = if last { t_end } else { state.t + dt };
        // Newton iterations on a_{n+1}, starting from a_n.
        let mut a = state.a;
        let mut converged = false;
        let mut iterations = 0;
        let (cq, cv) = (BETA * dt * dt, GAMMA * dt);
        let q_pred = state.q + state.v * dt + state.a * ((0.5 - BETA) * dt * dt);
        let v_pred = state.v + state.a * ((1.0 - GAMMA) * dt);
        while iterations < settings.max_newton_iterations {
            iterations += 1;
            let q = q_pred + a * cq;
            let v = v_pred + a * cv;
            system.evaluate(t1, &q, &v, true, &mut trial);
            stats.force_evaluations += 1;
            let residual = mass.component_mul(&a) - trial.force;
            let mut jac = trial.stiffness * cq + trial.damping * cv;
            for i in 0..N {
                jac[(i, i)] += mass[i];
            }
            let Some(delta) = jac.lu().solve(&residual) else {
                reason = format!("singular Newton tangent at t = {t1:.6e} s");
                break;
            };
            a -= delta;
            if !a.iter().all(|x| x.is_finite()) {
                reason = format!("non-finite acceleration in Newton iterations at t = {t1:.6e} s");
                break;
            }
            let correction = (delta * cq).component_mul(&scale).amax();
            if correction
                <= settings
                    .newton_tolerance
                    .max(1e-13 * cq * a.component_mul(&scale).amax())
            {
                converged = true;
                break;
            }
        }
        stats.newton_iterations += u64::from(iterations);
        if converged {
            // The films of the accepted state are those of the last Newton evaluation, which
            // differ from the converged state by less than the Newton tolerance.
            let worst = worst_film_change(&films[..film_count], &trial.films[..film_count], floor);
            if let Some((i, change, h)) = worst.filter(|w| w.1 > 2.0 * settings.max_film_change) {
                converged = false;
                reason = format!(
                    "film {i} changed by {:.0} % in one step (to h = {h:.3e} m)",
                    change * 100.0
                );
            }
        } else if reason.is_empty() {
            reason = format!("Newton iterations did not converge at t = {t1:.6e} s");
        }
        if !converged {
            stats.rejected_steps += 1;
            dt_next = 0.25 * dt;
            if dt_next < settings.min_step {
                return Err(SimulationError::StepSizeTooSmall {
                    time: state.t,
                    step: dt_next,
                    min_step: settings.min_step,
                    reason,
                });
            }
            reason.clear();
            continue;
        }
        reason.clear();
        let next = StepState {
            t: t1,
            q: q_pred + a * cq,
            v: v_pred + a * cv,
            a,
        };
        let step = Step {
            prev: &state,
            next: &next,
            dense: Dense::Cubic,
        };
        accept_step(&step, dt, &trial, floor, &mut stats, observer)?;
        films = trial.films;
        state = next;
        dt_next = if iterations <= 3 { dt * 1.5 } else { dt };
    }
    if stats.steps == 0 {
        stats.smallest_step_s = 0.0;
    }
    Ok(stats)
}

/// The film with the largest relative change between two states: (index, change, new h).
fn worst_film_change(
    before: &[crate::system::FilmState],
    after: &[crate::system::FilmState],
    floor: f64,
) -> Option<(usize, f64, f64)> {
    before
        .iter()
        .zip(after)
        .enumerate()
        .map(|(i, (b, a))| {
            let change = if a.h <= 0.0 {
                f64::INFINITY
            } else {
                (a.h - b.h).abs() / a.h.min(b.h).max(floor)
            };
            (i, change, a.h)
        })
        .max_by(|x, y| x.1.total_cmp(&y.1))
}
