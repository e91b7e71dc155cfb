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
