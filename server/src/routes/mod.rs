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

/// The query parameters of `raw` that are not in `allowed`, each named as not a parameter of
/// `what` with the ones it has (in name order, so that the answer does not depend on the
/// map's order). Shared by every endpoint that parses its query by hand.
pub(crate) fn unknown_parameters(
    raw: &std::collections::HashMap<String, String>,
    what: &str,
    allowed: &[&str],
) -> Vec<model::FieldError> {
    let has = match allowed {
        [one] => format!("the parameter is {one}"),
        [rest @ .., last] => format!("the parameters are {} and {last}", rest.join(", ")),
        [] => "it has none".to_string(),
    };
    let mut keys: Vec<&String> = raw
        .keys()
        .filter(|k| !allowed.contains(&k.as_str()))
        .collect();
    keys.sort();
    keys.into_iter()
        .map(|k| model::FieldError::new(k.clone(), format!("is not a parameter of {what}; {has}")))
        .collect()
}

/// The value of query parameter `key`, one of `choices` (`None` when it is absent), or the
/// error that names it, its value and the choices.
pub(crate) fn choice(
    raw: &std::collections::HashMap<String, String>,
    key: &str,
    choices: &[&'static str],
) -> Result<Option<&'static str>, model::FieldError> {
    let Some(v) = raw.get(key) else {
        return Ok(None);
    };
    choices
        .iter()
        .find(|c| **c == v.as_str())
        .map(|c| Some(*c))
        .ok_or_else(|| {
            model::FieldError::new(
                key.to_string(),
                format!("must be one of {}, got {v:?}", choices.join(", ")),
            )
            .allowing(model::ranges::Allowed::one_of(choices))
        })
}
