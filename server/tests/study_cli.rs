//! `rattle study` as a CI pipeline runs it: exit status, `study.json` and the JUnit report.

mod common;

use common::{rattle, temp_dir};

use serde_json::{Value, json};
use std::path::PathBuf;

/// A 2 x 2 grid over the idle speed and the 3rd wheel's needle clearance, 0.1 s runs.
fn write_spec(dir: &std::path::Path, backlash: f64) -> PathBuf {
    let mut base = serde_json::to_value(model::reference_config()).unwrap();
    base["simulation"]["duration_s"] = json!(0.1);
    base["simulation"]["discard_s"] = json!(0.05);
    let spec = json!({
        "name": "gate", "kind": "grid", "base": base,
        "parameters": [
            {"path": "excitation.mean_speed_rpm", "values": [700, 900]},
            {"path": "gear_pairs.3rd.needle_bearing.radial_clearance_um", "values": [10, 30]},
            {"path": "gear_pairs.3rd.backlash_um", "values": [backlash]}
        ]
    });
    let path = dir.join("spec.json");
    std::fs::write(&path, spec.to_string()).unwrap();
    path
}

#[test]
fn the_gate_passes_fails_and_reports_each_member_in_junit() {
    let tmp = temp_dir("study", "gate");
    let dir = tmp.path();
    let spec = write_spec(dir, 110.0);
    // The rattle ratio grows with the clearance (less drag): 2.7 at 10 um, 8.2 at 30 um.
    let run = |criterion: &str, junit: &str| {
        rattle()
            .args(["study", "--spec"])
            .arg(&spec)
            .arg("--out")
            .arg(dir.join("out"))
            .args(["--fail-if", criterion, "--junit"])
            .arg(dir.join(junit))
            .output()
            .unwrap()
    };
    let pass = run("gears.3rd.rattle_ratio > 20", "pass.xml");
    assert_eq!(
        pass.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&pass.stderr)
    );
    let fail = run("gears.3rd.rattle_ratio > 5", "fail.xml");
    assert_eq!(
        fail.status.code(),
        Some(1),
        "{}",
        String::from_utf8_lossy(&fail.stderr)
    );
    let stderr = String::from_utf8_lossy(&fail.stderr);
    assert!(stderr.contains("2 failed"), "{stderr}");
    assert!(
        stderr.contains("radial_clearance_um=30") && !stderr.contains("radial_clearance_um=10)"),
        "{stderr}"
    );
    let xml = std::fs::read_to_string(dir.join("fail.xml")).unwrap();
    assert!(
        xml.contains(r#"tests="4""#) && xml.contains(r#"failures="2""#),
        "{xml}"
    );
    assert_eq!(xml.matches("<testcase ").count(), 4, "{xml}");
    assert_eq!(xml.matches("<failure ").count(), 2, "{xml}");
    let xml = std::fs::read_to_string(dir.join("pass.xml")).unwrap();
    assert!(xml.contains(r#"failures="0""#), "{xml}");

    // study.json: the summary's tables over the grid, the members with their metrics.
    let doc: Value =
        serde_json::from_slice(&std::fs::read(dir.join("out/study.json")).unwrap()).unwrap();
    let ratio = doc["summary"]["tables"]["3rd.rattle_ratio"]
        .as_array()
        .unwrap();
    assert_eq!(ratio.len(), 4);
    let r: Vec<f64> = ratio.iter().map(|v| v.as_f64().unwrap()).collect();
    assert!(r[1] > 2.5 * r[0] && r[3] > 2.5 * r[2], "{r:?}");
    assert_eq!(
        doc["summary"]["margins"]["3rd"],
        doc["summary"]["tables"]["3rd.rattle_ratio"]
    );
    let members = doc["members"].as_array().unwrap();
    assert_eq!(members.len(), 4);
    assert_eq!(
        members[1]["parameters"]["gear_pairs.3rd.needle_bearing.radial_clearance_um"],
        30.0
    );
    assert!(members[1]["metrics"]["gears"]["3rd"]["rattle_ratio"].is_number());
}

#[test]
fn an_invalid_member_or_gate_is_refused_with_exit_2_naming_the_field() {
    let tmp = temp_dir("study", "invalid");
    let dir = tmp.path();
    let spec = write_spec(dir, -5.0);
    let out = rattle()
        .args(["study", "--spec"])
        .arg(&spec)
        .arg("--out")
        .arg(dir.join("out"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("4 member(s) have invalid configurations"),
        "{stderr}"
    );
    assert!(stderr.contains("gear_pairs.3rd.backlash_um=-5"), "{stderr}");
    assert!(
        stderr.contains("gear_pairs.3rd.backlash_um: must be"),
        "{stderr}"
    );
    assert!(!dir.join("out/study.json").exists());
    let out = rattle()
        .args(["study", "--spec"])
        .arg(&spec)
        .args(["--out", "x", "--fail-if", "total_rattle_power_w >> 1"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(
        String::from_utf8_lossy(&out.stderr).contains("the comparison must be one of"),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}
