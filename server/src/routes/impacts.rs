//! The impact log of a succeeded job, as JSON or CSV (`GET .../impacts`).
//!
//! The log is a file of the run's artifacts (`impacts.json`, `artifacts::impacts`), so it
//! lives and is evicted with the Parquet files and is computed again with them. Files written
//! before the log was recorded are computed again on first request (the data must come out
//! bit-identical, as after an eviction); a result stored as one document by an earlier
//! version has no log (`410`).

use crate::app::AppState;
use crate::artifacts::{IMPACTS, impacts};
use crate::error::{ApiError, Problem};
use crate::routes::results::{IMMUTABLE, artifact, blocking, recompute, summary_gz};
use axum::extract::rejection::QueryRejection;
use axum::extract::{Path, Query, State};
use axum::http::{HeaderMap, header};
use axum::response::{IntoResponse, Response};
use serde::Deserialize;
use std::collections::HashMap;
use std::path::PathBuf;
use utoipa::IntoParams;
use utoipa_axum::router::OpenApiRouter;
use utoipa_axum::routes;

/// Routes of this resource.
pub fn router() -> OpenApiRouter<AppState> {
    OpenApiRouter::new().routes(routes!(impacts))
}

/// Query of the impact log.
#[derive(Debug, Deserialize, IntoParams)]
#[into_params(parameter_in = Query)]
#[allow(
    dead_code,
    reason = "describes the query for OpenAPI; parsed by hand to name every bad value"
)]
struct ImpactsParams {
    /// `json` (default) or `csv`; without it, `Accept: text/csv` chooses CSV.
    #[param(value_type = Option<String>, pattern = "^(json|csv)$")]
    format: Option<String>,
}

/// Whether the answer is CSV: `format`, else the `Accept` header.
fn wants_csv(raw: &HashMap<String, String>, headers: &HeaderMap) -> Result<bool, ApiError> {
    let mut errors = super::unknown_parameters(raw, "the impact log", &["format"]);
    let format = super::choice(raw, "format", &["json", "csv"]).map_err(|e| errors.push(e));
    let csv = match format {
        Ok(Some(f)) => f == "csv",
        Err(()) => false,
        Ok(None) => headers
            .get_all(header::ACCEPT)
            .iter()
            .filter_map(|v| v.to_str().ok())
            .flat_map(|v| v.split(','))
            .any(|item| {
                item.split(';')
                    .next()
                    .is_some_and(|t| t.trim().eq_ignore_ascii_case("text/csv"))
            }),
    };
    if errors.is_empty() {
        Ok(csv)
    } else {
        Err(ApiError::BadParameters(errors))
    }
}

/// The path of the run's impact log, computing the run again when its files predate it.
async fn log_file(state: &AppState, id: &str) -> Result<PathBuf, ApiError> {
    let path = artifact(state, id, IMPACTS).await?;
    if path.is_file() {
        return Ok(path);
    }
    let no_log = || {
        ApiError::Gone(format!(
            "simulation {id} was stored by an earlier version of the service, which did not \
             record impacts; run its configuration again for an impact log"
        ))
    };
    if state.store.legacy_result(id).await?.is_some() {
        return Err(no_log());
    }
    let summary = summary_gz(state, id).await?;
    {
        let _one_at_a_time = state.restoring.lock().await;
        if !path.is_file() {
            recompute(state, id, summary).await?;
        }
    }
    if path.is_file() {
        Ok(path)
    } else {
        Err(no_log())
    }
}

/// The impact log: every impact the metrics counted (time from the start of the record,
/// gear, flank, approach velocity, energy, smallest film, largest film load, time below the
/// impact level), in time order.
///
/// JSON by default: `{"count": n, "impacts": [{"time_s", "gear", "flank",
/// "approach_velocity_m_s", "energy_j", "min_film_m", "peak_load_n", "duration_s",
/// "truncated"}, ...]}`. CSV with `format=csv` or `Accept: text/csv`: a header line with
/// these names, one line per impact.
#[utoipa::path(
    get,
    path = "/api/v1/simulations/{id}/impacts",
    tag = "results",
    params(("id" = String, Path, description = "Job id"), ImpactsParams),
    responses(
        (status = OK, description = "The impact log as JSON (`{count, impacts}`) or CSV \
            (`text/csv`)", content(
                (Object = "application/json"),
                (String = "text/csv"),
            )),
        (status = BAD_REQUEST, description = "A bad parameter", body = Problem,
            content_type = "application/problem+json"),
        (status = NOT_FOUND, description = "No such job", body = Problem,
            content_type = "application/problem+json"),
        (status = CONFLICT, description = "Not succeeded (yet)", body = Problem,
            content_type = "application/problem+json"),
        (status = GONE, description = "Deleted by retention, or stored without a log",
            body = Problem, content_type = "application/problem+json"),
    )
)]
async fn impacts(
    State(state): State<AppState>,
    Path(id): Path<String>,
    query: Result<Query<HashMap<String, String>>, QueryRejection>,
    headers: HeaderMap,
) -> Result<Response, ApiError> {
    let Query(raw) = query?;
    let csv = wants_csv(&raw, &headers)?;
    let path = log_file(&state, &id).await?;
    if !csv {
        let bytes = blocking(move || std::fs::read(&path).map_err(ApiError::internal)).await?;
        return Ok((
            [
                (header::CONTENT_TYPE, "application/json".to_string()),
                (header::CACHE_CONTROL, IMMUTABLE.to_string()),
                (header::VARY, "accept".to_string()),
            ],
            bytes,
        )
            .into_response());
    }
    let text = blocking(move || {
        impacts::read_file(&path)
            .map(|log| impacts::to_csv(&log))
            .map_err(ApiError::internal)
    })
    .await?;
    Ok((
        [
            (header::CONTENT_TYPE, "text/csv; charset=utf-8".to_string()),
            (
                header::CONTENT_DISPOSITION,
                format!("attachment; filename=\"rattle-{id}-impacts.csv\""),
            ),
            (header::CACHE_CONTROL, IMMUTABLE.to_string()),
            (header::VARY, "accept".to_string()),
        ],
        text,
    )
        .into_response())
}
