//! Issue 13, the service's part: the impact log (JSON and CSV), the audio of a channel as a
//! WAV file, and the levels, orders and resonances of the summary.

use crate::helpers::{JOB_WAIT, TestApp, config, spawn_app};
use reqwest::StatusCode;
use serde_json::Value;

/// A run of 0.2 s with the first 10 ms dropped: 0.19 s recorded, 2281 samples at 12 kHz.
async fn finished(app: &TestApp, name: &str) -> String {
    let id = app.submit_ok(&config(name, 0.2)).await;
    let s = app.wait_final(&id, JOB_WAIT).await;
    assert_eq!(s["status"], "succeeded", "{s}");
    id
}

#[tokio::test]
async fn the_impact_log_has_the_metrics_counts_as_json_and_as_csv() {
    let app = spawn_app().await;
    let id = finished(&app, "impact log").await;
    let summary = app
        .get_json(&format!("/api/v1/simulations/{id}/result"))
        .await;
    let log = app
        .get_json(&format!("/api/v1/simulations/{id}/impacts"))
        .await;
    let impacts = log["impacts"].as_array().unwrap();
    assert_eq!(log["count"].as_u64().unwrap() as usize, impacts.len());
    let mut total = 0;
    for (gear, m) in summary["metrics"]["gears"].as_object().unwrap() {
        for flank in ["drive", "coast"] {
            let counted = impacts
                .iter()
                .filter(|i| i["gear"] == gear.as_str() && i["flank"] == flank)
                .count() as u64;
            assert_eq!(counted, m[format!("impacts_{flank}")].as_u64().unwrap());
            total += counted;
        }
    }
    assert!(total > 0, "no impacts in the test run");
    // CSV: by parameter and by Accept header, one line per impact.
    for (query, accept) in [("?format=csv", "*/*"), ("", "text/csv")] {
        let r = app
            .client
            .get(format!(
                "{}/api/v1/simulations/{id}/impacts{query}",
                app.url
            ))
            .header("accept", accept)
            .send()
            .await
            .unwrap();
        assert_eq!(r.status(), StatusCode::OK);
        assert!(
            r.headers()["content-type"]
                .to_str()
                .unwrap()
                .starts_with("text/csv")
        );
        let text = r.text().await.unwrap();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines.len(), impacts.len() + 1);
        assert!(lines[0].starts_with("time_s,gear,flank,approach_velocity_m_s,energy_j"));
        let first: Vec<&str> = lines[1].split(',').collect();
        assert_eq!(first[1], impacts[0]["gear"]);
        assert_eq!(
            first[0].parse::<f64>().unwrap(),
            impacts[0]["time_s"].as_f64().unwrap()
        );
    }
    let r = app
        .get(&format!("/api/v1/simulations/{id}/impacts?format=xml"))
        .await;
    assert_eq!(r.status(), StatusCode::BAD_REQUEST);
    let body: Value = r.json().await.unwrap();
    assert_eq!(body["errors"][0]["field"], "format", "{body}");
    // Files written before the log existed: the run is computed again for it.
    let dir = app.settings.artifacts_dir().join(&id);
    std::fs::remove_file(dir.join("impacts.json")).unwrap();
    let again = app
        .get_json(&format!("/api/v1/simulations/{id}/impacts"))
        .await;
    assert_eq!(again, log);
    // The log of evicted files comes back with them.
    std::fs::remove_dir_all(app.settings.artifacts_dir().join(&id)).unwrap();
    let again = app
        .get_json(&format!("/api/v1/simulations/{id}/impacts"))
        .await;
    assert_eq!(again, log);
}

#[tokio::test]
async fn the_summary_carries_levels_orders_and_resonances() {
    let app = spawn_app().await;
    let id = finished(&app, "levels").await;
    let s = app
        .get_json(&format!("/api/v1/simulations/{id}/result"))
        .await;
    let levels = &s["levels"];
    assert_eq!(levels["amplitude"], "peak");
    assert_eq!(levels["references"]["x1"]["label"], "dB re 1e-12 m");
    assert_eq!(levels["references"]["bearing_a_x"]["reference"], 1e-6);
    assert_eq!(levels["references"]["accel_phi_3"]["a_weighting"], true);
    let points = s["spectra"]["frequency_hz"].as_array().unwrap().len();
    assert_eq!(levels["a_weighting_db"].as_array().unwrap().len(), points);
    let bands = levels["third_octave"]["bands"].as_array().unwrap();
    assert_eq!(bands.last().unwrap()["label"], "5k");
    let x1 = &levels["third_octave"]["channels"]["x1"];
    assert_eq!(x1["level_db"].as_array().unwrap().len(), bands.len());
    assert!(x1.get("a_weighted_level_db").is_none());
    let o = &s["orders"];
    assert_eq!(o["firing_order"], 2.0);
    let mesh: Vec<&str> = o["mesh"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| m["label"].as_str().unwrap())
        .collect();
    assert!(mesh.contains(&"4th, 6th"), "{mesh:?}");
    assert!(
        s["resonances"]["x1"]
            .as_array()
            .is_some_and(|r| !r.is_empty())
    );
    assert!(s.get("impacts").is_none(), "the log is not in the summary");
    let map = &s["time_frequency"]["accel_x1"];
    assert_eq!(map["unit"], "m/s^2");
    assert_eq!(map["label"], "dB re 1e-6 m/s^2");
}

/// Reads a WAV file with Python's `wave` module: (channels, sample width, rate, frames).
fn python_wave(bytes: &[u8]) -> (u64, u64, u64, u64) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("a.wav");
    std::fs::write(&path, bytes).unwrap();
    let out = std::process::Command::new("python3")
        .arg("-c")
        .arg(
            "import sys, wave\nw = wave.open(sys.argv[1])\n\
             print(w.getnchannels(), w.getsampwidth(), w.getframerate(), w.getnframes())",
        )
        .arg(&path)
        .output()
        .expect("python3 runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: Vec<u64> = String::from_utf8(out.stdout)
        .unwrap()
        .split_whitespace()
        .map(|x| x.parse().unwrap())
        .collect();
    (v[0], v[1], v[2], v[3])
}

#[tokio::test]
async fn a_channel_plays_as_a_wav_file_of_the_recorded_duration() {
    let app = spawn_app().await;
    let id = finished(&app, "audio").await;
    let recorded = 0.2 - 0.01;
    for (query, rate) in [
        ("channel=housing", 48_000u64),
        ("channel=accel_x1&a_weighting=true", 48_000),
        ("channel=bearing_c_y&rate_hz=44100", 44_100),
    ] {
        let r = app
            .get(&format!("/api/v1/simulations/{id}/audio.wav?{query}"))
            .await;
        assert_eq!(r.status(), StatusCode::OK, "{query}");
        assert_eq!(r.headers()["content-type"], "audio/wav");
        assert!(r.headers().get("content-encoding").is_none());
        let full_scale: f64 = r.headers()["x-rattle-full-scale"]
            .to_str()
            .unwrap()
            .parse()
            .unwrap();
        assert!(full_scale > 0.0, "{query}");
        let bytes = r.bytes().await.unwrap();
        assert!(bytes.starts_with(b"RIFF") && &bytes[8..12] == b"WAVE");
        let (channels, width, got_rate, frames) = python_wave(&bytes);
        assert_eq!((channels, width, got_rate), (1, 2, rate), "{query}");
        // The recorded window, 0.19 s, plus its first sample.
        let duration = frames as f64 / rate as f64;
        assert!(
            (duration - recorded).abs() <= 1.0 / 12_000.0 + 1.0 / rate as f64,
            "{query}: {duration} s"
        );
    }
    for (query, field, says) in [
        ("channel=film_3rd_drive", "channel", "housing, accel_"),
        ("channel=nope", "channel", "bearing_a_x"),
        ("", "channel", "is required"),
        (
            "channel=housing&a_weighting=yes",
            "a_weighting",
            "true or false",
        ),
        ("channel=housing&rate_hz=8000", "rate_hz", "48000 or 44100"),
        ("channel=housing&gain=2", "gain", "not a parameter"),
    ] {
        let r = app
            .get(&format!("/api/v1/simulations/{id}/audio.wav?{query}"))
            .await;
        assert_eq!(r.status(), StatusCode::BAD_REQUEST, "{query}");
        let body: Value = r.json().await.unwrap();
        let e = &body["errors"][0];
        assert_eq!(e["field"], field, "{query}: {body}");
        assert!(
            e["message"].as_str().unwrap().contains(says),
            "{query}: {body}"
        );
    }
}

#[tokio::test]
async fn the_new_endpoints_are_in_the_openapi_document_with_their_query_parameters() {
    let app = spawn_app().await;
    let spec = app.get_json("/api/openapi.json").await;
    for (path, params) in [
        ("/api/v1/simulations/{id}/impacts", &["format"][..]),
        (
            "/api/v1/simulations/{id}/audio.wav",
            &["channel", "a_weighting", "rate_hz"][..],
        ),
    ] {
        let op = &spec["paths"][path]["get"];
        let listed = op["parameters"]
            .as_array()
            .unwrap_or_else(|| panic!("{path}: {op}"));
        for name in params {
            let p = listed
                .iter()
                .find(|p| p["name"] == *name)
                .unwrap_or_else(|| panic!("{path}: no parameter {name}"));
            assert_eq!(p["in"], "query", "{path} {name}");
        }
        assert!(op["responses"]["400"].is_object(), "{path}");
    }
}
