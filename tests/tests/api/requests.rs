//! Requests that need no simulation: configuration, validation, limits, errors, access.

use crate::helpers::{
    INDEX_HTML, accepted_id, config, first_error, is_problem, problem, spawn_app, spawn_app_with,
};
use reqwest::{Method, StatusCode};
use serde_json::{Value, json};

#[tokio::test]
async fn reference_config_is_the_models() {
    let app = spawn_app().await;
    let got = app.get_json("/api/v1/reference-config").await;
    assert_eq!(
        got,
        serde_json::to_value(model::reference_config()).unwrap()
    );
    // And it is a valid configuration.
    model::Gearbox::from_json(&got.to_string()).unwrap();
}

#[tokio::test]
async fn validation_errors_list_every_field_path() {
    let app = spawn_app().await;
    let mut c = config("invalid", 0.03);
    c["gear_pairs"]["3rd"]["backlash_um"] = json!(-5.0);
    c["simulation"]["duration_s"] = json!(-1.0);
    let body = problem(app.submit(&c).await, StatusCode::UNPROCESSABLE_ENTITY).await;
    assert_eq!(body["status"], 422);
    assert_eq!(body["type"], "urn:rattle:problem:validation");
    let fields: Vec<&str> = body["errors"]
        .as_array()
        .unwrap()
        .iter()
        .map(|e| e["field"].as_str().unwrap())
        .collect();
    assert!(fields.contains(&"gear_pairs.3rd.backlash_um"), "{fields:?}");
    assert!(fields.contains(&"simulation.duration_s"), "{fields:?}");
    for e in body["errors"].as_array().unwrap() {
        assert!(!e["message"].as_str().unwrap().is_empty());
    }
    // Nothing was queued.
    let list = app.get_json("/api/v1/simulations").await;
    assert_eq!(list["simulations"].as_array().unwrap().len(), 0);
}

#[tokio::test]
async fn results_larger_than_the_service_allows_are_refused() {
    let app = spawn_app_with(|s| s.max_output_samples = 1000).await;
    let c = config("too long for this server", 0.2);
    let body = problem(app.submit(&c).await, StatusCode::UNPROCESSABLE_ENTITY).await;
    let (field, message) = first_error(&body);
    assert_eq!(field, "simulation.duration_s");
    assert!(message.contains("1000"), "{message}");
}

#[tokio::test]
async fn wrong_type_is_422_with_the_path() {
    let app = spawn_app().await;
    let mut c = config("wrong type", 0.03);
    c["gear_pairs"]["2nd"]["pinion_teeth"] = json!("many");
    let body = problem(app.submit(&c).await, StatusCode::UNPROCESSABLE_ENTITY).await;
    assert_eq!(first_error(&body).0, "gear_pairs.2nd.pinion_teeth");
}

/// The viscosity-temperature line takes exactly two points; any other count is refused with
/// the field, the count and what is allowed (a third point used to get serde_json's
/// "trailing characters").
#[tokio::test]
async fn a_viscosity_line_of_other_than_two_points_is_named_with_its_count() {
    let app = spawn_app().await;
    let point = |t: f64, nu: f64| json!({"temperature_c": t, "kinematic_viscosity_cst": nu});
    for (count, points) in [
        (
            3,
            vec![point(40.0, 68.0), point(70.0, 20.0), point(100.0, 8.6)],
        ),
        (1, vec![point(40.0, 68.0)]),
    ] {
        let mut c = config("viscosity points", 0.03);
        c["lubricant"] = json!({"viscosity_temperature": {
            "points": points,
            "density_kg_m3": 870.0,
            "oil_temperature_c": 60.0,
        }});
        let body = problem(app.submit(&c).await, StatusCode::UNPROCESSABLE_ENTITY).await;
        let (field, message) = first_error(&body);
        assert_eq!(field, "lubricant.viscosity_temperature.points", "{body}");
        assert!(
            message.contains(&format!(
                "invalid length {count}, expected exactly 2 points"
            )),
            "{message}"
        );
    }
}

/// Issue 15: the document's integers are JSON Schema's, for which 13.0 is the integer 13;
/// the server agrees (202), and still refuses 13.5 with the field, the value and the range.
#[tokio::test]
async fn teeth_written_as_floats_without_a_fraction_are_accepted() {
    let app = spawn_app().await;
    let mut c = config("teeth as floats", 0.03);
    for pair in c["gear_pairs"].as_object_mut().unwrap().values_mut() {
        for teeth in ["pinion_teeth", "wheel_teeth"] {
            pair[teeth] = json!(pair[teeth].as_u64().unwrap() as f64);
        }
    }
    // serde_json writes a float with its fraction: `"pinion_teeth":13.0`.
    let teeth = &c["gear_pairs"]["3rd"]["pinion_teeth"];
    assert!(
        teeth.is_f64() && teeth.to_string().ends_with(".0"),
        "{teeth}"
    );
    app.submit_ok(&c).await;
    c["gear_pairs"]["3rd"]["wheel_teeth"] = json!(37.5);
    let body = problem(app.submit(&c).await, StatusCode::UNPROCESSABLE_ENTITY).await;
    let (field, message) = first_error(&body);
    assert_eq!(field, "gear_pairs.3rd.wheel_teeth", "{body}");
    assert!(
        message.contains("must be a whole number from 0 to 4294967295, got 37.5"),
        "{message}"
    );
}

#[tokio::test]
async fn malformed_json_is_400_with_the_position() {
    let app = spawn_app().await;
    let r = app.post_raw("/api/v1/simulations", "{\"name\": ").await;
    assert_eq!(r.status(), StatusCode::BAD_REQUEST);
    assert!(is_problem(&r));
    let body: Value = r.json().await.unwrap();
    assert_eq!(body["type"], "urn:rattle:problem:malformed-json");
    let message = body["errors"][0]["message"].as_str().unwrap();
    assert!(message.contains("line 1"), "{message}");
    // Same for the modal endpoint, which parses the same way.
    let r = app.post_raw("/api/v1/modal", "[1, 2").await;
    assert_eq!(r.status(), StatusCode::BAD_REQUEST);
}

#[tokio::test]
async fn oversized_body_is_413() {
    let app = spawn_app_with(|s| s.max_body_bytes = 64 * 1024).await;
    let mut c = config("big", 0.03);
    c["name"] = json!("x".repeat(100 * 1024));
    let r = app.submit(&c).await;
    assert_eq!(r.status(), StatusCode::PAYLOAD_TOO_LARGE);
    assert!(is_problem(&r));
    let body: Value = r.json().await.unwrap();
    assert!(body["detail"].as_str().unwrap().contains("65536"), "{body}");
}

#[tokio::test]
async fn unknown_ids_are_404() {
    let app = spawn_app().await;
    for id in [
        "0123456789abcdef0123456789abcdef",
        "not-an-id",
        "..%2F..%2Fetc",
    ] {
        for path in [
            format!("/api/v1/simulations/{id}"),
            format!("/api/v1/simulations/{id}/result"),
            format!("/api/v1/simulations/{id}/result/time-histories.csv"),
            format!("/api/v1/simulations/{id}/result/spectra.csv"),
            format!("/api/v1/simulations/{id}/result/time-histories.parquet"),
            format!("/api/v1/simulations/{id}/channels/x1"),
        ] {
            let r = app.get(&path).await;
            assert_eq!(r.status(), StatusCode::NOT_FOUND, "{path}");
            assert!(is_problem(&r), "{path}");
        }
        let r = app.cancel(id).await;
        assert_eq!(r.status(), StatusCode::NOT_FOUND);
    }
    // The share page of an unknown id is still the page (it shows the problem itself).
    let r = app.get("/r/0123456789abcdef0123456789abcdef").await;
    assert_eq!(r.status(), StatusCode::NOT_FOUND);
    assert_eq!(r.text().await.unwrap(), INDEX_HTML);
}

#[tokio::test]
async fn unknown_routes_and_methods_are_problems() {
    let app = spawn_app().await;
    let r = app.get("/api/v1/nothing-here").await;
    assert_eq!(r.status(), StatusCode::NOT_FOUND);
    assert!(is_problem(&r));
    let r = app
        .client
        .delete(format!("{}/api/v1/reference-config", app.url))
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), StatusCode::METHOD_NOT_ALLOWED);
    assert!(is_problem(&r));
    let r = app.get("/api/v1/simulations?limit=1000").await;
    assert_eq!(r.status(), StatusCode::BAD_REQUEST);
    let p: Value = r.json().await.unwrap();
    assert_eq!(p["errors"][0]["field"], "limit", "{p}");
    assert_eq!(
        p["errors"][0]["allowed"],
        json!({"min": 1.0, "max": 100.0, "integer": true}),
        "{p}"
    );
    let r = app.get("/api/v1/simulations?limit=ten").await;
    assert_eq!(r.status(), StatusCode::BAD_REQUEST);
    assert!(is_problem(&r));
}

#[tokio::test]
async fn health_and_static_page() {
    let app = spawn_app().await;
    let health = app.get_json("/healthz").await;
    assert_eq!(health["status"], "ok");
    assert_eq!(health["model_version"], model::MODEL_VERSION);
    assert_eq!(health["workers"], 2);
    let r = app.get("/").await;
    assert_eq!(r.status(), StatusCode::OK);
    assert_eq!(r.text().await.unwrap(), INDEX_HTML);
    let r = app.get("/index.html").await;
    assert_eq!(r.status(), StatusCode::OK);
    let r = app.get("/missing.js").await;
    assert_eq!(r.status(), StatusCode::NOT_FOUND);
}

#[tokio::test]
async fn share_page_without_web_dir_is_a_clear_404() {
    let app = spawn_app_with(|s| s.web_dir = "/nonexistent/rattle-web".into()).await;
    let r = app.get("/r/0123456789abcdef0123456789abcdef").await;
    assert_eq!(r.status(), StatusCode::NOT_FOUND);
    assert!(is_problem(&r));
    let body: Value = r.json().await.unwrap();
    let detail = body["detail"].as_str().unwrap();
    assert!(
        detail.contains("index.html") && detail.contains("--web-dir"),
        "{detail}"
    );
}

#[tokio::test]
async fn tokens_guard_submit_and_cancel_but_not_reads() {
    let app = spawn_app_with(|s| s.api_tokens = vec!["s3cret".into(), "other".into()]).await;
    // Long enough to be still queued or running when it is cancelled below (a 0.03 s run
    // finishes in a few milliseconds, and cancelling a finished job is a 409).
    let c = config("guarded", 2.0);
    let submit = "/api/v1/simulations";
    let r = app.with_token(Method::POST, submit, None, Some(&c)).await;
    assert_eq!(r.status(), StatusCode::UNAUTHORIZED);
    assert!(
        r.headers()["www-authenticate"]
            .to_str()
            .unwrap()
            .starts_with("Bearer")
    );
    assert!(is_problem(&r));
    let r = app
        .with_token(Method::POST, submit, Some("wrong"), Some(&c))
        .await;
    assert_eq!(r.status(), StatusCode::UNAUTHORIZED);
    let id = accepted_id(
        app.with_token(Method::POST, submit, Some("s3cret"), Some(&c))
            .await,
    )
    .await;
    // Reading a run by its id is open; the list is not (hardening::the_list_needs_a_token_...).
    app.status(&id).await;
    // Cancel needs a token too.
    assert_eq!(app.cancel(&id).await.status(), StatusCode::UNAUTHORIZED);
    let cancel = format!("{submit}/{id}/cancel");
    let r = app
        .with_token(Method::POST, &cancel, Some("other"), None)
        .await;
    assert_eq!(r.status(), StatusCode::OK);
}

#[tokio::test]
async fn modal_endpoint_answers_the_models_modes() {
    let app = spawn_app().await;
    let c = config("modal", 0.03);
    let r = app.post_raw("/api/v1/modal", c.to_string()).await;
    assert_eq!(r.status(), StatusCode::OK);
    let text = r.text().await.unwrap();
    // Exactly what the model (and `rattle modal`) gives. (Compared as text: serde_json's
    // default float parsing may be off by an ulp, its printing is exact.)
    let gearbox = model::Gearbox::from_json(&c.to_string()).unwrap();
    let expected = serde_json::to_string(&model::modal::modal(&gearbox).unwrap()).unwrap();
    assert_eq!(text, expected);
    let got: Value = serde_json::from_str(&text).unwrap();
    let modes = got["modes"].as_array().unwrap();
    assert!(!modes.is_empty());
    let freqs: Vec<f64> = modes
        .iter()
        .map(|m| m["frequency_hz"].as_f64().unwrap())
        .collect();
    assert!(freqs.windows(2).all(|w| w[0] <= w[1]), "{freqs:?}");
}

#[tokio::test]
async fn modal_endpoint_validates_its_input() {
    let app = spawn_app().await;
    let mut c = config("modal, invalid", 0.03);
    c["gear_pairs"]["5th"]["wheel_teeth"] = json!(-3);
    let r = app.post_raw("/api/v1/modal", c.to_string()).await;
    assert_eq!(r.status(), StatusCode::UNPROCESSABLE_ENTITY);
    assert!(is_problem(&r));
    let body: Value = r.json().await.unwrap();
    assert_eq!(body["errors"][0]["field"], "gear_pairs.5th.wheel_teeth");
    // A per-mesh reference film is required for the linearised model.
    let mut c = config("modal, no film", 0.03);
    c["gear_pairs"]["4th"]
        .as_object_mut()
        .unwrap()
        .remove("reference_film_um");
    let r = app.post_raw("/api/v1/modal", c.to_string()).await;
    assert_eq!(r.status(), StatusCode::UNPROCESSABLE_ENTITY);
    let body: Value = r.json().await.unwrap();
    assert_eq!(
        body["errors"][0]["field"],
        "gear_pairs.4th.reference_film_um"
    );
}

/// Issue 15 (the fuzzer): `drag_balance` for a valid gearbox whose 3rd wheel drags far more
/// than its rolling reaction can carry (a needle clearance of 1e-15 um) answered 422 "the
/// reference film (0 um) must lie inside the pair's backlash", naming no field. It gets its
/// modes now, with the 3rd pair's drive film at the film floor, said so per pair.
#[tokio::test]
async fn a_drag_balance_below_the_film_floor_still_gives_modes() {
    let app = spawn_app().await;
    let mut c = config("modal, heavy drag", 0.03);
    c["modal"]["reference_film"] = json!("drag_balance");
    c["gear_pairs"]["3rd"]["needle_bearing"]["radial_clearance_um"] = json!(1e-15);
    let r = app.post_raw("/api/v1/modal", c.to_string()).await;
    assert_eq!(r.status(), StatusCode::OK, "{}", r.text().await.unwrap());
    let got: Value = r.json().await.unwrap();
    assert_eq!(got["reference_film"], "drag_balance");
    let third = &got["films"]["3rd"];
    assert_eq!(third["source"], "film_floor", "{third}");
    let floor_um = model::reference_config().physics.film_floor_nm * 1e-3;
    assert_eq!(third["reference_film_um"].as_f64().unwrap(), floor_um);
    let balance = third["balance_film_um"].as_f64().unwrap();
    assert!(balance > 0.0 && balance < floor_um, "{balance}");
    assert_eq!(got["films"]["2nd"]["source"], "drag_balance");
    assert!(got["films"]["2nd"].get("balance_film_um").is_none());
    let modes = got["modes"].as_array().unwrap();
    assert_eq!(modes.len(), model::modal::MODAL_DOF);
    assert!(
        modes.iter().all(|m| m["frequency_hz"].is_f64()),
        "{modes:?}"
    );
}
