//! `GET /r/{id}` and `GET /s/{id}`: the share pages of a result and of a study. Both are the
//! web page's `index.html`; the page reads the id from its address and loads the result or
//! the study through the API.

use crate::app::AppState;
use crate::error::ApiError;
use crate::error::Problem;
use crate::jobs;
use axum::extract::{Path, State};
use axum::http::{HeaderValue, StatusCode, header};
use axum::response::{IntoResponse, Response};
use utoipa_axum::router::OpenApiRouter;
use utoipa_axum::routes;

/// Routes of this resource.
pub fn router() -> OpenApiRouter<AppState> {
    OpenApiRouter::new()
        .routes(routes!(share_page))
        .routes(routes!(study_page))
}

/// The share page of a job: the web page, which loads the job's result through the API.
/// Status 404 (still the page) when no job has this id.
#[utoipa::path(
    get,
    path = "/r/{id}",
    tag = "simulations",
    params(("id" = String, Path, description = "Job id")),
    responses(
        (status = OK, description = "The page", body = String, content_type = "text/html"),
        (status = NOT_FOUND, description = "No such job (still the page, `text/html`), or \
            the page is not installed (a problem)", content(
                (String = "text/html"),
                (Problem = "application/problem+json"),
            )),
    )
)]
async fn share_page(
    State(state): State<AppState>,
    Path(id): Path<String>,
) -> Result<Response, ApiError> {
    let html = index_html(&state, &format!("/api/v1/simulations/{id}/result")).await?;
    let known = jobs::is_valid_id(&id) && state.store.get(&id).await?.is_some();
    Ok(page(html, known))
}

/// The share page of a study: the web page, which opens the study's view (its maps, filling
/// in while members run) through the API. Status 404 (still the page) when no study has
/// this id.
#[utoipa::path(
    get,
    path = "/s/{id}",
    tag = "studies",
    params(("id" = String, Path, description = "Study id")),
    responses(
        (status = OK, description = "The page", body = String, content_type = "text/html"),
        (status = NOT_FOUND, description = "No such study (still the page, `text/html`), or \
            the page is not installed (a problem)", content(
                (String = "text/html"),
                (Problem = "application/problem+json"),
            )),
    )
)]
async fn study_page(
    State(state): State<AppState>,
    Path(id): Path<String>,
) -> Result<Response, ApiError> {
    let html = index_html(&state, &format!("/api/v1/studies/{id}")).await?;
    let known = jobs::is_valid_id(&id) && state.store.study(&id).await?.is_some();
    Ok(page(html, known))
}

/// The page's `index.html`, or a 404 problem naming the missing file and where the data
/// itself is (`api`).
async fn index_html(state: &AppState, api: &str) -> Result<Vec<u8>, ApiError> {
    let index = state.settings.web_dir.join("index.html");
    match tokio::fs::read(&index).await {
        Ok(html) => Ok(html),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Err(ApiError::NotFound(format!(
            "the web page is not installed: {} does not exist (see --web-dir / \
             RATTLE_WEB_DIR); the data is at {api}",
            index.display()
        ))),
        Err(e) => Err(ApiError::internal(e)),
    }
}

/// The page as HTML, 200 when its id is known, else 404.
fn page(html: Vec<u8>, known: bool) -> Response {
    let status = if known {
        StatusCode::OK
    } else {
        StatusCode::NOT_FOUND
    };
    let mut response = (status, html).into_response();
    response.headers_mut().insert(
        header::CONTENT_TYPE,
        HeaderValue::from_static("text/html; charset=utf-8"),
    );
    response
}
