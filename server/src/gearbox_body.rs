//! The request body of a configuration: JSON, parsed and validated at the edge so that the
//! model only ever sees a valid [`Gearbox`].

use crate::app::AppState;
use crate::error::ApiError;
use axum::body::Bytes;
use axum::extract::{FromRequest, Request};
use model::{FieldError, Gearbox, GearboxConfig};

/// A validated gearbox from the request body.
///
/// Not JSON at all: 400 with the line and column. Not a gearbox configuration (a missing
/// field, a wrong type, a value out of range): 422 listing every problem with its field path.
#[derive(Debug)]
pub struct GearboxBody(pub Gearbox);

impl FromRequest<AppState> for GearboxBody {
    type Rejection = ApiError;

    async fn from_request(req: Request, state: &AppState) -> Result<Self, Self::Rejection> {
        let bytes = Bytes::from_request(req, state)
            .await
            .map_err(|r| ApiError::from_body_rejection(r, state.settings.max_body_bytes))?;
        parse(&bytes).map(GearboxBody)
    }
}

/// Parses and validates a configuration document.
pub fn parse(bytes: &[u8]) -> Result<Gearbox, ApiError> {
    let text = std::str::from_utf8(bytes).map_err(|e| {
        ApiError::MalformedJson(FieldError::new(
            String::new(),
            format!("the body is not UTF-8 text ({e})"),
        ))
    })?;
    if let Err(e) = serde_json::from_str::<serde::de::IgnoredAny>(text) {
        return Err(ApiError::MalformedJson(FieldError::new(
            String::new(),
            e.to_string(),
        )));
    }
    require_object(text)?;
    Ok(GearboxConfig::from_json(text)?.validate()?)
}

/// A well-formed JSON document that is not an object (an array, a number, ...) is refused as
/// such (422 naming the document), rather than read as a positional struct.
pub fn require_object(text: &str) -> Result<(), ApiError> {
    let first = text.trim_start().chars().next();
    if first == Some('{') {
        return Ok(());
    }
    let kind = match first {
        Some('[') => "an array",
        Some('"') => "a string",
        Some('t' | 'f') => "a boolean",
        Some('n') => "null",
        _ => "a number",
    };
    Err(ApiError::Validation(vec![FieldError::new(
        String::new(),
        format!("the document must be a JSON object, got {kind}"),
    )]))
}
