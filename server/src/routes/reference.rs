//! `GET /api/v1/reference-config`: the reference gearbox, a starting point to edit.

use crate::app::AppState;
use crate::openapi::GearboxConfigSchema;
use axum::Json;
use utoipa_axum::router::OpenApiRouter;
use utoipa_axum::routes;

/// Routes of this resource.
pub fn router() -> OpenApiRouter<AppState> {
    OpenApiRouter::new().routes(routes!(reference_config))
}

/// The reference gearbox configuration.
#[utoipa::path(
    get,
    path = "/api/v1/reference-config",
    tag = "configuration",
    responses((status = OK, description = "The reference gearbox", body = GearboxConfigSchema))
)]
async fn reference_config() -> Json<model::GearboxConfig> {
    Json(model::reference_config())
}
