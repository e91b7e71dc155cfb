//! Simulation jobs end to end: submit, poll, result, reuse, idempotency, cancel, queue
//! limits, time limit, load.

use crate::helpers::{
    JOB_WAIT, TestApp, assert_series_finite, config, has_media_type, spawn_app, spawn_app_with,
};
use reqwest::StatusCode;
use serde_json::Value;
use std::time::{Duration, Instant};

/// Simulated time of a "short" job, s (20 ms recorded after 10 ms discarded).
const SHORT: f64 = 0.03;
/// Simulated time of a job long enough to be caught running, s.
const LONG: f64 = 2.0;

#[tokio::test]
async fn reference_gearbox_runs_to_succeeded_with_its_result() {
    let app = spawn_app().await;
    let c = config("reference, short", SHORT);
    let id = accepted_as_a_new_job(&app, &c).await;
    ran_the_configuration_as_submitted(&app, &id, &c).await;
    let (summary, times, samples) = summary_without_sampled_data(&app, &id).await;
    time_histories_csv(&app, &id, &times, samples).await;
    spectra_and_modes(&app, &id, &summary).await;

    // The same configuration again: the stored result, not a new run.
    let r = app.submit(&c).await;
    assert_eq!(r.status(), StatusCode::OK);
    let again: Value = r.json().await.unwrap();
    assert_eq!(again["id"], id.as_str());
    assert_eq!(again["reused"], true);
    assert_eq!(again["status"], "succeeded");

    // It is listed.
    let list = app.get_json("/api/v1/simulations?limit=5").await;
    let listed = list["simulations"].as_array().unwrap();
    assert_eq!(listed.len(), 1);
    assert_eq!(listed[0]["id"], id.as_str());

    // The share page.
    let r = app.get(&format!("/r/{id}")).await;
    assert_eq!(r.status(), StatusCode::OK);
    assert!(has_media_type(&r, "text/html"));
}

/// Submits `c`, checks the 202 (id, links, no echo of the configuration); the job's id.
async fn accepted_as_a_new_job(app: &TestApp, c: &Value) -> String {
    let r = app.submit(c).await;
    assert_eq!(r.status(), StatusCode::ACCEPTED);
    let location = r.headers()["location"].to_str().unwrap().to_string();
    let body: Value = r.json().await.unwrap();
    let id = body["id"].as_str().unwrap().to_string();
    assert_eq!(id.len(), 32, "128-bit ids");
    assert_eq!(location, format!("/api/v1/simulations/{id}"));
    assert!(["queued", "running"].contains(&body["status"].as_str().unwrap()));
    assert_eq!(body["reused"], false);
    assert_eq!(body["links"]["self"], location);
    assert_eq!(body["links"]["share"], format!("/r/{id}"));
    assert!(
        body.get("config").is_none(),
        "the 202 does not echo the configuration"
    );
    id
}

/// Waits for the job; its view carries what it ran, the model's version and its times.
async fn ran_the_configuration_as_submitted(app: &TestApp, id: &str, c: &Value) {
    let status = app.wait_final(id, JOB_WAIT).await;
    assert_eq!(status["status"], "succeeded", "{status}");
    assert_eq!(status["progress"], 1.0);
    // The job view carries the configuration it ran, so that a shared link can be opened
    // for editing: exactly what was submitted (the reference leaves no field to a default).
    assert_eq!(&status["config"], c, "the job's configuration");
    let listed = app.get_json("/api/v1/simulations").await;
    assert!(
        listed["simulations"]
            .as_array()
            .unwrap()
            .iter()
            .all(|s| s.get("config").is_none()),
        "lists stay small"
    );
    assert_eq!(status["error"], Value::Null);
    assert_eq!(status["model_version"], model::MODEL_VERSION);
    for t in ["created_at", "started_at", "finished_at"] {
        let stamp = status[t]
            .as_str()
            .unwrap_or_else(|| panic!("{t} in {status}"));
        assert!(stamp.ends_with('Z') && stamp.contains('T'), "{t} = {stamp}");
    }
}

/// The result is its summary; with the names of its time histories and their sample count.
async fn summary_without_sampled_data(app: &TestApp, id: &str) -> (Value, Vec<String>, usize) {
    // The result is its summary: the small sections, the channel index, plot-resolution
    // spectra; no sampled data.
    let r = app.get(&format!("/api/v1/simulations/{id}/result")).await;
    assert_eq!(r.status(), StatusCode::OK);
    assert_eq!(r.headers()["content-type"], "application/json");
    assert!(
        r.headers()["cache-control"]
            .to_str()
            .unwrap()
            .contains("immutable")
    );
    let summary: Value = r.json().await.unwrap();
    // Every series finite (a NaN would be a `null` among numbers), and the walk saw the data.
    let numbers = assert_series_finite(&summary, "summary");
    assert!(numbers > 1_000, "{numbers} numbers in the summary");
    assert_eq!(summary["model_version"], model::MODEL_VERSION);
    assert_eq!(summary["summary_format"], 1);
    let rate = summary["time_histories"]["sample_rate_hz"]
        .as_f64()
        .unwrap();
    let samples = ((SHORT - 0.01) * rate).round() as usize + 1;
    assert_eq!(summary["time_histories"]["sample_count"], samples);
    let index = summary["channels"].as_array().unwrap();
    let times: Vec<String> = index
        .iter()
        .filter(|c| c["kind"] == "time_history")
        .map(|c| c["name"].as_str().unwrap().to_string())
        .collect();
    assert!(times.len() > 10, "channels: {times:?}");
    assert!(
        index
            .iter()
            .all(|c| c["unit"].is_string() && c["group"].is_string())
    );
    for key in [
        "metrics",
        "solver",
        "geometry",
        "peaks",
        "modal",
        "modal_run_mean",
        "warnings",
    ] {
        assert!(summary.get(key).is_some(), "{key} in the summary");
    }
    assert!(summary.get("time_s").is_none() && summary["time_histories"].get("channels").is_none());
    (summary, times, samples)
}

/// The CSV of the time histories agrees with the channel view; a selection; an unknown name.
async fn time_histories_csv(app: &TestApp, id: &str, times: &[String], samples: usize) {
    // CSV of the time histories: a header and one row per sample, streamed from the files.
    let r = app
        .get(&format!(
            "/api/v1/simulations/{id}/result/time-histories.csv"
        ))
        .await;
    assert_eq!(r.status(), StatusCode::OK);
    assert!(has_media_type(&r, "text/csv"));
    let csv = r.text().await.unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(header[0], "time_s");
    assert_eq!(header.len(), times.len() + 1);
    assert_eq!(lines.clone().count(), samples);
    let first: Vec<f64> = lines
        .next()
        .unwrap()
        .split(',')
        .map(|x| x.parse().unwrap())
        .collect();
    let channel = app
        .get_json(&format!("/api/v1/simulations/{id}/channels/{}", header[1]))
        .await;
    assert_eq!(first[0], channel["time_s"][0].as_f64().unwrap());
    assert_eq!(first[1], channel["values"][0].as_f64().unwrap());
    // A selection of channels, and an unknown one.
    let name = header[2];
    let r = app
        .get(&format!(
            "/api/v1/simulations/{id}/result/time-histories.csv?channels={name}"
        ))
        .await;
    assert_eq!(
        r.text().await.unwrap().lines().next().unwrap(),
        format!("time_s,{name}")
    );
    let r = app
        .get(&format!(
            "/api/v1/simulations/{id}/result/time-histories.csv?channels=nope"
        ))
        .await;
    // Reported as an unknown channel (a bad query parameter), not as a configuration problem.
    assert_eq!(r.status(), StatusCode::BAD_REQUEST);
    let p: Value = r.json().await.unwrap();
    assert_eq!(p["errors"][0]["field"], "channels");
    assert!(
        p["errors"][0]["message"]
            .as_str()
            .unwrap()
            .starts_with("unknown channel \"nope\""),
        "{p}"
    );
    assert!(
        !p["detail"].as_str().unwrap().contains("configuration"),
        "{p}"
    );
}

/// The spectra's CSV has the summary's bins; the summary has modes.
async fn spectra_and_modes(app: &TestApp, id: &str, summary: &Value) {
    // Spectra (full resolution in the files, plot resolution in the summary) and modes.
    let spectra = &summary["spectra"];
    let bins = spectra["bins"].as_u64().unwrap() as usize;
    assert!(bins > 1, "{spectra}");
    assert!(!spectra["channels"].as_object().unwrap().is_empty());
    let r = app
        .get(&format!("/api/v1/simulations/{id}/result/spectra.csv"))
        .await;
    assert_eq!(r.status(), StatusCode::OK);
    let csv = r.text().await.unwrap();
    assert!(csv.starts_with("frequency_hz,"));
    assert_eq!(csv.lines().count(), bins + 1);
    assert!(!summary["modal"]["modes"].as_array().unwrap().is_empty());
}

#[tokio::test]
async fn idempotency_key_makes_retries_safe() {
    let app = spawn_app().await;
    let c = config("idempotent", SHORT);
    let send = |c: Value, key: &'static str| {
        let app = &app;
        async move {
            app.client
                .post(format!("{}/api/v1/simulations", app.url))
                .header("Idempotency-Key", key)
                .json(&c)
                .send()
                .await
                .unwrap()
        }
    };
    // Concurrent retries: one job.
    let (a, b) = tokio::join!(send(c.clone(), "key-1"), send(c.clone(), "key-1"));
    assert_eq!(a.status(), StatusCode::ACCEPTED);
    assert_eq!(b.status(), StatusCode::ACCEPTED);
    let replayed = [&a, &b]
        .iter()
        .filter(|r| r.headers().contains_key("idempotent-replayed"))
        .count();
    assert_eq!(replayed, 1);
    let a: Value = a.json().await.unwrap();
    let b: Value = b.json().await.unwrap();
    assert_eq!(a["id"], b["id"]);
    let list = app.get_json("/api/v1/simulations").await;
    assert_eq!(list["simulations"].as_array().unwrap().len(), 1);
    // The key with another configuration is refused.
    let r = send(config("another", SHORT), "key-1").await;
    assert_eq!(r.status(), StatusCode::UNPROCESSABLE_ENTITY);
    let body: Value = r.json().await.unwrap();
    assert_eq!(body["errors"][0]["field"], "Idempotency-Key");
    let id = a["id"].as_str().unwrap();
    assert_eq!(app.wait_final(id, JOB_WAIT).await["status"], "succeeded");
}

#[tokio::test]
async fn cancel_running_and_queued_jobs() {
    let app = spawn_app_with(|s| s.workers = Some(1)).await;
    let running = app.submit_ok(&config("to cancel, running", LONG)).await;
    let queued = app.submit_ok(&config("to cancel, queued", LONG)).await;
    app.wait_until(&running, JOB_WAIT, |s| {
        s["status"] == "running" && s["progress"].as_f64().unwrap() > 0.0
    })
    .await;
    assert_eq!(app.status(&queued).await["status"], "queued");

    for id in [&queued, &running] {
        let r = app.cancel(id).await;
        assert_eq!(r.status(), StatusCode::OK);
        let body: Value = r.json().await.unwrap();
        assert_eq!(body["status"], "cancelled");
        assert!(body["finished_at"].is_string());
    }
    // The worker lets go of the running job promptly and stays free for the next.
    let next = app.submit_ok(&config("after cancel", SHORT)).await;
    assert_eq!(app.wait_final(&next, JOB_WAIT).await["status"], "succeeded");
    for id in [&queued, &running] {
        assert_eq!(app.status(id).await["status"], "cancelled");
        let r = app.get(&format!("/api/v1/simulations/{id}/result")).await;
        assert_eq!(r.status(), StatusCode::CONFLICT);
        // Cancelling again is fine.
        assert_eq!(app.cancel(id).await.status(), StatusCode::OK);
    }
    // A finished job cannot be cancelled.
    assert_eq!(app.cancel(&next).await.status(), StatusCode::CONFLICT);
}

#[tokio::test]
async fn full_queue_answers_429_with_retry_after() {
    let app = spawn_app_with(|s| {
        s.workers = Some(1);
        s.queue_capacity = 1;
    })
    .await;
    let running = app.submit_ok(&config("occupies the worker", LONG)).await;
    app.wait_until(&running, JOB_WAIT, |s| s["status"] == "running")
        .await;
    let queued = app.submit_ok(&config("fills the queue", LONG)).await;
    let r = app.submit(&config("one too many", LONG)).await;
    assert_eq!(r.status(), StatusCode::TOO_MANY_REQUESTS);
    let retry: u64 = r.headers()["retry-after"]
        .to_str()
        .unwrap()
        .parse()
        .unwrap();
    assert!(retry >= 1);
    let body: Value = r.json().await.unwrap();
    assert_eq!(body["type"], "urn:rattle:problem:queue-full");
    for id in [&running, &queued] {
        assert_eq!(app.cancel(id).await.status(), StatusCode::OK);
    }
}

#[tokio::test]
async fn time_limit_fails_the_job_and_the_server_carries_on() {
    let app = spawn_app_with(|s| {
        s.workers = Some(1);
        s.job_timeout = Duration::from_millis(300);
    })
    .await;
    // 10 s of simulated time take about 2.5 s in a debug build, far beyond the 300 ms limit
    // (LONG's 2 s took 0.5-0.7 s: too close to it for a model that keeps getting faster).
    let mut c = config("too slow", 10.0);
    c["simulation"]["sample_rate_hz"] = serde_json::json!(2000.0);
    let slow = app.submit_ok(&c).await;
    let status = app.wait_final(&slow, JOB_WAIT).await;
    assert_eq!(status["status"], "failed");
    let error = status["error"].as_str().unwrap();
    assert!(error.contains("time limit"), "{error}");
    let r = app.get(&format!("/api/v1/simulations/{slow}/result")).await;
    assert_eq!(r.status(), StatusCode::CONFLICT);
    let body: Value = r.json().await.unwrap();
    assert!(body["detail"].as_str().unwrap().contains("time limit"));
    assert_eq!(app.get_json("/healthz").await["status"], "ok");
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn load_100_concurrent_submissions() {
    let app = spawn_app_with(|s| s.queue_capacity = 12).await;
    let started = Instant::now();
    let mut set = tokio::task::JoinSet::new();
    for i in 0..100 {
        let client = app.client.clone();
        let url = format!("{}/api/v1/simulations", app.url);
        set.spawn(async move {
            let r = client
                .post(url)
                .json(&config(&format!("load {i}"), 0.015))
                .send()
                .await
                .expect("request");
            let status = r.status();
            let retry_after = r.headers().contains_key("retry-after");
            let body: Value = r.json().await.expect("JSON body");
            (status, retry_after, body)
        });
    }
    let mut accepted = Vec::new();
    let mut refused = 0;
    while let Some(joined) = set.join_next().await {
        let (status, retry_after, body) = joined.unwrap();
        match status {
            StatusCode::ACCEPTED => accepted.push(body["id"].as_str().unwrap().to_string()),
            StatusCode::TOO_MANY_REQUESTS => {
                assert!(retry_after, "429 without Retry-After");
                refused += 1;
            }
            other => panic!("unexpected {other}: {body}"),
        }
    }
    assert_eq!(accepted.len() + refused, 100);
    assert!(accepted.len() >= 12, "at least a full queue accepted");
    for id in &accepted {
        let s = app.wait_final(id, JOB_WAIT).await;
        assert_eq!(s["status"], "succeeded", "{s}");
    }
    assert!(started.elapsed() < Duration::from_secs(240));
}
