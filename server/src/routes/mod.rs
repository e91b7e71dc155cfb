//! HTTP routes, one module per resource, each with its own `router()`. The API routes are
//! collected with their OpenAPI descriptions (utoipa), so `/api/openapi.json` always lists
//! exactly what is served.

pub mod health;
pub mod modal;
pub mod reference;
pub mod share;
pub mod simulations;

use crate::app::AppState;
use crate::error::ApiError;
use crate::openapi;
use axum::Router;
use axum::extract::DefaultBodyLimit;
use axum::http::{HeaderValue, header};
use axum::routing::get;
use std::sync::Arc;
use tower_http::compression::CompressionLayer;
use tower_http::services::ServeDir;
use tower_http::set_header::SetResponseHeaderLayer;
use tower_http::trace::TraceLayer;
use utoipa_axum::router::OpenApiRouter;

/// The API routes with their OpenAPI document.
pub fn api() -> OpenApiRouter<AppState> {
    OpenApiRouter::with_openapi(openapi::base())
        .merge(reference::router())
        .merge(modal::router())
        .merge(simulations::router())
        .merge(health::router())
}

/// The whole service: API, OpenAPI document, share page and the static web page.
pub fn router(state: AppState) -> Router {
    let (api, spec) = api().split_for_parts();
    let spec = Arc::new(spec);
    let web = ServeDir::new(&state.settings.web_dir).not_found_service(axum::routing::any(
        || async { ApiError::NotFound("no such page or resource".to_string()) },
    ));
    api.route(
        "/api/openapi.json",
        get(move || {
            let spec = spec.clone();
            async move { axum::Json(spec.as_ref().clone()) }
        }),
    )
    .merge(share::router())
    .method_not_allowed_fallback(|| async { ApiError::MethodNotAllowed })
    .fallback_service(web)
    .layer(DefaultBodyLimit::max(state.settings.max_body_bytes))
    .layer(SetResponseHeaderLayer::if_not_present(
        header::X_CONTENT_TYPE_OPTIONS,
        HeaderValue::from_static("nosniff"),
    ))
    .layer(CompressionLayer::new())
    .layer(TraceLayer::new_for_http())
    .with_state(state)
}
