//! Studies (issue 11): expansion of grids and Monte Carlo samples into validated members,
//! reproducible Latin hypercube draws, statistics and sensitivities, and the gate criterion.

use model::reference_config;
use model::study::{
    Criterion, StudyError, StudySpec, margins, percentile, run_members, spearman, summarize,
};
use serde_json::{Value, json};

fn base() -> Value {
    let mut c = serde_json::to_value(reference_config()).unwrap();
    c["simulation"]["duration_s"] = json!(0.06);
    c["simulation"]["discard_s"] = json!(0.02);
    c
}

fn spec(v: Value) -> StudySpec {
    serde_json::from_value(v).unwrap()
}

#[test]
fn a_grid_is_the_full_product_with_the_first_parameter_slowest() {
    let s = spec(json!({
        "kind": "grid", "name": "envelope", "base": base(),
        "parameters": [
            {"path": "excitation.mean_speed_rpm", "values": [700, 800, 900]},
            {"path": "gear_pairs.3rd.backlash_um", "start": 90, "stop": 130, "count": 2},
        ]
    }));
    let members = s.members(100).unwrap();
    assert_eq!(members.len(), 6);
    let got: Vec<(f64, f64)> = members
        .iter()
        .map(|m| {
            (
                m.parameters["excitation.mean_speed_rpm"],
                m.parameters["gear_pairs.3rd.backlash_um"],
            )
        })
        .collect();
    assert_eq!(
        got,
        [
            (700.0, 90.0),
            (700.0, 130.0),
            (800.0, 90.0),
            (800.0, 130.0),
            (900.0, 90.0),
            (900.0, 130.0)
        ]
    );
    // The values reach the configurations.
    let c = members[3].gearbox.config();
    assert_eq!(c.gear_pairs.third.backlash_um, 130.0);
    match &c.excitation {
        model::config::ExcitationConfig::Fourier { mean_speed_rpm, .. } => {
            assert_eq!(*mean_speed_rpm, 800.0)
        }
        _ => unreachable!(),
    }
    // An order's amplitude by index, and an integer field from a whole number.
    let s = spec(json!({
        "kind": "grid", "base": base(),
        "parameters": [
            {"path": "excitation.orders[0].amplitude_rpm", "values": [10.5]},
            {"path": "gear_pairs.2nd.wheel_teeth", "values": [42]},
        ]
    }));
    let m = &s.members(10).unwrap()[0];
    assert_eq!(m.gearbox.config().gear_pairs.second.wheel_teeth, 42);
}

/// Issue 15: a study's whole numbers (`count`, `samples`, `seed`) written with a zero
/// fraction, as JSON Schema allows, are the same study; a fraction is refused with its value.
#[test]
fn a_studys_whole_numbers_may_be_written_with_a_zero_fraction() {
    let grid = |count: Value| {
        json!({"kind": "grid", "base": base(), "parameters": [
            {"path": "gear_pairs.3rd.backlash_um", "start": 90, "stop": 130, "count": count}]})
    };
    assert_eq!(spec(grid(json!(2.0))), spec(grid(json!(2))));
    let monte_carlo = |samples: Value, seed: Value| {
        json!({"kind": "monte_carlo", "base": base(), "samples": samples, "seed": seed,
            "parameters": [{"path": "gear_pairs.3rd.backlash_um",
                "distribution": {"uniform": {"low": 90, "high": 130}}}]})
    };
    let floats = spec(monte_carlo(json!(3.0), json!(7.0)));
    assert_eq!(floats, spec(monte_carlo(json!(3), json!(7))));
    assert_eq!(floats.members(10).unwrap().len(), 3);
    for (bad, got) in [
        (grid(json!(2.5)), "got 2.5"),
        (monte_carlo(json!(3.5), json!(7)), "got 3.5"),
        (monte_carlo(json!(3), json!(-7.0)), "got -7"),
    ] {
        let err = serde_json::from_value::<StudySpec>(bad)
            .unwrap_err()
            .to_string();
        assert!(err.contains("must be a whole number from 0 to"), "{err}");
        assert!(err.contains(got), "{err}");
    }
}

#[test]
fn invalid_members_too_many_members_and_unknown_paths_are_refused_clearly() {
    let s = spec(json!({
        "kind": "grid", "base": base(),
        "parameters": [{"path": "gear_pairs.3rd.backlash_um", "values": [100, -5]}]
    }));
    match s.members(100) {
        Err(StudyError::InvalidMembers(bad)) => {
            assert_eq!(bad.len(), 1);
            assert_eq!(bad[0].index, 1);
            assert_eq!(bad[0].parameters["gear_pairs.3rd.backlash_um"], -5.0);
            assert!(
                bad[0]
                    .errors
                    .iter()
                    .any(|e| e.field == "gear_pairs.3rd.backlash_um"),
                "{bad:?}"
            );
        }
        other => panic!("expected invalid members, got {other:?}"),
    }
    let s = spec(json!({
        "kind": "grid", "base": base(),
        "parameters": [
            {"path": "excitation.mean_speed_rpm", "start": 700, "stop": 900, "count": 30},
            {"path": "gear_pairs.3rd.backlash_um", "start": 90, "stop": 130, "count": 30},
        ]
    }));
    let e = s.members(500).unwrap_err();
    assert_eq!(
        e,
        StudyError::TooManyMembers {
            members: 900,
            limit: 500
        }
    );
    assert!(e.to_string().contains("limit is 500"), "{e}");
    let s = spec(json!({
        "kind": "grid", "base": base(),
        "parameters": [{"path": "gear_pairs.3rd.backlash_mm", "values": [0.1]}]
    }));
    match s.members(10) {
        Err(StudyError::Spec(errors)) => {
            assert_eq!(errors[0].field, "parameters[0].path");
            assert!(errors[0].message.contains("no such field"), "{errors:?}");
        }
        other => panic!("expected a path error, got {other:?}"),
    }
    let s = spec(json!({
        "kind": "monte_carlo", "base": base(), "samples": 10,
        "parameters": [{"path": "gear_pairs.3rd.backlash_um",
                        "distribution": {"uniform": {"low": 130, "high": 90}}}]
    }));
    match s.members(10) {
        Err(StudyError::Spec(errors)) => {
            assert_eq!(errors[0].field, "parameters[0].distribution.uniform")
        }
        other => panic!("expected a distribution error, got {other:?}"),
    }
}

fn monte_carlo(samples: usize, seed: u64) -> StudySpec {
    spec(json!({
        "kind": "monte_carlo", "name": "scatter", "base": base(),
        "samples": samples, "seed": seed,
        "parameters": [
            {"path": "gear_pairs.3rd.backlash_um", "distribution": {"uniform": {"low": 90, "high": 130}}},
            {"path": "gear_pairs.3rd.needle_bearing.radial_clearance_um",
             "distribution": {"tolerance": {"nominal": 20, "plus_minus": 5}}},
            {"path": "gear_pairs.3rd.wheel_inertia_kg_m2",
             "distribution": {"normal": {"mean": 7e-4, "sd": 5e-5, "low": 6e-4, "high": 8e-4}}},
            {"path": "input_shaft.inertia_kg_m2", "distribution": {"uniform": {"low": 6e-3, "high": 1e-2}}}
        ]
    }))
}

#[test]
fn latin_hypercube_draws_fill_every_stratum_and_repeat_with_the_seed() {
    let n = 40;
    let a = monte_carlo(n, 7).members(100).unwrap();
    let b = monte_carlo(n, 7).members(100).unwrap();
    let c = monte_carlo(n, 8).members(100).unwrap();
    let column = |m: &[model::study::Member], p: &str| -> Vec<f64> {
        m.iter().map(|m| m.parameters[p]).collect()
    };
    let backlash = column(&a, "gear_pairs.3rd.backlash_um");
    // Bit-identical with the same seed, different with another.
    assert_eq!(backlash, column(&b, "gear_pairs.3rd.backlash_um"));
    assert_ne!(backlash, column(&c, "gear_pairs.3rd.backlash_um"));
    // One draw in each of the n strata of [90, 130].
    let mut strata: Vec<usize> = backlash
        .iter()
        .map(|x| ((x - 90.0) / 40.0 * n as f64).floor() as usize)
        .collect();
    strata.sort_unstable();
    assert_eq!(strata, (0..n).collect::<Vec<_>>());
    // The tolerance: inside 20 +- 5 um, with sd near 5/3 (truncation at 3 sd narrows it by
    // under 2 %; the stratified sample's own spread is far smaller than the random one).
    let clearance = column(&a, "gear_pairs.3rd.needle_bearing.radial_clearance_um");
    assert!(clearance.iter().all(|x| (15.0..=25.0).contains(x)));
    let mean = clearance.iter().sum::<f64>() / n as f64;
    let sd = (clearance.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n as f64 - 1.0)).sqrt();
    assert!((mean - 20.0).abs() < 0.05, "mean {mean}");
    assert!((sd - 5.0 / 3.0).abs() < 0.1, "sd {sd}");
    // The truncated normal stays inside its bounds.
    let inertia = column(&a, "gear_pairs.3rd.wheel_inertia_kg_m2");
    assert!(inertia.iter().all(|x| (6e-4..=8e-4).contains(x)));
}

#[test]
fn statistics_and_sensitivities_of_a_sample() {
    let n = 100;
    let s = monte_carlo(n, 1);
    let members = s.members(100).unwrap();
    let outcomes = run_members(&members, |_, _| {});
    let metrics: Vec<_> = outcomes.into_iter().map(Result::ok).collect();
    assert!(metrics.iter().all(Option::is_some));
    let parameters: Vec<_> = members.iter().map(|m| m.parameters.clone()).collect();
    let summary = summarize(&s, &parameters, &metrics, &margins(&members));
    assert_eq!((summary.done, summary.total), (n, n));
    let stats = summary.statistics.as_ref().unwrap();
    let ratio = &stats["3rd.rattle_ratio"];
    // The rattle ratio is inertia x acceleration / drag, and the Petrov drag falls as 1 / C:
    // its rank correlation with the needle clearance is positive and strong, with the wheel
    // inertia too (the clearance varies by +-25 %, the inertia by +-14 %). The backlash and
    // the input-shaft inertia (which enters only the linearised model) do not enter the
    // ratio: their rank correlations are those of unrelated columns, about 0 +- 0.1 for 100
    // members; 0.3 is three standard deviations.
    let rho = |p: &str| ratio.sensitivity[p];
    assert!(
        rho("gear_pairs.3rd.needle_bearing.radial_clearance_um") > 0.6,
        "{ratio:?}"
    );
    assert!(rho("gear_pairs.3rd.wheel_inertia_kg_m2") > 0.2, "{ratio:?}");
    assert!(rho("gear_pairs.3rd.backlash_um").abs() < 0.3, "{ratio:?}");
    assert!(rho("input_shaft.inertia_kg_m2").abs() < 0.3, "{ratio:?}");
    // Ratio of every member from the margin computation, without integration, is the same.
    for (m, g) in metrics.iter().zip(margins(&members)) {
        let from_run = m.as_ref().unwrap().gears[&model::MeshId::Third].rattle_ratio;
        assert_eq!(from_run, g[&model::MeshId::Third]);
    }
    assert!(ratio.p5 <= ratio.p50 && ratio.p50 <= ratio.p95);
    let probability = summary.rattle_probability.as_ref().unwrap();
    assert!(probability.values().all(|p| (0.0..=1.0).contains(p)));
}

#[test]
fn rank_correlation_and_percentiles_match_hand_values() {
    assert_eq!(
        spearman(&[1.0, 2.0, 3.0, 4.0], &[10.0, 20.0, 35.0, 90.0]),
        1.0
    );
    assert_eq!(spearman(&[1.0, 2.0, 3.0, 4.0], &[4.0, 3.0, 2.0, 1.0]), -1.0);
    assert_eq!(spearman(&[1.0, 2.0, 3.0], &[5.0, 5.0, 5.0]), 0.0);
    // Ranks 1,2,3,4 against 2,1,4,3: 1 - 6 * 4 / (4 * 15) = 0.6.
    assert!((spearman(&[1.0, 2.0, 3.0, 4.0], &[2.0, 1.0, 4.0, 3.0]) - 0.6).abs() < 1e-12);
    let sorted = [1.0, 2.0, 3.0, 4.0, 5.0];
    assert_eq!(percentile(&sorted, 0.5), 3.0);
    assert!((percentile(&sorted, 0.05) - 1.2).abs() < 1e-12);
    assert!((percentile(&sorted, 0.95) - 4.8).abs() < 1e-12);
}

#[test]
fn the_gate_criterion_reads_any_metric_and_refuses_nonsense() {
    let gearbox = serde_json::from_value::<model::GearboxConfig>(base())
        .unwrap()
        .validate()
        .unwrap();
    let metrics = model::simulate(&gearbox).unwrap().metrics;
    let c: Criterion = "total_rattle_power_w > 0".parse().unwrap();
    assert!(c.fails(&metrics).unwrap());
    let c: Criterion = "gears.3rd.rattles == 1".parse().unwrap();
    assert_eq!(
        c.fails(&metrics).unwrap(),
        metrics.gears[&model::MeshId::Third].rattles
    );
    let c: Criterion = "gears.3rd.impacts_per_cycle_drive < -1".parse().unwrap();
    assert!(!c.fails(&metrics).unwrap());
    assert!(
        "gears.9th.rattles > 0"
            .parse::<Criterion>()
            .unwrap()
            .fails(&metrics)
            .is_err()
    );
    assert!("total_rattle_power_w >> 0.05".parse::<Criterion>().is_err());
    assert!("total_rattle_power_w > lots".parse::<Criterion>().is_err());
    assert!("total_rattle_power_w".parse::<Criterion>().is_err());
}

#[test]
fn rattle_power_rises_with_the_oil_temperature_on_the_reference_gearbox() {
    // The paper's finding: the viscosity governs the behaviour. Thinner (hotter) oil damps
    // the impacts less and drags less. Measured (1 s runs, 0.2 s dropped): total rattle
    // power 0.0552 W at 20 C, 0.1439 W at 40 C, 0.2030 W at 80 C; the 3rd gear's rattle
    // ratio 2.17, 5.61, 20.96.
    let preset = model::study::presets()
        .into_iter()
        .find(|p| p.name == "oil-temperature")
        .unwrap();
    let members = preset.spec.members(10).unwrap();
    let temperatures: Vec<f64> = members
        .iter()
        .map(|m| m.parameters["lubricant.viscosity_temperature.oil_temperature_c"])
        .collect();
    assert_eq!(temperatures, [20.0, 40.0, 80.0]);
    let power: Vec<f64> = run_members(&members, |_, _| {})
        .into_iter()
        .map(|r| r.unwrap().total_rattle_power_w)
        .collect();
    assert!(power[0] < power[1] && power[1] < power[2], "{power:?}");
    assert!(power[2] > 2.0 * power[0], "{power:?}");
}

#[test]
fn more_needle_bearing_drag_lowers_the_rattle_ratio() {
    // Petrov's drag (eqs 16-17) is pi eta l r^3 omega / C: halving the clearance doubles the
    // drag and halves the ratio exactly (the 3rd wheel carries no other wheel); a longer
    // bearing drags more too. Measured: 5.47 at 20 um, 2.73 at 10 um.
    let s = spec(json!({
        "kind": "grid", "base": base(),
        "parameters": [
            {"path": "gear_pairs.3rd.needle_bearing.radial_clearance_um", "values": [10, 20]},
            {"path": "gear_pairs.3rd.needle_bearing.length_mm", "values": [20, 25]}
        ]
    }));
    let m = margins(&s.members(10).unwrap());
    let r: Vec<f64> = m
        .iter()
        .map(|g| g[&model::MeshId::Third].unwrap())
        .collect();
    // Members: (10, 20), (10, 25), (20, 20), (20, 25).
    assert!((r[0] / r[2] - 0.5).abs() < 1e-12, "{r:?}");
    assert!((r[1] / r[0] - 20.0 / 25.0).abs() < 1e-12, "{r:?}");
    assert!((r[2] - 5.47).abs() < 0.01, "{r:?}");
    // The other gears do not see the 3rd wheel's bearing.
    assert_eq!(m[0][&model::MeshId::Second], m[3][&model::MeshId::Second]);
}

/// Regression (found by scripts/fuzz.sh): a grid of 8 parameters of 1000 values each has
/// 1e24 members; the members were listed before they were counted against the limit, and
/// the server aborted allocating 80 GB. Now it is refused with the count, nothing built; so
/// is a Monte Carlo study of 1e15 samples.
#[test]
fn a_huge_study_is_refused_before_its_members_are_built() {
    let base = base();
    let paths = [
        "input_shaft.inertia_kg_m2",
        "output_shafts.shaft_1.mass_kg",
        "output_shafts.shaft_2.mass_kg",
        "lubricant.viscosity_pa_s",
        "gear_pairs.1st.face_width_mm",
        "gear_pairs.2nd.face_width_mm",
        "gear_pairs.3rd.face_width_mm",
        "simulation.tolerance",
    ];
    let parameters: Vec<_> = paths
        .iter()
        .map(|p| json!({"path": p, "start": 0.1, "stop": 0.2, "count": 1000}))
        .collect();
    let grid: StudySpec = serde_json::from_value(json!({
        "kind": "grid", "base": base, "parameters": parameters}))
    .unwrap();
    match grid.members(4) {
        Err(StudyError::TooManyMembers { members, limit }) => {
            assert_eq!((members, limit), (usize::MAX, 4), "1e24 saturates");
        }
        other => panic!("{other:?}"),
    }
    let mc: StudySpec = serde_json::from_value(json!({
        "kind": "monte_carlo", "base": base, "samples": 1_000_000_000_000_000u64,
        "parameters": [{"path": paths[0], "distribution": {"uniform": {"low": 0.1, "high": 0.2}}}]}))
    .unwrap();
    match mc.members(4) {
        Err(StudyError::TooManyMembers { members, .. }) => {
            assert_eq!(members, 1_000_000_000_000_000)
        }
        other => panic!("{other:?}"),
    }
}

/// Regression (found by scripts/fuzz.sh): a tolerance of 5e-324 has sd = 5e-324 / 3 = 0, the
/// standard score 0/0 = NaN, and the normal's inverse panicked ("x must be in [0, 1]"), a 500.
/// Such a window is its nominal value.
#[test]
fn a_tolerance_too_narrow_for_an_sd_draws_its_nominal() {
    let s = spec(json!({
        "kind": "monte_carlo", "base": base(), "samples": 3,
        "parameters": [{"path": "excitation.mean_speed_rpm",
                        "distribution": {"tolerance": {"nominal": 800.0, "plus_minus": 5e-324}}}]
    }));
    let members = s.members(10).unwrap();
    for m in &members {
        assert_eq!(m.parameters["excitation.mean_speed_rpm"], 800.0);
    }
}

/// Regression (found by scripts/fuzz.sh): an even spacing ended at start + (stop - start),
/// which is not stop in floating point (2 + (1e-4 - 2) = 9.9999999999989e-5), so a grid
/// from 2 down to the viscosity's minimum 1e-4 Pa s made a member below it, refused.
#[test]
fn an_even_spacing_ends_exactly_at_its_start_and_stop() {
    let s = spec(json!({
        "kind": "grid", "base": base(),
        "parameters": [{"path": "lubricant.viscosity_pa_s", "start": 2.0, "stop": 1e-4, "count": 3}]
    }));
    let members = s.members(10).unwrap();
    let values: Vec<f64> = members
        .iter()
        .map(|m| m.parameters["lubricant.viscosity_pa_s"])
        .collect();
    assert_eq!(values.first(), Some(&2.0));
    assert_eq!(values.last(), Some(&1e-4));
}
