//! `POST /api/v1/modal`: the linearised model's natural frequencies and modes, computed
//! synchronously (it takes milliseconds).

use crate::app::AppState;
use crate::error::{ApiError, Problem};
use crate::gearbox_body::GearboxBody;
use crate::openapi::GearboxConfigSchema;
use axum::response::Response;
use utoipa_axum::router::OpenApiRouter;
use utoipa_axum::routes;

/// Routes of this resource.
pub fn router() -> OpenApiRouter<AppState> {
    OpenApiRouter::new().routes(routes!(modal))
}

/// Modal analysis of a configuration: the same JSON as `rattle modal`.
#[utoipa::path(
    post,
    path = "/api/v1/modal",
    tag = "modal",
    request_body(content = GearboxConfigSchema, description = "A gearbox configuration"),
    responses(
        (status = OK, description = "The modal result", body = Object),
        (status = BAD_REQUEST, description = "Not JSON", body = Problem,
            content_type = "application/problem+json"),
        (status = UNPROCESSABLE_ENTITY, description = "Invalid configuration", body = Problem,
            content_type = "application/problem+json"),
        (status = NOT_IMPLEMENTED, description = "This model version has no modal analysis",
            body = Problem, content_type = "application/problem+json"),
    )
)]
async fn modal(GearboxBody(_gearbox): GearboxBody) -> Result<Response, ApiError> {
    Err(ApiError::NotImplemented(format!(
        "modal analysis is not available in {}",
        model::MODEL_VERSION
    )))
}
