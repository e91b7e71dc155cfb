//! The OpenAPI document is valid OpenAPI 3.1 and lists every route.

use crate::helpers::spawn_app;

#[tokio::test]
async fn openapi_document_is_valid_and_complete() {
    let app = spawn_app().await;
    let r = app.get("/api/openapi.json").await;
    assert_eq!(r.status(), 200);
    let text = r.text().await.unwrap();
    let spec: oas3::OpenApiV3Spec = oas3::from_json(&text).expect("a valid OpenAPI 3.1 document");
    assert!(spec.openapi.starts_with("3.1"));
    let paths = spec.paths.as_ref().expect("paths");
    let expected = [
        ("get", "/api/v1/reference-config"),
        ("post", "/api/v1/modal"),
        ("post", "/api/v1/simulations"),
        ("get", "/api/v1/simulations"),
        ("get", "/api/v1/simulations/{id}"),
        ("get", "/api/v1/simulations/{id}/result"),
        ("get", "/api/v1/simulations/{id}/result/{file}"),
        ("get", "/api/v1/simulations/{id}/channels/{name}"),
        ("post", "/api/v1/simulations/{id}/cancel"),
        ("get", "/healthz"),
        ("get", "/api/openapi.json"),
        ("get", "/r/{id}"),
        ("post", "/api/v1/studies"),
        ("get", "/api/v1/studies/presets"),
        ("get", "/api/v1/studies/{id}"),
        ("post", "/api/v1/studies/{id}/cancel"),
        ("get", "/s/{id}"),
    ];
    for (method, path) in expected {
        let item = paths
            .get(path)
            .unwrap_or_else(|| panic!("{path} missing from the OpenAPI document"));
        let op = match method {
            "get" => item.get.as_ref(),
            "post" => item.post.as_ref(),
            _ => unreachable!(),
        };
        let op = op.unwrap_or_else(|| panic!("{method} {path} missing"));
        assert!(
            !op.responses.as_ref().is_none_or(|r| r.is_empty()),
            "{method} {path}"
        );
    }
    // Every operation's schema references resolve.
    let components = spec.components.as_ref().expect("components");
    for name in ["GearboxConfig", "Simulation", "Problem", "ResultSummary"] {
        assert!(
            components.schemas.contains_key(name),
            "schema {name} missing"
        );
    }
    for reference in text.split("\"$ref\":\"#/components/schemas/").skip(1) {
        let name = &reference[..reference.find('"').unwrap()];
        assert!(
            components.schemas.contains_key(name),
            "dangling $ref {name}"
        );
    }
    assert!(components.security_schemes.contains_key("bearer"));
}

/// Issue 15: query parameters are query parameters with their ranges, every status and
/// content type the server sends is listed, headers have their patterns.
#[tokio::test]
async fn openapi_document_describes_what_the_server_sends() {
    let app = spawn_app().await;
    let doc: serde_json::Value = app.get_json("/api/openapi.json").await;
    let op = |path: &str, method: &str| doc["paths"][path][method].clone();
    let param = |op: &serde_json::Value, name: &str| {
        op["parameters"]
            .as_array()
            .unwrap()
            .iter()
            .find(|p| p["name"] == name)
            .unwrap_or_else(|| panic!("parameter {name} in {op}"))
            .clone()
    };
    let list = op("/api/v1/simulations", "get");
    let limit = param(&list, "limit");
    assert_eq!(limit["in"], "query");
    assert_eq!(limit["required"], false);
    assert_eq!(limit["schema"]["minimum"], 1);
    assert_eq!(limit["schema"]["maximum"], 100);
    assert!(
        list["responses"].get("401").is_some(),
        "the list needs a token"
    );
    let download = op("/api/v1/simulations/{id}/result/{file}", "get");
    assert_eq!(param(&download, "channels")["in"], "query");
    let channel = op("/api/v1/simulations/{id}/channels/{name}", "get");
    for name in ["from_s", "to_s", "points", "format"] {
        assert_eq!(param(&channel, name)["in"], "query", "{name}");
    }
    assert_eq!(param(&channel, "points")["schema"]["maximum"], 100_000);
    let share = op("/r/{id}", "get");
    let content = &share["responses"]["404"]["content"];
    assert!(content.get("text/html").is_some(), "{content}");
    assert!(
        content.get("application/problem+json").is_some(),
        "{content}"
    );
    let cancel = op("/api/v1/simulations/{id}/cancel", "post");
    assert!(cancel["responses"].get("503").is_some());
    let submit = op("/api/v1/simulations", "post");
    for status in ["408", "413", "414", "415", "422", "429"] {
        let r = &submit["responses"][status];
        assert!(
            r["content"].get("application/problem+json").is_some(),
            "POST /api/v1/simulations {status}: {r}"
        );
    }
    assert!(op("/healthz", "get")["responses"].get("414").is_some());
    let key = param(&submit, "Idempotency-Key");
    assert_eq!(key["in"], "header");
    assert_eq!(key["schema"]["maxLength"], 255);
    assert_eq!(key["schema"]["minLength"], 1);
    assert!(key["schema"]["pattern"].is_string(), "{key}");
    assert!(
        doc["components"]["responses"]
            .get("MethodNotAllowed")
            .is_some()
    );
}

/// The configuration's schema is field by field, and its ranges are the server's: every
/// numeric field with a range in the document is refused by the server just above it, with
/// that field named.
#[tokio::test]
async fn the_configuration_schema_has_every_field_and_the_servers_ranges() {
    let app = spawn_app().await;
    let doc: serde_json::Value = app.get_json("/api/openapi.json").await;
    let schema = &doc["components"]["schemas"]["GearboxConfig"];
    let required = schema["required"].as_array().expect("required fields");
    assert!(
        required.contains(&serde_json::json!("gear_pairs")),
        "{required:?}"
    );
    let sim = &schema["properties"]["simulation"];
    let duration = &sim["properties"]["duration_s"];
    assert_eq!(duration["type"], "number");
    assert_eq!(duration["minimum"], 0.001);
    assert_eq!(duration["maximum"], 60.0);
    // Left out, the deserializer's default.
    assert_eq!(sim["properties"]["tolerance"]["default"], 1e-6);
    assert!(
        sim["required"]
            .as_array()
            .unwrap()
            .contains(&serde_json::json!("duration_s"))
    );
    // Walk every field with a maximum; just above it, the server names that field.
    let mut ranged = Vec::new();
    fn walk(s: &serde_json::Value, path: &mut Vec<String>, out: &mut Vec<(Vec<String>, f64)>) {
        if let Some(props) = s["properties"].as_object() {
            for (k, v) in props {
                path.push(k.clone());
                walk(v, path, out);
                path.pop();
            }
        } else if let Some(max) = s["maximum"].as_f64() {
            out.push((path.clone(), max));
        }
    }
    walk(schema, &mut Vec::new(), &mut ranged);
    assert!(ranged.len() > 20, "{} ranged fields", ranged.len());
    let reference = serde_json::to_value(model::reference_config()).unwrap();
    for (path, max) in ranged {
        let mut c = reference.clone();
        let mut at = &mut c;
        for p in &path {
            at = &mut at[p.as_str()];
        }
        *at = serde_json::json!(max * 2.0 + 1.0);
        let r = app.post_raw("/api/v1/modal", c.to_string()).await;
        let field = path.join(".");
        assert_eq!(r.status(), 422, "{field} above its maximum {max}");
        let p: serde_json::Value = r.json().await.unwrap();
        assert!(
            p["errors"]
                .as_array()
                .unwrap()
                .iter()
                .any(|e| e["field"] == field.as_str()),
            "{field}: {p}"
        );
    }
}

/// The schema's choices, lengths and whole-number ranges are the server's too (issue 15: the
/// fuzzer found `{}`-like holes: teeth, bearing names and list lengths had no limits in the
/// document and string choices no enum): each value just outside what the document allows
/// is refused by the server naming that field, and the document's edge values are accepted.
#[tokio::test]
async fn the_configuration_schema_has_the_servers_choices_and_lengths() {
    let app = spawn_app().await;
    let doc: serde_json::Value = app.get_json("/api/openapi.json").await;
    let schema = &doc["components"]["schemas"]["GearboxConfig"];
    let pair = &schema["properties"]["gear_pairs"]["properties"]["3rd"]["properties"];
    let teeth = &pair["pinion_teeth"];
    assert_eq!(teeth["type"], "integer", "{teeth}");
    let shaft = &schema["properties"]["output_shafts"]["properties"]["shaft_1"]["properties"];
    let bearings = &shaft["bearings"];
    let name = &bearings["items"]["properties"]["name"];
    let integrator = &schema["properties"]["simulation"]["properties"]["integrator"];
    assert_eq!(
        schema["additionalProperties"], false,
        "unknown fields are refused"
    );
    let reference = serde_json::to_value(model::reference_config()).unwrap();
    let refused = |field: &str, edit: &dyn Fn(&mut serde_json::Value)| {
        let mut c = reference.clone();
        edit(&mut c);
        (field.to_string(), c)
    };
    let min_teeth = teeth["minimum"].as_u64().unwrap();
    let max_name = name["maxLength"].as_u64().unwrap() as usize;
    let max_bearings = bearings["maxItems"].as_u64().unwrap() as usize;
    let choices: Vec<String> = integrator["enum"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_str().unwrap().to_string())
        .collect();
    assert!(choices.contains(&"dopri5".to_string()), "{choices:?}");
    for (field, c) in [
        refused("gear_pairs.3rd.pinion_teeth", &|c| {
            c["gear_pairs"]["3rd"]["pinion_teeth"] = (min_teeth - 1).into()
        }),
        refused("output_shafts.shaft_1.bearings[0].name", &|c| {
            c["output_shafts"]["shaft_1"]["bearings"][0]["name"] = "n".repeat(max_name + 1).into()
        }),
        refused("output_shafts.shaft_1.bearings", &|c| {
            let b = c["output_shafts"]["shaft_1"]["bearings"][0].clone();
            c["output_shafts"]["shaft_1"]["bearings"] = vec![b; max_bearings + 1].into()
        }),
        refused("simulation.integrator", &|c| {
            c["simulation"]["integrator"] = "euler".into()
        }),
    ] {
        let r = app.post_raw("/api/v1/modal", c.to_string()).await;
        assert_eq!(r.status(), 422, "{field}");
        let p: serde_json::Value = r.json().await.unwrap();
        assert!(
            p["errors"]
                .as_array()
                .unwrap()
                .iter()
                .any(|e| e["field"].as_str().unwrap().starts_with(&field)),
            "{field}: {p}"
        );
    }
    // Every choice the document offers is accepted.
    for choice in &choices {
        let mut c = reference.clone();
        c["simulation"]["integrator"] = choice.as_str().into();
        let r = app.post_raw("/api/v1/modal", c.to_string()).await;
        assert_eq!(r.status(), 200, "integrator {choice}");
    }
}
