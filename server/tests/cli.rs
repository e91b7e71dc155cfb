//! The command line, run as a user would: the real `rattle` binary.

use std::path::PathBuf;
use std::process::Command;

fn rattle() -> Command {
    Command::new(env!("CARGO_BIN_EXE_rattle"))
}

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("rattle-cli-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn reference_config_prints_the_reference_gearbox() {
    let out = rattle().arg("reference-config").output().unwrap();
    assert!(out.status.success());
    let parsed: model::GearboxConfig = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(parsed, model::reference_config());
}

#[test]
fn simulate_one_second_of_the_reference_gearbox() {
    let dir = temp_dir("simulate");
    let config = dir.join("reference.json");
    let result = dir.join("result.json");
    let out = rattle().arg("reference-config").output().unwrap();
    std::fs::write(&config, &out.stdout).unwrap();
    let status = rattle()
        .args(["simulate", "--config"])
        .arg(&config)
        .arg("--out")
        .arg(&result)
        .status()
        .unwrap();
    assert!(status.success());
    let r: serde_json::Value = serde_json::from_slice(&std::fs::read(&result).unwrap()).unwrap();
    let metrics = &r["metrics"];
    let gears = metrics["gears"].as_object().unwrap();
    assert_eq!(gears.len(), 7);
    let rattling: Vec<&str> = metrics["rattling_gears"]
        .as_array()
        .unwrap()
        .iter()
        .map(|g| g.as_str().unwrap())
        .collect();
    for (id, g) in gears {
        let ratio = g["rattle_ratio"].as_f64().unwrap();
        let rattles = g["rattles"].as_bool().unwrap();
        // The metrics say which gears rattle, consistently with their rattle ratios.
        assert_eq!(
            rattles,
            ratio > 1.0,
            "{id}: ratio {ratio}, rattles {rattles}"
        );
        assert_eq!(rattling.contains(&id.as_str()), rattles, "{id}");
        if rattles {
            let per_cycle = g["impacts_per_cycle_drive"].as_f64().unwrap()
                + g["impacts_per_cycle_coast"].as_f64().unwrap();
            assert!(per_cycle >= 1.0, "{id}: {per_cycle} impacts per cycle");
        }
    }
    // 0.8 s recorded at 12 kHz.
    let t = r["time_histories"]["time_s"].as_array().unwrap();
    assert_eq!(t.len(), 9601);
    assert!(
        r["time_histories"]["channels"]["x1"]
            .as_array()
            .unwrap()
            .len()
            == t.len()
    );
    std::fs::remove_dir_all(dir).ok();
}

#[test]
fn invalid_configuration_exits_non_zero_with_field_paths() {
    let dir = temp_dir("invalid");
    let config = dir.join("bad.json");
    let mut c = serde_json::to_value(model::reference_config()).unwrap();
    c["gear_pairs"]["2nd"]["pinion_teeth"] = 3.into();
    c["simulation"]["duration_s"] = 31_557_600.0.into();
    std::fs::write(&config, c.to_string()).unwrap();
    let out = rattle()
        .args(["simulate", "--config"])
        .arg(&config)
        .output()
        .unwrap();
    assert!(!out.status.success());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("gear_pairs.2nd.pinion_teeth: must be a whole number from 8 to 200, got 3"),
        "{stderr}"
    );
    assert!(stderr.contains("simulation.duration_s"), "{stderr}");
    assert!(out.stdout.is_empty());

    let out = rattle()
        .args(["simulate", "--config", "/nonexistent/rattle.json"])
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("cannot read configuration"));
    std::fs::remove_dir_all(dir).ok();
}
