//! What every request must be before a handler sees it, and what the page is.
//!
//! - Request targets longer than [`MAX_URI_BYTES`]: `414`.
//! - A `POST` body must be `application/json` (`415` otherwise, also for a body without a
//!   `Content-Type`), not content-encoded (`415`), at most `--max-body-bytes` (`413`), and
//!   arrive whole within `--body-timeout` (`408`). The body is read here, so every route
//!   that takes one gets these rules. Requiring `application/json` also means a browser
//!   cannot be made to submit from a foreign page: a cross-site form or a "simple" `fetch`
//!   can only send `text/plain`, form or multipart bodies, and a JSON one needs a CORS
//!   preflight this server never grants.
//! - The page ([`page`]): only its own files (`index.html`, top-level stylesheets and
//!   images, `js/*.js`, `vendor/*`), never `package.json`, `vendor.mjs` or `node_modules`;
//!   and the security headers of [`SECURITY_HEADERS`] on every answer.

use crate::app::AppState;
use crate::error::ApiError;
use axum::body::Body;
use axum::extract::{Request, State};
use axum::http::{HeaderValue, Method, StatusCode, header};
use axum::middleware::Next;
use axum::response::{IntoResponse, Response};
use tower_http::services::ServeDir;

/// Longest request target (path and query) answered, bytes.
pub const MAX_URI_BYTES: usize = 8 * 1024;

/// The headers every answer carries (unless the handler set its own). The policy fits what
/// the page loads: its own scripts (modules), stylesheets and data (the API), styles set
/// from scripts (uPlot sets element styles through the CSSOM, which `style-src 'self'`
/// allows) and the `data:` favicon; no inline script, no frames, no foreign origin.
pub const SECURITY_HEADERS: [(&str, &str); 3] = [
    (
        "content-security-policy",
        "default-src 'self'; script-src 'self'; style-src 'self'; img-src 'self' data: blob:; \
         connect-src 'self'; object-src 'none'; base-uri 'none'; form-action 'self'; \
         frame-ancestors 'none'",
    ),
    ("x-frame-options", "DENY"),
    // Share links carry the run's id: never send them on to another site.
    ("referrer-policy", "no-referrer"),
];

/// The middleware: checks the request target and reads the body of a `POST` (see the module
/// documentation).
pub async fn guard(State(state): State<AppState>, request: Request, next: Next) -> Response {
    match admit(&state, request).await {
        Ok(request) => next.run(request).await,
        Err(e) => e.into_response(),
    }
}

async fn admit(state: &AppState, request: Request) -> Result<Request, ApiError> {
    let target = request
        .uri()
        .path_and_query()
        .map_or(0, |p| p.as_str().len());
    if target > MAX_URI_BYTES {
        return Err(ApiError::UriTooLong {
            limit: MAX_URI_BYTES,
        });
    }
    if !matches!(
        *request.method(),
        Method::POST | Method::PUT | Method::PATCH
    ) {
        return Ok(request);
    }
    let headers = request.headers();
    if let Some(coding) = headers.get(header::CONTENT_ENCODING) {
        if !coding.as_bytes().eq_ignore_ascii_case(b"identity") {
            return Err(ApiError::UnsupportedMediaType(format!(
                "the body must not be content-encoded (got Content-Encoding {}); send it \
                 uncompressed",
                String::from_utf8_lossy(coding.as_bytes())
            )));
        }
    }
    let length = headers
        .get(header::CONTENT_LENGTH)
        .and_then(|v| v.to_str().ok()?.trim().parse::<u64>().ok());
    let has_body = match length {
        Some(n) => n > 0,
        None => headers.contains_key(header::TRANSFER_ENCODING),
    };
    match headers.get(header::CONTENT_TYPE) {
        Some(kind) if is_json(kind) => {}
        Some(kind) => {
            return Err(ApiError::UnsupportedMediaType(format!(
                "the body must be application/json, got Content-Type {}",
                String::from_utf8_lossy(kind.as_bytes())
            )));
        }
        None if has_body => {
            return Err(ApiError::UnsupportedMediaType(
                "the body must be application/json; the request has no Content-Type".into(),
            ));
        }
        None => {}
    }
    let limit = state.settings.max_body_bytes;
    if length.is_some_and(|n| n > limit as u64) {
        return Err(ApiError::PayloadTooLarge { limit });
    }
    let (parts, body) = request.into_parts();
    let timeout = state.settings.body_timeout;
    let bytes = match tokio::time::timeout(timeout, axum::body::to_bytes(body, limit)).await {
        Err(_) => return Err(ApiError::RequestTimeout(timeout)),
        Ok(Err(e)) if is_length_limit(&e) => return Err(ApiError::PayloadTooLarge { limit }),
        Ok(Err(e)) => {
            return Err(ApiError::BadRequest(format!(
                "the request body could not be read: {e}"
            )));
        }
        Ok(Ok(bytes)) => bytes,
    };
    Ok(Request::from_parts(parts, Body::from(bytes)))
}

/// `application/json`, with parameters (`; charset=utf-8`) or not.
fn is_json(kind: &HeaderValue) -> bool {
    let essence = kind.to_str().unwrap_or_default().split(';').next();
    essence.is_some_and(|e| e.trim().eq_ignore_ascii_case("application/json"))
}

fn is_length_limit(e: &axum::Error) -> bool {
    let mut source: Option<&(dyn std::error::Error + 'static)> = Some(e);
    while let Some(s) = source {
        if s.is::<http_body_util::LengthLimitError>() {
            return true;
        }
        source = s.source();
    }
    false
}

/// Whether `path` is one of the page's own files: `/`, top-level `.html`, `.css`, `.svg`,
/// `.png`, `.ico`, scripts under `/js/` and the copied dependencies under `/vendor/`.
pub fn is_page_file(path: &str) -> bool {
    let name_ok = |name: &str| {
        !name.is_empty()
            && !name.starts_with('.')
            && name
                .bytes()
                .all(|b| b.is_ascii_alphanumeric() || matches!(b, b'-' | b'_' | b'.'))
    };
    let ext = |name: &str, allowed: &[&str]| {
        name.rsplit_once('.')
            .is_some_and(|(_, e)| allowed.contains(&e))
    };
    match path.trim_start_matches('/').split_once('/') {
        None => {
            let name = path.trim_start_matches('/');
            name.is_empty() || name_ok(name) && ext(name, &["html", "css", "svg", "png", "ico"])
        }
        Some(("js", name)) => name_ok(name) && ext(name, &["js"]),
        Some(("vendor", name)) => name_ok(name),
        Some(_) => false,
    }
}

/// The page's files from `--web-dir`; anything else is a `404` problem.
pub async fn page(State(state): State<AppState>, request: Request) -> Response {
    if !is_page_file(request.uri().path()) {
        return ApiError::NotFound("no such page or resource".to_string()).into_response();
    }
    let served = ServeDir::new(&state.settings.web_dir)
        .try_call(request)
        .await
        .map(|r| r.map(Body::new));
    match served {
        Ok(r) if r.status() == StatusCode::NOT_FOUND => {
            ApiError::NotFound("no such page or resource".to_string()).into_response()
        }
        Ok(r) if r.status() == StatusCode::METHOD_NOT_ALLOWED => {
            ApiError::MethodNotAllowed.into_response()
        }
        Ok(r) => r,
        Err(e) => ApiError::internal(e).into_response(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_the_pages_own_files() {
        for ok in [
            "/",
            "/index.html",
            "/style.css",
            "/js/app.js",
            "/vendor/uPlot.esm.js",
            "/vendor/uPlot.min.css",
        ] {
            assert!(is_page_file(ok), "{ok}");
        }
        for no in [
            "/package.json",
            "/package-lock.json",
            "/vendor.mjs",
            "/node_modules/uplot/package.json",
            "/js/../package.json",
            "/js/.hidden.js",
            "/js/sub/x.js",
            "/.git/config",
            "/tests/browser.spec.js",
        ] {
            assert!(!is_page_file(no), "{no}");
        }
    }
}
