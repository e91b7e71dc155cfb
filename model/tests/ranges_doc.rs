//! `docs/configuration.md`'s "Allowed ranges" table is the range table validation checks
//! against (`model::ranges`), written out: this fails when they differ, and with
//! `RATTLE_UPDATE_DOCS=1` rewrites the doc's table.

use model::ranges;

const START: &str = "<!-- ranges -->\n";
const END: &str = "<!-- /ranges -->";

#[test]
fn the_docs_range_table_is_the_models() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../docs/configuration.md");
    let doc = std::fs::read_to_string(path).unwrap();
    let start = doc.find(START).expect("the start marker") + START.len();
    let end = doc.find(END).expect("the end marker");
    let table = ranges::markdown();
    if std::env::var_os("RATTLE_UPDATE_DOCS").is_some() {
        let updated = format!("{}{table}{}", &doc[..start], &doc[end..]);
        std::fs::write(path, updated).unwrap();
        return;
    }
    assert!(
        doc[start..end] == table,
        "docs/configuration.md's range table differs from model/src/ranges.rs: run \
         RATTLE_UPDATE_DOCS=1 cargo test -p rattle-model --test ranges_doc\n--- doc\n{}\n--- model\n{table}",
        &doc[start..end]
    );
}

/// The table covers what validation checks: every row names a field of the reference or of
/// one of its documented alternatives (a row that names nothing would document nothing).
#[test]
fn every_row_names_a_field() {
    let reference = serde_json::to_value(model::reference_config()).unwrap();
    let mut paths = Vec::new();
    fn walk(v: &serde_json::Value, path: String, out: &mut Vec<String>) {
        out.push(ranges::pattern_of(&path));
        match v {
            serde_json::Value::Object(m) => {
                for (k, c) in m {
                    let p = if path.is_empty() {
                        k.clone()
                    } else {
                        format!("{path}.{k}")
                    };
                    walk(c, p, out);
                }
            }
            serde_json::Value::Array(items) => {
                for (i, c) in items.iter().enumerate() {
                    walk(c, format!("{path}[{i}]"), out);
                }
            }
            _ => {}
        }
    }
    walk(&reference, String::new(), &mut paths);
    // Fields the reference leaves out (docs/configuration.md): the clocking, the
    // viscosity-temperature line and the measured excitation.
    let optional = [
        "gear_pairs.*.pinion_clocking_deg",
        "lubricant.viscosity_temperature.points",
        "lubricant.viscosity_temperature.points[].temperature_c",
        "lubricant.viscosity_temperature.points[].kinematic_viscosity_cst",
        "lubricant.viscosity_temperature.density_kg_m3",
        "lubricant.viscosity_temperature.oil_temperature_c",
        "excitation.time_s",
        "excitation.speed_rpm[]",
        "excitation.angle_rad[]",
    ];
    for r in ranges::RANGES {
        assert!(
            paths.iter().any(|p| p == r.field) || optional.contains(&r.field),
            "{} names no field of the reference",
            r.field
        );
    }
}
