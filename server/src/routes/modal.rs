//! `POST /api/v1/modal`: the linearised model's natural frequencies and modes, computed
//! synchronously (it takes milliseconds).

use crate::app::AppState;
use crate::error::{ApiError, Problem};
use crate::gearbox_body::GearboxBody;
use crate::openapi::GearboxConfigSchema;
use axum::response::{IntoResponse, Response};
use model::FieldError;
use model::modal::ModalError;
use utoipa_axum::router::OpenApiRouter;
use utoipa_axum::routes;

/// Routes of this resource.
pub fn router() -> OpenApiRouter<AppState> {
    OpenApiRouter::new().routes(routes!(modal))
}

/// Modal analysis of a configuration: the same JSON as `rattle modal` (modes by increasing
/// frequency, mesh frequencies, the reference films used).
#[utoipa::path(
    post,
    path = "/api/v1/modal",
    tag = "modal",
    request_body(content = GearboxConfigSchema, description = "A gearbox configuration"),
    responses(
        (status = OK, description = "The modal result", body = Object),
        (status = BAD_REQUEST, description = "Not JSON", body = Problem,
            content_type = "application/problem+json"),
        (status = PAYLOAD_TOO_LARGE, description = "Body too large", body = Problem,
            content_type = "application/problem+json"),
        (status = UNPROCESSABLE_ENTITY, description = "Invalid configuration, or one the \
            linearised model cannot be built for (every problem listed with its field path)",
            body = Problem, content_type = "application/problem+json"),
    )
)]
async fn modal(GearboxBody(gearbox): GearboxBody) -> Result<Response, ApiError> {
    // Small, but CPU work all the same: off the async threads.
    let result = tokio::task::spawn_blocking(move || model::modal::modal(&gearbox))
        .await
        .map_err(ApiError::internal)?;
    match result {
        Ok(modes) => Ok(axum::Json(modes).into_response()),
        Err(ModalError::FilmOutsideBacklash { mesh, film_um }) => {
            Err(ApiError::Validation(vec![FieldError::new(
                format!("gear_pairs.{mesh}.reference_film_um"),
                format!("the reference film ({film_um} um) must lie inside the pair's backlash"),
            )]))
        }
        Err(e) => Err(ApiError::Validation(vec![FieldError::new(
            "modal",
            format!("the linearised model cannot be analysed: {e}"),
        )])),
    }
}
