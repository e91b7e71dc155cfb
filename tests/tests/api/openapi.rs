//! The OpenAPI document is valid OpenAPI 3.1 and lists every route.

use crate::helpers::{config, error_of, names_field, spawn_app};
use crate::schema::violations;
use serde_json::{Value, json};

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
    // `format=f64|f32` answers little-endian floats (found by the fuzzer: documented as JSON
    // only, docs/service.md)
    let window = &channel["responses"]["200"]["content"];
    for kind in ["application/json", "application/octet-stream"] {
        assert!(window.get(kind).is_some(), "{kind}: {window}");
    }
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
    // Walk every field with a maximum, into every form of a field of several (`oneOf`, each
    // form based on the body of `forms()` that conforms to it); just above the maximum, the
    // server names that field.
    type Ranged = (Value, Vec<String>, f64);
    struct Walk<'a> {
        doc: &'a Value,
        bodies: Vec<Value>,
        out: Vec<Ranged>,
    }
    fn walk(w: &mut Walk, s: &Value, base: &Value, path: &mut Vec<String>) {
        if let Some(forms) = s["oneOf"].as_array() {
            for form in forms {
                let body = w
                    .bodies
                    .iter()
                    .find(|b| violations(w.doc, form, at_path(&mut (*b).clone(), path)).is_empty())
                    .unwrap_or_else(|| panic!("no body of this form of {path:?}: {form}"))
                    .clone();
                let mut base = base.clone();
                *at_path(&mut base, path) = at_path(&mut body.clone(), path).clone();
                walk(w, form, &base, path);
            }
        } else if let Some(props) = s["properties"].as_object() {
            for (k, v) in props {
                path.push(k.clone());
                walk(w, v, base, path);
                path.pop();
            }
        } else if let Some(max) = s["maximum"].as_f64() {
            w.out.push((base.clone(), path.clone(), max));
        }
    }
    fn at_path<'a>(c: &'a mut Value, path: &[String]) -> &'a mut Value {
        path.iter().fold(c, |at, p| &mut at[p.as_str()])
    }
    let reference = serde_json::to_value(model::reference_config()).unwrap();
    let mut w = Walk {
        doc: &doc,
        bodies: forms(),
        out: Vec::new(),
    };
    walk(&mut w, schema, &reference, &mut Vec::new());
    let ranged = w.out;
    assert!(ranged.len() > 20, "{} ranged fields", ranged.len());
    let fields: Vec<String> = ranged.iter().map(|(_, p, _)| p.join(".")).collect();
    for other_form in [
        "gear_pairs.3rd.pinion_clocking_deg",
        "lubricant.viscosity_temperature.density_kg_m3",
        "lubricant.viscosity_temperature.oil_temperature_c",
    ] {
        assert!(
            fields.iter().any(|f| f == other_form),
            "{other_form}: {fields:?}"
        );
    }
    for (base, path, max) in ranged {
        let mut c = base;
        *at_path(&mut c, &path) = serde_json::json!(max * 2.0 + 1.0);
        let r = app.post_raw("/api/v1/modal", c.to_string()).await;
        let field = path.join(".");
        assert_eq!(r.status(), 422, "{field} above its maximum {max}");
        let p: serde_json::Value = r.json().await.unwrap();
        let error = error_of(&p, &field).unwrap_or_else(|| panic!("{field}: {p}"));
        // The machine-readable range is the document's.
        assert_eq!(
            error["allowed"]["max"].as_f64(),
            Some(max),
            "{field}: {error}"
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
        assert!(names_field(&p, |f| f.starts_with(&field)), "{field}: {p}");
        // What the error allows, machine-readable, is what the document says.
        let allowed = &error_of(&p, &field).unwrap_or_else(|| panic!("{field}: {p}"))["allowed"];
        let expected = match field.as_str() {
            "gear_pairs.3rd.pinion_teeth" => {
                serde_json::json!({"min": teeth["minimum"], "max": teeth["maximum"], "integer": true})
            }
            "output_shafts.shaft_1.bearings[0].name" => serde_json::json!({
                "min": name["minLength"], "max": name["maxLength"], "integer": true,
                "unit": "characters"
            }),
            "output_shafts.shaft_1.bearings" => serde_json::json!({
                "min": bearings["minItems"], "max": bearings["maxItems"], "integer": true,
                "unit": "entries"
            }),
            _ => serde_json::json!({ "one_of": choices }),
        };
        // Numbers compare as numbers (the document's 8 is the problem's 8.0).
        let keys = |v: &Value| v.as_object().map(|o| o.keys().cloned().collect::<Vec<_>>());
        assert_eq!(keys(allowed), keys(&expected), "{field}: {p}");
        for (key, want) in expected.as_object().unwrap() {
            match want.as_f64() {
                Some(x) => assert_eq!(allowed[key].as_f64(), Some(x), "{field}.{key}: {p}"),
                None => assert_eq!(&allowed[key], want, "{field}.{key}: {p}"),
            }
        }
    }
    // Every choice the document offers is accepted.
    for choice in &choices {
        let mut c = reference.clone();
        c["simulation"]["integrator"] = choice.as_str().into();
        let r = app.post_raw("/api/v1/modal", c.to_string()).await;
        assert_eq!(r.status(), 200, "integrator {choice}");
    }
}

/// Issue 15: the document describes every form the server accepts, not the reference's only:
/// the measured excitation (by speed or by angle, serde's internal tag `kind`), the
/// viscosity-temperature lubricant and the pinions' clocking. A body of each form conforms to
/// the document and is accepted by the server (202, and 200 from the modal endpoint); bodies
/// that mix forms are refused by both.
#[tokio::test]
async fn every_form_the_server_accepts_is_in_the_document() {
    let app = spawn_app().await;
    let doc: Value = app.get_json("/api/openapi.json").await;
    let schema = &doc["components"]["schemas"]["GearboxConfig"];
    let props = &schema["properties"];
    // The forms as the document gives them.
    let excitation = props["excitation"]["oneOf"]
        .as_array()
        .expect("excitation forms");
    let kinds: Vec<&Value> = excitation
        .iter()
        .map(|f| &f["properties"]["kind"]["enum"])
        .collect();
    assert_eq!(
        kinds,
        [
            &json!(["fourier"]),
            &json!(["measured"]),
            &json!(["measured"])
        ]
    );
    let measured = &excitation[1]["properties"];
    assert_eq!(measured["time_s"]["minItems"], 4);
    assert_eq!(measured["speed_rpm"]["items"]["exclusiveMinimum"], 0.0);
    assert_eq!(measured["speed_rpm"]["items"]["maximum"], 10_000.0);
    let lubricant = props["lubricant"]["oneOf"]
        .as_array()
        .expect("lubricant forms");
    assert_eq!(lubricant.len(), 2);
    let line = &lubricant[1]["properties"]["viscosity_temperature"];
    assert_eq!(line["properties"]["points"]["minItems"], 2);
    assert_eq!(line["properties"]["points"]["maxItems"], 2);
    let pair = &props["gear_pairs"]["properties"]["3rd"];
    let clocking = &pair["properties"]["pinion_clocking_deg"];
    assert_eq!(
        (clocking["minimum"].as_f64(), clocking["maximum"].as_f64()),
        (Some(-360.0), Some(360.0))
    );
    let required = pair["required"].as_array().unwrap();
    for optional in [
        "pinion_clocking_deg",
        "reference_coast_film_um",
        "pinion_inertia_kg_m2",
    ] {
        assert!(
            !required.contains(&json!(optional)),
            "{optional} is optional"
        );
    }
    assert!(
        required.contains(&json!("reference_film_um")),
        "per_mesh needs it"
    );
    // A field the parser gives a default is optional in every pair, also where leaving it
    // out of the reference breaks a relation with another field (the 1st pair's wheel shift
    // of -0.3, without which its tips are too large for its centre distance).
    for (name, pair) in props["gear_pairs"]["properties"].as_object().unwrap() {
        for shift in ["pinion_profile_shift", "wheel_profile_shift"] {
            let required = pair["required"].as_array().unwrap();
            assert!(!required.contains(&json!(shift)), "{name}.{shift}");
            assert_eq!(pair["properties"][shift]["default"], 0.0, "{name}.{shift}");
        }
    }
    assert!(
        props["gear_pairs"]["properties"]["reverse"]["required"]
            .as_array()
            .unwrap()
            .contains(&json!("pinion_inertia_kg_m2"))
    );

    let document = json!({"$ref": "#/components/schemas/GearboxConfig"});
    let accepted: Vec<Value> = forms();
    for body in &accepted {
        let name = body["name"].as_str().unwrap();
        assert_eq!(
            violations(&doc, &document, body),
            Vec::<String>::new(),
            "{name}"
        );
        app.submit_ok(body).await;
        let r = app.post_raw("/api/v1/modal", body.to_string()).await;
        assert_eq!(r.status(), 200, "{name}: {}", r.text().await.unwrap());
    }
    let form = form_of;
    let refused = [
        (
            "lubricant",
            form("both viscosities", &|c| {
                c["lubricant"]["viscosity_temperature"] =
                    accepted[3]["lubricant"]["viscosity_temperature"].clone()
            }),
        ),
        (
            "excitation",
            form("speed and angle", &|c| {
                c["excitation"] = accepted[1]["excitation"].clone();
                c["excitation"]["angle_rad"] = json!([0.0, 1.0, 2.0, 3.0, 4.0]);
            }),
        ),
        (
            "excitation",
            form("a measured record with a mean speed", &|c| {
                c["excitation"] = accepted[1]["excitation"].clone();
                c["excitation"]["mean_speed_rpm"] = json!(800.0);
            }),
        ),
        (
            "gear_pairs.6th",
            form("the 6th pinion clocked", &|c| {
                c["gear_pairs"]["6th"]["pinion_clocking_deg"] = json!(7.5)
            }),
        ),
    ];
    for (field, body) in &refused {
        let name = body["name"].as_str().unwrap();
        assert!(
            !violations(&doc, &document, body).is_empty(),
            "the document allows {name}"
        );
        let r = app.submit(body).await;
        assert_eq!(r.status(), 422, "{name}");
        let p: Value = r.json().await.unwrap();
        assert!(names_field(&p, |f| f.starts_with(field)), "{name}: {p}");
    }
}

/// The reference (shortened) as `name`, edited.
fn form_of(name: &str, edit: &dyn Fn(&mut Value)) -> Value {
    let mut c = config("forms", 0.03);
    c["name"] = json!(name);
    edit(&mut c);
    c
}

/// A body of every form of the configuration the server accepts, by name: the reference,
/// the measured excitation by speed and by angle, the viscosity-temperature line, clocked
/// pinions.
fn forms() -> Vec<Value> {
    let form = form_of;
    vec![
        form("reference", &|_| {}),
        form("measured speed", &|c| {
            c["excitation"] = json!({"kind": "measured",
                "time_s": [0.0, 0.0095, 0.0189, 0.0284, 0.0378],
                "speed_rpm": [794.4, 823.1, 794.4, 765.7, 794.4]})
        }),
        form("measured angle", &|c| {
            c["excitation"] = json!({"kind": "measured", "time_s": [0.0, 0.01, 0.02, 0.03],
                "angle_rad": [0.0, 0.832, 1.664, 2.496]})
        }),
        form("viscosity-temperature line", &|c| {
            c["lubricant"] = json!({"viscosity_temperature": {
                "points": [{"temperature_c": 40.0, "kinematic_viscosity_cst": 68.0},
                           {"temperature_c": 100.0, "kinematic_viscosity_cst": 8.6}],
                "density_kg_m3": 870.0, "oil_temperature_c": 80.0}})
        }),
        form("clocked pinions", &|c| {
            for (id, pair) in c["gear_pairs"].as_object_mut().unwrap() {
                if id != "6th" {
                    pair["pinion_clocking_deg"] = json!(7.5);
                }
            }
        }),
    ]
}
