//! Calibration of the reference gearbox on its own run (docs/reference-gearbox.md):
//! `cargo run --release -p rattle-model --example calibrate [-- --write]`.
//!
//! The paper's gear-pair and shaft frequencies are those of the film stiffness averaged over
//! a rattling run (docs/validation.md), so the reference gearbox is calibrated on its run,
//! not on a chosen film. The run-mean stiffness of a pair depends on how hard and how often
//! it rattles, which moves with every number of the gearbox (a 1 % change of a bearing
//! stiffness can move a pair mode by 5 %, and decide which firing harmonic near a shaft mode
//! carries the largest spectral peak), so the calibration is a search over few numbers:
//!
//! 1. The rolling-bearing stiffness per shaft and axis stays as fitted before (to the shaft
//!    modes of the single-flank linearisation): the run's shaft modes then lie 0.2-0.8 %
//!    above the paper's and every shaft's largest spectral peak lies on the firing harmonic
//!    next to the paper's peak. Recentring them on the paper's modes moves the x1 resonance
//!    down between two harmonics and the largest y1 peak (which the x1 resonance carries) to
//!    the lower one, 2.8 % below Fig. 5 (measured with an earlier version of this program).
//! 2. The 6th wheel inertia (the paper does not publish it; MODEL.md 9: 2e-4 to 4e-3 kg m^2)
//!    is chosen from `CANDIDATES`: each is run from its nominal start and from 8 perturbed
//!    starts (`model::ensemble`) and scored on the issue-14 bars: run-mean gear-pair modes
//!    within 3 % of 367 and 436 Hz, run-mean shaft modes within 1 % of 1775, 1800, 1989 and
//!    2146 Hz, the largest 1-3 kHz peak of each shaft spectrum within 1.5 % of Fig. 5's
//!    1771, 1798, 1990 and 2137 Hz. The score is the largest fraction of its bar that any
//!    error uses, on the nominal run and on the ensemble mean; the smallest wins.
//! 3. Every pair's `reference_film_um` and `reference_coast_film_um` become the films at
//!    which each flank's cycle-mean stiffness is the nominal run's time-mean stiffness of that
//!    flank (`modal::equivalent_reference_films`), so that the shipped linearisation is the
//!    run's: both flanks, as the wheel hits both.
//!
//! Prints the candidates; with `--write` rewrites `model/data/reference_gearbox.json`.

use model::config::GearboxConfig;
use model::ensemble::{RunStatistics, mean_sd, run_many};
use model::modal::{FilmSource, equivalent_reference_films, modal_with};
use model::reference::{PAPER_MODES, PAPER_PEAKS};
use model::{Gearbox, MeshId, reference_config};
use std::collections::BTreeMap;

/// The 6th wheel inertias tried, kg m^2 (2.5e-4 before issue 14).
const CANDIDATES: [f64; 7] = [2.2e-4, 2.25e-4, 2.3e-4, 2.35e-4, 2.4e-4, 2.45e-4, 2.5e-4];
const MEMBERS: usize = 8;
const TOLERANCE: f64 = 1e-6;

/// The run's time-mean film stiffness per mesh, [drive, coast], from its statistics.
fn stiffness(stats: &RunStatistics) -> BTreeMap<MeshId, [f64; 2]> {
    let get = |name: String| stats.iter().find(|(n, _)| *n == name).map(|(_, v)| *v);
    MeshId::ALL
        .into_iter()
        .map(|id| {
            let k = |flank| get(format!("{id} mean film stiffness {flank}, N/m")).unwrap();
            (id, [k("drive"), k("coast")])
        })
        .collect()
}

/// Relative errors against every bar, as (name, error, bar).
fn errors(gearbox: &Gearbox, stats: &RunStatistics) -> Vec<(String, f64, f64)> {
    let modes = modal_with(gearbox, &FilmSource::Stiffness(stiffness(stats))).unwrap();
    let mut out = Vec::new();
    for (_, dof, paper) in PAPER_MODES {
        let bar = if dof.starts_with("phi") { 0.03 } else { 0.01 };
        let f = modes.frequency_of(dof).unwrap_or(f64::NAN);
        out.push((format!("mode {dof}"), f / paper - 1.0, bar));
    }
    for (ch, paper) in PAPER_PEAKS {
        let name = format!("{ch} peak frequency, Hz");
        let f = stats.iter().find(|(n, _)| *n == name).unwrap().1;
        out.push((format!("peak {ch}"), f / paper - 1.0, 0.015));
    }
    out
}

/// The largest fraction of its bar that any error uses (NaN counts as failing).
fn score(errors: &[(String, f64, f64)]) -> f64 {
    fractions(errors).fold(0.0, f64::max)
}

/// The fraction of its bar that each error uses.
fn fractions(errors: &[(String, f64, f64)]) -> impl Iterator<Item = f64> + '_ {
    errors.iter().map(|(_, e, bar)| {
        if e.is_nan() {
            f64::INFINITY
        } else {
            e.abs() / bar
        }
    })
}

fn with_inertia(inertia: f64) -> GearboxConfig {
    let mut c = reference_config();
    c.gear_pairs.sixth.wheel_inertia_kg_m2 = inertia;
    c
}

fn main() {
    let write = std::env::args().any(|a| a == "--write");
    let mut best: Option<(f64, GearboxConfig, RunStatistics)> = None;
    println!(
        "| 6th wheel inertia, kg m^2 | score, nominal | score, mean of {MEMBERS} | mean fraction | worst |"
    );
    println!("|---|---|---|---|---|");
    for inertia in CANDIDATES {
        let config = with_inertia(inertia);
        let gearbox = config.clone().validate().unwrap();
        let cases: Vec<(f64, Option<usize>)> = std::iter::once((TOLERANCE, None))
            .chain((0..MEMBERS).map(|j| (TOLERANCE, Some(j))))
            .collect();
        let runs = run_many(&gearbox, &cases).expect("every run completes");
        let (nominal, members) = runs.split_first().unwrap();
        let per_member: Vec<Vec<(String, f64, f64)>> =
            members.iter().map(|m| errors(&gearbox, m)).collect();
        let mean_errors: Vec<(String, f64, f64)> = (0..per_member[0].len())
            .map(|k| {
                let (name, _, bar) = per_member[0][k].clone();
                let column: Vec<f64> = per_member.iter().map(|e| e[k].1).collect();
                (name, mean_sd(&column).0, bar)
            })
            .collect();
        let nominal_errors = errors(&gearbox, nominal);
        let (s_nominal, s_mean) = (score(&nominal_errors), score(&mean_errors));
        let worst = nominal_errors
            .iter()
            .chain(&mean_errors)
            .max_by(|a, b| (a.1.abs() / a.2).total_cmp(&(b.1.abs() / b.2)))
            .map(|(n, e, _)| format!("{n} {:+.2} %", 100.0 * e))
            .unwrap();
        // Near-ties of the largest fraction (within 0.05) go to the smaller mean fraction.
        let mean_fraction = fractions(&nominal_errors)
            .chain(fractions(&mean_errors))
            .sum::<f64>()
            / (2 * mean_errors.len()) as f64;
        println!("| {inertia:.3e} | {s_nominal:.2} | {s_mean:.2} | {mean_fraction:.2} | {worst} |");
        let s = (20.0 * s_nominal.max(s_mean)).round() + mean_fraction;
        if best.as_ref().is_none_or(|(b, _, _)| s < *b) {
            best = Some((s, config, nominal.clone()));
        }
    }
    let (s, mut config, nominal) = best.expect("a candidate");
    assert!(
        s < 20.0,
        "no candidate meets every bar (best score {:.2})",
        s / 20.0
    );
    let films =
        equivalent_reference_films(&config.clone().validate().unwrap(), &stiffness(&nominal))
            .expect("run-mean films");
    for (id, [drive, coast]) in films {
        let pair = config.gear_pairs.get_mut(id);
        pair.reference_film_um = Some((drive * 1e4).round() / 1e4);
        pair.reference_coast_film_um = Some((coast * 1e4).round() / 1e4);
    }
    println!(
        "\nchosen (largest fraction of a bar, to 0.05: {:.2}): 6th wheel inertia {:e} kg m^2; reference films (um):",
        s.floor() / 20.0,
        config.gear_pairs.sixth.wheel_inertia_kg_m2
    );
    for id in MeshId::ALL {
        let pair = config.gear_pairs.get(id);
        println!(
            "  {id}: drive {}, coast {}",
            pair.reference_film_um.unwrap(),
            pair.reference_coast_film_um.unwrap()
        );
    }
    if write {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/data/reference_gearbox.json");
        let json = serde_json::to_string_pretty(&config).expect("serialises") + "\n";
        std::fs::write(path, json).expect("writes the reference gearbox");
        println!("wrote {path}");
    }
}
