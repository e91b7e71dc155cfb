//! A channel of a succeeded job as sound (`GET .../audio.wav`): see [`crate::audio`] for what
//! is rendered and how.

use crate::app::AppState;
use crate::artifacts::TIME_HISTORIES;
use crate::artifacts::columns::TableFile;
use crate::audio::{self, RATES_HZ};
use crate::error::{ApiError, Problem};
use crate::routes::results::{IMMUTABLE, artifact, blocking};
use axum::extract::rejection::QueryRejection;
use axum::extract::{Path, Query, State};
use axum::http::{HeaderName, HeaderValue, header};
use axum::response::{IntoResponse, Response};
use model::FieldError;
use model::ranges::Allowed;
use serde::Deserialize;
use std::collections::HashMap;
use utoipa::IntoParams;
use utoipa_axum::router::OpenApiRouter;
use utoipa_axum::routes;

/// The proxy channel: the sum of every bearing force.
pub const HOUSING: &str = "housing";

/// Routes of this resource.
pub fn router() -> OpenApiRouter<AppState> {
    OpenApiRouter::new().routes(routes!(audio_wav))
}

/// Query of the audio endpoint.
#[derive(Debug, Deserialize, IntoParams)]
#[into_params(parameter_in = Query)]
#[allow(
    dead_code,
    reason = "describes the query for OpenAPI; parsed by hand to name every bad value"
)]
struct AudioParams {
    /// The channel: an acceleration (`accel_x1`, `accel_phi_3`, ...), a bearing force
    /// (`bearing_a_x`, ...) or `housing` (the sum of every bearing force).
    channel: String,
    /// A-weighting (IEC 61672-1) before normalising: `true` or `false` (default).
    a_weighting: Option<bool>,
    /// Audio rate, Hz: 48000 (default) or 44100.
    #[param(schema_with = audio_rates)]
    rate_hz: Option<u32>,
}

struct AudioQuery {
    channel: String,
    a_weighting: bool,
    rate_hz: u32,
}

fn parse(raw: &HashMap<String, String>) -> Result<AudioQuery, Vec<FieldError>> {
    let mut errors = Vec::new();
    let mut bad = |e: FieldError| errors.push(e);
    let allowed = ["channel", "a_weighting", "rate_hz"];
    for e in super::unknown_parameters(raw, "the audio", &allowed) {
        bad(e);
    }
    let channel = raw.get("channel").cloned().unwrap_or_default();
    if channel.is_empty() {
        bad(FieldError::new(
            "channel",
            "is required: an acceleration (accel_*), a bearing force (bearing_*) or housing",
        ));
    }
    let a_weighting = match raw.get("a_weighting").map(String::as_str) {
        None | Some("false") => false,
        Some("true") => true,
        Some(other) => {
            bad(FieldError::new(
                "a_weighting",
                format!("must be true or false, got {other:?}"),
            )
            .allowing(Allowed::one_of(["true", "false"])));
            false
        }
    };
    let rate_hz = match raw.get("rate_hz") {
        None => RATES_HZ[0],
        Some(text) => match text.trim().parse::<u32>() {
            Ok(r) if RATES_HZ.contains(&r) => r,
            _ => {
                bad(
                    FieldError::new("rate_hz", format!("must be 48000 or 44100, got {text:?}"))
                        .allowing(Allowed::one_of(RATES_HZ)),
                );
                RATES_HZ[0]
            }
        },
    };
    if errors.is_empty() {
        Ok(AudioQuery {
            channel,
            a_weighting,
            rate_hz,
        })
    } else {
        Err(errors)
    }
}

/// Whether a time-history channel can be listened to.
fn audible(name: &str) -> bool {
    name.starts_with("accel_") || name.starts_with("bearing_")
}

/// Reads the channel (or the sum of the bearing forces) and renders it.
fn render(path: &std::path::Path, q: &AudioQuery) -> Result<(audio::Rendered, String), ApiError> {
    let table = TableFile::open(path).map_err(ApiError::internal)?;
    let names = table.names();
    let allowed: Vec<&String> = names.iter().skip(1).filter(|n| audible(n)).collect();
    let columns: Vec<String> = if q.channel == HOUSING {
        allowed
            .iter()
            .filter(|n| n.starts_with("bearing_"))
            .map(|n| n.to_string())
            .collect()
    } else if allowed.iter().any(|n| **n == q.channel) {
        vec![q.channel.clone()]
    } else {
        let list: Vec<&str> = std::iter::once(HOUSING)
            .chain(allowed.iter().map(|n| n.as_str()))
            .collect();
        return Err(ApiError::BadParameters(vec![
            FieldError::new(
                "channel",
                format!(
                    "cannot be listened to: {:?}; the channels are {}",
                    q.channel,
                    list.join(", ")
                ),
            )
            .allowing(Allowed::one_of(list)),
        ]));
    };
    let unit = columns
        .first()
        .and_then(|c| table.unit(c))
        .unwrap_or_default();
    let axis = table.axis("time_s").map_err(ApiError::internal)?;
    let mut signal = vec![0.0; axis.count];
    let mut row = 0;
    table
        .for_each_batch(&columns, |cols| {
            let rows = cols.first().map_or(0, |c| c.len());
            for c in cols {
                for (s, v) in signal.iter_mut().skip(row).zip(c.iter()) {
                    *s += v;
                }
            }
            row += rows;
            true
        })
        .map_err(ApiError::internal)?;
    if axis.count < 2 || axis.last <= axis.first {
        return Err(ApiError::Conflict(
            "the record has fewer than two samples: nothing to listen to".into(),
        ));
    }
    let fs = (axis.count - 1) as f64 / (axis.last - axis.first);
    Ok((audio::render(&signal, fs, q.rate_hz, q.a_weighting), unit))
}

/// A channel as sound: a 16-bit mono PCM WAV at 48 kHz (or 44.1 kHz).
///
/// The channel's signal over the recorded window (the simulated duration less the
/// transient), mean removed, optionally A-weighted, resampled by Kaiser-windowed sinc
/// interpolation, faded over 10 ms at both ends, its largest sample at -1 dBFS, played at
/// real time. `housing` is the sum of every bearing force (every component in its shaft's
/// frame): a proxy without any transfer path to the housing surface or the air.
/// `X-Rattle-Full-Scale` gives the physical value of full scale in `X-Rattle-Unit`.
#[utoipa::path(
    get,
    path = "/api/v1/simulations/{id}/audio.wav",
    tag = "results",
    params(("id" = String, Path, description = "Job id"), AudioParams),
    responses(
        (status = OK, description = "`audio/wav`: RIFF WAVE, PCM 16-bit mono",
            body = String, content_type = "audio/wav"),
        (status = BAD_REQUEST, description = "A bad parameter, e.g. a channel that cannot \
            be listened to (the message lists those that can)", body = Problem,
            content_type = "application/problem+json"),
        (status = NOT_FOUND, description = "No such job", body = Problem,
            content_type = "application/problem+json"),
        (status = CONFLICT, description = "Not succeeded (yet)", body = Problem,
            content_type = "application/problem+json"),
    )
)]
async fn audio_wav(
    State(state): State<AppState>,
    Path(id): Path<String>,
    query: Result<Query<HashMap<String, String>>, QueryRejection>,
) -> Result<Response, ApiError> {
    let Query(raw) = query?;
    let q = parse(&raw).map_err(ApiError::BadParameters)?;
    let path = artifact(&state, &id, TIME_HISTORIES).await?;
    let channel = q.channel.clone();
    let (rendered, unit, wav) = blocking(move || {
        let (rendered, unit) = render(&path, &q)?;
        let wav = audio::wav_bytes(&rendered).map_err(ApiError::internal)?;
        Ok((rendered, unit, wav))
    })
    .await?;
    let mut response = (
        [
            (header::CONTENT_TYPE, "audio/wav".to_string()),
            (header::CACHE_CONTROL, IMMUTABLE.to_string()),
            (
                header::CONTENT_DISPOSITION,
                format!("inline; filename=\"rattle-{id}-{channel}.wav\""),
            ),
        ],
        wav,
    )
        .into_response();
    let h = response.headers_mut();
    for (name, value) in [
        ("x-rattle-channel", channel),
        ("x-rattle-unit", unit),
        ("x-rattle-full-scale", rendered.full_scale.to_string()),
    ] {
        if let Ok(v) = HeaderValue::from_str(&value) {
            h.insert(HeaderName::from_static(name), v);
        }
    }
    Ok(response)
}

/// The schema of `rate_hz`: the two rates the endpoint renders.
fn audio_rates() -> utoipa::openapi::Object {
    use utoipa::openapi::schema::{ObjectBuilder, SchemaType, Type};
    ObjectBuilder::new()
        .schema_type(SchemaType::new(Type::Integer))
        .enum_values(Some([48_000, 44_100]))
        .build()
}
