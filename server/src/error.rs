//! The one error type of the HTTP API. Every error answers `application/problem+json`
//! (RFC 9457) in the same shape; internal causes are logged, never sent to the client.

use axum::extract::rejection::{BytesRejection, PathRejection, QueryRejection};
use axum::http::{HeaderValue, StatusCode, header};
use axum::response::{IntoResponse, Response};
use model::{FieldError, ValidationErrors};
use serde::Serialize;
use utoipa::ToSchema;

/// Media type of every error body.
pub const PROBLEM_JSON: &str = "application/problem+json";

/// Everything a request can fail with.
#[derive(Debug, thiserror::Error)]
pub enum ApiError {
    /// The body is not JSON at all (status 400).
    #[error("the request body is not valid JSON")]
    MalformedJson(FieldError),
    /// The configuration does not describe a valid gearbox (status 422), every problem listed.
    #[error("the configuration is invalid")]
    Validation(Vec<FieldError>),
    /// A query parameter or header is wrong (status 400).
    #[error("{0}")]
    BadRequest(String),
    /// Query parameters are wrong (status 400), each named with its value and allowed range.
    #[error("the request has {} bad parameter{}", .0.len(), if .0.len() == 1 { "" } else { "s" })]
    BadParameters(Vec<FieldError>),
    /// The resource does not exist (status 404).
    #[error("{0}")]
    NotFound(String),
    /// The resource existed and is gone for good (status 410).
    #[error("{0}")]
    Gone(String),
    /// The request conflicts with the state of the resource (status 409).
    #[error("{0}")]
    Conflict(String),
    /// An `Idempotency-Key` was reused with another configuration (status 422).
    #[error("the Idempotency-Key {0:?} was already used with a different configuration")]
    IdempotencyKeyReused(String),
    /// The body is larger than allowed (status 413).
    #[error("the request body is larger than the limit of {limit} bytes")]
    PayloadTooLarge {
        /// The limit, bytes.
        limit: usize,
    },
    /// The configuration would need more computation than this server allows a job
    /// (status 422): the fields that drive the cost, each with its value.
    #[error("{detail}")]
    OverBudget {
        /// The estimate against the budget.
        detail: String,
        /// The fields that drive the cost.
        errors: Vec<FieldError>,
    },
    /// The body is not `application/json`, or is content-encoded (status 415).
    #[error("{0}")]
    UnsupportedMediaType(String),
    /// The body did not arrive within the body timeout (status 408).
    #[error("the request body did not arrive within {}", humantime::format_duration(*.0))]
    RequestTimeout(std::time::Duration),
    /// The request target is longer than allowed (status 414).
    #[error("the request target is longer than the limit of {limit} bytes")]
    UriTooLong {
        /// The limit, bytes.
        limit: usize,
    },
    /// The job queue is full (status 429 with `Retry-After`).
    #[error("the simulation queue is full ({capacity} jobs waiting); retry later")]
    QueueFull {
        /// The queue capacity.
        capacity: usize,
        /// Suggested wait, s.
        retry_after_s: u64,
    },
    /// No or a wrong bearer token (status 401).
    #[error("this operation needs an `Authorization: Bearer <token>` header with a valid token")]
    Unauthorized,
    /// The route exists but not with this method (status 405).
    #[error("method not allowed on this resource")]
    MethodNotAllowed,
    /// The operation is not offered by this build (status 501).
    #[error("{0}")]
    NotImplemented(String),
    /// The service cannot answer right now (status 503).
    #[error("{0}")]
    Unavailable(String),
    /// A bug or an infrastructure failure (status 500); the cause is logged only.
    #[error("internal error")]
    Internal(#[source] Box<dyn std::error::Error + Send + Sync>),
}

/// The JSON body of every error (RFC 9457 problem details).
#[derive(Debug, Serialize, ToSchema)]
pub struct Problem {
    /// A URI naming the kind of problem, e.g. `urn:rattle:problem:validation`.
    #[serde(rename = "type")]
    pub kind: String,
    /// Short summary of the kind of problem.
    pub title: String,
    /// The HTTP status code.
    pub status: u16,
    /// What went wrong in this case.
    pub detail: String,
    /// For validation problems: every offending field with its path and what is wrong
    /// (an empty `field` means the document as a whole).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub errors: Option<Vec<FieldErrorDoc>>,
}

/// One problem of a configuration or a request.
#[derive(Debug, Serialize, ToSchema)]
#[schema(as = FieldError)]
pub struct FieldErrorDoc {
    /// Path of the offending field, e.g. `gear_pairs.3rd.backlash_um`.
    pub field: String,
    /// What is wrong, with the value and the allowed range.
    pub message: String,
    /// The allowed range or values in machine-readable form, where they are fixed (by the
    /// range table, the server's limits or the stored run); absent for relations between
    /// fields, which the message states.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub allowed: Option<AllowedDoc>,
}

/// What a refused field allows (`model::ranges::Allowed`): a range or a list of values.
#[derive(Debug, Serialize, ToSchema)]
#[schema(as = Allowed)]
pub struct AllowedDoc {
    /// Smallest value allowed (excluded when `min_exclusive`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub min: Option<f64>,
    /// Whether `min` itself is refused (absent: allowed).
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub min_exclusive: bool,
    /// Largest value allowed.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max: Option<f64>,
    /// Whether only whole numbers are allowed (absent: any number).
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub integer: bool,
    /// Unit of `min` and `max`; `entries` or `characters` where they bound a list's or a
    /// name's length.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub unit: Option<String>,
    /// The values allowed, when the field is a choice.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub one_of: Option<Vec<String>>,
}

impl From<FieldError> for FieldErrorDoc {
    fn from(e: FieldError) -> Self {
        FieldErrorDoc {
            field: e.field,
            message: e.message,
            allowed: e.allowed.map(|a| AllowedDoc {
                min: a.min,
                min_exclusive: a.min_exclusive,
                max: a.max,
                integer: a.integer,
                unit: a.unit,
                one_of: a.one_of,
            }),
        }
    }
}

impl ApiError {
    /// The status code of this error.
    pub fn status(&self) -> StatusCode {
        match self {
            ApiError::MalformedJson(_) | ApiError::BadRequest(_) | ApiError::BadParameters(_) => {
                StatusCode::BAD_REQUEST
            }
            ApiError::Gone(_) => StatusCode::GONE,
            ApiError::Validation(_)
            | ApiError::IdempotencyKeyReused(_)
            | ApiError::OverBudget { .. } => StatusCode::UNPROCESSABLE_ENTITY,
            ApiError::UnsupportedMediaType(_) => StatusCode::UNSUPPORTED_MEDIA_TYPE,
            ApiError::RequestTimeout(_) => StatusCode::REQUEST_TIMEOUT,
            ApiError::UriTooLong { .. } => StatusCode::URI_TOO_LONG,
            ApiError::NotFound(_) => StatusCode::NOT_FOUND,
            ApiError::Conflict(_) => StatusCode::CONFLICT,
            ApiError::PayloadTooLarge { .. } => StatusCode::PAYLOAD_TOO_LARGE,
            ApiError::QueueFull { .. } => StatusCode::TOO_MANY_REQUESTS,
            ApiError::Unauthorized => StatusCode::UNAUTHORIZED,
            ApiError::MethodNotAllowed => StatusCode::METHOD_NOT_ALLOWED,
            ApiError::NotImplemented(_) => StatusCode::NOT_IMPLEMENTED,
            ApiError::Unavailable(_) => StatusCode::SERVICE_UNAVAILABLE,
            ApiError::Internal(_) => StatusCode::INTERNAL_SERVER_ERROR,
        }
    }

    fn kind(&self) -> &'static str {
        match self {
            ApiError::MalformedJson(_) => "malformed-json",
            ApiError::Validation(_) => "validation",
            ApiError::BadRequest(_) => "bad-request",
            ApiError::BadParameters(_) => "bad-parameter",
            ApiError::Gone(_) => "gone",
            ApiError::NotFound(_) => "not-found",
            ApiError::Conflict(_) => "conflict",
            ApiError::IdempotencyKeyReused(_) => "idempotency-key-reused",
            ApiError::PayloadTooLarge { .. } => "payload-too-large",
            ApiError::OverBudget { .. } => "over-budget",
            ApiError::UnsupportedMediaType(_) => "unsupported-media-type",
            ApiError::RequestTimeout(_) => "request-timeout",
            ApiError::UriTooLong { .. } => "uri-too-long",
            ApiError::QueueFull { .. } => "queue-full",
            ApiError::Unauthorized => "unauthorized",
            ApiError::MethodNotAllowed => "method-not-allowed",
            ApiError::NotImplemented(_) => "not-implemented",
            ApiError::Unavailable(_) => "unavailable",
            ApiError::Internal(_) => "internal",
        }
    }

    /// Wraps an internal failure (logged, answered as a bare 500).
    pub fn internal(e: impl Into<Box<dyn std::error::Error + Send + Sync>>) -> ApiError {
        ApiError::Internal(e.into())
    }

    /// The problem document of this error.
    pub fn problem(&self) -> Problem {
        let status = self.status();
        let detail = match self {
            ApiError::Validation(errors) => format!(
                "the configuration has {} problem{}",
                errors.len(),
                if errors.len() == 1 { "" } else { "s" }
            ),
            ApiError::MalformedJson(e) => {
                format!("the request body is not valid JSON: {}", e.message)
            }
            other => other.to_string(),
        };
        let errors = match self {
            ApiError::Validation(errors)
            | ApiError::BadParameters(errors)
            | ApiError::OverBudget { errors, .. } => {
                Some(errors.iter().cloned().map(FieldErrorDoc::from).collect())
            }
            ApiError::MalformedJson(e) => Some(vec![e.clone().into()]),
            ApiError::IdempotencyKeyReused(_) => Some(vec![
                FieldError::new(
                    "Idempotency-Key",
                    "was already used with a different configuration; use a new key",
                )
                .into(),
            ]),
            _ => None,
        };
        Problem {
            kind: format!("urn:rattle:problem:{}", self.kind()),
            title: status.canonical_reason().unwrap_or("Error").to_string(),
            status: status.as_u16(),
            detail,
            errors,
        }
    }
}

impl IntoResponse for ApiError {
    fn into_response(self) -> Response {
        if let ApiError::Internal(cause) = &self {
            tracing::error!(error = %cause, source = ?cause.source(), "internal error");
        }
        let status = self.status();
        let body = serde_json::to_vec(&self.problem()).unwrap_or_default();
        let mut response = (status, body).into_response();
        let headers = response.headers_mut();
        headers.insert(header::CONTENT_TYPE, HeaderValue::from_static(PROBLEM_JSON));
        match self {
            ApiError::QueueFull { retry_after_s, .. } => {
                headers.insert(header::RETRY_AFTER, HeaderValue::from(retry_after_s));
            }
            ApiError::UnsupportedMediaType(_) => {
                headers.insert("accept-post", HeaderValue::from_static("application/json"));
            }
            ApiError::Unauthorized => {
                headers.insert(
                    header::WWW_AUTHENTICATE,
                    HeaderValue::from_static("Bearer realm=\"rattle\""),
                );
            }
            _ => {}
        }
        response
    }
}

impl From<ValidationErrors> for ApiError {
    fn from(errors: ValidationErrors) -> Self {
        ApiError::Validation(errors.0)
    }
}

impl From<sqlx::Error> for ApiError {
    fn from(e: sqlx::Error) -> Self {
        ApiError::internal(e)
    }
}

impl ApiError {
    /// The error for a body that could not be read; `limit` is the configured body limit.
    pub fn from_body_rejection(rejection: BytesRejection, limit: usize) -> ApiError {
        if rejection.status() == StatusCode::PAYLOAD_TOO_LARGE {
            ApiError::PayloadTooLarge { limit }
        } else {
            ApiError::BadRequest(rejection.body_text())
        }
    }
}

impl From<QueryRejection> for ApiError {
    fn from(rejection: QueryRejection) -> Self {
        ApiError::BadRequest(rejection.body_text())
    }
}

impl From<PathRejection> for ApiError {
    fn from(rejection: PathRejection) -> Self {
        ApiError::BadRequest(rejection.body_text())
    }
}
