//! The command line, run as a user would: the real `rattle` binary.

mod common;

use common::{rattle, temp_dir};

use std::process::Command;

#[test]
fn reference_config_prints_the_reference_gearbox() {
    let out = rattle().arg("reference-config").output().unwrap();
    assert!(out.status.success());
    let parsed: model::GearboxConfig = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(parsed, model::reference_config());
}

#[test]
fn simulate_one_second_of_the_reference_gearbox() {
    let tmp = temp_dir("cli", "simulate");
    let dir = tmp.path();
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

    // The same run as Parquet (chosen by the extension), read back by pyarrow and compared
    // value for value with the JSON.
    let parquet = dir.join("result.parquet");
    let status = rattle()
        .args(["simulate", "--config"])
        .arg(&config)
        .arg("--out")
        .arg(&parquet)
        .status()
        .unwrap();
    assert!(status.success());
    assert!(dir.join("result.spectra.parquet").is_file());
    // The impact log beside, the JSON document's `impacts`.
    let log: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.join("result.impacts.json")).unwrap()).unwrap();
    assert_eq!(log["impacts"], r["impacts"]);
    assert!(log["count"].as_u64().unwrap() > 0);
    let has_pyarrow = Command::new("python3")
        .args(["-c", "import pyarrow"])
        .status()
        .is_ok_and(|s| s.success());
    if has_pyarrow {
        let script = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../tests/python/check_parquet.py"
        );
        let out = Command::new("python3")
            .arg(script)
            .arg(&parquet)
            .arg(dir.join("result.spectra.parquet"))
            .arg(&result)
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}{}",
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        );
        eprintln!("{}", String::from_utf8_lossy(&out.stdout));
    } else {
        assert!(
            std::env::var_os("CI").is_none(),
            "pyarrow is missing (scripts/test.sh installs it with pip)"
        );
        eprintln!("pyarrow missing: the Parquet file was not read back in Python");
    }
}

#[test]
fn parquet_needs_an_output_file() {
    let tmp = temp_dir("cli", "parquet-stdout");
    let dir = tmp.path();
    let config = dir.join("reference.json");
    let out = rattle().arg("reference-config").output().unwrap();
    std::fs::write(&config, &out.stdout).unwrap();
    let out = rattle()
        .args(["simulate", "--format", "parquet", "--config"])
        .arg(&config)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--out FILE.parquet"));
}

#[test]
fn invalid_configuration_exits_non_zero_with_field_paths() {
    let tmp = temp_dir("cli", "invalid");
    let dir = tmp.path();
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
}

/// `rattle validate` checks without running: a valid file passes (exit 0), and every problem
/// of every file is listed, in words on standard error or, with `--json`, machine-readable on
/// standard output (exit 2 either way), an unreadable file as a problem of the document.
#[test]
fn validate_lists_every_problem_of_every_file_in_words_or_as_json() {
    let tmp = temp_dir("cli", "validate");
    let dir = tmp.path();
    let good = dir.join("good.json");
    std::fs::write(
        &good,
        serde_json::to_string(&model::reference_config()).unwrap(),
    )
    .unwrap();
    let bad = dir.join("bad.json");
    let mut c = serde_json::to_value(model::reference_config()).unwrap();
    c["gear_pairs"]["2nd"]["pinion_teeth"] = 3.into();
    c["simulation"]["duration_s"] = 31_557_600.0.into();
    std::fs::write(&bad, c.to_string()).unwrap();
    let missing = dir.join("missing.json");

    let out = rattle()
        .args(["validate", "--config"])
        .arg(&good)
        .output()
        .unwrap();
    assert!(out.status.success(), "{out:?}");
    assert!(String::from_utf8_lossy(&out.stdout).contains("good.json: valid"));

    let out = rattle()
        .args(["validate", "--config"])
        .arg(&good)
        .arg("--config")
        .arg(&bad)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("gear_pairs.2nd.pinion_teeth: must be a whole number from 8 to 200, got 3"),
        "{stderr}"
    );
    assert!(stderr.contains("simulation.duration_s"), "{stderr}");
    assert!(stderr.contains("1 of 2 configurations"), "{stderr}");

    let out = rattle()
        .args(["validate", "--json", "--config"])
        .arg(&good)
        .args(["--config"])
        .arg(&bad)
        .arg("--config")
        .arg(&missing)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let doc: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let files = doc["files"].as_array().unwrap();
    assert_eq!(files.len(), 3);
    assert_eq!(files[0]["valid"], true);
    assert_eq!(files[0]["errors"], serde_json::json!([]));
    assert_eq!(files[1]["valid"], false);
    let teeth = files[1]["errors"]
        .as_array()
        .unwrap()
        .iter()
        .find(|e| e["field"] == "gear_pairs.2nd.pinion_teeth")
        .expect("the teeth's error");
    assert_eq!(
        teeth["allowed"],
        serde_json::json!({"min": 8.0, "max": 200.0, "integer": true})
    );
    let duration = files[1]["errors"]
        .as_array()
        .unwrap()
        .iter()
        .find(|e| e["field"] == "simulation.duration_s")
        .expect("the duration's error");
    assert_eq!(duration["allowed"]["unit"], "s", "{duration}");
    assert_eq!(files[2]["valid"], false);
    assert_eq!(files[2]["errors"][0]["field"], "");
    let message = files[2]["errors"][0]["message"].as_str().unwrap();
    assert!(message.contains("cannot read configuration"), "{message}");
}

#[test]
fn the_committed_validation_report_is_the_models_own_output() {
    // docs/validation.md is generated by `rattle validation-report`; regenerate it when the
    // model changes (the command is in its first lines).
    let out = rattle().arg("validation-report").output().unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let committed = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../docs/validation.md"
    ))
    .unwrap();
    let fresh = String::from_utf8(out.stdout).unwrap();
    assert_eq!(
        fresh.trim_end(),
        committed.trim_end(),
        "docs/validation.md is out of date"
    );
}

#[test]
fn modal_prints_modes_and_mesh_frequencies() {
    let tmp = temp_dir("cli", "modal");
    let dir = tmp.path();
    let config = dir.join("reference.json");
    std::fs::write(
        &config,
        serde_json::to_string(&model::reference_config()).unwrap(),
    )
    .unwrap();
    let out = rattle()
        .args(["modal", "--config"])
        .arg(&config)
        .output()
        .unwrap();
    assert!(out.status.success());
    let r: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let modes = r["modes"].as_array().unwrap();
    assert_eq!(modes.len(), 12);
    let names = [
        "phi_in", "phi_1", "phi_2", "phi_3", "phi_4", "phi_5", "phi_6", "phi_rev", "x1", "y1",
        "x2", "y2",
    ];
    for m in modes {
        let shape = m["shape"].as_object().unwrap();
        assert_eq!(shape.len(), 12);
        assert!(names.iter().all(|n| shape[*n].is_f64()));
        assert!(names.contains(&m["dominant_dof"].as_str().unwrap()));
        assert!(m["frequency_hz"].as_f64().unwrap() >= 0.0);
    }
    let mesh = r["mesh_frequencies_hz"].as_object().unwrap();
    for key in ["1st", "2nd", "3rd", "4th", "5th", "6th", "reverse"] {
        assert!(mesh[key].as_f64().unwrap() > 100.0, "{key}");
    }
}

#[test]
fn bench_ensemble_compares_every_statistic_and_refuses_a_one_member_ensemble() {
    let out = rattle()
        .args(["bench", "--ensemble", "1"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("--ensemble") && stderr.contains("2..=100000"),
        "{stderr}"
    );

    let out = rattle()
        .args(["bench", "--ensemble", "2"])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let table = String::from_utf8(out.stdout).unwrap();
    let rows: Vec<&str> = table
        .lines()
        .filter(|l| l.starts_with("| ") && !l.starts_with("| statistic"))
        .collect();
    assert_eq!(rows.len(), 61, "{table}");
    // Every row: name, default run, min <= max, mean, sd, inside; and the count agrees.
    let mut inside = 0;
    for row in &rows {
        let cells: Vec<&str> = row.trim_matches('|').split('|').map(str::trim).collect();
        assert_eq!(cells.len(), 7, "{row}");
        let num = |i: usize| cells[i].parse::<f64>().unwrap();
        let (value, lo, hi) = (num(1), num(2), num(3));
        assert!(lo <= hi, "{row}");
        assert!(value.is_finite(), "{row}");
        let expected = if (lo..=hi).contains(&value) {
            "yes"
        } else {
            "**no**"
        };
        assert_eq!(cells[6], expected, "{row}");
        inside += usize::from(cells[6] == "yes");
    }
    assert!(
        table.contains(&format!(
            "{inside} of 61 statistics inside the reference range"
        )),
        "{table}"
    );
}

/// The same run with the C library told that the processor has neither FMA nor AVX2 (glibc's
/// `glibc.cpu.hwcaps` tunable: its loader then picks the baseline variants of `sin`, `cos`,
/// `pow` and the rest, as on such a processor) gives bit-identical time histories, because
/// the model's elementary functions do not come from the C library (`model/src/math.rs`).
/// With them (rattle-model 0.1.0) the first 20 ms of the reference gearbox hashed otherwise
/// under this tunable (checked). Where the C library has no such tunable, the two runs are
/// simply the same run.
#[test]
fn a_run_does_not_depend_on_the_code_the_c_library_picks_for_the_processor() {
    let tmp = temp_dir("cli", "hwcaps");
    let dir = tmp.path();
    let mut c = model::reference_config();
    c.simulation.duration_s = 0.02;
    c.simulation.discard_s = 0.0;
    let config = dir.join("first-20-ms.json");
    std::fs::write(&config, serde_json::to_vec(&c).unwrap()).unwrap();
    let run = |tunables: Option<&str>| -> serde_json::Value {
        let mut cmd = rattle();
        cmd.args(["simulate", "--config"])
            .arg(&config)
            .env_remove("GLIBC_TUNABLES");
        if let Some(t) = tunables {
            cmd.env("GLIBC_TUNABLES", t);
        }
        let out = cmd.output().unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let mut r: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        r["time_histories"].take()
    };
    let native = run(None);
    let baseline = run(Some("glibc.cpu.hwcaps=-AVX2,-FMA"));
    assert!(native["time_s"].as_array().unwrap().len() > 100, "{native}");
    assert!(
        native == baseline,
        "the time histories differ when glibc picks its baseline code"
    );
}
