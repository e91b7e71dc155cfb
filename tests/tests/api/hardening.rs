//! Issue 15: who may list, what a body must be, what the page sends and serves, the compute
//! budget and the time limit, attempts against process deaths, identical submissions.

use crate::helpers::{JOB_WAIT, accepted_id, config, is_problem, spawn_app, spawn_app_with};
use reqwest::{Method, StatusCode};
use serde_json::{Value, json};
use std::time::Duration;

#[tokio::test]
async fn the_list_needs_a_token_when_tokens_are_set_and_a_run_by_id_does_not() {
    let app = spawn_app_with(|s| s.api_tokens = vec!["s3cret".into()]).await;
    let list = "/api/v1/simulations";
    let body = config("listed", 0.03);
    let id = accepted_id(
        app.with_token(Method::POST, list, Some("s3cret"), Some(&body))
            .await,
    )
    .await;
    let r = app.get(list).await;
    assert_eq!(r.status(), StatusCode::UNAUTHORIZED);
    assert!(is_problem(&r));
    assert!(!r.text().await.unwrap().contains(&id), "no id leaks");
    let r = app.with_token(Method::GET, list, Some("wrong"), None).await;
    assert_eq!(r.status(), StatusCode::UNAUTHORIZED);
    let r = app
        .with_token(Method::GET, list, Some("s3cret"), None)
        .await;
    assert_eq!(r.status(), StatusCode::OK);
    let listed: Value = r.json().await.unwrap();
    assert_eq!(listed["simulations"][0]["id"], id.as_str());
    // A run by its id (a share link) stays open.
    assert_eq!(app.status(&id).await["id"], id.as_str());
    assert_eq!(app.get(&format!("/r/{id}")).await.status(), StatusCode::OK);
}

#[tokio::test]
async fn bodies_must_be_json_objects_sent_as_application_json() {
    let app = spawn_app().await;
    let body = config("content types", 0.03).to_string();
    let url = format!("{}/api/v1/simulations", app.url);
    let send = |kind: Option<&'static str>, encoding: Option<&'static str>, body: String| {
        let mut r = app.client.post(&url).body(body);
        if let Some(kind) = kind {
            r = r.header("content-type", kind);
        }
        if let Some(encoding) = encoding {
            r = r.header("content-encoding", encoding);
        }
        r.send()
    };
    for kind in [
        Some("text/plain"),
        Some("application/x-www-form-urlencoded"),
        Some("multipart/form-data; boundary=x"),
        None,
    ] {
        let r = send(kind, None, body.clone()).await.unwrap();
        assert_eq!(r.status(), StatusCode::UNSUPPORTED_MEDIA_TYPE, "{kind:?}");
        assert!(is_problem(&r));
        assert_eq!(r.headers()["accept-post"], "application/json");
        let p: Value = r.json().await.unwrap();
        assert_eq!(p["type"], "urn:rattle:problem:unsupported-media-type");
    }
    let r = send(Some("application/json"), Some("gzip"), body.clone())
        .await
        .unwrap();
    assert_eq!(r.status(), StatusCode::UNSUPPORTED_MEDIA_TYPE);
    let p: Value = r.json().await.unwrap();
    assert!(p["detail"].as_str().unwrap().contains("gzip"), "{p}");
    // The modal endpoint, which takes the same body, too.
    let r = app
        .client
        .post(format!("{}/api/v1/modal", app.url))
        .header("content-type", "text/plain")
        .body(body.clone())
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), StatusCode::UNSUPPORTED_MEDIA_TYPE);
    // A top-level array is refused as such, not read as a positional struct.
    let fields: Vec<Value> = config("array", 0.03)
        .as_object()
        .unwrap()
        .values()
        .cloned()
        .collect();
    let r = send(
        Some("application/json"),
        None,
        Value::Array(fields).to_string(),
    )
    .await
    .unwrap();
    assert_eq!(r.status(), StatusCode::UNPROCESSABLE_ENTITY);
    let p: Value = r.json().await.unwrap();
    assert_eq!(p["errors"][0]["field"], "");
    assert!(
        p["errors"][0]["message"]
            .as_str()
            .unwrap()
            .contains("array"),
        "{p}"
    );
    // JSON with a charset parameter is JSON.
    let r = send(Some("application/json; charset=utf-8"), None, body)
        .await
        .unwrap();
    let id = accepted_id(r).await;
    // A cancel has no body and needs no content type.
    let r = app.cancel(&id).await;
    assert!(
        [StatusCode::OK, StatusCode::CONFLICT].contains(&r.status()),
        "{}",
        r.status()
    );
}

#[tokio::test]
async fn the_page_has_security_headers_and_only_its_own_files_are_served() {
    let app = spawn_app().await;
    let web = &app.settings.web_dir;
    for (path, text) in [
        ("package.json", "{}"),
        ("package-lock.json", "{}"),
        ("vendor.mjs", "//"),
        ("node_modules/uplot/package.json", "{}"),
        ("js/app.js", "// app"),
        ("vendor/uPlot.esm.js", "// uPlot"),
        ("style.css", "body {}"),
    ] {
        let file = web.join(path);
        std::fs::create_dir_all(file.parent().unwrap()).unwrap();
        std::fs::write(file, text).unwrap();
    }
    let r = app.get("/").await;
    assert_eq!(r.status(), StatusCode::OK);
    let csp = r.headers()["content-security-policy"].to_str().unwrap();
    for directive in [
        "default-src 'self'",
        "script-src 'self'",
        "frame-ancestors 'none'",
    ] {
        assert!(csp.contains(directive), "{csp}");
    }
    assert!(!csp.contains("unsafe-inline"), "{csp}");
    assert_eq!(r.headers()["x-frame-options"], "DENY");
    assert_eq!(r.headers()["referrer-policy"], "no-referrer");
    assert_eq!(r.headers()["x-content-type-options"], "nosniff");
    for ok in [
        "/js/app.js",
        "/vendor/uPlot.esm.js",
        "/style.css",
        "/index.html",
    ] {
        assert_eq!(app.get(ok).await.status(), StatusCode::OK, "{ok}");
    }
    for hidden in [
        "/package.json",
        "/package-lock.json",
        "/vendor.mjs",
        "/node_modules/uplot/package.json",
    ] {
        let r = app.get(hidden).await;
        assert_eq!(r.status(), StatusCode::NOT_FOUND, "{hidden}");
        assert!(is_problem(&r), "{hidden}");
    }
}

#[tokio::test]
async fn method_not_allowed_and_uri_too_long_are_problems() {
    let app = spawn_app().await;
    for (method, path) in [
        (reqwest::Method::PUT, "/api/v1/simulations"),
        (reqwest::Method::DELETE, "/healthz"),
        (reqwest::Method::PATCH, "/api/v1/reference-config"),
    ] {
        let r = app
            .client
            .request(method.clone(), format!("{}{path}", app.url))
            .send()
            .await
            .unwrap();
        assert_eq!(
            r.status(),
            StatusCode::METHOD_NOT_ALLOWED,
            "{method} {path}"
        );
        assert!(is_problem(&r), "{method} {path}");
    }
    let long = format!("/api/v1/simulations/{}", "a".repeat(10_000));
    let r = app.get(&long).await;
    assert_eq!(r.status(), StatusCode::URI_TOO_LONG);
    assert!(is_problem(&r));
}

/// The 4.6-day configuration: the linear acceleration method at 1 ns steps for a
/// minute of simulated time.
#[tokio::test]
async fn a_run_far_over_the_compute_budget_is_refused_naming_its_fields() {
    let app = spawn_app().await;
    let mut c = config("4.6 days", 60.0);
    c["simulation"]["integrator"] = json!("newmark");
    c["simulation"]["step_s"] = json!(1e-9);
    // Within the output limit, so that the cost is what is refused.
    c["simulation"]["sample_rate_hz"] = json!(2000.0);
    let r = app.submit(&c).await;
    assert_eq!(r.status(), StatusCode::UNPROCESSABLE_ENTITY);
    let p: Value = r.json().await.unwrap();
    assert_eq!(p["type"], "urn:rattle:problem:over-budget");
    let fields: Vec<&str> = p["errors"]
        .as_array()
        .unwrap()
        .iter()
        .map(|e| e["field"].as_str().unwrap())
        .collect();
    assert_eq!(fields, ["simulation.step_s", "simulation.duration_s"]);
    let detail = p["detail"].as_str().unwrap();
    assert!(
        detail.contains("15m") && detail.contains("days"),
        "{detail}"
    );
    // The duration that fits, machine-readable: a tenth more is still refused, a tenth less
    // is accepted (and cancelled at once).
    let fits = p["errors"][1]["allowed"]["max"].as_f64().unwrap();
    assert_eq!(p["errors"][1]["allowed"]["unit"], "s");
    assert!(fits > 0.0 && fits < 60.0, "{fits}");
    c["simulation"]["duration_s"] = json!(1.1 * fits);
    assert_eq!(app.submit(&c).await.status(), 422, "1.1 x {fits} s");
    c["simulation"]["duration_s"] = json!(0.9 * fits);
    let r = app.submit(&c).await;
    assert_eq!(r.status(), StatusCode::ACCEPTED, "0.9 x {fits} s");
    let id = r.json::<Value>().await.unwrap()["id"]
        .as_str()
        .unwrap()
        .to_string();
    assert!(app.cancel(&id).await.status().is_success());
    // The reference configuration, in full, is within the default budget.
    let mut reference = serde_json::to_value(model::reference_config()).unwrap();
    reference["name"] = json!("reference in full");
    let r = app.submit(&reference).await;
    assert_eq!(
        r.status(),
        StatusCode::ACCEPTED,
        "{}",
        r.text().await.unwrap()
    );
}

/// Seconds of the day of an RFC 3339 UTC stamp (`2026-12-13T12:25:22.840Z`).
fn seconds_of_day(stamp: &str) -> f64 {
    let time = stamp.split('T').nth(1).unwrap().trim_end_matches('Z');
    let parts: Vec<f64> = time.split(':').map(|x| x.parse().unwrap()).collect();
    parts[0] * 3600.0 + parts[1] * 60.0 + parts[2]
}

/// The time limit was checked once per simulated millisecond: at 1 ns steps a millisecond
/// is a million steps, seconds of computation, so a 20 s limit stopped at 21.9 s.
#[tokio::test]
async fn the_time_limit_stops_a_run_within_a_second() {
    let limit = Duration::from_secs(1);
    let app = spawn_app_with(|s| {
        s.workers = Some(1);
        s.job_timeout = limit;
        s.job_budget = Duration::from_secs(365 * 86_400);
    })
    .await;
    let mut c = config("tiny steps", 1.0);
    c["simulation"]["integrator"] = json!("newmark");
    c["simulation"]["step_s"] = json!(1e-9);
    c["simulation"]["sample_rate_hz"] = json!(2000.0);
    let id = app.submit_ok(&c).await;
    let s = app.wait_final(&id, JOB_WAIT).await;
    assert_eq!(s["status"], "failed", "{s}");
    assert!(s["error"].as_str().unwrap().contains("time limit"), "{s}");
    let mut took = seconds_of_day(s["finished_at"].as_str().unwrap())
        - seconds_of_day(s["started_at"].as_str().unwrap());
    if took < 0.0 {
        took += 86_400.0;
    }
    assert!(
        took <= limit.as_secs_f64() + 1.0,
        "stopped {took} s after its start, limit {limit:?}"
    );
}

/// A run long enough to be caught running after every restart.
fn long_run(name: &str) -> Value {
    let mut c = config(name, 10.0);
    c["simulation"]["sample_rate_hz"] = json!(1000.0);
    c
}

/// kill -9 while a job runs counted against its three attempts: a healthy job failed with
/// "given up after 3 attempts" when the server was killed three times during it.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_job_survives_three_kills_and_then_succeeds() {
    let mut app = spawn_app_with(|s| s.workers = Some(1)).await;
    // Each attempt is killed within a poll or two (20 ms apart) of its first progress, so 3
    // simulated seconds (at least 0.4 s of work even in a release build) outlast every kill,
    // and the last attempt finishes soon (10 s took 16-25 s of the test command's CPU).
    let mut c = long_run("killed three times");
    c["simulation"]["duration_s"] = json!(3.0);
    let id = app.submit_ok(&c).await;
    for _ in 0..3 {
        app.wait_until(&id, JOB_WAIT, |s| {
            s["status"] == "running" && s["progress"].as_f64().unwrap() > 0.0
        })
        .await;
        app = app.crash().restart().await;
    }
    let s = app.wait_final(&id, JOB_WAIT).await;
    assert_eq!(s["status"], "succeeded", "{s}");
    assert_eq!(s["attempts"], 1, "{s}");
    assert_eq!(s["interruptions"], 3, "{s}");
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn identical_submissions_in_flight_make_one_computation() {
    let app = spawn_app_with(|s| s.workers = Some(1)).await;
    let c = long_run("thirty times the same");
    let mut set = tokio::task::JoinSet::new();
    for _ in 0..30 {
        let (client, url, c) = (
            app.client.clone(),
            format!("{}/api/v1/simulations", app.url),
            c.clone(),
        );
        set.spawn(async move {
            let r = client.post(url).json(&c).send().await.unwrap();
            (r.status(), r.json::<Value>().await.unwrap())
        });
    }
    let mut ids = std::collections::BTreeSet::new();
    let mut joined = 0;
    while let Some(r) = set.join_next().await {
        let (status, body) = r.unwrap();
        assert_eq!(status, StatusCode::ACCEPTED, "{body}");
        ids.insert(body["id"].as_str().unwrap().to_string());
        joined += usize::from(body["reused"] == true);
    }
    assert_eq!(ids.len(), 1, "one job: {ids:?}");
    assert_eq!(joined, 29);
    let list = app.get_json("/api/v1/simulations?limit=100").await;
    assert_eq!(list["simulations"].as_array().unwrap().len(), 1);
    let id = ids.pop_first().unwrap();
    assert_eq!(app.cancel(&id).await.status(), StatusCode::OK);
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn on_sigterm_a_run_that_can_finish_in_the_grace_period_finishes() {
    let app = spawn_app_with(|s| {
        s.workers = Some(1);
        s.shutdown_grace = Duration::from_secs(600);
    })
    .await;
    let mut c = config("finishes during the shutdown", 2.0);
    c["simulation"]["sample_rate_hz"] = json!(2000.0);
    let id = app.submit_ok(&c).await;
    app.wait_until(&id, JOB_WAIT, |s| {
        s["status"] == "running" && s["progress"].as_f64().unwrap() > 0.05
    })
    .await;
    let app = app.shutdown().await.restart().await;
    // Finished by the stopping server, not run again by the new one.
    let s = app.status(&id).await;
    assert_eq!(s["status"], "succeeded", "{s}");
    assert_eq!(s["attempts"], 1, "{s}");
}
