//! The solver's cost pinned as snapshots (`insta`): the counters (accepted and rejected
//! steps, force evaluations, film-floor and stiff steps) of the default integrator on the
//! reference gearbox over the first 20 ms (the accuracy run of `tests/adaptive.rs`) and over
//! one full run (1 s, first 0.2 s dropped). A change that alters the cost of a run, or the
//! run itself at rounding level (the counts follow every step-size decision), shows up in
//! review as a diff of `tests/snapshots/`; accept it with `cargo insta review` (or
//! `INSTA_UPDATE=always`) when it is meant, and say why in the commit.

use model::integrate::SolverStats;
use model::{reference_config, simulate};
use serde::Serialize;

/// The counters of a run, without the step-length extremes (floats that add nothing a
/// reviewer reads beyond the counts).
#[derive(Serialize)]
struct Counters {
    steps: u64,
    rejected_steps: u64,
    force_evaluations: u64,
    film_floor_steps: u64,
    stiff_steps: u64,
}

fn counters(duration_s: f64, discard_s: f64) -> Counters {
    let mut c = reference_config();
    c.simulation.duration_s = duration_s;
    c.simulation.discard_s = discard_s;
    let s: SolverStats = simulate(&c.validate().unwrap()).unwrap().solver;
    Counters {
        steps: s.steps,
        rejected_steps: s.rejected_steps,
        force_evaluations: s.force_evaluations,
        film_floor_steps: s.film_floor_steps,
        stiff_steps: s.stiff_steps,
    }
}

#[test]
fn solver_counters_of_the_first_20_ms() {
    insta::assert_yaml_snapshot!(counters(0.02, 0.0));
}

#[test]
fn solver_counters_of_a_full_run() {
    let c = reference_config();
    let (duration, discard) = (c.simulation.duration_s, c.simulation.discard_s);
    assert_eq!(
        (duration, discard),
        (1.0, 0.2),
        "the reference gearbox's full run"
    );
    insta::assert_yaml_snapshot!(counters(duration, discard));
}
