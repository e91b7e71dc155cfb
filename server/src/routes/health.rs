//! `GET /healthz`: liveness and readiness (the database answers).

use crate::app::AppState;
use crate::error::{ApiError, Problem};
use crate::jobs::Status;
use crate::jobs::store::Backend;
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
    /// Jobs running: in this process (SQLite), or in every process sharing the database
    /// (PostgreSQL).
    pub running: usize,
    /// Simulations run at the same time: by this process (SQLite), or by every process
    /// sharing the database that was seen within a lease (PostgreSQL: servers and `rattle
    /// worker` processes; 0 when none runs jobs).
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
    let unavailable = |e: sqlx::Error| {
        tracing::error!(error = %e, "health check: database unavailable");
        ApiError::Unavailable("the database does not answer".to_string())
    };
    let queued = state
        .store
        .count(Status::Queued)
        .await
        .map_err(unavailable)?;
    let (running, workers) = match state.store.backend() {
        Backend::Sqlite => (state.runner.running_count(), state.settings.worker_count()),
        Backend::Postgres => (
            state
                .store
                .count(Status::Running)
                .await
                .map_err(unavailable)? as usize,
            state
                .store
                .workers_alive(state.settings.lease)
                .await
                .map_err(unavailable)? as usize,
        ),
    };
    Ok(Json(Health {
        status: "ok".to_string(),
        model_version: model::MODEL_VERSION.to_string(),
        queued,
        running,
        workers,
        queue_capacity: state.settings.queue_capacity,
    }))
}
