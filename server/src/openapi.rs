//! The OpenAPI document: the base (title, security scheme, tags) here, the paths from the
//! `#[utoipa::path]` attributes of the handlers, collected by the routers.
//!
//! The model's types (configuration, results) are not annotated for utoipa (the model knows
//! nothing of HTTP); they appear as documented JSON objects with an example.

use std::borrow::Cow;
use utoipa::openapi::schema::{ObjectBuilder, Schema};
use utoipa::openapi::security::{HttpAuthScheme, HttpBuilder, SecurityScheme};
use utoipa::openapi::{OpenApi, RefOr};
use utoipa::{Modify, OpenApi as _, PartialSchema, ToSchema};

#[derive(utoipa::OpenApi)]
#[openapi(
    info(
        title = "Rattle",
        description = "Idle gear rattle of manual transmissions: submit a gearbox \
                       configuration, follow the simulation job, fetch the result's \
                       summary, its channels on demand, and the bulk data (Parquet, CSV). Errors are `application/problem+json` (RFC 9457).",
    ),
    modifiers(&BearerAuth),
    tags(
        (name = "simulations", description = "Simulation jobs"),
        (name = "results", description = "Results: summary, channels, Parquet and CSV"),
        (name = "modal", description = "Linearised model: natural frequencies and modes"),
        (name = "configuration", description = "Gearbox configurations"),
        (name = "service", description = "Health of the service"),
    )
)]
struct ApiDoc;

/// The document before the routes add their paths.
pub fn base() -> OpenApi {
    ApiDoc::openapi()
}

/// Adds the bearer scheme used when the server has `RATTLE_API_TOKENS`.
struct BearerAuth;

impl Modify for BearerAuth {
    fn modify(&self, openapi: &mut OpenApi) {
        let components = openapi.components.get_or_insert_with(Default::default);
        components.add_security_scheme(
            "bearer",
            SecurityScheme::Http(
                HttpBuilder::new()
                    .scheme(HttpAuthScheme::Bearer)
                    .description(Some(
                        "Needed to submit and cancel when the server is started with \
                         RATTLE_API_TOKENS, and to list jobs; reading one job or study \
                         by its id stays open (share links).",
                    ))
                    .build(),
            ),
        );
    }
}

/// Schema of `model::GearboxConfig`, field by field, from the model itself: the fields and
/// their types from the reference configuration with every optional field it leaves out
/// ([`every_field`]) and the other forms of its enums ([`other_forms`]: a `oneOf`), which
/// fields may be left out and their defaults from the parser and validation (each field
/// removed in turn, [`presence`]), and the ranges, lengths, choices and units from the range
/// table validation checks against (`model::ranges`). Relations between fields (a film inside
/// its backlash, the meshing geometry, the output size, a measured record's lengths) are
/// validation's alone and answered as `422`.
pub struct GearboxConfigSchema;

impl PartialSchema for GearboxConfigSchema {
    fn schema() -> RefOr<Schema> {
        let reference = serde_json::to_value(model::reference_config()).unwrap_or_default();
        let root = every_field(reference.clone());
        let mut schema = field_schema(&root, &root, &mut Vec::new());
        if let Schema::Object(object) = &mut schema {
            object.description = Some(
                "A gearbox configuration, as `GET /api/v1/reference-config` returns it and \
                 `rattle simulate --config` reads it (docs/configuration.md). Units are in \
                 the field names where not SI; ranges are those validation checks."
                    .to_string(),
            );
            object.examples = vec![reference];
        }
        schema.into()
    }
}

/// The reference (as JSON) with the optional fields it leaves out, each at a valid value:
/// every pair's `pinion_clocking_deg` (not the 6th pair's, which validation refuses: its
/// pinion is the 4th pair's) and `pinion_inertia_kg_m2` (the reverse pair's is set; the
/// others' are accepted and left out of the model).
fn every_field(mut reference: serde_json::Value) -> serde_json::Value {
    use serde_json::json;
    let inertia = reference["gear_pairs"]["reverse"]["pinion_inertia_kg_m2"].clone();
    if let Some(pairs) = reference["gear_pairs"].as_object_mut() {
        for (id, pair) in pairs {
            if id != "6th" {
                pair["pinion_clocking_deg"] = json!(0.0);
            }
            if pair.get("pinion_inertia_kg_m2").is_none() {
                pair["pinion_inertia_kg_m2"] = inertia.clone();
            }
        }
    }
    reference
}

/// The forms of a configuration field other than the reference's, for the fields whose type
/// has several (its schema is their `oneOf`): the lubricant by its viscosity-temperature line
/// (`LubricantConfig`, exactly one of its two fields), and the measured excitation
/// (`ExcitationConfig::Measured`, internally tagged by `kind` as serde reads it) by speed or
/// by angle (exactly one of the two). Each is valid in the reference.
fn other_forms(field: &str) -> Vec<serde_json::Value> {
    use serde_json::json;
    match field {
        "lubricant" => vec![json!({"viscosity_temperature": {
            "points": [
                {"temperature_c": 40.0, "kinematic_viscosity_cst": 68.0},
                {"temperature_c": 100.0, "kinematic_viscosity_cst": 8.6},
            ],
            "density_kg_m3": 870.0,
            "oil_temperature_c": 60.0,
        }})],
        "excitation" => vec![
            // One period of the firing order at 794.4 rpm: the last sample is the first's.
            json!({"kind": "measured", "time_s": [0.0, 0.0095, 0.0189, 0.0284, 0.0378],
                "speed_rpm": [794.4, 823.1, 794.4, 765.7, 794.4]}),
            json!({"kind": "measured", "time_s": [0.0, 0.01, 0.02, 0.03],
                "angle_rad": [0.0, 0.832, 1.664, 2.496]}),
        ],
        _ => Vec::new(),
    }
}

/// The schema of the value at `path` (in `value`, a part of `root`, the reference as JSON):
/// the `oneOf` of its forms where it has several.
fn field_schema(
    root: &serde_json::Value,
    value: &serde_json::Value,
    path: &mut Vec<String>,
) -> Schema {
    let forms = other_forms(&path.join("."));
    if forms.is_empty() {
        return form_schema(root, value, path);
    }
    let mut one_of = utoipa::openapi::schema::OneOfBuilder::new()
        .description(Some(form_description(&path.join("."))));
    // (No example per form: the fuzzer builds bodies from a nested example with every other
    // field at its minimum, which breaks the relations between fields.)
    for form in std::iter::once(value.clone()).chain(forms) {
        let mut variant = root.clone();
        if let Some(at) = value_at(&mut variant, path) {
            *at = form.clone();
        }
        one_of = one_of.item(form_schema(&variant, &form, path));
    }
    one_of.into()
}

/// What the forms of a `oneOf` field are.
fn form_description(field: &str) -> String {
    match field {
        "lubricant" => "Exactly one of `viscosity_pa_s` (the dynamic viscosity) or \
            `viscosity_temperature` (two points of the ASTM D341 line, the density and the oil \
            temperature)"
            .into(),
        _ => "`kind: fourier` (mean speed and engine orders) or `kind: measured` (samples \
            against `time_s`, strictly increasing: `speed_rpm`, or `angle_rad`, of as many \
            samples; the record repeats, so a speed record's last sample equals its first)"
            .into(),
    }
}

/// The value at `path` in `doc`; a key ending in `[]` is its list's first item.
fn value_at<'a>(
    doc: &'a mut serde_json::Value,
    path: &[String],
) -> Option<&'a mut serde_json::Value> {
    path.iter()
        .try_fold(doc, |at, key| match key.strip_suffix("[]") {
            Some(list) => at.get_mut(list)?.get_mut(0),
            None => at.get_mut(key),
        })
}

/// The schema of one form of the value at `path`.
fn form_schema(
    root: &serde_json::Value,
    value: &serde_json::Value,
    path: &mut Vec<String>,
) -> Schema {
    use model::ranges::{Kind, choices, lookup};
    use serde_json::Value;
    use utoipa::openapi::schema::{AdditionalProperties, ArrayBuilder, SchemaType, Type};
    let field = path.join(".");
    let row = lookup(&field);
    match value {
        Value::Object(map) => {
            let mut object = ObjectBuilder::new()
                .schema_type(SchemaType::new(Type::Object))
                // Every configuration type refuses unknown fields.
                .additional_properties(Some(AdditionalProperties::FreeForm(false)));
            for (key, child) in map {
                path.push(key.clone());
                let mut schema = field_schema(root, child, path);
                match presence(root, path) {
                    Presence::Required => object = object.required(key),
                    Presence::Optional(None) => {}
                    Presence::Optional(Some(default)) => {
                        if let Schema::Object(o) = &mut schema {
                            o.default = Some(default);
                        }
                    }
                }
                path.pop();
                object = object.property(key, schema);
            }
            object.into()
        }
        Value::Array(items) => {
            // The items' path: `orders[]` stands for the first item (`value_at`).
            let mut item_path = path.clone();
            if let Some(last) = item_path.last_mut() {
                last.push_str("[]");
            }
            let item = items.first().map_or_else(
                || Schema::Object(ObjectBuilder::new().build()),
                |first| field_schema(root, first, &mut item_path),
            );
            let mut array = ArrayBuilder::new().items(
                utoipa::openapi::schema::ArrayItems::RefOrSchema(Box::new(RefOr::T(item))),
            );
            if let Some(r) = row.filter(|r| r.kind == Kind::Items) {
                array = array
                    .min_items(Some(r.min as usize))
                    .max_items(Some(r.max as usize));
            }
            array.into()
        }
        Value::Number(n) => {
            let kind = if n.is_f64() {
                Type::Number
            } else {
                Type::Integer
            };
            let mut number = ObjectBuilder::new().schema_type(SchemaType::new(kind));
            if let Some(r) = row {
                number = if r.min_exclusive {
                    number.exclusive_minimum(Some(r.min))
                } else {
                    number.minimum(Some(r.min))
                };
                number = number.maximum(Some(r.max));
                if !r.unit.is_empty() {
                    number = number.description(Some(format!("Unit: {}", r.unit)));
                }
            }
            number.into()
        }
        Value::Bool(_) => ObjectBuilder::new()
            .schema_type(SchemaType::new(Type::Boolean))
            .into(),
        Value::String(_) => {
            let mut string = ObjectBuilder::new().schema_type(SchemaType::new(Type::String));
            if field == "excitation.kind" {
                // The tag of this form (serde's internal tag): one value per branch.
                string = string.enum_values(Some([value.as_str().unwrap_or_default()]));
            } else if let Some(values) = choices(&field) {
                string = string.enum_values(Some(values.iter().copied()));
            }
            if let Some(r) = row.filter(|r| r.kind == Kind::Chars) {
                string = string
                    .min_length(Some(r.min as usize))
                    .max_length(Some(r.max as usize));
            }
            string.into()
        }
        Value::Null => ObjectBuilder::new().into(),
    }
}

/// Whether a field may be left out, and then its default.
enum Presence {
    /// Without it the document is refused: by the parser, or by validation at the field
    /// itself or at the object holding it (`lubricant`: "give exactly one of ...").
    Required,
    /// Without it the document is valid; the default the parser gives it, if any (an
    /// optional field with no default is absent from the parsed configuration).
    Optional(Option<serde_json::Value>),
}

/// Whether the field at `path` of `root` (a valid configuration) may be left out: `root`
/// without it, parsed and validated. A validation error elsewhere does not make the field
/// required: it is a relation of the reference's values (the 1st pair's wheel profile shift
/// of -0.3 left out, its default 0 makes that pair's tips too large for its centre
/// distance), not a property of the field. Inside a list (`orders[]`) any validation error
/// still counts.
fn presence(root: &serde_json::Value, path: &[String]) -> Presence {
    let mut doc = root.clone();
    let Some((last, parents)) = path.split_last() else {
        return Presence::Required;
    };
    if let Some(parent) = value_at(&mut doc, parents).and_then(|p| p.as_object_mut()) {
        parent.remove(last);
    }
    let Ok(config) = model::config::GearboxConfig::from_json(&doc.to_string()) else {
        return Presence::Required;
    };
    let mut parsed = serde_json::to_value(&config).unwrap_or_default();
    if let Err(errors) = config.validate() {
        let (field, parent) = (path.join("."), parents.join("."));
        let in_list = path.iter().any(|key| key.ends_with("[]"));
        if in_list
            || errors
                .0
                .iter()
                .any(|e| e.field == field || e.field == parent)
        {
            return Presence::Required;
        }
    }
    Presence::Optional(value_at(&mut parsed, path).map(|v| v.take()))
}

impl ToSchema for GearboxConfigSchema {
    fn name() -> Cow<'static, str> {
        Cow::Borrowed("GearboxConfig")
    }
}

/// Schema of a study request (`model::study::StudySpec`): its two kinds, the two forms of a
/// grid parameter and the three distributions. The members' count limit is a server setting
/// and each member's validity a relation of its path, values and base: both answered `422`.
pub struct StudyRequestSchema;

impl PartialSchema for StudyRequestSchema {
    fn schema() -> RefOr<Schema> {
        use serde_json::json;
        let number = json!({"type": "number"});
        let positive = json!({"type": "number", "exclusiveMinimum": 0});
        let path = json!({"type": "string", "minLength": 1,
            "description": "Field path of a number of the base, e.g. `gear_pairs.3rd.backlash_um`"});
        let count =
            json!({"type": "integer", "minimum": 1, "maximum": model::study::MAX_GRID_VALUES});
        let closed = |properties: serde_json::Value, required: &[&str]| {
            json!({"type": "object", "additionalProperties": false,
                   "required": required, "properties": properties})
        };
        let grid_parameter = json!({
            "examples": [{"path": "simulation.tolerance", "values": [1e-6, 1e-5]}],
            "oneOf": [
            closed(json!({"path": path, "values": {"type": "array", "items": number,
                "minItems": 1, "maxItems": model::study::MAX_GRID_VALUES}}), &["path", "values"]),
            closed(json!({"path": path, "start": number, "stop": number, "count": count}),
                &["path", "start", "stop", "count"]),
        ]});
        let distribution = json!({"oneOf": [
            closed(json!({"uniform": closed(json!({"low": number, "high": number}),
                &["low", "high"])}), &["uniform"]),
            closed(json!({"normal": closed(json!({"mean": number, "sd": positive,
                "low": number, "high": number}), &["mean", "sd"])}), &["normal"]),
            closed(json!({"tolerance": closed(json!({"nominal": number,
                "plus_minus": positive}), &["nominal", "plus_minus"])}), &["tolerance"]),
        ]});
        let base = json!({"$ref": "#/components/schemas/GearboxConfig"});
        let parameters = |items: serde_json::Value| {
            // Two parameters on one path are refused (model/src/study.rs); the document
            // cannot say "distinct paths", but it can say "distinct entries".
            json!({"type": "array", "items": items, "minItems": 1,
                   "maxItems": model::study::MAX_PARAMETERS, "uniqueItems": true})
        };
        let mut example = serde_json::to_value(model::reference_config()).unwrap_or_default();
        example["simulation"]["duration_s"] = json!(0.1);
        example["simulation"]["discard_s"] = json!(0.05);
        let schema = json!({
            "examples": [{"kind": "grid", "name": "backlash of the 3rd pair", "base": example,
                "parameters": [{"path": "gear_pairs.3rd.backlash_um", "values": [90, 130]}]}],
            "description": "A study: a grid (the product of each parameter's values) or a \
                Monte Carlo sample, of `base` with the parameters' fields set (docs/studies.md).",
            "oneOf": [
                closed(json!({"kind": {"type": "string", "enum": ["grid"]}, "name": {"type": "string"},
                    "base": base, "parameters": parameters(grid_parameter)}),
                    &["kind", "base", "parameters"]),
                closed(json!({"kind": {"type": "string", "enum": ["monte_carlo"]}, "name": {"type": "string"},
                    "base": base, "parameters": parameters(json!({"type": "object",
                        "examples": [{"path": "simulation.tolerance",
                            "distribution": {"uniform": {"low": 1e-6, "high": 1e-5}}}],
                        "additionalProperties": false, "required": ["path", "distribution"],
                        "properties": {"path": path, "distribution": distribution}})),
                    "samples": {"type": "integer", "minimum": 2, "examples": [2]},
                    "seed": {"type": "integer", "minimum": 0, "maximum": u64::MAX, "default": 1},
                    "sampling": {"type": "string", "enum": ["latin_hypercube", "random"],
                                 "default": "latin_hypercube"}}),
                    &["kind", "base", "parameters", "samples"]),
            ],
        });
        RefOr::T(serde_json::from_value(schema).expect("the study schema is a schema"))
    }
}

impl ToSchema for StudyRequestSchema {
    fn name() -> Cow<'static, str> {
        Cow::Borrowed("StudyRequest")
    }
}

/// Schema of the result summary (`GET /api/v1/simulations/{id}/result`).
pub struct SummarySchema;

impl PartialSchema for SummarySchema {
    fn schema() -> RefOr<Schema> {
        ObjectBuilder::new()
            .description(Some(
                "The summary of a result (`summary_format` 1): `model_version`, `metrics`, \
                 `solver`, `geometry`, `peaks`, `modal`, `modal_run_mean`, `warnings` as in \
                 the full result of `rattle simulate`; `time_histories` (`sample_rate_hz`, \
                 `sample_count`, `start_s`, `end_s`); `channels` (the index of \
                 `/channels/{name}`: `name`, `unit`, `kind`, `group`, `axis`, \
                 `sample_rate_hz` or `resolution_hz`, `sample_count`, `first`, `last`; the \
                 derived `vibration:phi_*` too, kind `derived_time_history`, each angle \
                 about its mean rotation); `spectra` (`frequency_hz`, `channels`: max-pooled \
                 to at most 1024 points, 5 significant digits) and `time_frequency` (coarse \
                 maps over the spectra's range, max-pooled to at most 32 x 32; the fine map \
                 is `/time-frequency/{name}`); `orders` (engine speed, firing order and \
                 harmonics, mesh orders one mark per distinct frequency), `resonances` (per spectrum, the firing comb \
                 grouped into resonances) and `levels` (ISO 1683 references, each plot \
                 spectrum as peak levels `spectra_db`, `rms_offset_db`, A-weighting at each \
                 plot frequency, 1/3-octave band levels). See docs/service.md.",
            ))
            .into()
    }
}

impl ToSchema for SummarySchema {
    fn name() -> Cow<'static, str> {
        Cow::Borrowed("ResultSummary")
    }
}

/// Adds the answers every operation can get from the layers in front of the handlers
/// (`edge::guard`): `414` on every operation; on those that take a body `408`, `413` and
/// `415`; and `405` as a reusable response (for methods a path does not have).
pub fn add_edge_responses(openapi: &mut OpenApi) {
    use utoipa::openapi::{ContentBuilder, Ref, ResponseBuilder};
    let problem = |description: &str| {
        ResponseBuilder::new()
            .description(description)
            .content(
                crate::error::PROBLEM_JSON,
                ContentBuilder::new()
                    .schema(Some(Ref::from_schema_name("Problem")))
                    .build(),
            )
            .build()
    };
    for item in openapi.paths.paths.values_mut() {
        let operations = [
            (&mut item.get, false),
            (&mut item.post, true),
            (&mut item.put, true),
            (&mut item.patch, true),
            (&mut item.delete, false),
        ];
        for (operation, with_body) in operations {
            let Some(op) = operation.as_mut() else {
                continue;
            };
            let responses = &mut op.responses.responses;
            responses
                .entry("414".into())
                .or_insert_with(|| problem("Request target longer than 8192 bytes").into());
            if with_body {
                responses.entry("408".into()).or_insert_with(|| {
                    problem("The body did not arrive within the body timeout").into()
                });
                responses
                    .entry("413".into())
                    .or_insert_with(|| problem("Body larger than the server's limit").into());
                responses.entry("415".into()).or_insert_with(|| {
                    problem("The body is not `application/json`, or is content-encoded").into()
                });
            }
        }
    }
    openapi
        .components
        .get_or_insert_with(Default::default)
        .responses
        .insert(
            "MethodNotAllowed".into(),
            problem("405: the path exists, not with this method").into(),
        );
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The study request is described by its two kinds (the JSON above parses as a schema).
    #[test]
    fn study_request_schema_has_both_kinds() {
        let schema = serde_json::to_value(StudyRequestSchema::schema()).unwrap();
        let kinds = schema["oneOf"].as_array().expect("oneOf");
        assert_eq!(kinds.len(), 2, "{schema}");
        assert_eq!(kinds[1]["properties"]["kind"]["enum"][0], "monte_carlo");
        assert_eq!(schema["examples"][0]["kind"], "grid", "{schema}");
    }
}
