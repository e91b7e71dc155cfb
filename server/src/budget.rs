//! The compute cost of a configuration, estimated at submission and checked against the
//! per-job budget (`--job-budget`, default 15 minutes), so that a valid but
//! hours-long configuration is refused with the fields that drive its cost instead of
//! holding a worker until the time limit.
//!
//! cost = steps per simulated second (from the integrator) x `duration_s` x seconds per
//! step, with the coefficients measured on the reference gearbox with the release build by
//! `scripts/measure-cost.py` (command and figures in docs/service.md, "Compute budget"):
//!
//! - `newmark`: the step is at most `step_s` and cut further where a film changes fast, so
//!   steps per second = max(1 / `step_s`, the film-limited rate measured at a large
//!   `step_s`);
//! - `dopri5` and `dop853`: the error-controlled step shrinks with the tolerance as a power
//!   law, steps per second = A x `tolerance`^-B (fitted from 1e-4 to 1e-12, each pair its
//!   own A, B and cost of a step), and at least 1 / (the largest step, 1e-4 s).

use crate::error::ApiError;
use model::FieldError;
use model::config::{IntegratorKind, SimulationConfig};
use model::integrate::adaptive::AdaptiveSettings;
use model::ranges::Allowed;
use std::time::Duration;

/// Newmark: wall seconds per accepted step (release build, reference gearbox, at the default
/// `step_s` = 1e-6: 8.5 us; at 1e-7 the Newton iterations converge sooner, 3.8 us, so the
/// estimate is on the safe side for smaller steps).
pub const NEWMARK_S_PER_STEP: f64 = 8.5e-6;
/// Newmark: accepted steps per simulated second at a step so large (`step_s` = 1e-4) that
/// the film-change limit sets the step.
pub const NEWMARK_FILM_STEPS_PER_S: f64 = 3.74e4;
/// Dopri5: wall seconds per accepted step.
pub const DOPRI5_S_PER_STEP: f64 = 3.8e-6;
/// Dopri5: steps per simulated second = A x tolerance^-B.
pub const DOPRI5_A: f64 = 3592.0;
/// See [`DOPRI5_A`] (an order-5 method: about 1/5).
pub const DOPRI5_B: f64 = 0.2055;
/// Dop853: wall seconds per accepted step (12 evaluations, 3 more for the output, and its
/// rejections): 3.10 x Dopri5's, the ratio measured side by side (docs/service.md).
pub const DOP853_S_PER_STEP: f64 = 11.8e-6;
/// Dop853: steps per simulated second = A x tolerance^-B.
pub const DOP853_A: f64 = 1155.0;
/// See [`DOP853_A`] (the steps are limited by the kinks of the force laws, not the order:
/// about 1/4, not 1/8).
pub const DOP853_B: f64 = 0.2531;

/// What a run is estimated to cost.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Estimate {
    /// Accepted steps.
    pub steps: f64,
    /// Wall time on one core, s (release build, hardware of the measurement).
    pub seconds: f64,
}

/// The estimated cost of a run of `sim`.
pub fn estimate(sim: &SimulationConfig) -> Estimate {
    // The embedded pairs take at least one step per largest step.
    let fewest = 1.0 / AdaptiveSettings::new(sim.tolerance).max_step;
    let (per_s, cost) = match sim.integrator {
        IntegratorKind::Newmark => (
            (1.0 / sim.step_s).max(NEWMARK_FILM_STEPS_PER_S),
            NEWMARK_S_PER_STEP,
        ),
        IntegratorKind::Dopri5 => (
            (DOPRI5_A * sim.tolerance.powf(-DOPRI5_B)).max(fewest),
            DOPRI5_S_PER_STEP,
        ),
        IntegratorKind::Dop853 => (
            (DOP853_A * sim.tolerance.powf(-DOP853_B)).max(fewest),
            DOP853_S_PER_STEP,
        ),
    };
    let steps = per_s * sim.duration_s;
    Estimate {
        steps,
        seconds: steps * cost,
    }
}

/// Refuses a run estimated above `budget`: 422 naming the fields that drive the cost.
pub fn check(sim: &SimulationConfig, budget: Duration) -> Result<(), ApiError> {
    let e = estimate(sim);
    if e.seconds <= budget.as_secs_f64() {
        return Ok(());
    }
    let (field, value, advice) = match sim.integrator {
        IntegratorKind::Newmark => (
            "simulation.step_s",
            sim.step_s,
            "raise simulation.step_s (or use the dopri5 integrator)",
        ),
        IntegratorKind::Dopri5 | IntegratorKind::Dop853 => (
            "simulation.tolerance",
            sim.tolerance,
            "raise simulation.tolerance",
        ),
    };
    let took = human(e.seconds);
    let fits = sim.duration_s * budget.as_secs_f64() / e.seconds;
    let allowed = humantime::format_duration(Duration::from_secs(budget.as_secs()));
    let detail = format!(
        "the run is estimated at about {took} of computation ({:.2e} steps), more than the \
         {allowed} this server allows a job: {advice} or shorten simulation.duration_s",
        e.steps
    );
    Err(ApiError::OverBudget {
        detail,
        errors: vec![
            FieldError::new(
                field.to_string(),
                format!(
                    "{value:e} with {} s of simulated time gives about {:.2e} steps ({took}; \
                     this server allows {allowed} per job)",
                    sim.duration_s, e.steps
                ),
            ),
            FieldError::new(
                "simulation.duration_s",
                format!(
                    "{} s at {field} = {value:e} is estimated at {took}; at most about {fits:.3} \
                     s fit this server's {allowed} per job",
                    sim.duration_s,
                ),
            )
            .allowing(Allowed::at_most(fits, "s")),
        ],
    })
}

/// `93 s`, `14 min`, `4.6 days`.
fn human(seconds: f64) -> String {
    if seconds < 120.0 {
        format!("{seconds:.0} s")
    } else if seconds < 7200.0 {
        format!("{:.0} min", seconds / 60.0)
    } else if seconds < 172_800.0 {
        format!("{:.1} h", seconds / 3600.0)
    } else {
        format!("{:.1} days", seconds / 86_400.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sim() -> SimulationConfig {
        model::reference_config().simulation
    }

    #[test]
    fn the_reference_run_fits_the_default_budget_and_tiny_steps_do_not() {
        let budget = Duration::from_secs(15 * 60);
        let mut s = sim();
        check(&s, budget).unwrap();
        s.duration_s = 60.0;
        check(&s, budget).unwrap();
        s.integrator = IntegratorKind::Newmark;
        s.step_s = 1e-9;
        let e = check(&s, budget).unwrap_err();
        let fields: Vec<String> = match &e {
            ApiError::OverBudget { errors, .. } => errors.iter().map(|e| e.field.clone()).collect(),
            other => panic!("{other:?}"),
        };
        assert_eq!(fields, ["simulation.step_s", "simulation.duration_s"]);
    }

    #[test]
    fn cost_grows_as_the_step_or_tolerance_shrinks() {
        let mut s = sim();
        s.integrator = IntegratorKind::Newmark;
        s.step_s = 1e-6;
        let a = estimate(&s).seconds;
        s.step_s = 1e-7;
        assert!(estimate(&s).seconds > 9.0 * a);
        s.integrator = IntegratorKind::Dopri5;
        s.tolerance = 1e-6;
        let b = estimate(&s).seconds;
        s.tolerance = 1e-10;
        assert!(estimate(&s).seconds > b);
    }

    #[test]
    fn dop853_costs_more_than_dopri5_at_a_tolerance_and_is_refused_by_its_tolerance() {
        // The measured figures (docs/performance.md, "Integrator choice"): at 1e-6 it takes
        // 0.6 x the steps of dopri5 at 3.1 x the cost of a step.
        let mut s = sim();
        s.tolerance = 1e-6;
        let dopri5 = estimate(&s).seconds;
        s.integrator = IntegratorKind::Dop853;
        let dop853 = estimate(&s).seconds;
        assert!(dop853 > 1.5 * dopri5, "{dop853} s against {dopri5} s");
        s.tolerance = 1e-12;
        s.duration_s = 600.0;
        let fields: Vec<String> = match check(&s, Duration::from_secs(15 * 60)) {
            Err(ApiError::OverBudget { errors, .. }) => {
                errors.iter().map(|e| e.field.clone()).collect()
            }
            other => panic!("{other:?}"),
        };
        assert_eq!(fields, ["simulation.tolerance", "simulation.duration_s"]);
    }
}
