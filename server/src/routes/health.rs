//! `GET /healthz`: liveness and readiness (the database answers).

use crate::app::AppState;
use crate::error::{ApiError, Problem};
use crate::jobs::Status;
use axum::Json;
use axum::extract::State;
use serde::Serialize;
use utoipa::ToSchema;
use utoipa_axum::router::OpenApiRouter;
use utoipa_axum::routes;

/// Routes of this resource.
pub fn router() -> OpenApiRouter<AppState> {
    OpenApiRouter::new().routes(routes!(health))
}

/// The health report.
#[derive(Debug, Serialize, ToSchema)]
pub struct Health {
    /// Always `ok` (otherwise the answer is a 503 problem).
    pub status: String,
    /// Version of the model that computes results.
    pub model_version: String,
    /// Jobs waiting.
    pub queued: u64,
    /// Jobs running in this process.
    pub running: usize,
    /// Number of workers (simulations at the same time).
    pub workers: usize,
    /// Capacity of the queue.
    pub queue_capacity: usize,
}

/// Health check: 200 when the service and its database answer.
#[utoipa::path(
    get,
    path = "/healthz",
    tag = "service",
    responses(
        (status = OK, description = "Healthy", body = Health),
        (status = SERVICE_UNAVAILABLE, description = "The database does not answer",
            body = Problem, content_type = "application/problem+json"),
    )
)]
async fn health(State(state): State<AppState>) -> Result<Json<Health>, ApiError> {
    let queued = state.store.count(Status::Queued).await.map_err(|e| {
        tracing::error!(error = %e, "health check: database unavailable");
        ApiError::Unavailable("the database does not answer".to_string())
    })?;
    Ok(Json(Health {
        status: "ok".to_string(),
        model_version: model::MODEL_VERSION.to_string(),
        queued,
        running: state.runner.running_count(),
        workers: state.settings.worker_count(),
        queue_capacity: state.settings.queue_capacity,
    }))
}
