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
                       configuration, follow the simulation job, fetch the result (JSON or \
                       CSV). Errors are `application/problem+json` (RFC 9457).",
    ),
    modifiers(&BearerAuth),
    tags(
        (name = "simulations", description = "Simulation jobs and their results"),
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
                         RATTLE_API_TOKENS; reads are open.",
                    ))
                    .build(),
            ),
        );
    }
}

/// Schema stand-in for `model::GearboxConfig`.
pub struct GearboxConfigSchema;

impl PartialSchema for GearboxConfigSchema {
    fn schema() -> RefOr<Schema> {
        let example = serde_json::to_value(model::reference_config()).ok();
        ObjectBuilder::new()
            .description(Some(
                "A gearbox configuration, as `GET /api/v1/reference-config` returns it and \
                 `rattle simulate --config` reads it. Units are in the field names where not \
                 SI.",
            ))
            .examples(example)
            .into()
    }
}

impl ToSchema for GearboxConfigSchema {
    fn name() -> Cow<'static, str> {
        Cow::Borrowed("GearboxConfig")
    }
}

/// Schema stand-in for `model::SimulationResult`.
pub struct SimulationResultSchema;

impl PartialSchema for SimulationResultSchema {
    fn schema() -> RefOr<Schema> {
        ObjectBuilder::new()
            .description(Some(
                "The result of a simulation, exactly as `rattle simulate` writes it: \
                 `model_version`, `metrics`, `time_histories` (`sample_rate_hz`, `time_s`, \
                 `channels`, `units`), `solver`, `geometry`, `spectra` (`frequency_hz`, \
                 `channels`), `peaks`, `time_frequency`, `modal`, `modal_run_mean`, \
                 `warnings`. See docs/model.md for their meaning.",
            ))
            .into()
    }
}

impl ToSchema for SimulationResultSchema {
    fn name() -> Cow<'static, str> {
        Cow::Borrowed("SimulationResult")
    }
}
