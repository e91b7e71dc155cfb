//! Invalid configurations are rejected with field-path errors; random and mutated
//! configurations never panic: each one either runs or is rejected.

use model::ranges::Allowed;
use model::{Gearbox, GearboxConfig, reference_config, reference_gearbox, simulate};
use proptest::prelude::*;
use serde_json::Value;

fn errors_of(config: GearboxConfig) -> Vec<(String, String)> {
    match config.validate() {
        Ok(_) => Vec::new(),
        Err(e) => e.0.into_iter().map(|e| (e.field, e.message)).collect(),
    }
}

fn assert_rejected(config: GearboxConfig, field: &str, needle: &str) {
    let errors = errors_of(config);
    assert!(
        errors.iter().any(|(f, m)| f == field && m.contains(needle)),
        "expected an error on {field} mentioning {needle:?}, got {errors:?}"
    );
}

#[test]
fn the_reference_gearbox_is_valid() {
    assert_eq!(
        errors_of(reference_config()),
        Vec::<(String, String)>::new()
    );
}

#[test]
fn negative_inertia_is_rejected_with_its_path_and_range() {
    let mut c = reference_config();
    c.gear_pairs.third.wheel_inertia_kg_m2 = -1e-3;
    assert_rejected(
        c,
        "gear_pairs.3rd.wheel_inertia_kg_m2",
        "above 0 and at most 1 kg m^2, got -0.001",
    );
}

#[test]
fn zero_backlash_is_rejected() {
    let mut c = reference_config();
    c.gear_pairs.sixth.backlash_um = 0.0;
    assert_rejected(c, "gear_pairs.6th.backlash_um", "got 0");
}

#[test]
fn an_invalid_backlash_is_reported_on_its_own_field_only() {
    // The reference films must be less than the backlash; a negative backlash is its own
    // problem, not also one of the films (issue 13: -5 also named reference_film_um).
    let mut c = reference_config();
    c.gear_pairs.third.backlash_um = -5.0;
    let errors = errors_of(c);
    let fields: Vec<&str> = errors.iter().map(|(f, _)| f.as_str()).collect();
    assert_eq!(fields, ["gear_pairs.3rd.backlash_um"], "{errors:?}");
    // A valid backlash below the film still names the film.
    let mut c = reference_config();
    c.gear_pairs.third.backlash_um = 3.0;
    assert_rejected(
        c,
        "gear_pairs.3rd.reference_film_um",
        "less than the backlash",
    );
}

#[test]
fn a_flank_without_a_run_mean_film_gives_no_run_mean_modes_not_nan() {
    // Found by the proptest below: fewer teeth on the 1st wheel (and less profile shift),
    // and the 1st coast flank's run-mean stiffness gave a non-finite film, written as null.
    let mut c = reference_config();
    let p = &mut c.gear_pairs.first;
    p.wheel_teeth = (f64::from(p.wheel_teeth) * 0.9185).round() as u32;
    p.wheel_profile_shift *= 0.9185;
    run_briefly(c.validate().expect("a valid gearbox"));
}

#[test]
fn three_teeth_are_rejected() {
    let mut c = reference_config();
    c.gear_pairs.first.pinion_teeth = 3;
    assert_rejected(
        c.clone(),
        "gear_pairs.1st.pinion_teeth",
        "from 8 to 200, got 3",
    );
    // The same range, machine-readable.
    let e = c.validate().unwrap_err();
    let allowed = e.0[0].allowed.as_deref().expect("a range");
    let expected = Allowed {
        integer: true,
        ..Allowed::between(8.0, 200.0, "")
    };
    assert_eq!(allowed, &expected, "{e:?}");
    let json = serde_json::to_value(&e.0[0]).unwrap();
    assert_eq!(
        json["allowed"],
        serde_json::json!({"min": 8.0, "max": 200.0, "integer": true})
    );
}

/// A refused choice names the values allowed (the range table's choices), in words and as a
/// list.
#[test]
fn an_unknown_integrator_is_refused_with_the_choices() {
    let mut v: Value = serde_json::to_value(reference_config()).unwrap();
    v["simulation"]["integrator"] = Value::from("euler");
    let e = Gearbox::from_json(&v.to_string()).unwrap_err();
    assert_eq!(e.0[0].field, "simulation.integrator", "{e:?}");
    let one_of = e.0[0].allowed.as_ref().and_then(|a| a.one_of.clone());
    let choices = model::ranges::choices("simulation.integrator").unwrap();
    let expected: Vec<String> = choices.iter().map(|c| c.to_string()).collect();
    assert_eq!(one_of, Some(expected));
    for c in choices {
        assert!(e.0[0].message.contains(c), "{c}: {e:?}");
    }
}

/// A number's machine-readable range says what its message says in words, and the refused
/// value is outside it.
fn assert_allowed_agrees_with_message(e: &model::FieldError) -> Result<(), TestCaseError> {
    let Some(a) = e.allowed.as_deref() else {
        return Ok(());
    };
    if a.one_of.is_some() || matches!(a.unit.as_deref(), Some("entries" | "characters")) {
        return Ok(());
    }
    let (min, max) = (a.min.unwrap(), a.max.unwrap());
    let words = if a.min_exclusive {
        format!("above {min} and at most {max}")
    } else {
        format!("from {min} to {max}")
    };
    prop_assert!(e.message.contains(&words), "{words:?} not in {e:?}");
    if let Some(got) = e
        .message
        .rsplit("got ")
        .next()
        .and_then(|g| g.parse::<f64>().ok())
    {
        let inside = (if a.min_exclusive {
            got > min
        } else {
            got >= min
        }) && got <= max
            && (!a.integer || got.fract() == 0.0);
        prop_assert!(!inside, "{got} is allowed by {a:?}: {e:?}");
    }
    Ok(())
}

#[test]
fn non_finite_numbers_are_rejected() {
    let mut c = reference_config();
    c.lubricant.viscosity_pa_s = Some(f64::NAN);
    c.output_shafts.shaft_2.bearings[1].y.stiffness = f64::INFINITY;
    let errors = errors_of(c);
    assert!(
        errors.iter().any(|(f, _)| f == "lubricant.viscosity_pa_s"),
        "{errors:?}"
    );
    assert!(
        errors
            .iter()
            .any(|(f, _)| f == "output_shafts.shaft_2.bearings[1].y.stiffness"),
        "{errors:?}"
    );
    // JSON has no NaN; a number too large for f64 is a parse error with its path.
    let mut v: Value = serde_json::to_value(reference_config()).unwrap();
    v["simulation"]["duration_s"] = Value::from(1.0);
    let text = serde_json::to_string(&v)
        .unwrap()
        .replace("\"duration_s\":1.0", "\"duration_s\":1e400");
    let e = Gearbox::from_json(&text).unwrap_err();
    assert_eq!(e.0[0].field, "simulation.duration_s", "{e:?}");
}

#[test]
fn a_duration_of_a_year_is_rejected() {
    let mut c = reference_config();
    c.simulation.duration_s = 365.25 * 86400.0;
    assert_rejected(c, "simulation.duration_s", "from 0.001 to 60 s");
}

#[test]
fn every_problem_is_reported_at_once() {
    let mut c = reference_config();
    c.gear_pairs.second.backlash_um = -5.0;
    c.gear_pairs.fourth.face_width_mm = 0.0;
    c.simulation.discard_s = 2.0;
    let fields: Vec<String> = errors_of(c).into_iter().map(|(f, _)| f).collect();
    for f in [
        "gear_pairs.2nd.backlash_um",
        "gear_pairs.4th.face_width_mm",
        "simulation.discard_s",
    ] {
        assert!(fields.iter().any(|x| x == f), "{f} missing from {fields:?}");
    }
}

#[test]
fn inconsistent_layout_is_rejected() {
    let mut c = reference_config();
    c.gear_pairs.second.centre_distance_mm += 0.5;
    assert_rejected(
        c,
        "gear_pairs.2nd.centre_distance_mm",
        "share one centre distance",
    );
    let mut c = reference_config();
    c.gear_pairs.reverse.centre_distance_mm = 200.0;
    assert_rejected(
        c,
        "gear_pairs.reverse.centre_distance_mm",
        "close the triangle",
    );
}

#[test]
fn unknown_and_mistyped_fields_name_their_path() {
    let mut v: Value = serde_json::to_value(reference_config()).unwrap();
    v["gear_pairs"]["5th"]["backlash_um"] = Value::from("wide");
    let e = Gearbox::from_json(&v.to_string()).unwrap_err();
    assert_eq!(e.0[0].field, "gear_pairs.5th.backlash_um", "{e:?}");
    let mut v: Value = serde_json::to_value(reference_config()).unwrap();
    v["simulation"]["duration"] = Value::from(1.0);
    let e = Gearbox::from_json(&v.to_string()).unwrap_err();
    assert!(e.0[0].message.contains("unknown field `duration`"), "{e:?}");
}

/// Issue 15 (the fuzzer's integers): JSON Schema counts 13.0 as an integer, so a whole
/// number written with a zero fraction is one; 13.5 or -13 are refused naming the field and
/// the value, and an accepted number out of the table's range is validation's, as for 13.
#[test]
fn teeth_written_as_13_0_are_13_and_13_5_is_refused_naming_the_field() {
    let reference: Value = serde_json::to_value(reference_config()).unwrap();
    let with_teeth = |pinion: Value, wheel: Value| {
        let mut v = reference.clone();
        v["gear_pairs"]["3rd"]["pinion_teeth"] = pinion;
        v["gear_pairs"]["3rd"]["wheel_teeth"] = wheel;
        Gearbox::from_json(&v.to_string())
    };
    let (zp, zw) = {
        let p = &reference_config().gear_pairs.third;
        (p.pinion_teeth, p.wheel_teeth)
    };
    let floats = with_teeth(Value::from(f64::from(zp)), Value::from(f64::from(zw)))
        .expect("teeth as floats with no fraction");
    assert!(
        reference["gear_pairs"]["3rd"]["pinion_teeth"].is_u64()
            && serde_json::to_string(&Value::from(f64::from(zp)))
                .unwrap()
                .ends_with(".0"),
        "the test sends 13.0, not 13"
    );
    assert_eq!(floats.config(), reference_gearbox().config());
    assert_eq!(floats.config().gear_pairs.third.pinion_teeth, zp);
    for (bad, shown) in [
        (
            Value::from(f64::from(zp) + 0.5),
            format!("{}", f64::from(zp) + 0.5),
        ),
        (Value::from(-i64::from(zp)), format!("-{zp}")),
    ] {
        let e = with_teeth(bad, Value::from(zw)).unwrap_err();
        assert_eq!(e.0.len(), 1, "{e:?}");
        assert_eq!(e.0[0].field, "gear_pairs.3rd.pinion_teeth", "{e:?}");
        assert!(
            e.0[0].message.contains(&format!(
                "must be a whole number from 0 to 4294967295, got {shown}"
            )),
            "{e:?}"
        );
    }
    // Whole but outside the table: validation's message with the table's range.
    let e = with_teeth(Value::from(300.0), Value::from(zw)).unwrap_err();
    assert_eq!(e.0[0].field, "gear_pairs.3rd.pinion_teeth", "{e:?}");
    assert!(e.0[0].message.contains("from 8 to 200, got 300"), "{e:?}");
}

/// Every numeric leaf of a JSON value, as a path of keys and indices.
fn numeric_paths(v: &Value, path: &mut Vec<Value>, out: &mut Vec<Vec<Value>>) {
    match v {
        Value::Number(_) => out.push(path.clone()),
        Value::Object(m) => {
            for (k, x) in m {
                path.push(Value::from(k.as_str()));
                numeric_paths(x, path, out);
                path.pop();
            }
        }
        Value::Array(a) => {
            for (i, x) in a.iter().enumerate() {
                path.push(Value::from(i));
                numeric_paths(x, path, out);
                path.pop();
            }
        }
        _ => {}
    }
}

fn leaf<'a>(v: &'a mut Value, path: &[Value]) -> &'a mut Value {
    path.iter().fold(v, |v, k| match k {
        Value::String(s) => &mut v[s.as_str()],
        Value::Number(n) => &mut v[n.as_u64().unwrap() as usize],
        _ => unreachable!(),
    })
}

/// Runs a configuration that validated, for a few milliseconds.
fn run_briefly(gearbox: Gearbox) {
    let mut c = gearbox.into_config();
    c.simulation.duration_s = 0.003;
    c.simulation.discard_s = 0.001;
    c.simulation.sample_rate_hz = 12_000.0;
    c.simulation.step_s = c.simulation.step_s.max(1e-7);
    if let Ok(g) = c.validate() {
        // Either a result or a SimulationError: both are fine, a panic is not.
        if let Ok(r) = simulate(&g) {
            for (id, gear) in &r.metrics.gears {
                assert!(
                    gear.rattle_ratio.is_none_or(f64::is_finite),
                    "{id:?} rattle ratio"
                );
            }
            // serde_json writes a non-finite number as null: every null of the document must
            // be an absent optional field (and the rattle ratio's is checked above).
            assert_no_null(&serde_json::to_value(&r).unwrap(), "result");
        }
    }
}

/// The optional fields of a result, whose absence serde_json writes as null.
const OPTIONAL_FIELDS: [&str; 3] = ["modal", "modal_run_mean", "rattle_ratio"];

/// Panics naming the path of a null in `v` other than an absent optional field.
fn assert_no_null(v: &Value, path: &str) {
    match v {
        Value::Null => panic!("{path} is null: a non-finite number"),
        Value::Array(items) => {
            for (i, x) in items.iter().enumerate() {
                assert_no_null(x, &format!("{path}[{i}]"));
            }
        }
        Value::Object(fields) => {
            for (k, x) in fields {
                if !(x.is_null() && OPTIONAL_FIELDS.contains(&k.as_str())) {
                    assert_no_null(x, &format!("{path}.{k}"));
                }
            }
        }
        _ => {}
    }
}

#[test]
fn a_non_finite_number_in_a_result_is_caught() {
    // The check above must be able to fail: serde_json writes NaN as null.
    let mut c = reference_config();
    c.simulation.duration_s = 0.003;
    c.simulation.discard_s = 0.001;
    let mut r = simulate(&c.validate().unwrap()).unwrap();
    r.metrics.total_rattle_power_w = f64::NAN;
    let caught = std::panic::catch_unwind(|| {
        assert_no_null(&serde_json::to_value(&r).unwrap(), "result");
    });
    assert!(caught.is_err());
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    /// Mutate up to three numeric fields of the reference to arbitrary values (negative,
    /// zero, huge, tiny): validation must either accept (then the run returns) or reject.
    #[test]
    fn mutated_configurations_run_or_are_rejected(
        picks in proptest::collection::vec((any::<prop::sample::Index>(), prop_oneof![
            Just(0.0), Just(-1.0), Just(1e30), Just(-1e30), Just(1e-30),
            -1e6..1e6f64, 0.0..2.0f64, 1.0..500.0f64,
        ]), 1..4)
    ) {
        let mut v: Value = serde_json::to_value(reference_config()).unwrap();
        let mut paths = Vec::new();
        numeric_paths(&v, &mut Vec::new(), &mut paths);
        for (index, value) in &picks {
            let path = index.get(&paths);
            let slot = leaf(&mut v, path);
            *slot = if slot.is_u64() {
                Value::from(value.abs().min(1e6) as u64)
            } else {
                Value::from(*value)
            };
        }
        match Gearbox::from_json(&v.to_string()) {
            Ok(g) => run_briefly(g),
            Err(e) => {
                prop_assert!(!e.0.is_empty());
                for f in &e.0 {
                    prop_assert!(!f.message.is_empty());
                    assert_allowed_agrees_with_message(f)?;
                }
            }
        }
    }

    /// Scale up to three numeric fields by factors from 0.3 to 3: mostly valid gearboxes,
    /// which must run for a few milliseconds without a panic, or be rejected.
    #[test]
    fn perturbed_configurations_run_or_are_rejected(
        picks in proptest::collection::vec((any::<prop::sample::Index>(), 0.3..3.0f64), 1..4)
    ) {
        let mut v: Value = serde_json::to_value(reference_config()).unwrap();
        let mut paths = Vec::new();
        numeric_paths(&v, &mut Vec::new(), &mut paths);
        for (index, factor) in &picks {
            let path: &Vec<Value> = index.get(&paths);
            let slot = leaf(&mut v, path);
            *slot = if let Some(n) = slot.as_u64() {
                Value::from((n as f64 * factor).round() as u64)
            } else {
                Value::from(slot.as_f64().unwrap() * factor)
            };
        }
        match Gearbox::from_json(&v.to_string()) {
            Ok(g) => run_briefly(g),
            Err(e) => prop_assert!(!e.0.is_empty()),
        }
    }

    /// Arbitrary JSON documents are rejected with an error, never a panic.
    #[test]
    fn random_documents_are_rejected(text in ".{0,200}") {
        prop_assert!(Gearbox::from_json(&text).is_err());
    }
}

/// Regression (found by scripts/fuzz.sh's relations): two bearings of one name gave two
/// channels of one name, and the second bearing's force channels were silently lost from
/// the result (its CSV had `bearing_a_x` once).
#[test]
fn two_bearings_of_one_name_are_refused() {
    let mut c = reference_config();
    let first = c.output_shafts.shaft_1.bearings[0].name.clone();
    c.output_shafts.shaft_2.bearings[1].name = first.clone();
    assert_rejected(
        c,
        "output_shafts.shaft_2.bearings[1].name",
        "output_shafts.shaft_1.bearings[0].name",
    );
}

/// The range table's `lubricant.viscosity_temperature.points` (exactly 2 entries, as the
/// OpenAPI document says) is the parser's: one point or three are refused naming the list
/// and the count.
#[test]
fn a_viscosity_temperature_line_has_exactly_two_points() {
    let mut v: Value = serde_json::to_value(reference_config()).unwrap();
    let point =
        |t: f64, nu: f64| serde_json::json!({"temperature_c": t, "kinematic_viscosity_cst": nu});
    v["lubricant"] = serde_json::json!({"viscosity_temperature": {
        "points": [point(40.0, 68.0), point(100.0, 8.6)],
        "density_kg_m3": 870.0, "oil_temperature_c": 60.0}});
    let eta = Gearbox::from_json(&v.to_string())
        .expect("two points")
        .lubricant()
        .eta0;
    assert!(eta > 0.01 && eta < 0.05, "{eta} Pa s at 60 C");
    let row = model::ranges::lookup("lubricant.viscosity_temperature.points").unwrap();
    assert_eq!((row.min, row.max), (2.0, 2.0));
    for points in [
        vec![point(40.0, 68.0)],
        vec![point(40.0, 68.0), point(70.0, 20.0), point(100.0, 8.6)],
    ] {
        let mut w = v.clone();
        let n = points.len();
        w["lubricant"]["viscosity_temperature"]["points"] = Value::from(points);
        let e = Gearbox::from_json(&w.to_string()).unwrap_err();
        assert!(
            e.0[0]
                .field
                .starts_with("lubricant.viscosity_temperature.points"),
            "{n} points: {e:?}"
        );
        // The count given and the count allowed (serde_json's own words for a third point
        // of a two-element array were "trailing characters").
        let words = format!("invalid length {n}, expected exactly 2 points");
        assert!(e.0[0].message.contains(&words), "{n} points: {e:?}");
    }
}

/// Issue 15 (the 10-minute fuzz run of 2026-12-18): a measured record with sample times from
/// -2e16 s to 5e16 s, 5e-159 s apart, was valid and made the spline of the input speed
/// non-finite (the modal endpoint: "stiffness matrix entry (0, 0) is not finite"). Samples
/// closer than 1 us, or a record longer than an hour, are refused naming `time_s`.
#[test]
fn a_measured_record_needs_samples_1_us_apart_and_at_most_an_hour() {
    let mut v: Value = serde_json::to_value(reference_config()).unwrap();
    let record = |times: Vec<f64>| {
        let n = times.len();
        serde_json::json!({"kind": "measured", "time_s": times, "speed_rpm": vec![800.0; n]})
    };
    v["excitation"] = record(vec![0.0, 0.01, 0.02, 0.03]);
    let gearbox = Gearbox::from_json(&v.to_string()).expect("a 30 ms record");
    model::modal::modal(&gearbox).expect("its modes");
    for (times, field, words) in [
        (
            vec![-2.09e16, -4.7e-234, 4.9e-159, 100.0, 800.0, 5.4e16],
            "excitation.time_s[2]",
            "at least 0.000001 s apart",
        ),
        (
            vec![0.0, 1e-7, 1.0, 2.0],
            "excitation.time_s[1]",
            "got 0.0000001 after 0",
        ),
        (
            vec![0.0, 1.0, 2.0, 3601.0],
            "excitation.time_s",
            "at most 3600 s, got 3601 s",
        ),
    ] {
        v["excitation"] = record(times.clone());
        let e = Gearbox::from_json(&v.to_string()).unwrap_err();
        assert!(
            e.0.iter()
                .any(|e| e.field == field && e.message.contains(words)),
            "{times:?}: {e:?}"
        );
    }
}

/// A measured angle record inside +-1e7 rad and turning at most 10 000 rpm between samples
/// (the fuzzer's record from -1.8e308 rad made the linearised model non-finite: 422 on
/// `modal`, a field-less failure where the input should have been refused).
#[test]
fn a_measured_angle_record_is_bounded_in_value_and_speed() {
    let mut v: Value = serde_json::to_value(reference_config()).unwrap();
    let times = vec![0.0, 0.01, 0.02, 0.03, 0.04];
    let record = |angle: Vec<f64>| serde_json::json!({"kind": "measured", "time_s": times, "angle_rad": angle});
    // 83.2 rad/s = 794.4 rpm, the reference's mean speed.
    v["excitation"] = record(times.iter().map(|t| 83.2 * t).collect());
    let gearbox = Gearbox::from_json(&v.to_string()).expect("a steady 794 rpm record");
    model::modal::modal(&gearbox).expect("its modes");
    for (angle, field, words) in [
        (
            vec![-1.797e308, -3.3e16, -1.7e16, 0.01, 68.0],
            "excitation.angle_rad[0]",
            "from -10000000 to 10000000 rad, got -1797",
        ),
        (
            vec![0.0, 0.8, 1.6, 2.4, 13.0],
            "excitation.angle_rad[4]",
            "at most 10000 rpm (1047.2 rad/s) between two samples, got 1.060000e3 rad/s",
        ),
        (
            vec![0.0, 0.8, 0.8, 2.4, 3.2],
            "excitation.angle_rad[2]",
            "must increase",
        ),
    ] {
        v["excitation"] = record(angle.clone());
        let e = Gearbox::from_json(&v.to_string()).unwrap_err();
        assert!(
            e.0.iter()
                .any(|e| e.field == field && e.message.contains(words)),
            "{angle:?}: {e:?}"
        );
    }
}
