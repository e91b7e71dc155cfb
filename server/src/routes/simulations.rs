//! Simulation jobs: submit, follow, cancel, list (their results: `results.rs`).

use crate::app::AppState;
use crate::auth::Authorized;
use crate::error::{ApiError, Problem};
use crate::gearbox_body::GearboxBody;
use crate::jobs::store::{Inserted, NewJob};
use crate::jobs::{self, Job, Status};
use crate::openapi::GearboxConfigSchema;
use axum::Json;
use axum::extract::rejection::QueryRejection;
use axum::extract::{Path, Query, State};
use axum::http::{HeaderMap, HeaderName, HeaderValue, StatusCode, header};
use axum::response::{IntoResponse, Response};
use serde::{Deserialize, Serialize};
use std::time::{Duration, UNIX_EPOCH};
use utoipa::{IntoParams, ToSchema};
use utoipa_axum::router::OpenApiRouter;
use utoipa_axum::routes;

/// Header naming a client's key that makes retries of a submission safe.
pub const IDEMPOTENCY_KEY: HeaderName = HeaderName::from_static("idempotency-key");
/// Header set on the answer to a retried submission.
pub const IDEMPOTENT_REPLAYED: HeaderName = HeaderName::from_static("idempotent-replayed");

/// Routes of this resource.
pub fn router() -> OpenApiRouter<AppState> {
    OpenApiRouter::new()
        .routes(routes!(submit, list))
        .routes(routes!(get_simulation))
        .routes(routes!(cancel))
}

/// A simulation job.
#[derive(Debug, Serialize, ToSchema)]
pub struct Simulation {
    /// Random id (also the share link `/r/{id}`).
    pub id: String,
    /// `queued`, `running`, `succeeded`, `failed`, `cancelled` or `expired` (succeeded, and
    /// the result deleted by the server's retention setting; `error` says when).
    pub status: Status,
    /// Fraction done, 0 to 1.
    pub progress: f64,
    /// Model version the job runs under.
    pub model_version: String,
    /// When it was submitted (RFC 3339).
    pub created_at: String,
    /// When its (last) run started.
    pub started_at: Option<String>,
    /// When it finished.
    pub finished_at: Option<String>,
    /// Why it failed.
    pub error: Option<String>,
    /// Runs of the job that ended by themselves (succeeded or failed, at most 1), or the
    /// one running. A run cut short by the server process dying does not count.
    pub attempts: i64,
    /// Runs cut short by the server process dying (kill -9, a crash), each resumed from the
    /// start by the next process; after 10 the job is given up.
    pub interruptions: i64,
    /// True when a submission found this identical configuration already computed (`200`)
    /// or being computed (`202`) under the same model version: that job is answered instead
    /// of computing again.
    pub reused: bool,
    /// The validated configuration the job runs (only in `GET /api/v1/simulations/{id}`, not
    /// in lists and submissions): what a shared link's reader opens to edit and run again.
    #[serde(skip_serializing_if = "Option::is_none")]
    #[schema(value_type = Option<Object>)]
    pub config: Option<serde_json::Value>,
    /// Where to go next.
    pub links: Links,
}

/// Links of a job.
#[derive(Debug, Serialize, ToSchema)]
pub struct Links {
    /// This job.
    #[serde(rename = "self")]
    pub self_: String,
    /// The result summary (once succeeded).
    pub result: String,
    /// One channel of the result: replace `{name}` by a name of the summary's `channels`.
    pub channel: String,
    /// The time histories as Parquet (once succeeded).
    pub time_histories_parquet: String,
    /// The full-resolution spectra as Parquet.
    pub spectra_parquet: String,
    /// The time histories as CSV (once succeeded).
    pub time_histories_csv: String,
    /// The full-resolution spectra as CSV.
    pub spectra_csv: String,
    /// The share page.
    pub share: String,
    /// Cancels the job (POST).
    pub cancel: String,
}

/// A page of recent jobs.
#[derive(Debug, Serialize, ToSchema)]
pub struct SimulationList {
    /// Newest first.
    pub simulations: Vec<Simulation>,
}

/// Query of the job list.
#[derive(Debug, Deserialize, IntoParams)]
#[into_params(parameter_in = Query)]
pub struct ListQuery {
    /// How many jobs, 1 to 100 (default 20).
    #[param(minimum = 1, maximum = 100, default = 20)]
    pub limit: Option<u32>,
}

fn rfc3339(ms: i64) -> String {
    let t = UNIX_EPOCH + Duration::from_millis(ms.max(0) as u64);
    humantime::format_rfc3339_millis(t).to_string()
}

fn view(state: &AppState, job: Job, reused: bool) -> Simulation {
    let progress = match job.status {
        Status::Running => state.runner.progress(&job.id).unwrap_or(job.progress),
        Status::Succeeded | Status::Expired => 1.0,
        _ => job.progress,
    };
    let base = format!("/api/v1/simulations/{}", job.id);
    Simulation {
        links: Links {
            result: format!("{base}/result"),
            channel: format!("{base}/channels/{{name}}"),
            time_histories_parquet: format!("{base}/result/time-histories.parquet"),
            spectra_parquet: format!("{base}/result/spectra.parquet"),
            time_histories_csv: format!("{base}/result/time-histories.csv"),
            spectra_csv: format!("{base}/result/spectra.csv"),
            share: format!("/r/{}", job.id),
            cancel: format!("{base}/cancel"),
            self_: base,
        },
        id: job.id,
        status: job.status,
        progress: if progress.is_finite() { progress } else { 0.0 },
        model_version: job.model_version,
        created_at: rfc3339(job.created_at),
        started_at: job.started_at.map(rfc3339),
        finished_at: job.finished_at.map(rfc3339),
        error: job.error,
        attempts: job.attempts,
        interruptions: job.interruptions,
        reused,
        config: None,
    }
}

fn with_location(status: StatusCode, sim: Simulation) -> Response {
    let location = HeaderValue::from_str(&sim.links.self_).ok();
    let mut response = (status, Json(sim)).into_response();
    if let Some(location) = location {
        response.headers_mut().insert(header::LOCATION, location);
    }
    response
}

/// The job with this id, or a 404 naming it.
pub(crate) async fn find(state: &AppState, id: &str) -> Result<Job, ApiError> {
    let not_found = || ApiError::NotFound(format!("no simulation with id {id:?}"));
    if !jobs::is_valid_id(id) {
        return Err(not_found());
    }
    state.store.get(id).await?.ok_or_else(not_found)
}

fn idempotency_key(headers: &HeaderMap) -> Result<Option<String>, ApiError> {
    let Some(value) = headers.get(IDEMPOTENCY_KEY) else {
        return Ok(None);
    };
    let key = value
        .to_str()
        .ok()
        .map(str::trim)
        .filter(|k| {
            !k.is_empty() && k.len() <= 255 && k.bytes().all(|b| (0x20..=0x7e).contains(&b))
        })
        .ok_or_else(|| {
            ApiError::BadRequest(
                "the Idempotency-Key header must be 1 to 255 visible ASCII characters".to_string(),
            )
        })?;
    Ok(Some(key.to_string()))
}

/// The answer to a retried submission: the job the key was first used for.
fn replay(state: &AppState, job: Job, config_hash: &str, key: &str) -> Result<Response, ApiError> {
    if job.config_hash != config_hash {
        return Err(ApiError::IdempotencyKeyReused(key.to_string()));
    }
    let mut response = with_location(StatusCode::ACCEPTED, view(state, job, false));
    response
        .headers_mut()
        .insert(IDEMPOTENT_REPLAYED, HeaderValue::from_static("true"));
    Ok(response)
}

/// Submits a simulation. The job is stored before the answer.
///
/// `202 Accepted` with `Location` for a new job. With an `Idempotency-Key` header, a retry
/// answers the first job again (header `Idempotent-Replayed: true`). A configuration already
/// computed under the same model version answers `200 OK` with that job and `reused: true`.
#[utoipa::path(
    post,
    path = "/api/v1/simulations",
    tag = "simulations",
    request_body(content = GearboxConfigSchema, description = "A gearbox configuration"),
    params(("Idempotency-Key" = Option<String>, Header, min_length = 1, max_length = 255,
        pattern = r"^[!-~]([ -~]{0,253}[!-~])?$",
        description = "Client-chosen key making retries safe: 1-255 visible ASCII \
            characters (spaces inside allowed)")),
    security((), ("bearer" = [])),
    responses(
        (status = ACCEPTED, description = "Queued", body = Simulation,
            headers(("Location" = String, description = "The job"))),
        (status = OK, description = "Already computed: the stored job", body = Simulation,
            headers(("Location" = String, description = "The job"))),
        (status = BAD_REQUEST, description = "Not JSON", body = Problem,
            content_type = "application/problem+json"),
        (status = UNAUTHORIZED, description = "Token missing or wrong", body = Problem,
            content_type = "application/problem+json"),
        (status = PAYLOAD_TOO_LARGE, description = "Body too large", body = Problem,
            content_type = "application/problem+json"),
        (status = UNPROCESSABLE_ENTITY, description = "Invalid configuration (every problem \
            listed with its field path), a run estimated above the server's compute budget \
            (the fields that drive the cost), or an idempotency key reused with another \
            configuration", body = Problem, content_type = "application/problem+json"),
        (status = TOO_MANY_REQUESTS, description = "Queue full", body = Problem,
            content_type = "application/problem+json",
            headers(("Retry-After" = u64, description = "Seconds to wait"))),
    )
)]
async fn submit(
    State(state): State<AppState>,
    _auth: Authorized,
    headers: HeaderMap,
    GearboxBody(gearbox): GearboxBody,
) -> Result<Response, ApiError> {
    let key = idempotency_key(&headers)?;
    check_output_size(&gearbox, state.settings.max_output_samples)?;
    crate::budget::check(&gearbox.config().simulation, state.settings.job_budget)?;
    let config = serde_json::to_string(&gearbox).map_err(ApiError::internal)?;
    let config_hash = jobs::config_hash(model::MODEL_VERSION, &config);
    if let Some(key) = &key {
        if let Some(job) = state.store.find_by_key(key).await? {
            return replay(&state, job, &config_hash, key);
        }
    }
    if let Some(job) = state.store.find_succeeded(&config_hash).await? {
        return Ok(with_location(StatusCode::OK, view(&state, job, true)));
    }
    let admission = state.admission.lock().await;
    // The same computation already queued or running (and no key of its own asked for a job
    // of its own): join it. Under the admission lock, so that identical submissions
    // arriving together make one job.
    if key.is_none() {
        if let Some(job) = state.store.find_live(&config_hash).await? {
            return Ok(with_location(StatusCode::ACCEPTED, view(&state, job, true)));
        }
    }
    let queued = state.store.count(Status::Queued).await?;
    let capacity = state.settings.queue_capacity;
    if queued >= capacity as u64 {
        return Err(ApiError::QueueFull {
            capacity,
            retry_after_s: state.runner.next_free_s(),
        });
    }
    let new = NewJob {
        id: jobs::new_id().map_err(|e| ApiError::internal(e.to_string()))?,
        config,
        config_hash: config_hash.clone(),
        model_version: model::MODEL_VERSION.to_string(),
        idempotency_key: key.clone(),
    };
    let inserted = state.store.insert(new).await?;
    drop(admission);
    match inserted {
        Inserted::Created(job) => {
            tracing::info!(job = %job.id, "simulation queued");
            state.runner.job_queued();
            Ok(with_location(
                StatusCode::ACCEPTED,
                view(&state, job, false),
            ))
        }
        Inserted::KeyTaken => {
            // A concurrent retry with the same key won the race.
            let key = key.unwrap_or_default();
            let job = state
                .store
                .find_by_key(&key)
                .await?
                .ok_or_else(|| ApiError::internal("idempotency key vanished"))?;
            replay(&state, job, &config_hash, &key)
        }
    }
}

/// The service's own limit on the size of a result (the model allows far more).
fn check_output_size(gearbox: &model::Gearbox, max_samples: u64) -> Result<(), ApiError> {
    let sim = &gearbox.config().simulation;
    let samples = sim.output_samples();
    if samples > max_samples as f64 {
        return Err(ApiError::Validation(vec![
            model::FieldError::new(
                "simulation.duration_s",
                format!(
                    "(duration_s - discard_s) x sample_rate_hz gives {samples:.0} samples per \
                 channel; this server records at most {max_samples} (shorten the run or \
                 lower simulation.sample_rate_hz)"
                ),
            )
            .allowing(model::ranges::Allowed::at_most(
                sim.discard_s + max_samples as f64 / sim.sample_rate_hz,
                "s",
            )),
        ]));
    }
    Ok(())
}

/// Recent jobs, newest first. Needs a token when the server has tokens: the list would
/// otherwise hand out every id, and through them every configuration and result (reading
/// one run by its id stays open, for share links).
#[utoipa::path(
    get,
    path = "/api/v1/simulations",
    tag = "simulations",
    params(ListQuery),
    security((), ("bearer" = [])),
    responses(
        (status = OK, description = "Recent jobs", body = SimulationList),
        (status = BAD_REQUEST, description = "Bad limit", body = Problem,
            content_type = "application/problem+json"),
        (status = UNAUTHORIZED, description = "Token missing or wrong", body = Problem,
            content_type = "application/problem+json"),
    )
)]
async fn list(
    State(state): State<AppState>,
    _auth: Authorized,
    query: Result<Query<ListQuery>, QueryRejection>,
) -> Result<Json<SimulationList>, ApiError> {
    let Query(query) = query?;
    let limit = query.limit.unwrap_or(20);
    if !(1..=100).contains(&limit) {
        return Err(ApiError::BadParameters(vec![
            model::FieldError::new("limit", format!("must be from 1 to 100, got {limit}"))
                .allowing(model::ranges::Allowed {
                    integer: true,
                    ..model::ranges::Allowed::between(1.0, 100.0, "")
                }),
        ]));
    }
    let jobs = state.store.list(limit).await?;
    Ok(Json(SimulationList {
        simulations: jobs.into_iter().map(|j| view(&state, j, false)).collect(),
    }))
}

/// The state of a job: status, progress, timestamps, error, links, and its configuration.
#[utoipa::path(
    get,
    path = "/api/v1/simulations/{id}",
    tag = "simulations",
    params(("id" = String, Path, description = "Job id")),
    responses(
        (status = OK, description = "The job", body = Simulation),
        (status = NOT_FOUND, description = "No such job", body = Problem,
            content_type = "application/problem+json"),
    )
)]
async fn get_simulation(
    State(state): State<AppState>,
    Path(id): Path<String>,
) -> Result<Json<Simulation>, ApiError> {
    let job = find(&state, &id).await?;
    let config = state.store.config(&id).await?;
    let mut sim = view(&state, job, false);
    // Stored as validated JSON by the submission; a row that somehow is not JSON is left out
    // rather than failing the whole view.
    sim.config = config.and_then(|c| serde_json::from_str(&c).ok());
    Ok(Json(sim))
}

/// Cancels a queued or running job (a cancelled job stays cancelled; asking again is fine).
#[utoipa::path(
    post,
    path = "/api/v1/simulations/{id}/cancel",
    tag = "simulations",
    params(("id" = String, Path, description = "Job id")),
    security((), ("bearer" = [])),
    responses(
        (status = OK, description = "Cancelled", body = Simulation),
        (status = UNAUTHORIZED, description = "Token missing or wrong", body = Problem,
            content_type = "application/problem+json"),
        (status = NOT_FOUND, description = "No such job", body = Problem,
            content_type = "application/problem+json"),
        (status = CONFLICT, description = "Already succeeded or failed", body = Problem,
            content_type = "application/problem+json"),
        (status = SERVICE_UNAVAILABLE, description = "The job changed state meanwhile; \
            try again", body = Problem, content_type = "application/problem+json"),
    )
)]
async fn cancel(
    State(state): State<AppState>,
    _auth: Authorized,
    Path(id): Path<String>,
) -> Result<Json<Simulation>, ApiError> {
    let job = find(&state, &id).await?;
    if matches!(job.status, Status::Queued | Status::Running) && state.store.cancel(&id).await? {
        state.runner.cancel(&id);
        tracing::info!(job = %id, "simulation cancelled on request");
    }
    // Read again: the job may also have finished meanwhile.
    let job = find(&state, &id).await?;
    match job.status {
        Status::Cancelled => Ok(Json(view(&state, job, false))),
        Status::Succeeded | Status::Failed | Status::Expired => Err(ApiError::Conflict(format!(
            "the simulation has {}; it can no longer be cancelled",
            job.status.as_str()
        ))),
        Status::Queued | Status::Running => Err(ApiError::Unavailable(
            "the job changed state meanwhile; try again".to_string(),
        )),
    }
}
