//! `GET /r/{id}`: the share page of a result. It is the web page's `index.html`; the page
//! reads the id from its address and loads the result through the API.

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
    OpenApiRouter::new().routes(routes!(share_page))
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
    let index = state.settings.web_dir.join("index.html");
    let html = match tokio::fs::read(&index).await {
        Ok(html) => html,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            return Err(ApiError::NotFound(format!(
                "the web page is not installed: {} does not exist (see --web-dir / \
                 RATTLE_WEB_DIR); the result is at /api/v1/simulations/{id}/result",
                index.display()
            )));
        }
        Err(e) => return Err(ApiError::internal(e)),
    };
    let known = jobs::is_valid_id(&id) && state.store.get(&id).await?.is_some();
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
    Ok(response)
}
