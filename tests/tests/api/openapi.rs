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
