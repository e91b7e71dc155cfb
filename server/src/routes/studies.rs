//! Studies (issue 11): a grid or a Monte Carlo sample of one gearbox, run as simulation jobs
//! and reduced by the model crate (`model::study`).

use crate::app::AppState;
use crate::auth::Authorized;
use crate::error::{ApiError, Problem};
use crate::jobs::Status;
use crate::jobs::studies::{NewMember, StoredMember};
use crate::routes::results::summary_gz;
use axum::Json;
use axum::body::Bytes;
use axum::extract::rejection::QueryRejection;
use axum::extract::{Path, Query, State};
use axum::http::{HeaderValue, StatusCode, header};
use axum::response::{IntoResponse, Response};
use model::FieldError;
use model::metrics::Metrics;
use model::study::{Criterion, StudyError, StudySpec, StudySummary, margins, summarize};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use utoipa::{IntoParams, ToSchema};
use utoipa_axum::router::OpenApiRouter;
use utoipa_axum::routes;

/// Routes of this resource.
pub fn router() -> OpenApiRouter<AppState> {
    OpenApiRouter::new()
        .routes(routes!(submit))
        .routes(routes!(presets))
        .routes(routes!(get_study))
        .routes(routes!(cancel))
}

/// One member of a study.
#[derive(Debug, Serialize, ToSchema)]
pub struct StudyMember {
    /// Position in the study.
    pub index: i64,
    /// Parameter path -> value.
    pub parameters: BTreeMap<String, f64>,
    /// Its simulation's status.
    pub status: Status,
    /// Its simulation (open it at `/r/{simulation_id}` like any run).
    pub simulation_id: String,
    /// Its metrics (shaped as a simulation's), once succeeded.
    #[schema(value_type = Option<Object>)]
    pub metrics: Option<Metrics>,
}

/// The gate: criteria and the members that fail them.
#[derive(Debug, Serialize, ToSchema)]
pub struct Gate {
    /// The criteria (`METRIC OP VALUE`), each failing a member when it holds.
    pub criteria: Vec<String>,
    /// Whether every member is done and none fails.
    pub passed: bool,
    /// Members that fail a criterion: index and the criteria they fail, with the values.
    pub failures: Vec<GateFailure>,
}

/// A member failing the gate.
#[derive(Debug, Serialize, ToSchema)]
pub struct GateFailure {
    /// Its index.
    pub index: i64,
    /// The criteria it fails, with its values.
    pub failed: Vec<String>,
}

/// A study.
#[derive(Debug, Serialize, ToSchema)]
pub struct Study {
    /// Random id (the study's share link is `/s/{id}` on the page).
    pub id: String,
    /// Its name.
    pub name: String,
    /// `queued` (no member started), `running`, `succeeded` (every member), `failed` (every
    /// member done, some failed) or `cancelled`.
    pub status: String,
    /// Members done (succeeded, failed or cancelled) and in all.
    pub progress: Progress,
    /// Submission time, ms since the epoch.
    pub created_at: i64,
    /// The members.
    pub members: Vec<StudyMember>,
    /// What the model makes of the members done so far (`model::study::summarize`).
    #[schema(value_type = Object)]
    pub summary: StudySummary,
    /// The gate, when `fail_if` was asked for.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub gate: Option<Gate>,
    /// The request.
    #[schema(value_type = Object)]
    pub spec: StudySpec,
}

/// Members done and in all.
#[derive(Debug, Serialize, ToSchema)]
pub struct Progress {
    /// Members done.
    pub done: usize,
    /// Members in all.
    pub total: usize,
}

/// Query of a study.
#[derive(Debug, Deserialize, IntoParams)]
#[into_params(parameter_in = Query)]
pub struct StudyQuery {
    /// Gate criteria, `;`-separated (`total_rattle_power_w > 0.05; gears.3rd.rattles == 1`):
    /// the answer's `gate` says which members fail them.
    #[param(
        pattern = "^ *[^\\s;]+ +(<|<=|>|>=|==|!=) +[-+]?([0-9]{1,15}(\\.[0-9]{0,15})?|\\.[0-9]{1,15})([eE][-+]?[0-9]{1,2})? *(; *[^\\s;]+ +(<|<=|>|>=|==|!=) +[-+]?([0-9]{1,15}(\\.[0-9]{0,15})?|\\.[0-9]{1,15})([eE][-+]?[0-9]{1,2})? *)*$"
    )]
    pub fail_if: Option<String>,
}

fn problem_of(e: StudyError) -> ApiError {
    match e {
        StudyError::Spec(errors) => ApiError::Validation(errors),
        StudyError::TooManyMembers { members, limit } => {
            ApiError::Validation(vec![FieldError::new(
                "parameters",
                format!(
                    "the study has {members} members; this server runs at most {limit} per study \
                 (fewer values or samples)"
                ),
            )])
        }
        StudyError::InvalidMembers(bad) => ApiError::Validation(
            bad.iter()
                .flat_map(|m| {
                    let values: Vec<String> = m
                        .parameters
                        .iter()
                        .map(|(p, v)| format!("{p} = {v}"))
                        .collect();
                    m.errors.iter().map(move |e| {
                        FieldError::new(
                            format!("members[{}].{}", m.index, e.field),
                            format!("with {}: {}", values.join(", "), e.message),
                        )
                    })
                })
                .take(100)
                .collect(),
        ),
    }
}

/// Submits a study: every member is validated, then the study and its members (each a
/// simulation job, or an earlier job of the same configuration) are stored before the
/// answer.
#[utoipa::path(
    post,
    path = "/api/v1/studies",
    tag = "studies",
    request_body(content = crate::openapi::StudyRequestSchema, description = "A study: `kind` \
        (`grid` or `monte_carlo`), `name`, `base` (a gearbox configuration), `parameters` (each \
        a `path` with `values` or `start`/`stop`/`count`, or a `distribution`), for Monte \
        Carlo `samples`, `seed`, `sampling`"),
    security((), ("bearer" = [])),
    responses(
        (status = ACCEPTED, description = "Stored; members queued", body = Study,
            headers(("Location" = String, description = "The study"))),
        (status = BAD_REQUEST, description = "Not JSON, or not a study", body = Problem,
            content_type = "application/problem+json"),
        (status = UNAUTHORIZED, description = "Token missing or wrong", body = Problem,
            content_type = "application/problem+json"),
        (status = UNPROCESSABLE_ENTITY, description = "The study or a member is invalid \
            (members named with their parameter values and field paths), or too many members",
            body = Problem, content_type = "application/problem+json"),
    )
)]
async fn submit(
    State(state): State<AppState>,
    _auth: Authorized,
    body: Bytes,
) -> Result<Response, ApiError> {
    let text = std::str::from_utf8(&body)
        .map_err(|e| ApiError::BadRequest(format!("the body is not UTF-8 text ({e})")))?;
    if serde_json::from_str::<serde::de::IgnoredAny>(text).is_ok() {
        crate::gearbox_body::require_object(text)?;
    }
    let de = &mut serde_json::Deserializer::from_str(text);
    let spec: StudySpec = serde_path_to_error::deserialize(de).map_err(|e| {
        let path = e.path().to_string();
        ApiError::Validation(vec![FieldError::new(
            if path == "." { String::new() } else { path },
            e.into_inner().to_string(),
        )])
    })?;
    let limit = state.settings.max_study_members;
    let budget = state.settings.job_budget;
    let (spec, members, margins_json, news) = tokio::task::spawn_blocking(move || {
        let members = spec.members(limit).map_err(problem_of)?;
        for (i, m) in members.iter().enumerate() {
            crate::budget::check(&m.gearbox.config().simulation, budget).map_err(|e| match e {
                ApiError::OverBudget { detail, errors } => ApiError::OverBudget {
                    detail: format!("member {i}: {detail}"),
                    errors: errors
                        .into_iter()
                        .map(|e| FieldError::new(format!("members[{i}].{}", e.field), e.message))
                        .collect(),
                },
                other => other,
            })?;
        }
        let margins = serde_json::to_string(&margins(&members)).map_err(ApiError::internal)?;
        let news = members
            .iter()
            .map(|m| {
                Ok(NewMember {
                    parameters: serde_json::to_string(&m.parameters).map_err(ApiError::internal)?,
                    config: serde_json::to_string(&m.gearbox).map_err(ApiError::internal)?,
                })
            })
            .collect::<Result<Vec<_>, ApiError>>()?;
        Ok::<_, ApiError>((spec, members.len(), margins, news))
    })
    .await
    .map_err(ApiError::internal)??;
    let spec_json = serde_json::to_string(&spec).map_err(ApiError::internal)?;
    let kind = match spec {
        StudySpec::Grid { .. } => "grid",
        StudySpec::MonteCarlo { .. } => "monte_carlo",
    };
    let inserted = state
        .store
        .insert_study(spec.name(), kind, &spec_json, &margins_json, &news)
        .await?;
    tracing::info!(study = %inserted.id, members, queued = inserted.queued,
        reused = inserted.reused, "study stored");
    for _ in 0..inserted.queued.min(64) {
        state.runner.job_queued();
    }
    let view = view(&state, &inserted.id, None).await?;
    let mut response = (StatusCode::ACCEPTED, Json(view)).into_response();
    if let Ok(location) = HeaderValue::from_str(&format!("/api/v1/studies/{}", inserted.id)) {
        response.headers_mut().insert(header::LOCATION, location);
    }
    Ok(response)
}

/// The metrics of a succeeded member, from its summary (kept in the study table after the
/// first read).
async fn member_metrics(
    state: &AppState,
    study: &str,
    m: &StoredMember,
) -> Result<Option<Metrics>, ApiError> {
    if let Some(json) = &m.metrics {
        return Ok(Some(
            serde_json::from_str(json).map_err(ApiError::internal)?,
        ));
    }
    if m.status != Status::Succeeded {
        return Ok(None);
    }
    let gz = summary_gz(state, &m.simulation_id).await?;
    let metrics = tokio::task::spawn_blocking(move || {
        let json = crate::artifacts::gunzip(&gz).map_err(ApiError::internal)?;
        let doc: serde_json::Value = serde_json::from_slice(&json).map_err(ApiError::internal)?;
        serde_json::from_value::<Metrics>(doc["metrics"].clone()).map_err(ApiError::internal)
    })
    .await
    .map_err(ApiError::internal)??;
    let json = serde_json::to_string(&metrics).map_err(ApiError::internal)?;
    state
        .store
        .set_member_metrics(study, m.index, &json)
        .await?;
    Ok(Some(metrics))
}

/// The stored study with this id, or a 404 naming it.
async fn find_study(
    state: &AppState,
    id: &str,
) -> Result<crate::jobs::studies::StoredStudy, ApiError> {
    let not_found = || ApiError::NotFound(format!("no study with id {id:?}"));
    if !crate::jobs::is_valid_id(id) {
        return Err(not_found());
    }
    state.store.study(id).await?.ok_or_else(not_found)
}

async fn view(state: &AppState, id: &str, fail_if: Option<&str>) -> Result<Study, ApiError> {
    let study = find_study(state, id).await?;
    let criteria: Vec<Criterion> = match fail_if {
        None => Vec::new(),
        Some(text) => text
            .split(';')
            .map(str::trim)
            .filter(|c| !c.is_empty())
            .map(|c| {
                c.parse::<Criterion>().map_err(|m| {
                    ApiError::BadParameters(vec![FieldError::new(
                        "fail_if",
                        format!("{m}, got {c:?}"),
                    )])
                })
            })
            .collect::<Result<_, _>>()?,
    };
    let spec: StudySpec = serde_json::from_str(&study.spec).map_err(ApiError::internal)?;
    let margins: Vec<BTreeMap<model::MeshId, Option<f64>>> =
        serde_json::from_str(&study.margins).map_err(ApiError::internal)?;
    let stored = state.store.study_members(id).await?;
    let mut members = Vec::with_capacity(stored.len());
    for m in &stored {
        members.push(StudyMember {
            index: m.index,
            parameters: serde_json::from_str(&m.parameters).map_err(ApiError::internal)?,
            status: m.status,
            simulation_id: m.simulation_id.clone(),
            metrics: member_metrics(state, id, m).await?,
        });
    }
    let parameters: Vec<_> = members.iter().map(|m| m.parameters.clone()).collect();
    let metrics: Vec<Option<Metrics>> = members.iter().map(|m| m.metrics.clone()).collect();
    let summary = summarize(&spec, &parameters, &metrics, &margins);
    let finished = |s: Status| s.is_final();
    let done = members.iter().filter(|m| finished(m.status)).count();
    let status = if study.cancelled && done < members.len()
        || members.iter().any(|m| m.status == Status::Cancelled)
    {
        "cancelled"
    } else if done < members.len() {
        if members.iter().any(|m| m.status != Status::Queued) {
            "running"
        } else {
            "queued"
        }
    } else if members.iter().all(|m| m.status == Status::Succeeded) {
        "succeeded"
    } else {
        "failed"
    };
    let gate = (!criteria.is_empty())
        .then(|| {
            let mut failures = Vec::new();
            for m in &members {
                let Some(metrics) = &m.metrics else { continue };
                let mut failed = Vec::new();
                for c in &criteria {
                    let value = c.value_in(metrics).map_err(|message| {
                        ApiError::BadParameters(vec![FieldError::new("fail_if", message)])
                    })?;
                    if c.fails(metrics).unwrap_or(false) {
                        failed.push(format!("{c} (value {value})"));
                    }
                }
                if !failed.is_empty() {
                    failures.push(GateFailure {
                        index: m.index,
                        failed,
                    });
                }
            }
            Ok::<_, ApiError>(Gate {
                criteria: criteria.iter().map(ToString::to_string).collect(),
                passed: status == "succeeded" && failures.is_empty(),
                failures,
            })
        })
        .transpose()?;
    Ok(Study {
        id: study.id,
        name: study.name,
        status: status.to_string(),
        progress: Progress {
            done,
            total: members.len(),
        },
        created_at: study.created_at,
        members,
        summary,
        gate,
        spec,
    })
}

/// Study templates: the idle-rattle test conditions of SAE J2555 (cold, intermediate and
/// hot oil; idle speed low and high; with and without accessory load) and production
/// scatter, each a study on the reference gearbox to edit and submit.
#[utoipa::path(
    get,
    path = "/api/v1/studies/presets",
    tag = "studies",
    responses((status = OK, description = "The templates (name, description, spec)",
        body = [Object])),
)]
async fn presets() -> Json<Vec<model::study::Preset>> {
    Json(model::study::presets())
}

/// A study: status, progress, members (each with its simulation and metrics) and the model's
/// summary of the members done so far; with `fail_if`, the gate.
#[utoipa::path(
    get,
    path = "/api/v1/studies/{id}",
    tag = "studies",
    params(("id" = String, Path, description = "Study id"), StudyQuery),
    responses(
        (status = OK, description = "The study", body = Study),
        (status = BAD_REQUEST, description = "A bad fail_if criterion", body = Problem,
            content_type = "application/problem+json"),
        (status = NOT_FOUND, description = "No such study", body = Problem,
            content_type = "application/problem+json"),
    )
)]
async fn get_study(
    State(state): State<AppState>,
    Path(id): Path<String>,
    query: Result<Query<StudyQuery>, QueryRejection>,
) -> Result<Json<Study>, ApiError> {
    let Query(query) = query?;
    Ok(Json(view(&state, &id, query.fail_if.as_deref()).await?))
}

/// Cancels a study: its members not yet started are cancelled (running members finish).
#[utoipa::path(
    post,
    path = "/api/v1/studies/{id}/cancel",
    tag = "studies",
    params(("id" = String, Path, description = "Study id")),
    security((), ("bearer" = [])),
    responses(
        (status = OK, description = "Cancelled", body = Study),
        (status = UNAUTHORIZED, description = "Token missing or wrong", body = Problem,
            content_type = "application/problem+json"),
        (status = NOT_FOUND, description = "No such study", body = Problem,
            content_type = "application/problem+json"),
    )
)]
async fn cancel(
    State(state): State<AppState>,
    _auth: Authorized,
    Path(id): Path<String>,
) -> Result<Json<Study>, ApiError> {
    find_study(&state, &id).await?;
    let cancelled = state.store.cancel_study(&id).await?;
    tracing::info!(study = %id, cancelled, "study cancelled");
    Ok(Json(view(&state, &id, None).await?))
}
