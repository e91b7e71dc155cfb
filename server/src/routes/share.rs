//! `GET /r/{id}`: the share page of a result. It is the web page's `index.html`; the page
//! reads the id from its address and loads the result through the API.

use crate::app::AppState;
use crate::error::ApiError;
use crate::jobs;
use axum::Router;
use axum::extract::{Path, State};
use axum::http::{HeaderValue, StatusCode, header};
use axum::response::{IntoResponse, Response};
use axum::routing::get;

/// Routes of this resource (an HTML page, so not part of the OpenAPI document).
pub fn router() -> Router<AppState> {
    Router::new().route("/r/{id}", get(share_page))
}

/// The page, with status 404 when no job has this id (the page then shows its own message).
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
