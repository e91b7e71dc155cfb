//! The tests of `model::ranges`.

use model::ranges::*;

#[test]
fn patterns_replace_pair_shaft_axis_and_index() {
    assert_eq!(
        pattern_of("gear_pairs.reverse.needle_bearing.length_mm"),
        "gear_pairs.*.needle_bearing.length_mm"
    );
    assert_eq!(
        pattern_of("output_shafts.shaft_2.bearings[3].y.clearance_um"),
        "output_shafts.*.bearings[].*.clearance_um"
    );
    assert_eq!(
        pattern_of("excitation.orders[12].order"),
        "excitation.orders[].order"
    );
    assert_eq!(
        pattern_of("output_shafts.shaft_1.bearings[0].name"),
        "output_shafts.*.bearings[].name"
    );
    let step = lookup("simulation.step_s").expect("the step has a range");
    assert_eq!(
        (step.field, step.min, step.max, step.unit),
        ("simulation.step_s", 1e-9, 1e-4, "s")
    );
}

#[test]
fn every_field_is_in_the_table_once() {
    for (i, r) in RANGES.iter().enumerate() {
        assert!(
            RANGES[i + 1..].iter().all(|s| s.field != r.field),
            "{} twice",
            r.field
        );
        assert!(r.min <= r.max, "{}", r.field);
    }
}

/// Each choice list is exactly the variants serde accepts: the reference with an unknown
/// value is refused with serde's list of the variants, which must be the table's.
#[test]
fn choices_are_the_variants_serde_accepts() {
    let reference = serde_json::to_value(model::reference_config()).unwrap();
    for (field, values) in CHOICES {
        let mut doc = reference.clone();
        let mut at = &mut doc;
        for key in field.split('.') {
            let object = at.as_object_mut().unwrap();
            at = object
                .entry(key.to_string())
                .or_insert(serde_json::Value::Null);
        }
        *at = serde_json::Value::String("nope".into());
        let err = model::GearboxConfig::from_json(&doc.to_string())
            .err()
            .unwrap_or_else(|| panic!("{field} = \"nope\" accepted"))
            .to_string();
        // serde's wording: "expected `a`", "expected `a` or `b`", "expected one of `a`, ..."
        let listed: Vec<String> = values.iter().map(|v| format!("`{v}`")).collect();
        let expected = match listed.as_slice() {
            [one] => one.clone(),
            [a, b] => format!("{a} or {b}"),
            _ => format!("one of {}", listed.join(", ")),
        };
        assert!(
            err.contains(&format!("unknown variant `nope`, expected {expected}")),
            "{field}: {err}"
        );
    }
}
