//! Request bodies checked against the service's own OpenAPI document (JSON Schema 2020-12,
//! the keywords the document uses). A keyword this check does not know fails it, so that a
//! body cannot pass by a keyword being ignored.

use serde_json::Value;

/// Where `value` breaks `schema` (resolved in `doc`), one line per problem; empty when it
/// conforms.
pub fn violations(doc: &Value, schema: &Value, value: &Value) -> Vec<String> {
    let mut out = Vec::new();
    check(doc, schema, value, "", &mut out);
    out
}

fn check(doc: &Value, schema: &Value, value: &Value, at: &str, out: &mut Vec<String>) {
    let Some(keywords) = schema.as_object() else {
        out.push(format!("{at}: the schema is not an object: {schema}"));
        return;
    };
    let mut fail = |what: String| out.push(format!("{at}: {what}"));
    let number = value.as_f64();
    let mut nested = Vec::new();
    for (keyword, s) in keywords {
        match keyword.as_str() {
            "$ref" => {
                let name = s.as_str().unwrap_or_default();
                let target = name
                    .strip_prefix("#/")
                    .map(|p| format!("/{p}"))
                    .and_then(|p| doc.pointer(&p));
                match target {
                    Some(t) => check(doc, t, value, at, &mut nested),
                    None => fail(format!("dangling $ref {name}")),
                }
            }
            "type" => {
                let types: Vec<&str> = match s {
                    Value::Array(a) => a.iter().filter_map(Value::as_str).collect(),
                    _ => s.as_str().into_iter().collect(),
                };
                if !types.iter().any(|t| is_type(value, t)) {
                    fail(format!("{value} is not of type {s}"));
                }
            }
            "enum" => {
                if !s.as_array().is_some_and(|v| v.contains(value)) {
                    fail(format!("{value} is not one of {s}"));
                }
            }
            "minimum" | "maximum" | "exclusiveMinimum" | "exclusiveMaximum" => {
                if let (Some(x), Some(limit)) = (number, s.as_f64()) {
                    let ok = match keyword.as_str() {
                        "minimum" => x >= limit,
                        "maximum" => x <= limit,
                        "exclusiveMinimum" => x > limit,
                        _ => x < limit,
                    };
                    if !ok {
                        fail(format!("{x} breaks {keyword} {limit}"));
                    }
                }
            }
            "minLength" | "maxLength" => {
                if let (Some(text), Some(limit)) = (value.as_str(), s.as_u64()) {
                    let n = text.chars().count() as u64;
                    if (keyword == "minLength" && n < limit)
                        || (keyword == "maxLength" && n > limit)
                    {
                        fail(format!("{n} characters break {keyword} {limit}"));
                    }
                }
            }
            "minItems" | "maxItems" => {
                if let (Some(items), Some(limit)) = (value.as_array(), s.as_u64()) {
                    let n = items.len() as u64;
                    if (keyword == "minItems" && n < limit) || (keyword == "maxItems" && n > limit)
                    {
                        fail(format!("{n} items break {keyword} {limit}"));
                    }
                }
            }
            "uniqueItems" => {
                if let (Some(true), Some(items)) = (s.as_bool(), value.as_array()) {
                    let repeated = items
                        .iter()
                        .enumerate()
                        .any(|(i, a)| items[..i].contains(a));
                    if repeated {
                        fail("repeated entries".to_string());
                    }
                }
            }
            "items" => {
                for (i, item) in value.as_array().into_iter().flatten().enumerate() {
                    check(doc, s, item, &format!("{at}[{i}]"), &mut nested);
                }
            }
            "properties" => {
                if let (Some(object), Some(properties)) = (value.as_object(), s.as_object()) {
                    for (key, sub) in properties {
                        if let Some(v) = object.get(key) {
                            check(doc, sub, v, &format!("{at}.{key}"), &mut nested);
                        }
                    }
                }
            }
            "required" => {
                if let Some(object) = value.as_object() {
                    for key in s.as_array().into_iter().flatten().filter_map(Value::as_str) {
                        if !object.contains_key(key) {
                            fail(format!("{key} is required"));
                        }
                    }
                }
            }
            "additionalProperties" => {
                let known = keywords.get("properties").and_then(Value::as_object);
                for (key, v) in value.as_object().into_iter().flatten() {
                    if known.is_some_and(|k| k.contains_key(key)) {
                        continue;
                    }
                    match s {
                        Value::Bool(false) => fail(format!("{key} is not a field here")),
                        Value::Bool(true) => {}
                        _ => check(doc, s, v, &format!("{at}.{key}"), &mut nested),
                    }
                }
            }
            "oneOf" => {
                let forms = s.as_array().map(Vec::as_slice).unwrap_or_default();
                let matching = forms
                    .iter()
                    .filter(|form| violations(doc, form, value).is_empty())
                    .count();
                if matching != 1 {
                    fail(format!(
                        "{matching} of the {} forms of oneOf match",
                        forms.len()
                    ));
                }
            }
            // Annotations: no assertion.
            "description" | "default" | "examples" | "example" | "title" | "format" => {}
            other => fail(format!("keyword {other} is not known to this check")),
        }
    }
    out.extend(nested);
}

fn is_type(value: &Value, name: &str) -> bool {
    match name {
        "object" => value.is_object(),
        "array" => value.is_array(),
        "string" => value.is_string(),
        "boolean" => value.is_boolean(),
        "null" => value.is_null(),
        "number" => value.is_number(),
        // JSON Schema's integer: a number without a fraction (13.0 is one).
        "integer" => value.as_f64().is_some_and(|x| x.fract() == 0.0),
        _ => false,
    }
}

#[test]
fn the_check_finds_what_breaks_a_schema() {
    let doc =
        serde_json::json!({"components": {"schemas": {"N": {"type": "integer", "minimum": 2}}}});
    let schema = serde_json::json!({"type": "object", "additionalProperties": false,
        "required": ["n"], "properties": {"n": {"$ref": "#/components/schemas/N"},
        "k": {"oneOf": [{"enum": ["a"]}, {"type": "string", "maxLength": 1}]},
        "l": {"type": "array", "uniqueItems": true}}});
    let ok = |v: Value| violations(&doc, &schema, &v);
    assert_eq!(ok(serde_json::json!({"n": 13.0})), Vec::<String>::new());
    assert_eq!(
        ok(serde_json::json!({"n": 3, "k": "b", "l": [{"p": 1}, {"p": 2}]})),
        Vec::<String>::new()
    );
    for bad in [
        serde_json::json!({"n": 13.5}),
        serde_json::json!({"n": 1}),
        serde_json::json!({}),
        serde_json::json!({"n": 3, "x": 1}),
        serde_json::json!({"n": 3, "k": "a"}),
        serde_json::json!({"n": 3, "k": "bc"}),
        serde_json::json!({"n": 3, "l": [{"p": 1}, {"p": 1}]}),
    ] {
        assert!(!ok(bad.clone()).is_empty(), "{bad} passed");
    }
    let unknown = serde_json::json!({"pattern": "^a$"});
    assert!(!violations(&doc, &unknown, &serde_json::json!("a")).is_empty());
}
