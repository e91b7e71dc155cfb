//! Studies over HTTP (issue 11): submit, follow, members as runs, the gate, reuse, cancel,
//! limits, and a restart.

use crate::helpers::{INDEX_HTML, JOB_WAIT, TestApp, config, spawn_app, spawn_app_with};
use reqwest::StatusCode;
use serde_json::{Value, json};
use std::time::{Duration, Instant};

fn grid(name: &str, duration_s: f64, clearances: Value, speeds: Value) -> Value {
    json!({
        "name": name, "kind": "grid", "base": config(name, duration_s),
        "parameters": [
            {"path": "excitation.mean_speed_rpm", "values": speeds},
            {"path": "gear_pairs.3rd.needle_bearing.radial_clearance_um", "values": clearances},
        ]
    })
}

async fn submit_study(app: &TestApp, spec: &Value) -> (StatusCode, Value, Option<String>) {
    let r = app.post_raw("/api/v1/studies", spec.to_string()).await;
    let status = r.status();
    let location = r
        .headers()
        .get("location")
        .map(|l| l.to_str().unwrap().to_string());
    (status, r.json().await.unwrap(), location)
}

async fn wait_study(app: &TestApp, id: &str, timeout: Duration) -> Value {
    let start = Instant::now();
    loop {
        let s = app.get_json(&format!("/api/v1/studies/{id}")).await;
        if ["succeeded", "failed", "cancelled"].contains(&s["status"].as_str().unwrap()) {
            return s;
        }
        assert!(
            start.elapsed() < timeout,
            "study {id} not done: {}",
            s["status"]
        );
        tokio::time::sleep(Duration::from_millis(100)).await;
    }
}

#[tokio::test]
async fn a_grid_study_runs_its_members_as_runs_and_reports_maps_and_the_gate() {
    let app = spawn_app().await;
    let spec = grid("study grid", 0.05, json!([10, 30]), json!([700, 900]));
    let (status, body, location) = submit_study(&app, &spec).await;
    assert_eq!(status, StatusCode::ACCEPTED, "{body}");
    let id = body["id"].as_str().unwrap().to_string();
    assert_eq!(location.unwrap(), format!("/api/v1/studies/{id}"));
    assert_eq!(body["progress"]["total"], 4);
    let s = wait_study(&app, &id, JOB_WAIT).await;
    assert_eq!(s["status"], "succeeded", "{s}");
    assert_eq!(s["progress"]["done"], 4);
    let members = s["members"].as_array().unwrap();
    assert_eq!(members.len(), 4);
    // Row-major over the parameters, each member a run with its own share link.
    assert_eq!(members[1]["parameters"]["excitation.mean_speed_rpm"], 700.0);
    assert_eq!(
        members[1]["parameters"]["gear_pairs.3rd.needle_bearing.radial_clearance_um"],
        30.0
    );
    for m in members {
        let sim = m["simulation_id"].as_str().unwrap();
        assert_eq!(app.status(sim).await["status"], "succeeded");
        assert_eq!(app.get(&format!("/r/{sim}")).await.status(), StatusCode::OK);
        assert!(
            m["metrics"]["gears"]["3rd"]["rattle_ratio"].is_number(),
            "{m}"
        );
    }
    // The model's tables: the 3rd gear's rattle ratio grows with the clearance (less drag),
    // and the instant margins agree with the runs.
    let table = s["summary"]["tables"]["3rd.rattle_ratio"]
        .as_array()
        .unwrap();
    let r: Vec<f64> = table.iter().map(|v| v.as_f64().unwrap()).collect();
    assert!(r[1] > 2.5 * r[0], "{r:?}");
    assert_eq!(
        s["summary"]["margins"]["3rd"],
        s["summary"]["tables"]["3rd.rattle_ratio"]
    );
    assert_eq!(s["summary"]["axes"][0][0], "excitation.mean_speed_rpm");
    // The gate through the API.
    let g = app
        .get_json(&format!(
            "/api/v1/studies/{id}?fail_if=gears.3rd.rattle_ratio%20%3E%205"
        ))
        .await;
    assert_eq!(g["gate"]["passed"], false, "{g}");
    let failing: Vec<i64> = g["gate"]["failures"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| f["index"].as_i64().unwrap())
        .collect();
    assert_eq!(failing, [1, 3]);
    let g = app
        .get_json(&format!(
            "/api/v1/studies/{id}?fail_if=gears.3rd.rattle_ratio%20%3E%2050"
        ))
        .await;
    assert_eq!(g["gate"]["passed"], true, "{g}");
    let bad = app
        .get(&format!("/api/v1/studies/{id}?fail_if=nonsense"))
        .await;
    assert_eq!(bad.status(), StatusCode::BAD_REQUEST);

    // The same study again reuses every run; a member repeated inside a study, too.
    let (status, again, _) = submit_study(&app, &spec).await;
    assert_eq!(status, StatusCode::ACCEPTED);
    let ids = |v: &Value| -> Vec<String> {
        v["members"]
            .as_array()
            .unwrap()
            .iter()
            .map(|m| m["simulation_id"].as_str().unwrap().to_string())
            .collect()
    };
    assert_eq!(ids(&again), ids(&s));
    assert_eq!(again["status"], "succeeded");
    let twice = grid("study grid", 0.05, json!([10, 10]), json!([700]));
    let (_, twice, _) = submit_study(&app, &twice).await;
    let t = ids(&twice);
    assert_eq!(t[0], t[1]);
    assert_eq!(t[0], ids(&s)[0]);
}

#[tokio::test]
async fn invalid_members_and_too_many_members_are_422_with_the_member_named() {
    let app = spawn_app_with(|s| s.max_study_members = 10).await;
    let mut spec = grid("bad", 0.05, json!([10, 30]), json!([700]));
    spec["parameters"][1] = json!({"path": "gear_pairs.3rd.backlash_um", "values": [100, -5]});
    let (status, body, _) = submit_study(&app, &spec).await;
    assert_eq!(status, StatusCode::UNPROCESSABLE_ENTITY, "{body}");
    let e = &body["errors"][0];
    assert_eq!(
        e["field"], "members[1].gear_pairs.3rd.backlash_um",
        "{body}"
    );
    assert!(
        e["message"]
            .as_str()
            .unwrap()
            .contains("gear_pairs.3rd.backlash_um = -5"),
        "{body}"
    );
    let big = grid(
        "big",
        0.05,
        json!([10, 15, 20, 25, 30]),
        json!([700, 800, 900]),
    );
    let (status, body, _) = submit_study(&app, &big).await;
    assert_eq!(status, StatusCode::UNPROCESSABLE_ENTITY, "{body}");
    assert!(
        body["errors"][0]["message"]
            .as_str()
            .unwrap()
            .contains("15 members; this server runs at most 10"),
        "{body}"
    );
    // The templates submit as they are (here: the 3-member oil-temperature grid, shortened).
    let presets = app.get_json("/api/v1/studies/presets").await;
    let oil = presets
        .as_array()
        .unwrap()
        .iter()
        .find(|p| p["name"] == "oil-temperature")
        .unwrap();
    let mut spec = oil["spec"].clone();
    spec["base"]["simulation"]["duration_s"] = json!(0.05);
    spec["base"]["simulation"]["discard_s"] = json!(0.01);
    let (status, body, _) = submit_study(&app, &spec).await;
    assert_eq!(status, StatusCode::ACCEPTED, "{body}");
    assert_eq!(body["progress"]["total"], 3);
    let (status, body, _) = submit_study(&app, &json!({"kind": "grid", "base": {}})).await;
    assert_eq!(status, StatusCode::UNPROCESSABLE_ENTITY, "{body}");
    assert_eq!(
        app.get("/api/v1/studies/00000000000000000000000000000000")
            .await
            .status(),
        StatusCode::NOT_FOUND
    );
}

#[tokio::test]
async fn cancel_stops_the_members_not_yet_run_and_a_study_survives_a_restart() {
    let app = spawn_app_with(|s| s.workers = Some(1)).await;
    // Six 3 s members on one worker: cancel while the first runs.
    let spec = grid("long", 3.0, json!([10, 20, 30]), json!([700, 900]));
    let (status, body, _) = submit_study(&app, &spec).await;
    assert_eq!(status, StatusCode::ACCEPTED, "{body}");
    let id = body["id"].as_str().unwrap();
    let r = app
        .client
        .post(format!("{}/api/v1/studies/{id}/cancel", app.url))
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), StatusCode::OK);
    let s: Value = r.json().await.unwrap();
    assert_eq!(s["status"], "cancelled", "{s}");
    let cancelled = s["members"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|m| m["status"] == "cancelled")
        .count();
    assert!(cancelled >= 5, "{s}");

    // A study stored before a crash completes after the restart.
    let spec = grid("restart", 0.05, json!([12, 24]), json!([750]));
    let (_, body, _) = submit_study(&app, &spec).await;
    let id = body["id"].as_str().unwrap().to_string();
    let app = app.crash().restart().await;
    let s = wait_study(&app, &id, JOB_WAIT).await;
    assert_eq!(s["status"], "succeeded", "{s}");
    assert_eq!(s["progress"]["done"], 2);
}

#[tokio::test]
async fn a_study_share_link_serves_the_page_and_an_unknown_one_is_a_404_page() {
    let app = spawn_app().await;
    let spec = grid("shared study", 0.02, json!([20]), json!([700, 800]));
    let (status, body, _) = submit_study(&app, &spec).await;
    assert_eq!(status, StatusCode::ACCEPTED, "{body}");
    let id = body["id"].as_str().unwrap();
    // The page at once, while the members run: it loads the study through the API.
    let r = app.get(&format!("/s/{id}")).await;
    assert_eq!(r.status(), StatusCode::OK);
    assert_eq!(
        r.headers()["content-type"].to_str().unwrap(),
        "text/html; charset=utf-8"
    );
    assert_eq!(r.text().await.unwrap(), INDEX_HTML);
    // A study id is not a run's, nor the reverse; an unknown or malformed id is still the
    // page (it says so itself), with a 404.
    let sim = body["members"][0]["simulation_id"].as_str().unwrap();
    for path in [
        format!("/s/{sim}"),
        format!("/r/{id}"),
        "/s/0123456789abcdef0123456789abcdef".to_string(),
        "/s/not-an-id".to_string(),
    ] {
        let r = app.get(&path).await;
        assert_eq!(r.status(), StatusCode::NOT_FOUND, "{path}");
        assert_eq!(r.text().await.unwrap(), INDEX_HTML, "{path}");
    }
    let s = wait_study(&app, id, JOB_WAIT).await;
    assert_eq!(s["status"], "succeeded", "{s}");
    assert_eq!(app.get(&format!("/s/{id}")).await.status(), StatusCode::OK);
}

#[tokio::test]
async fn a_study_share_link_without_the_page_installed_is_a_clear_404() {
    let app = spawn_app_with(|s| s.web_dir = "/nonexistent/rattle-web".into()).await;
    let r = app.get("/s/0123456789abcdef0123456789abcdef").await;
    assert_eq!(r.status(), StatusCode::NOT_FOUND);
    let body: Value = r.json().await.unwrap();
    let detail = body["detail"].as_str().unwrap();
    assert!(
        detail.contains("index.html") && detail.contains("/api/v1/studies/"),
        "{detail}"
    );
}
