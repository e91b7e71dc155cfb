//! HTTP routes, one module per resource, each with its own `router()`. The API routes are
//! collected with their OpenAPI descriptions (utoipa), so `/api/openapi.json` always lists
//! exactly what is served (the page at `/` aside).

pub mod audio;
pub mod health;
pub mod impacts;
pub mod modal;
pub mod reference;
pub mod results;
pub mod share;
pub mod simulations;
pub mod studies;

use crate::app::AppState;
use crate::edge;
use crate::error::ApiError;
use crate::openapi;
use axum::extract::DefaultBodyLimit;
use axum::http::{HeaderValue, header};
use axum::response::{IntoResponse, Response};
use axum::{Extension, Router};
use std::sync::Arc;
use tower_http::compression::CompressionLayer;
use tower_http::compression::predicate::{DefaultPredicate, NotForContentType, Predicate};
use tower_http::set_header::SetResponseHeaderLayer;
use tower_http::trace::TraceLayer;
use utoipa_axum::router::OpenApiRouter;

/// The API routes with their OpenAPI document.
pub fn api() -> OpenApiRouter<AppState> {
    OpenApiRouter::with_openapi(openapi::base())
        .merge(reference::router())
        .merge(modal::router())
        .merge(simulations::router())
        .merge(studies::router())
        .merge(results::router())
        .merge(impacts::router())
        .merge(audio::router())
        .merge(health::router())
        .merge(share::router())
        .routes(utoipa_axum::routes!(openapi_json))
}

/// This document (OpenAPI 3.1).
#[utoipa::path(
    get,
    path = "/api/openapi.json",
    tag = "service",
    responses((status = OK, description = "The OpenAPI document", body = Object))
)]
async fn openapi_json(Extension(spec): Extension<OpenApiJson>) -> Response {
    (
        [(header::CONTENT_TYPE, "application/json")],
        spec.0.as_ref().clone(),
    )
        .into_response()
}

/// The OpenAPI document, serialised once.
#[derive(Debug, Clone)]
struct OpenApiJson(Arc<String>);

/// The whole service: API, OpenAPI document, share page and the static web page.
pub fn router(state: AppState) -> Router {
    let (api, mut spec) = api().split_for_parts();
    openapi::add_edge_responses(&mut spec);
    let spec = OpenApiJson(Arc::new(spec.to_json().unwrap_or_else(|e| {
        tracing::error!(error = %e, "cannot serialise the OpenAPI document");
        String::from("{}")
    })));
    let mut router = api
        .layer(Extension(spec))
        .method_not_allowed_fallback(|| async { ApiError::MethodNotAllowed })
        .fallback(edge::page)
        .layer(axum::middleware::from_fn_with_state(
            state.clone(),
            edge::guard,
        ))
        .layer(DefaultBodyLimit::max(state.settings.max_body_bytes))
        .layer(SetResponseHeaderLayer::if_not_present(
            header::X_CONTENT_TYPE_OPTIONS,
            HeaderValue::from_static("nosniff"),
        ));
    for (name, value) in edge::SECURITY_HEADERS {
        router = router.layer(SetResponseHeaderLayer::if_not_present(
            header::HeaderName::from_static(name),
            HeaderValue::from_static(value),
        ));
    }
    router
        // Small dynamic answers only: stored results come compressed already (summary,
        // Parquet) or are compressed where they are written (CSV), off the async threads.
        .layer(
            CompressionLayer::new().compress_when(
                DefaultPredicate::new()
                    .and(NotForContentType::const_new("text/csv"))
                    .and(NotForContentType::const_new(
                        crate::artifacts::PARQUET_MEDIA_TYPE,
                    ))
                    .and(NotForContentType::const_new("application/octet-stream"))
                    .and(NotForContentType::const_new("audio/")),
            ),
        )
        .layer(TraceLayer::new_for_http())
        .with_state(state)
}
