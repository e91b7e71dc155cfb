//! Full-run statistics of the default integrator against an ensemble of reference runs from
//! slightly perturbed starts (issue 4; the statistics and perturbations are those of
//! `model::ensemble`).
//!
//! One run is the reference gearbox's full run (1 s, the first 0.2 s dropped). The reference
//! ensemble: 64 members of Dormand-Prince at tol 1e-8 (100 x tighter than the default, 30 x
//! more accurate over the first 20 ms: `docs/performance.md`), each from its own start.
//!
//! **The reference members are stored** (`tests/fixtures/reference_ensemble.json`, their 61
//! statistics each), and two of them are run again on every test: the run is bit-for-bit
//! reproducible (`tests/reproducible.rs`) and chaotic, so any change to the physics, the
//! integrator or the statistics moves the two members' statistics by far more than the 1e-12
//! allowed here, and the test then fails and says how to store the ensemble again:
//! `RATTLE_UPDATE_ENSEMBLE=1 cargo test --workspace --test ensemble` (the 64 members, about
//! 40 s on two cores in the test build). So the check still rests on the current model
//! alone, for 2 reference runs instead of 64 (decision in `docs/performance.md`, "Test time").
//! The allowance of 1e-12 is for the spectral peaks' last bits, which depend on the
//! processor's FFT kernels (`model/src/math.rs`); the time histories do not.
//!
//! What is asserted, and why it is not the bar word for word. Issue 4 asks for every
//! statistic of a default run inside the range of the reference ensemble. A run that is
//! statistically identical to the members falls outside the range of n members with
//! probability 2 / (n + 1) per statistic, so the bar is a matter of ensemble size: with 64
//! members an exact integrator has 61 x 2 / 65 = 1.9 of the 61 statistics outside on
//! average, and it takes `ensemble::members_for(61, 0.95)` = 2439 members for all 61 to be
//! inside with 95 % probability. Such an ensemble is measured by `rattle bench --ensemble N`
//! (`docs/performance.md`; the tolerance decision of issue 14 in `docs/model.md`), too long
//! for every CI run. Here, with 64 members:
//! - over the nominal default run and 6 default runs from their own perturbed starts, the
//!   (run, statistic) pairs outside the reference range are at most 2.5 times as many as an
//!   exact integrator has on average (2 / (n + 1) of the pairs: 13 of 427; at most 32
//!   allowed). The factor leaves room for the scatter of the count, which is wider than a
//!   binomial one because the statistics of a run move together (x2's RMS with its peak),
//!   and still catches a bias that puts three statistics of every run outside. (Before the
//!   check moved to release mode it used 200 members and at most 5 % of the pairs, 5 times
//!   the exact integrator's 1 %; that run had 3 of 427 outside.)
//! - statistic by statistic, the mean of the default runs agrees with the reference
//!   ensemble's mean within four standard errors (Welch): the test that catches a bias of a
//!   single statistic.

use model::ensemble::{self, RunStatistics};
use model::reference_gearbox;
use serde::{Deserialize, Serialize};

const REFERENCE_MEMBERS: usize = 64;
const DEFAULT_MEMBERS: usize = 6;
const REFERENCE_TOLERANCE: f64 = 1e-8;
const DEFAULT_TOLERANCE: f64 = 1e-6;
/// Largest number of (run, statistic) pairs outside the reference range, as a multiple of an
/// exact integrator's average 2 / (n + 1) of the pairs (module docs).
const MAX_OUTSIDE_RATIO: f64 = 2.5;
/// The stored reference ensemble.
const STORED: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/tests/fixtures/reference_ensemble.json"
);
/// The environment variable that, set to 1, runs the reference members and stores them.
const UPDATE: &str = "RATTLE_UPDATE_ENSEMBLE";
/// The reference members run again on every test, to show the stored ones are current.
const RERUN_MEMBERS: [usize; 2] = [0, REFERENCE_MEMBERS - 1];
/// Largest relative difference between a rerun member's statistic and the stored one.
const RERUN_TOLERANCE: f64 = 1e-12;

/// The reference ensemble as stored: the statistics' names once, then each member's values
/// in that order (`null` for a statistic a run does not have, such as a peak that is absent).
#[derive(Serialize, Deserialize)]
struct StoredEnsemble {
    tolerance: f64,
    statistics: Vec<String>,
    members: Vec<Vec<Option<f64>>>,
}

impl StoredEnsemble {
    fn from_runs(runs: &[RunStatistics]) -> Self {
        StoredEnsemble {
            tolerance: REFERENCE_TOLERANCE,
            statistics: runs[0].iter().map(|(name, _)| name.clone()).collect(),
            members: runs
                .iter()
                .map(|r| r.iter().map(|&(_, v)| v.is_finite().then_some(v)).collect())
                .collect(),
        }
    }

    fn runs(&self) -> Vec<RunStatistics> {
        self.members
            .iter()
            .map(|values| {
                self.statistics
                    .iter()
                    .cloned()
                    .zip(values.iter().map(|v| v.unwrap_or(f64::NAN)))
                    .collect()
            })
            .collect()
    }
}

/// The stored reference ensemble; with `RATTLE_UPDATE_ENSEMBLE=1`, its members are run and
/// stored first.
fn reference_ensemble(gearbox: &model::Gearbox) -> Vec<RunStatistics> {
    if std::env::var_os(UPDATE).is_some_and(|v| v == "1") {
        let cases: Vec<(f64, Option<usize>)> = (0..REFERENCE_MEMBERS)
            .map(|j| (REFERENCE_TOLERANCE, Some(j)))
            .collect();
        let runs = ensemble::run_many(gearbox, &cases).expect("every reference run completes");
        let json = serde_json::to_string_pretty(&StoredEnsemble::from_runs(&runs)).unwrap();
        std::fs::write(STORED, json + "\n").expect("the fixture is writable");
        println!("stored {REFERENCE_MEMBERS} reference members in {STORED}");
    }
    let text = std::fs::read_to_string(STORED).unwrap_or_else(|e| {
        panic!("{STORED}: {e}; store the reference ensemble with {UPDATE}=1 (module docs)")
    });
    let stored: StoredEnsemble = serde_json::from_str(&text).expect("the fixture parses");
    assert_eq!(stored.tolerance, REFERENCE_TOLERANCE, "{STORED}: tolerance");
    assert_eq!(stored.members.len(), REFERENCE_MEMBERS, "{STORED}: members");
    stored.runs()
}

/// Fails, naming the first statistic that moved, unless `rerun` (member `j` run now) has the
/// stored member's statistics.
fn assert_current(j: usize, rerun: &RunStatistics, stored: &RunStatistics) {
    assert_eq!(
        rerun.len(),
        stored.len(),
        "member {j}: number of statistics"
    );
    for ((name, now), (stored_name, then)) in rerun.iter().zip(stored) {
        assert_eq!(name, stored_name, "member {j}: statistic names");
        let same = (now.is_nan() && then.is_nan())
            || (now - then).abs() <= RERUN_TOLERANCE * now.abs().max(then.abs());
        assert!(
            same,
            "the stored reference ensemble is not the current model's: member {j}'s {name} is \
             {now:e} now, {then:e} stored. If the change to the model is meant, store the \
             ensemble again: {UPDATE}=1 cargo test --workspace --test ensemble"
        );
    }
}

#[test]
fn full_run_statistics_of_the_default_integrator_match_the_reference_ensemble() {
    let gearbox = reference_gearbox();
    assert_eq!(gearbox.config().simulation.tolerance, DEFAULT_TOLERANCE);
    let reference = reference_ensemble(&gearbox);
    // Default members are numbered apart from the reference members: their own starts.
    let cases: Vec<(f64, Option<usize>)> = RERUN_MEMBERS
        .iter()
        .map(|&j| (REFERENCE_TOLERANCE, Some(j)))
        .chain([(DEFAULT_TOLERANCE, None)])
        .chain((0..DEFAULT_MEMBERS).map(|j| (DEFAULT_TOLERANCE, Some(100_000 + j))))
        .collect();
    let runs = ensemble::run_many(&gearbox, &cases).expect("every run completes");
    let (reruns, defaults) = runs.split_at(RERUN_MEMBERS.len());
    for (&j, rerun) in RERUN_MEMBERS.iter().zip(reruns) {
        assert_current(j, rerun, &reference[j]);
    }
    let reference = &reference[..];
    let statistics = defaults[0].len();
    assert_eq!(statistics, 61, "7 gears x 7 + 4 coordinates x 3");

    // 1. Each default run against the range of the reference ensemble.
    let mut outside_total = 0;
    for (k, run) in defaults.iter().enumerate() {
        let rows = ensemble::compare(run, reference);
        if k == 0 {
            for r in &rows {
                println!(
                    "{:32} nominal {:11.4e} {} [{:11.4e}, {:11.4e}] mean {:11.4e} sd {:9.2e}",
                    r.name,
                    r.value,
                    if r.inside { "inside " } else { "OUTSIDE" },
                    r.range.0,
                    r.range.1,
                    r.mean,
                    r.sd
                );
            }
        }
        let outside: Vec<&str> = rows
            .iter()
            .filter(|r| !r.inside)
            .map(|r| r.name.as_str())
            .collect();
        println!(
            "default run {}: {} of {statistics} statistics inside the {REFERENCE_MEMBERS}-member \
             range; outside: {outside:?}",
            if k == 0 {
                "nominal".to_string()
            } else {
                format!("member {k}")
            },
            statistics - outside.len(),
        );
        outside_total += outside.len();
    }
    let pairs = defaults.len() * statistics;
    let exact = 2.0 / (REFERENCE_MEMBERS as f64 + 1.0) * pairs as f64;
    let allowed = (MAX_OUTSIDE_RATIO * exact).floor();
    println!(
        "{outside_total} of {pairs} (run, statistic) pairs outside the reference range \
         (an exact integrator: {exact:.1} on average; at most {allowed} allowed)"
    );
    assert!(
        outside_total as f64 <= allowed,
        "{outside_total} of {pairs} (run, statistic) pairs outside the reference range \
         (at most {allowed} allowed)"
    );

    // 2. Means of the default runs against the reference ensemble's.
    let record_hz = {
        let s = &gearbox.config().simulation;
        1.0 / (s.duration_s - s.discard_s)
    };
    let cycles = 0.8 * 794.4 / 120.0;
    let column =
        |runs: &[RunStatistics], k: usize| -> Vec<f64> { runs.iter().map(|r| r[k].1).collect() };
    let mut failures = Vec::new();
    for (k, (name, _)) in defaults[0].iter().enumerate() {
        let ((mr, sr), (md, sd)) = (
            ensemble::mean_sd(&column(reference, k)),
            ensemble::mean_sd(&column(defaults, k)),
        );
        // A floor for statistics that hardly scatter: the frequency resolution of the record
        // for peak frequencies, one impact per record for impact rates.
        let floor = if name.contains("peak frequency") {
            record_hz
        } else if name.contains("impacts/cycle") {
            1.0 / cycles
        } else {
            1e-3 * mr.abs()
        };
        let se = (sr * sr / reference.len() as f64 + sd * sd / defaults.len() as f64).sqrt();
        let allowed = 4.0 * se.max(floor);
        if (md - mr).abs() > allowed {
            failures.push(format!(
                "{name}: default {md:e}, reference {mr:e}, allowed {allowed:e}"
            ));
        }
    }
    assert!(
        failures.is_empty(),
        "ensemble means disagree: {failures:#?}"
    );
    // Every gear rattles in every run (the reference gearbox's design point).
    for r in reference.iter().chain(defaults) {
        for (name, v) in r {
            if name.contains("impacts/cycle") {
                assert!(*v > 0.0, "{name}");
            }
        }
    }
}

#[test]
fn the_ensemble_size_for_the_literal_bar() {
    // n + 1 >= 2 * 47 / 0.05 = 1880.
    assert_eq!(ensemble::members_for(47, 0.95), 1879);
    // Two statistics at 90 %: n + 1 >= 40.
    assert_eq!(ensemble::members_for(2, 0.9), 39);
}
