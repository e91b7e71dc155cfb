//! Issue 13, the service's part: the impact log (JSON and CSV), the audio of a channel as a
//! WAV file, the levels, orders and resonances of the summary, the fine time-frequency map
//! and the wheel angles about their mean rotation.

use crate::helpers::{
    JOB_WAIT, TestApp, assert_first_error, config, first_error, has_media_type, problem, spawn_app,
};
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
        assert!(has_media_type(&r, "text/csv"));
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
    // each plot point as a peak level: 20 log10(A / ref) of the summary's amplitude
    let rms = levels["rms_offset_db"].as_f64().unwrap();
    assert!((rms + 20.0 * 2f64.sqrt().log10()).abs() < 1e-12, "{rms}");
    for (name, reference) in [("x1", 1e-12), ("bearing_a_x", 1e-6), ("accel_phi_3", 1e-6)] {
        let a = s["spectra"]["channels"][name].as_array().unwrap();
        let db = levels["spectra_db"][name].as_array().unwrap();
        assert_eq!(db.len(), a.len(), "{name}");
        let mut checked = 0;
        for (a, l) in a.iter().zip(db) {
            let a = a.as_f64().unwrap();
            match l.as_f64() {
                Some(l) => {
                    let want = 20.0 * (a / reference).log10();
                    assert!((l - want).abs() <= 0.005 + 1e-9, "{name}: {l} dB for {a}");
                    checked += 1;
                }
                None => assert_eq!(a, 0.0, "{name}: no level only for nothing"),
            }
        }
        assert!(checked > 100, "{name}: {checked}");
    }
}

#[tokio::test]
async fn the_fine_time_frequency_map_covers_the_spectra_in_levels_re_the_reference() {
    let app = spawn_app().await;
    let id = finished(&app, "fine map").await;
    let s = app
        .get_json(&format!("/api/v1/simulations/{id}/result"))
        .await;
    let m = app
        .get_json(&format!("/api/v1/simulations/{id}/time-frequency/accel_x1"))
        .await;
    assert_eq!(m["label"], "dB re 1e-6 m/s^2");
    assert_eq!(m["reference"], 1e-6);
    let f: Vec<f64> = m["frequency_hz"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    let fs = s["time_histories"]["sample_rate_hz"].as_f64().unwrap();
    // every bin of the frames up to the Nyquist frequency, where the spectra end too
    let window = m["window_len"].as_u64().unwrap() as usize;
    assert_eq!(f.len(), window / 2 + 1);
    assert_eq!(*f.last().unwrap(), fs / 2.0);
    let spectrum = s["channels"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["name"] == "spectrum:x1")
        .unwrap();
    let last = spectrum["last"].as_f64().unwrap();
    assert!(fs / 2.0 - last <= spectrum["resolution_hz"].as_f64().unwrap() + 1e-9);
    // finer than the summary's overview, and its largest level at least the overview's
    let coarse = &s["time_frequency"]["accel_x1"];
    let rows = m["level_db"].as_array().unwrap();
    assert_eq!(rows.len(), m["time_s"].as_array().unwrap().len());
    assert!(rows.len() >= 2 * coarse["time_s"].as_array().unwrap().len());
    assert!(f.len() > 4 * coarse["frequency_hz"].as_array().unwrap().len());
    let coarse_max = coarse["magnitude"]
        .as_array()
        .unwrap()
        .iter()
        .flat_map(|r| r.as_array().unwrap())
        .map(|v| v.as_f64().unwrap())
        .fold(0.0, f64::max);
    let max = m["max_level_db"].as_f64().unwrap();
    assert!(max >= 20.0 * (coarse_max / 1e-6).log10() - 0.01, "{max}");
    let largest = rows
        .iter()
        .flat_map(|r| r.as_array().unwrap())
        .filter_map(Value::as_f64)
        .fold(f64::NEG_INFINITY, f64::max);
    assert_eq!(largest, max);
    // bad requests: a parameter (it takes none), a channel that is not there
    let r = app
        .get(&format!(
            "/api/v1/simulations/{id}/time-frequency/x1?points=5"
        ))
        .await;
    assert_eq!(r.status(), StatusCode::BAD_REQUEST);
    let body: Value = r.json().await.unwrap();
    assert_eq!(body["errors"][0]["field"], "points", "{body}");
    let r = app
        .get(&format!("/api/v1/simulations/{id}/time-frequency/nope"))
        .await;
    assert_eq!(r.status(), StatusCode::NOT_FOUND);
    let body: Value = r.json().await.unwrap();
    assert!(
        body["detail"].as_str().unwrap().contains("accel_x1"),
        "{body}"
    );
}

fn floats(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

/// The largest level of every frequency row over the map's time columns, dB.
fn profile(map: &Value) -> Vec<f64> {
    let rows = map["level_db"].as_array().unwrap();
    let nf = map["frequency_hz"].as_array().unwrap().len();
    (0..nf)
        .map(|j| {
            rows.iter()
                .filter_map(|r| r[j].as_f64())
                .fold(f64::NEG_INFINITY, f64::max)
        })
        .collect()
}

#[tokio::test]
async fn the_morlet_map_is_on_a_log_grid_with_its_ridge_where_the_stft_map_peaks() {
    use model::analysis::{MORLET_CELLS, MORLET_OMEGA0};
    let app = spawn_app().await;
    let id = finished(&app, "morlet map").await;
    let s = app
        .get_json(&format!("/api/v1/simulations/{id}/result"))
        .await;
    let stft = app
        .get_json(&format!("/api/v1/simulations/{id}/time-frequency/accel_x1"))
        .await;
    let m = app
        .get_json(&format!(
            "/api/v1/simulations/{id}/time-frequency/accel_x1?transform=morlet"
        ))
        .await;
    assert_eq!(m["method"], "morlet");
    assert_eq!(m["frequency_spacing"], "logarithmic");
    assert_eq!(stft["method"], "stft", "the default is unchanged");
    for key in ["reference", "label", "unit", "amplitude"] {
        assert_eq!(
            m[key], stft[key],
            "{key}: the same reference as the STFT map"
        );
    }
    // rows: increasing with equal ratios (to the 7 significant digits sent), from the lowest
    // row whose envelope deviation w0 / (2 pi f) is an eighth of the 0.19 s record (above
    // 50 Hz here) to fs / 2 / (1 + 2 / w0), below the Nyquist frequency
    let fs = s["time_histories"]["sample_rate_hz"].as_f64().unwrap();
    let n = s["time_histories"]["sample_count"].as_f64().unwrap();
    let f = floats(&m["frequency_hz"]);
    assert_eq!(f.len(), MORLET_CELLS);
    let ratio = f[1] / f[0];
    assert!(ratio > 1.0);
    for w in f.windows(2) {
        assert!((w[1] / w[0] / ratio - 1.0).abs() < 1e-6, "{w:?}");
    }
    let sigma = MORLET_OMEGA0 / (2.0 * std::f64::consts::PI * f[0]);
    assert!(
        (sigma / (n / fs / 8.0) - 1.0).abs() < 1e-6,
        "lowest row {} Hz",
        f[0]
    );
    assert!(f[0] > 50.0);
    let top = fs / 2.0 / (1.0 + 2.0 / MORLET_OMEGA0);
    assert!((f[f.len() - 1] / top - 1.0).abs() < 1e-6 && top < fs / 2.0);
    assert_eq!(m["omega0"], MORLET_OMEGA0);
    // columns: at most 256, increasing, inside the record; every level a finite number (a
    // vibrating shaft has no zero wavelet magnitude, the only documented null)
    let t = floats(&m["time_s"]);
    assert!(
        t.len() <= MORLET_CELLS && t.len() > MORLET_CELLS / 2,
        "{}",
        t.len()
    );
    assert!(t.windows(2).all(|w| w[1] > w[0]));
    assert!(t[0] >= 0.0 && t[t.len() - 1] <= n / fs);
    let rows = m["level_db"].as_array().unwrap();
    assert_eq!(rows.len(), t.len());
    let mut largest = f64::NEG_INFINITY;
    for row in rows {
        let row = row.as_array().unwrap();
        assert_eq!(row.len(), f.len());
        for v in row {
            let v = v.as_f64().unwrap_or_else(|| panic!("not a level: {v}"));
            largest = largest.max(v);
        }
    }
    assert_eq!(largest, m["max_level_db"].as_f64().unwrap());
    // the ridge: the row of the map's largest level (the first output shaft's x mode near
    // 1775 Hz for this run) lies on a peak of the STFT map, within one STFT bin (23.4 Hz):
    // the STFT map's largest level over time per bin has a local maximum there, within
    // 3 dB of the STFT map's largest level
    let wavelet = profile(&m);
    let j = (0..f.len())
        .max_by(|&a, &b| wavelet[a].total_cmp(&wavelet[b]))
        .unwrap();
    let bins = floats(&stft["frequency_hz"]);
    let levels = profile(&stft);
    let near: Vec<usize> = (1..bins.len() - 1)
        .filter(|&k| levels[k] >= levels[k - 1] && levels[k] >= levels[k + 1])
        .filter(|&k| (bins[k] - f[j]).abs() <= stft["resolution_hz"].as_f64().unwrap())
        .collect();
    let stft_max = stft["max_level_db"].as_f64().unwrap();
    assert!(
        near.iter().any(|&k| levels[k] >= stft_max - 3.0),
        "wavelet ridge at {} Hz ({} dB); STFT peaks near it: {:?}, its largest {stft_max} dB",
        f[j],
        wavelet[j],
        near.iter()
            .map(|&k| (bins[k], levels[k]))
            .collect::<Vec<_>>()
    );
    // bad requests: another transform, an unknown parameter beside a good one
    let r = app
        .get(&format!(
            "/api/v1/simulations/{id}/time-frequency/accel_x1?transform=wavelet"
        ))
        .await;
    let body = problem(r, StatusCode::BAD_REQUEST).await;
    let (field, says) = first_error(&body);
    assert_eq!(field, "transform", "{body}");
    assert!(
        says.contains("stft, morlet") && says.contains("\"wavelet\""),
        "{body}"
    );
    let r = app
        .get(&format!(
            "/api/v1/simulations/{id}/time-frequency/accel_x1?transform=morlet&rows=5"
        ))
        .await;
    assert_eq!(r.status(), StatusCode::BAD_REQUEST);
    let body: Value = r.json().await.unwrap();
    assert_eq!(body["errors"][0]["field"], "rows", "{body}");
    assert_eq!(body["errors"].as_array().unwrap().len(), 1, "{body}");
}

#[tokio::test]
async fn a_time_frequency_map_is_computed_once_and_then_answered_from_its_file() {
    let app = spawn_app().await;
    let id = finished(&app, "stored maps").await;
    let path = format!("/api/v1/simulations/{id}/time-frequency/accel_x1?transform=morlet");
    // Four requests at once: one computes the map, the other three wait for it and are
    // answered from its file.
    let ask = || async {
        let r = app.get(&path).await;
        assert_eq!(r.status(), StatusCode::OK);
        let source = r.headers()["x-rattle-map"].to_str().unwrap().to_string();
        let body: Value = r.json().await.unwrap();
        (source, body)
    };
    let answers = tokio::join!(ask(), ask(), ask(), ask());
    let answers = [answers.0, answers.1, answers.2, answers.3];
    let computed = answers.iter().filter(|(s, _)| s == "computed").count();
    let stored = answers.iter().filter(|(s, _)| s == "stored").count();
    assert_eq!((computed, stored), (1, 3), "{:?}", answers.map(|a| a.0));
    let first = &answers[0].1;
    assert_eq!(first["method"], "morlet");
    assert!(answers.iter().all(|(_, body)| body == first));
    let file = app
        .settings
        .artifacts_dir()
        .join(&id)
        .join("map-morlet-accel_x1.json.gz");
    assert!(file.is_file(), "{}", file.display());
    // With gzip accepted: the stored stream itself.
    let r = app.get_gzip(&path).await;
    assert_eq!(r.headers()["content-encoding"], "gzip");
    assert_eq!(r.headers()["x-rattle-map"], "stored");
    let packed = r.bytes().await.unwrap();
    assert_eq!(packed.as_ref(), std::fs::read(&file).unwrap());
    let unpacked = rattle_server::artifacts::gunzip(&packed).unwrap();
    assert_eq!(&serde_json::from_slice::<Value>(&unpacked).unwrap(), first);
    // Another transform of the channel is another map; the stored one survives a restart.
    let stft = app
        .get(&format!("/api/v1/simulations/{id}/time-frequency/accel_x1"))
        .await;
    assert_eq!(stft.headers()["x-rattle-map"], "computed");
    let app = app.shutdown().await.restart().await;
    let r = app.get(&path).await;
    assert_eq!(r.headers()["x-rattle-map"], "stored");
    assert_eq!(&r.json::<Value>().await.unwrap(), first);
    // A channel that is not there is refused each time, and leaves no file.
    for _ in 0..2 {
        let r = app
            .get(&format!("/api/v1/simulations/{id}/time-frequency/nope"))
            .await;
        assert_eq!(r.status(), StatusCode::NOT_FOUND);
    }
    assert!(!file.with_file_name("map-stft-nope.json.gz").exists());
}

#[tokio::test]
async fn a_wheel_angle_about_its_mean_rotation_is_the_angle_minus_its_line() {
    let app = spawn_app().await;
    let id = finished(&app, "angles").await;
    let s = app
        .get_json(&format!("/api/v1/simulations/{id}/result"))
        .await;
    let entry = s["channels"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["name"] == "vibration:phi_3")
        .expect("the derived channel is in the index");
    assert_eq!(entry["derived_from"], "phi_3");
    assert_eq!(entry["kind"], "derived_time_history");
    assert_eq!(entry["group"], "angle_vibration");
    let floats = |v: &Value| -> Vec<f64> {
        v.as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect()
    };
    let raw = app
        .get_json(&format!("/api/v1/simulations/{id}/channels/phi_3"))
        .await;
    let vib = app
        .get_json(&format!(
            "/api/v1/simulations/{id}/channels/vibration:phi_3"
        ))
        .await;
    let (t, phi, v) = (
        floats(&raw["time_s"]),
        floats(&raw["values"]),
        floats(&vib["values"]),
    );
    assert_eq!(floats(&vib["time_s"]), t);
    let n = t.len() as f64;
    let (tm, pm) = (t.iter().sum::<f64>() / n, phi.iter().sum::<f64>() / n);
    let (mut stp, mut stt) = (0.0, 0.0);
    for (t, p) in t.iter().zip(&phi) {
        stp += (t - tm) * (p - pm);
        stt += (t - tm) * (t - tm);
    }
    let omega = stp / stt;
    for i in 0..t.len() {
        let want = phi[i] - pm - omega * (t[i] - tm);
        assert!(
            (v[i] - want).abs() < 1e-9,
            "sample {i}: {} against {want}",
            v[i]
        );
    }
    // the angle rises by far more than it vibrates; its vibration has mean 0
    let span = v.iter().cloned().fold(f64::NEG_INFINITY, f64::max)
        - v.iter().cloned().fold(f64::INFINITY, f64::min);
    assert!(
        (phi[phi.len() - 1] - phi[0]).abs() > 100.0 * span,
        "rise against {span}"
    );
    assert!((v.iter().sum::<f64>() / n).abs() < 1e-9 * span.max(1.0));
    // a window is the window of the whole record's vibration, not a new fit
    let from = t[500];
    let to = t[900];
    let w = app
        .get_json(&format!(
            "/api/v1/simulations/{id}/channels/vibration:phi_3?from_s={from}&to_s={to}"
        ))
        .await;
    assert_eq!(floats(&w["values"]), v[500..=900].to_vec());
    // only angles have one
    let r = app
        .get(&format!("/api/v1/simulations/{id}/channels/vibration:x1"))
        .await;
    assert_eq!(r.status(), StatusCode::NOT_FOUND);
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
        assert_first_error(r, StatusCode::BAD_REQUEST, (field, says), query).await;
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
        (
            "/api/v1/simulations/{id}/time-frequency/{name}",
            &["transform"][..],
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
    let transform =
        spec["paths"]["/api/v1/simulations/{id}/time-frequency/{name}"]["get"]["parameters"]
            .as_array()
            .unwrap()
            .iter()
            .find(|p| p["name"] == "transform")
            .unwrap();
    assert_eq!(
        transform["schema"]["enum"],
        serde_json::json!(["stft", "morlet"])
    );
    assert_eq!(transform["schema"]["default"], "stft");
}
