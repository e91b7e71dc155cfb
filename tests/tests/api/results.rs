//! Light results (issue 10): the summary, channels on demand with exact min/max envelopes,
//! the Parquet files, eviction and recomputation, and results stored before all this.

use crate::helpers::{
    JOB_WAIT, TestApp, assert_first_error, config, error_of, problem, spawn_app, spawn_app_with,
};
use reqwest::StatusCode;
use serde_json::{Value, json};

/// A run of 0.2 s, 0.19 s recorded: 2281 samples per channel at 12 kHz.
const RUN: f64 = 0.2;

async fn finished(app: &TestApp, name: &str, duration_s: f64) -> String {
    let id = app.submit_ok(&config(name, duration_s)).await;
    let s = app.wait_final(&id, JOB_WAIT).await;
    assert_eq!(s["status"], "succeeded", "{s}");
    id
}

fn floats(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap_or_else(|| panic!("not an array: {v}"))
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

/// Checks an envelope answer against the full samples of the same window.
fn check_envelope(env: &Value, full: &[f64], full_axis: &[f64], axis: &str, points: usize) {
    assert_eq!(env["envelope"], true, "{env}");
    let (min, max) = (floats(&env["min"]), floats(&env["max"]));
    let starts = floats(&env[axis]);
    let b = env["buckets"].as_u64().unwrap() as usize;
    assert_eq!((min.len(), max.len(), starts.len()), (b, b, b));
    assert!(b <= points && min.len() + max.len() <= 2 * points);
    let n = full.len();
    assert_eq!(env["sample_count"], n);
    for k in 0..b {
        // Bucket k holds samples floor(k n / b) .. floor((k + 1) n / b).
        let (s, e) = (k * n / b, (k + 1) * n / b);
        let bucket = &full[s..e];
        let lo = bucket.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = bucket.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        assert_eq!((min[k], max[k]), (lo, hi), "bucket {k} of {b}");
        assert_eq!(starts[k], full_axis[s]);
    }
}

#[tokio::test]
async fn envelopes_hold_exactly_the_min_and_max_of_the_full_samples_in_each_bucket() {
    let app = spawn_app().await;
    let id = finished(&app, "envelopes", RUN).await;
    let base = format!("/api/v1/simulations/{id}/channels");
    for channel in ["x1", "film_3rd_drive", "accel_phi_3"] {
        let full = app.get_json(&format!("{base}/{channel}")).await;
        assert_eq!(full["envelope"], false);
        let (t, v) = (floats(&full["time_s"]), floats(&full["values"]));
        assert_eq!(v.len(), 2281);
        assert_eq!(full["total_count"], 2281);
        for points in [1, 7, 100, 1140] {
            let env = app
                .get_json(&format!("{base}/{channel}?points={points}"))
                .await;
            check_envelope(&env, &v, &t, "time_s", points);
        }
        // Enough points for every sample: the samples themselves.
        let all = app.get_json(&format!("{base}/{channel}?points=1141")).await;
        assert_eq!(all["envelope"], false);
        assert_eq!(floats(&all["values"]), v);
        // A window: from_s and to_s included, in the file's own time values.
        let (from, to) = (t[100], t[1700]);
        let window = app
            .get_json(&format!("{base}/{channel}?from_s={from}&to_s={to}"))
            .await;
        assert_eq!(window["first_index"], 100);
        assert_eq!(floats(&window["values"]), v[100..=1700]);
        let env = app
            .get_json(&format!(
                "{base}/{channel}?from_s={from}&to_s={to}&points=50"
            ))
            .await;
        check_envelope(&env, &v[100..=1700], &t[100..=1700], "time_s", 50);
        // The same as little-endian float64.
        let r = app
            .get(&format!(
                "{base}/{channel}?from_s={from}&to_s={to}&points=50&format=f64"
            ))
            .await;
        assert_eq!(r.status(), StatusCode::OK);
        assert_eq!(r.headers()["content-type"], "application/octet-stream");
        assert_eq!(r.headers()["x-rattle-layout"], "min-max");
        assert_eq!(r.headers()["x-rattle-dtype"], "float64");
        let bytes = r.bytes().await.unwrap();
        let values: Vec<f64> = bytes
            .chunks_exact(8)
            .map(|c| f64::from_le_bytes(c.try_into().unwrap()))
            .collect();
        let pairs: Vec<f64> = floats(&env["min"])
            .into_iter()
            .zip(floats(&env["max"]))
            .flat_map(|(a, b)| [a, b])
            .collect();
        assert_eq!(values, pairs);
    }
    // Spectra at full resolution, and their envelopes.
    let full = app.get_json(&format!("{base}/spectrum:x1")).await;
    let (f, a) = (floats(&full["frequency_hz"]), floats(&full["values"]));
    assert_eq!(a.len(), 2281 / 2 + 1);
    let env = app.get_json(&format!("{base}/spectrum:x1?points=64")).await;
    check_envelope(&env, &a, &f, "frequency_hz", 64);
    let band = app
        .get_json(&format!("{base}/spectrum:x1?from_hz=1000&to_hz=3000"))
        .await;
    let band_f = floats(&band["frequency_hz"]);
    assert!(band_f[0] >= 1000.0 && *band_f.last().unwrap() <= 3000.0);
}

#[tokio::test]
async fn bad_channel_parameters_are_named_with_their_value_and_range() {
    let app = spawn_app().await;
    let id = finished(&app, "bad parameters", 0.03).await;
    let base = format!("/api/v1/simulations/{id}/channels");
    for (query, field, says) in [
        ("x1?from_s=abc", "from_s", "finite number"),
        ("x1?from_s=NaN", "from_s", "finite number"),
        ("x1?to_s=5", "to_s", "from 0 to"),
        (
            "x1?from_s=0.015&to_s=0.01",
            "to_s",
            "must not be below from_s",
        ),
        ("x1?points=0", "points", "from 1 to 100000"),
        ("x1?points=1e9", "points", "whole number"),
        ("x1?format=xml", "format", "json, f64, f32"),
        ("x1?from_hz=10", "from_hz", "parameters are from_s, to_s"),
        (
            "spectrum:x1?from_s=0",
            "from_s",
            "parameters are from_hz, to_hz",
        ),
    ] {
        let r = app.get(&format!("{base}/{query}")).await;
        assert_first_error(r, StatusCode::BAD_REQUEST, (field, says), query).await;
    }
    // What is allowed, machine-readable: a window's range is the channel's own time axis.
    let axis = floats(&app.get_json(&format!("{base}/x1")).await["time_s"]);
    for (query, field, allowed) in [
        (
            "x1?to_s=5",
            "to_s",
            json!({"min": axis[0], "max": axis[axis.len() - 1], "unit": "s"}),
        ),
        (
            "x1?points=0",
            "points",
            json!({"min": 1.0, "max": 100000.0, "integer": true}),
        ),
        (
            "x1?format=xml",
            "format",
            json!({"one_of": ["json", "f64", "f32"]}),
        ),
    ] {
        let p: Value = app
            .get(&format!("{base}/{query}"))
            .await
            .json()
            .await
            .unwrap();
        let error = error_of(&p, field).unwrap_or_else(|| panic!("{query}: {p}"));
        assert_eq!(error["allowed"], allowed, "{query}: {p}");
    }
    let r = app.get(&format!("{base}/nope")).await;
    assert_eq!(r.status(), StatusCode::NOT_FOUND);
    let body: Value = r.json().await.unwrap();
    assert!(body["detail"].as_str().unwrap().contains("x1"), "{body}");
}

#[tokio::test]
async fn the_reference_summary_is_small_and_the_parquet_file_is_served_as_stored() {
    let app = spawn_app().await;
    let c = serde_json::to_value(model::reference_config()).unwrap();
    let id = app.submit_ok(&c).await;
    assert_eq!(app.wait_final(&id, JOB_WAIT).await["status"], "succeeded");
    let r = app.get(&format!("/api/v1/simulations/{id}/result")).await;
    let text = r.text().await.unwrap();
    assert!(text.len() <= 500_000, "summary of {} bytes", text.len());
    let summary: Value = serde_json::from_str(&text).unwrap();
    assert_eq!(summary["time_histories"]["sample_count"], 9601);
    assert!(summary["spectra"]["frequency_hz"].as_array().unwrap().len() <= 1024);
    // With gzip accepted, the stored gzip stream itself.
    let r = app
        .get_gzip(&format!("/api/v1/simulations/{id}/result"))
        .await;
    assert_eq!(r.headers()["content-encoding"], "gzip");
    let packed = r.bytes().await.unwrap();
    assert!(packed.len() < text.len() / 2);

    let r = app
        .get(&format!(
            "/api/v1/simulations/{id}/result/time-histories.parquet"
        ))
        .await;
    assert_eq!(r.status(), StatusCode::OK);
    assert_eq!(
        r.headers()["content-type"],
        "application/vnd.apache.parquet"
    );
    assert!(r.headers().get("content-encoding").is_none());
    let bytes = r.bytes().await.unwrap();
    let file = app
        .settings
        .artifacts_dir()
        .join(&id)
        .join("time-histories.parquet");
    assert_eq!(bytes.as_ref(), std::fs::read(file).unwrap());
    assert!(bytes.starts_with(b"PAR1") && bytes.ends_with(b"PAR1"));
}

#[tokio::test]
async fn evicted_files_are_computed_again_bit_for_bit() {
    let app = spawn_app().await;
    let id = finished(&app, "evicted", 0.05).await;
    let path = format!("/api/v1/simulations/{id}/channels/film_2nd_coast");
    let before = app.get_json(&path).await;
    let dir = app.settings.artifacts_dir().join(&id);
    std::fs::remove_dir_all(&dir).unwrap();
    let after = app.get_json(&path).await;
    assert_eq!(before, after);
    assert!(dir.join("spectra.parquet").is_file());
}

#[tokio::test]
async fn an_evicted_run_that_this_model_computes_otherwise_is_gone_and_says_why() {
    use std::io::Write;
    let app = spawn_app().await;
    let id = finished(&app, "from another model", 0.03).await;
    // The summary as another model would have stored it: its version, other data.
    let mut summary = app
        .get_json(&format!("/api/v1/simulations/{id}/result"))
        .await;
    summary["model_version"] = json!("rattle-model 0.1.0");
    summary["data_sha256"] = json!("0".repeat(64));
    let mut gz = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::fast());
    gz.write_all(summary.to_string().as_bytes()).unwrap();
    let pool = app.database().await;
    sqlx::query("UPDATE summaries SET body = $1 WHERE simulation_id = $2")
        .bind(gz.finish().unwrap())
        .bind(&id)
        .execute(&pool)
        .await
        .unwrap();
    pool.close().await;
    std::fs::remove_dir_all(app.settings.artifacts_dir().join(&id)).unwrap();

    let r = app
        .get(&format!("/api/v1/simulations/{id}/channels/x1"))
        .await;
    let body = problem(r, StatusCode::GONE).await;
    let detail = body["detail"].as_str().unwrap();
    assert!(
        detail.contains("computed by rattle-model 0.1.0")
            && detail.contains(&format!("this build's model ({})", model::MODEL_VERSION)),
        "{detail}"
    );
    // Nothing was written for it, and its summary stays.
    assert!(!app.settings.artifacts_dir().join(&id).exists());
    let r = app.get(&format!("/api/v1/simulations/{id}/result")).await;
    assert_eq!(r.status(), StatusCode::OK);
}

#[tokio::test]
async fn a_result_stored_before_summaries_still_opens() {
    let app = spawn_app().await;
    // A result as the earlier service stored it: the job row and `rattle simulate`'s JSON,
    // here of an older model (no run-mean modes, no time-frequency maps, no spectra, no
    // impact log, orders or resonances).
    let c = config("stored by an earlier version", 0.05);
    let gearbox = model::Gearbox::from_json(&c.to_string()).unwrap();
    let result = model::simulate(&gearbox).unwrap();
    let mut old = serde_json::to_value(&result).unwrap();
    for key in [
        "modal_run_mean",
        "time_frequency",
        "spectra",
        "impacts",
        "orders",
        "resonances",
    ] {
        old.as_object_mut().unwrap().remove(key);
    }
    old["model_version"] = json!("rattle-model 0.0.9");
    let id = "00112233445566778899aabbccddeeff";
    let pool = app.database().await;
    sqlx::query(
        "INSERT INTO simulations (id, status, config, config_hash, model_version, progress, \
         attempts, created_at, started_at, finished_at) \
         VALUES ($1, 'succeeded', $2, 'old', 'rattle-model 0.0.9', 1, 1, 1, 2, 3)",
    )
    .bind(id)
    .bind(c.to_string())
    .execute(&pool)
    .await
    .unwrap();
    sqlx::query("INSERT INTO results (simulation_id, body) VALUES ($1, $2)")
        .bind(id)
        .bind(old.to_string())
        .execute(&pool)
        .await
        .unwrap();
    pool.close().await;

    // The share page, the summary, and the channels with the stored values exactly.
    assert_eq!(app.get(&format!("/r/{id}")).await.status(), StatusCode::OK);
    let summary = app
        .get_json(&format!("/api/v1/simulations/{id}/result"))
        .await;
    assert_eq!(summary["model_version"], "rattle-model 0.0.9");
    assert_eq!(summary["metrics"], old["metrics"]);
    assert!(summary["spectra"]["bins"].as_u64().unwrap() > 1);
    let x1 = app
        .get_json(&format!("/api/v1/simulations/{id}/channels/x1"))
        .await;
    assert_eq!(floats(&x1["values"]), result.time_histories.channels["x1"]);
    // Its files come from the stored document again when they are evicted.
    std::fs::remove_dir_all(app.settings.artifacts_dir().join(id)).unwrap();
    let again = app
        .get_json(&format!("/api/v1/simulations/{id}/channels/x1"))
        .await;
    assert_eq!(again, x1);
    let csv = app
        .get(&format!(
            "/api/v1/simulations/{id}/result/time-histories.csv?channels=x1"
        ))
        .await
        .text()
        .await
        .unwrap();
    assert_eq!(csv.lines().count(), result.time_histories.time_s.len() + 1);
    // It has no impact log, and says so.
    let r = app.get(&format!("/api/v1/simulations/{id}/impacts")).await;
    assert_eq!(r.status(), StatusCode::GONE);
    let body: Value = r.json().await.unwrap();
    assert!(
        body["detail"]
            .as_str()
            .unwrap()
            .contains("did not record impacts"),
        "{body}"
    );
}

#[tokio::test]
async fn retention_deletes_old_results_and_their_link_says_so() {
    let app =
        spawn_app_with(|s| s.keep_results = Some(std::time::Duration::from_millis(1500))).await;
    let c = config("kept briefly", 0.03);
    let id = app.submit_ok(&c).await;
    assert_eq!(app.wait_final(&id, JOB_WAIT).await["status"], "succeeded");
    app.wait_until(&id, JOB_WAIT, |s| s["status"] == "expired")
        .await;
    let s = app.status(&id).await;
    let why = s["error"].as_str().unwrap();
    assert!(
        why.contains("retention setting") && why.contains("1s 500ms"),
        "{why}"
    );
    assert_eq!(s["config"], c, "the configuration stays, to run it again");
    for path in ["result", "channels/x1", "result/time-histories.parquet"] {
        let r = app.get(&format!("/api/v1/simulations/{id}/{path}")).await;
        assert_eq!(r.status(), StatusCode::GONE, "{path}");
        let body: Value = r.json().await.unwrap();
        assert_eq!(body["detail"], why);
    }
    assert!(!app.settings.artifacts_dir().join(&id).exists());
    // The share page is still there (and shows the reason); the same configuration runs again.
    assert_eq!(app.get(&format!("/r/{id}")).await.status(), StatusCode::OK);
    assert_eq!(app.submit(&c).await.status(), StatusCode::ACCEPTED);
}
