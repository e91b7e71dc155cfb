//! The result of a succeeded job: the summary, its channels on demand (full samples or a
//! min/max envelope of any window), and the bulk data as Parquet files and CSV.
//!
//! The summary is stored gzip-compressed and sent as it is to clients that accept gzip, and
//! so are the time-frequency maps, each compressed once when it is computed (`crate::maps`);
//! Parquet files are sent from disk as they are (doubles that hardly compress, written
//! uncompressed); CSV is written and, when accepted, gzip-compressed on a blocking thread. So no
//! answer of this module is compressed on the async threads.

use crate::app::AppState;
use crate::artifacts::columns::{self, ColumnsError};
use crate::artifacts::summary::{SIGNIFICANT_DIGITS, SPECTRUM_PREFIX, db, round_sig, vibration_of};
use crate::artifacts::{
    PARQUET_MEDIA_TYPE, RunData, SPECTRA, TIME_HISTORIES, Written, csv, gunzip, gzip,
};
use crate::error::{ApiError, Problem};
use crate::jobs::Status;
use crate::maps::MapCache;
use crate::openapi::SummarySchema;
use crate::routes::simulations::find;
use axum::body::Body;
use axum::extract::rejection::QueryRejection;
use axum::extract::{Path, Query, Request, State};
use axum::http::{HeaderMap, HeaderValue, header};
use axum::response::{IntoResponse, Response};
use model::FieldError;
use model::envelope::EnvelopeBuilder;
use model::ranges::Allowed;
use serde::Deserialize;
use serde_json::{Value, json};
use std::collections::HashMap;
use std::path::PathBuf;
use utoipa::IntoParams;
use utoipa_axum::router::OpenApiRouter;
use utoipa_axum::routes;

/// A result never changes once stored: caches may keep it.
pub const IMMUTABLE: &str = "public, max-age=31536000, immutable";
/// Most envelope buckets (or samples) a channel request may ask for.
pub const MAX_POINTS: u64 = 100_000;

/// Routes of this resource.
pub fn router() -> OpenApiRouter<AppState> {
    OpenApiRouter::new()
        .routes(routes!(result))
        .routes(routes!(channel))
        .routes(routes!(time_frequency))
        .routes(routes!(download))
}

/// Whether the request accepts a gzip-encoded answer.
pub(crate) fn accepts_gzip(headers: &HeaderMap) -> bool {
    headers
        .get_all(header::ACCEPT_ENCODING)
        .iter()
        .filter_map(|v| v.to_str().ok())
        .flat_map(|v| v.split(','))
        .any(|item| {
            let mut parts = item.split(';').map(str::trim);
            let coding = parts.next().unwrap_or_default();
            let refused = parts.any(|p| matches!(p.replace(' ', "").as_str(), "q=0" | "q=0.0"));
            (coding.eq_ignore_ascii_case("gzip") || coding == "*") && !refused
        })
}

pub(crate) async fn blocking<T: Send + 'static>(
    f: impl FnOnce() -> Result<T, ApiError> + Send + 'static,
) -> Result<T, ApiError> {
    tokio::task::spawn_blocking(f)
        .await
        .map_err(ApiError::internal)?
}

/// The gzip summary of a succeeded job; a result stored by an earlier version gets its
/// summary and files first (once: restoring is serialised, a second caller finds it done).
pub(crate) async fn summary_gz(state: &AppState, id: &str) -> Result<Vec<u8>, ApiError> {
    let job = find(state, id).await?;
    if let (Status::Expired, Some(why)) = (job.status, &job.error) {
        return Err(ApiError::Gone(why.clone()));
    }
    if job.status != Status::Succeeded {
        let why = match (&job.status, &job.error) {
            (Status::Failed, Some(e)) => format!("the simulation failed: {e}"),
            (status, _) => format!(
                "the simulation is {}; the result is there once it has succeeded",
                status.as_str()
            ),
        };
        return Err(ApiError::Conflict(why));
    }
    if let Some(gz) = state.store.summary(id).await? {
        return Ok(gz);
    }
    let _one_at_a_time = state.restoring.lock().await;
    if let Some(gz) = state.store.summary(id).await? {
        return Ok(gz);
    }
    let written = restore_legacy(state, id)
        .await?
        .ok_or_else(|| ApiError::internal(format!("result of succeeded job {id} missing")))?;
    state.store.add_legacy_summary(id, &written).await?;
    tracing::info!(job = %id, "result of an earlier version given its summary and files");
    Ok(written.summary_gz)
}

/// Writes the files of a result stored as one document by an earlier version; `None` when
/// the job has no such document.
async fn restore_legacy(state: &AppState, id: &str) -> Result<Option<Written>, ApiError> {
    let Some(body) = state.store.legacy_result(id).await? else {
        return Ok(None);
    };
    let (artifacts, id) = (state.artifacts.clone(), id.to_string());
    blocking(move || {
        let data = RunData::from_legacy_json(&body).map_err(ApiError::internal)?;
        artifacts.write(&id, &data).map_err(ApiError::internal)
    })
    .await
    .map(Some)
}

/// Computes a run again from its stored configuration and writes its files, if the data come
/// out bit-identical to those the summary describes (`data_sha256`).
pub(crate) async fn recompute(
    state: &AppState,
    id: &str,
    summary_gz: Vec<u8>,
) -> Result<(), ApiError> {
    let config = state
        .store
        .config(id)
        .await?
        .ok_or_else(|| ApiError::internal(format!("configuration of job {id} missing")))?;
    let (artifacts, owned_id) = (state.artifacts.clone(), id.to_string());
    let timeout = state.settings.job_timeout;
    let started = std::time::Instant::now();
    blocking(move || {
        let gone = |why: String| {
            ApiError::Gone(format!(
                "the sampled data of simulation {owned_id} were evicted from this server's \
                 cache and cannot be computed again identically ({why}); its summary stays"
            ))
        };
        let summary: Value =
            serde_json::from_slice(&gunzip(&summary_gz).map_err(ApiError::internal)?)
                .map_err(ApiError::internal)?;
        let expected = summary["data_sha256"]
            .as_str()
            .unwrap_or_default()
            .to_string();
        let gearbox = model::Gearbox::from_json(&config).map_err(|e| gone(e.to_string()))?;
        let deadline = std::time::Instant::now() + timeout;
        let result = model::simulate_with(&gearbox, |_| {
            if std::time::Instant::now() > deadline {
                std::ops::ControlFlow::Break(())
            } else {
                std::ops::ControlFlow::Continue(())
            }
        })
        .map_err(|e| gone(e.to_string()))?;
        let data = RunData::from_result(result).map_err(ApiError::internal)?;
        if data.data_sha256() != expected {
            let stored_by = summary["model_version"]
                .as_str()
                .unwrap_or("an unknown model");
            return Err(gone(format!(
                "it was computed by {stored_by}, and this build's model ({}) gives other data",
                model::MODEL_VERSION
            )));
        }
        artifacts
            .write(&owned_id, &data)
            .map_err(ApiError::internal)?;
        Ok(())
    })
    .await?;
    tracing::info!(job = %id, seconds = started.elapsed().as_secs_f64(), "files computed again");
    Ok(())
}

/// The path of a file of a succeeded job, restoring the run's files first when they are
/// not (or no longer) there.
pub(crate) async fn artifact(state: &AppState, id: &str, name: &str) -> Result<PathBuf, ApiError> {
    let summary = summary_gz(state, id).await?;
    if !state.artifacts.exists(id) {
        let _one_at_a_time = state.restoring.lock().await;
        if !state.artifacts.exists(id) && restore_legacy(state, id).await?.is_none() {
            recompute(state, id, summary).await?;
        }
    }
    state.artifacts.touch(id);
    Ok(state.artifacts.path(id, name))
}

/// The summary of the result: metrics, peaks, modes, geometry, solver counters, warnings,
/// the index of the channels, and spectra and time-frequency maps at plot resolution.
#[utoipa::path(
    get,
    path = "/api/v1/simulations/{id}/result",
    tag = "results",
    params(("id" = String, Path, description = "Job id")),
    responses(
        (status = OK, description = "The summary (gzip-encoded when accepted)",
            body = SummarySchema),
        (status = NOT_FOUND, description = "No such job", body = Problem,
            content_type = "application/problem+json"),
        (status = CONFLICT, description = "Not succeeded (yet)", body = Problem,
            content_type = "application/problem+json"),
    )
)]
async fn result(
    State(state): State<AppState>,
    Path(id): Path<String>,
    headers: HeaderMap,
) -> Result<Response, ApiError> {
    let gz = summary_gz(&state, &id).await?;
    gzip_json(gz, &headers).await
}

/// A stored gzip JSON document as the answer: sent as it is to a client that accepts gzip,
/// decompressed on a blocking thread for one that does not.
async fn gzip_json(gz: Vec<u8>, headers: &HeaderMap) -> Result<Response, ApiError> {
    let common = [
        (header::CONTENT_TYPE, "application/json"),
        (header::CACHE_CONTROL, IMMUTABLE),
        (header::VARY, "accept-encoding"),
    ];
    if accepts_gzip(headers) {
        return Ok((common, [(header::CONTENT_ENCODING, "gzip")], gz).into_response());
    }
    let json = blocking(move || gunzip(&gz).map_err(ApiError::internal)).await?;
    Ok((common, json).into_response())
}

/// Which table a channel name refers to.
struct ChannelRef {
    file: &'static str,
    column: String,
    /// A derived channel: the angle `column` about its mean rotation.
    about_mean_rotation: bool,
    axis: &'static str,
    from_key: &'static str,
    to_key: &'static str,
    unit: &'static str,
}

fn channel_ref(name: &str) -> ChannelRef {
    match name.strip_prefix(SPECTRUM_PREFIX) {
        Some(column) => ChannelRef {
            file: SPECTRA,
            column: column.to_string(),
            about_mean_rotation: false,
            axis: "frequency_hz",
            from_key: "from_hz",
            to_key: "to_hz",
            unit: "Hz",
        },
        None => ChannelRef {
            file: TIME_HISTORIES,
            column: vibration_of(name).unwrap_or(name).to_string(),
            about_mean_rotation: vibration_of(name).is_some(),
            axis: "time_s",
            from_key: "from_s",
            to_key: "to_s",
            unit: "s",
        },
    }
}

/// Query of the channel endpoint (documentation; parsed by hand to name every bad value).
#[derive(Debug, Deserialize, IntoParams)]
#[into_params(parameter_in = Query)]
#[allow(
    dead_code,
    reason = "describes the query for OpenAPI; parsed by `ChannelQuery`"
)]
struct ChannelParams {
    /// Window start, s (time histories; default: the first sample).
    from_s: Option<f64>,
    /// Window end, s (time histories; default: the last sample).
    to_s: Option<f64>,
    /// Window start, Hz (spectra; default: 0).
    from_hz: Option<f64>,
    /// Window end, Hz (spectra; default: the last bin).
    to_hz: Option<f64>,
    /// At most this many min/max buckets (1 to 100000): a window with more than
    /// `2 x points` samples is answered as an envelope; absent: every sample of the window.
    #[param(minimum = 1, maximum = 100_000)]
    points: Option<u64>,
    /// `json` (default), `f64` or `f32`: the values as little-endian floats.
    #[param(pattern = "^(json|f64|f32)$")]
    format: Option<String>,
}

/// The parsed query of the channel endpoint.
struct ChannelQuery {
    from: Option<f64>,
    to: Option<f64>,
    points: Option<u64>,
    format: Format,
}

#[derive(Clone, Copy, PartialEq)]
enum Format {
    Json,
    F64,
    F32,
}

fn parse_query(
    raw: &HashMap<String, String>,
    r: &ChannelRef,
) -> Result<ChannelQuery, Vec<FieldError>> {
    let mut errors = Vec::new();
    let mut bad = |e: FieldError| errors.push(e);
    let allowed = [r.from_key, r.to_key, "points", "format"];
    for e in super::unknown_parameters(raw, "this channel", &allowed) {
        bad(e);
    }
    let mut number = |key: &str| {
        let text = raw.get(key)?;
        match text.trim().parse::<f64>() {
            Ok(v) if v.is_finite() => Some(v),
            _ => {
                bad(FieldError::new(
                    key,
                    format!("must be a finite number in {}, got {text:?}", r.unit),
                ));
                None
            }
        }
    };
    let (from, to) = (number(r.from_key), number(r.to_key));
    let points = raw
        .get("points")
        .and_then(|text| match text.trim().parse::<u64>() {
            Ok(p) if (1..=MAX_POINTS).contains(&p) => Some(p),
            _ => {
                bad(FieldError::new(
                    "points",
                    format!("must be a whole number from 1 to {MAX_POINTS}, got {text:?}"),
                )
                .allowing(Allowed {
                    integer: true,
                    ..Allowed::between(1.0, MAX_POINTS as f64, "")
                }));
                None
            }
        });
    let format = match raw.get("format").map(String::as_str) {
        None | Some("json") => Format::Json,
        Some("f64") => Format::F64,
        Some("f32") => Format::F32,
        Some(other) => {
            bad(FieldError::new(
                "format",
                format!("must be one of json, f64, f32, got {other:?}"),
            )
            .allowing(Allowed::one_of(["json", "f64", "f32"])));
            Format::Json
        }
    };
    if errors.is_empty() {
        Ok(ChannelQuery {
            from,
            to,
            points,
            format,
        })
    } else {
        Err(errors)
    }
}

/// One channel of the result, in a window, as samples or as a min/max envelope.
///
/// Time histories by name (`x1`), spectra as `spectrum:` and the name (`spectrum:x1`); the
/// summary's `channels` lists them. The window is `from_s`..`to_s` (spectra:
/// `from_hz`..`to_hz`), both included, default the whole channel. With `points`, a window of
/// more than `2 x points` samples comes as `points` buckets of consecutive samples (bucket
/// `b` of `n` starts at sample `floor(b n / points)` of the window) with each bucket's exact
/// minimum and maximum; otherwise every sample. JSON by default; `format=f64` or `f32`
/// answers little-endian floats (samples, or min and max of each bucket in turn), described
/// by the `X-Rattle-*` headers.
#[utoipa::path(
    get,
    path = "/api/v1/simulations/{id}/channels/{name}",
    tag = "results",
    params(
        ("id" = String, Path, description = "Job id"),
        ("name" = String, Path, description = "Channel name, e.g. `x1` or `spectrum:x1`"),
        ChannelParams
    ),
    responses(
        (status = OK, description = "The window: JSON `{channel, unit, axis, envelope, \
            first_index, sample_count, ...}` with the axis values and `values` (samples) or \
            `min` and `max` (envelope); or, with `format=f64|f32`, the values as \
            little-endian floats (`application/octet-stream`, described by the `X-Rattle-*` \
            headers)", content(
                (Object = "application/json"),
                (String = "application/octet-stream"),
            )),
        (status = BAD_REQUEST, description = "A bad parameter (named, with its value and \
            allowed range)", body = Problem, content_type = "application/problem+json"),
        (status = NOT_FOUND, description = "No such job or channel", body = Problem,
            content_type = "application/problem+json"),
        (status = CONFLICT, description = "Not succeeded (yet)", body = Problem,
            content_type = "application/problem+json"),
    )
)]
async fn channel(
    State(state): State<AppState>,
    Path((id, name)): Path<(String, String)>,
    query: Result<Query<HashMap<String, String>>, QueryRejection>,
) -> Result<Response, ApiError> {
    let Query(raw) = query?;
    let r = channel_ref(&name);
    let q = parse_query(&raw, &r).map_err(ApiError::BadParameters)?;
    let path = artifact(&state, &id, r.file).await?;
    let answer = blocking(move || read_channel(&path, &name, &r, &q)).await?;
    Ok(answer)
}

/// Query of the time-frequency map.
#[derive(Debug, Deserialize, IntoParams)]
#[into_params(parameter_in = Query)]
#[allow(
    dead_code,
    reason = "describes the query for OpenAPI; parsed by hand to name every bad value"
)]
struct TimeFrequencyParams {
    /// `stft` (default): Hann short-time FFT on a linear grid; `morlet`: Morlet continuous
    /// wavelet transform on a logarithmic grid (as the paper's measured maps, Fig. 7).
    #[param(schema_with = map_transforms)]
    transform: Option<String>,
}

/// The transforms of the time-frequency map.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Transform {
    /// Hann short-time FFT on a linear grid (`model::analysis::fine_map`), the default.
    Stft,
    /// Morlet continuous wavelet transform on a logarithmic grid
    /// (`model::analysis::morlet_map`).
    Morlet,
}

impl Transform {
    /// Every transform, the default first.
    const ALL: [Transform; 2] = [Transform::Stft, Transform::Morlet];

    /// The name in the query (`transform=...`) and in the stored map's file name.
    fn as_str(self) -> &'static str {
        match self {
            Transform::Stft => "stft",
            Transform::Morlet => "morlet",
        }
    }
}

/// The schema of `transform`: its values, `stft` by default.
fn map_transforms() -> utoipa::openapi::Object {
    use utoipa::openapi::schema::{ObjectBuilder, SchemaType, Type};
    ObjectBuilder::new()
        .schema_type(SchemaType::new(Type::String))
        .enum_values(Some(Transform::ALL.map(Transform::as_str)))
        .default(Some(json!(Transform::ALL[0].as_str())))
        .build()
}

/// The transform a time-frequency query asks for, or every bad parameter named.
fn parse_transform(raw: &HashMap<String, String>) -> Result<Transform, Vec<FieldError>> {
    let mut errors = super::unknown_parameters(raw, "the time-frequency map", &["transform"]);
    let transform = super::choice(raw, "transform", &Transform::ALL.map(Transform::as_str))
        .unwrap_or_else(|e| {
            errors.push(e);
            None
        })
        .and_then(|name| Transform::ALL.into_iter().find(|t| t.as_str() == name))
        .unwrap_or(Transform::ALL[0]);
    if errors.is_empty() {
        Ok(transform)
    } else {
        Err(errors)
    }
}

/// The time-frequency map of one time-history channel, computed on demand by the model from
/// the stored samples, as levels in dB re the ISO 1683 reference of the channel's quantity
/// (`model::levels`; a unit without one: re 1 of the unit). `transform=stft` (default):
/// the fine grid (`model::analysis::fine_map`: Hann short-time FFT, frames of a quarter of
/// the record up to 512 samples, hop of an eighth of a frame, every bin up to the Nyquist
/// frequency, the spectra's range). `transform=morlet`: a Morlet continuous wavelet
/// transform (`model::analysis::morlet_map`: w0 = 16, 256 rows with equal ratios from
/// 50 Hz to the Nyquist frequency / 1.125, at most 256 time columns). The summary's
/// `time_frequency` holds the STFT maps on a coarse grid; these are too large for it (about
/// 37 000 and 65 000 cells a channel for the reference run). Each map is computed once and
/// then answered from its stored file, also after a restart (at most one computation per
/// core at a time; concurrent requests for one map share its computation); the header
/// `X-Rattle-Map` says which.
#[utoipa::path(
    get,
    path = "/api/v1/simulations/{id}/time-frequency/{name}",
    tag = "results",
    params(
        ("id" = String, Path, description = "Job id"),
        ("name" = String, Path, description = "Time-history channel, e.g. `accel_x1`"),
        TimeFrequencyParams
    ),
    responses(
        (status = OK, description = "The map: JSON `{channel, unit, method (the transform), \
            frequency_spacing, time_s, frequency_hz, level_db, max_level_db, reference, label, \
            reference_source, amplitude}` and the transform's settings (`stft`: `window_len`, \
            `hop`, `resolution_hz`; `morlet`: `omega0`, `min_frequency_hz`, \
            `max_frequency_hz`); `level_db[time][frequency]` in dB re `reference` (peak \
            amplitude: of each frame's Hann spectrum, or the largest wavelet magnitude in each \
            time column; 0.01 dB, null where it is zero); `time_s` from the first sample of \
            the record", body = Object,
            headers(("X-Rattle-Map" = String, description = "`computed` for this request, \
                or `stored`: the file of an earlier computation"))),
        (status = BAD_REQUEST, description = "A bad query parameter (named, with its value and \
            the allowed values), or a record too short for the map", body = Problem,
            content_type = "application/problem+json"),
        (status = NOT_FOUND, description = "No such job or channel", body = Problem,
            content_type = "application/problem+json"),
        (status = CONFLICT, description = "Not succeeded (yet)", body = Problem,
            content_type = "application/problem+json"),
    )
)]
async fn time_frequency(
    State(state): State<AppState>,
    Path((id, name)): Path<(String, String)>,
    query: Result<Query<HashMap<String, String>>, QueryRejection>,
    headers: HeaderMap,
) -> Result<Response, ApiError> {
    let Query(raw) = query?;
    let transform = parse_transform(&raw).map_err(ApiError::BadParameters)?;
    let path = artifact(&state, &id, TIME_HISTORIES).await?;
    let file =
        MapCache::file_name(transform.as_str(), &name).map(|f| state.artifacts.path(&id, &f));
    let (gz, source) = state
        .maps
        .get_or_compute(file, move || {
            let body = map_of(&path, &name, transform)?;
            gzip(body.to_string().as_bytes()).map_err(ApiError::internal)
        })
        .await?;
    let mut response = gzip_json(gz, &headers).await?;
    response
        .headers_mut()
        .insert(MAP_SOURCE, HeaderValue::from_static(source.as_str()));
    Ok(response)
}

/// The response header that says whether a map was computed for the request or stored.
pub const MAP_SOURCE: &str = "x-rattle-map";

fn map_of(path: &std::path::Path, name: &str, transform: Transform) -> Result<Value, ApiError> {
    use model::levels::{Amplitude, Quantity, level_db};
    let table = columns::TableFile::open(path).map_err(columns_error)?;
    let names = table.names();
    if !names.iter().skip(1).any(|n| n == name) {
        return Err(ApiError::NotFound(format!(
            "no time-history channel {name:?} in this result; the channels are: {}",
            names[1..].join(", ")
        )));
    }
    let axis = table.axis("time_s").map_err(columns_error)?;
    let fs = table
        .key_value("rattle.sample_rate_hz")
        .and_then(|v| v.parse::<f64>().ok())
        .filter(|f| f.is_finite() && *f > 0.0)
        .unwrap_or(1.0 / axis.step);
    let mut x = Vec::with_capacity(axis.count);
    table
        .for_each_in_window("time_s", name, 0..axis.count, |_, v| x.extend_from_slice(v))
        .map_err(columns_error)?;
    let map = match transform {
        Transform::Stft => model::analysis::fine_map(&x, fs),
        Transform::Morlet => model::analysis::morlet_map(&x, fs),
    }
    .map_err(|e| {
        ApiError::BadParameters(vec![FieldError::new(
            "name",
            format!("{name}: no time-frequency map ({e})"),
        )])
    })?;
    let unit = table.unit(name).unwrap_or_default();
    let quantity = Quantity::from_unit(&unit);
    let (reference, label, source) = match quantity {
        Some(q) => (q.reference(), q.label(), q.reference_source().to_string()),
        None => (
            1.0,
            format!("dB re 1 {unit}"),
            "no ISO 1683 reference for this unit: re 1 of the unit".to_string(),
        ),
    };
    let mut max = f64::NEG_INFINITY;
    let level: Vec<Vec<Value>> = map
        .magnitude
        .iter()
        .map(|row| {
            row.iter()
                .map(|&m| {
                    let l = db((m > 0.0).then(|| level_db(m, reference, Amplitude::Peak)));
                    if let Some(v) = l.as_f64() {
                        max = max.max(v);
                    }
                    l
                })
                .collect()
        })
        .collect();
    let sig = |v: &[f64]| -> Vec<f64> {
        v.iter()
            .map(|&t| round_sig(t, SIGNIFICANT_DIGITS + 2))
            .collect()
    };
    let settings = match transform {
        Transform::Morlet => {
            let m = model::analysis::morlet_settings(x.len(), fs);
            json!({
                "frequency_spacing": "logarithmic",
                "omega0": m.omega0,
                "min_frequency_hz": m.min_frequency_hz,
                "max_frequency_hz": m.max_frequency_hz,
            })
        }
        Transform::Stft => {
            let s = model::analysis::map_settings(x.len(), true);
            json!({
                "frequency_spacing": "linear",
                "window_len": s.window_len,
                "hop": s.hop,
                "resolution_hz": fs / s.window_len as f64,
            })
        }
    };
    let mut body = json!({
        "channel": name,
        "unit": unit,
        "method": map.method,
        "amplitude": Amplitude::Peak,
        "time_s": sig(&map.time_s),
        "frequency_hz": sig(&map.frequency_hz),
        "level_db": level,
        "max_level_db": if max.is_finite() { json!(max) } else { Value::Null },
        "reference": reference,
        "label": label,
        "reference_source": source,
    });
    if let (Some(body), Value::Object(settings)) = (body.as_object_mut(), settings) {
        body.extend(settings);
    }
    Ok(body)
}

fn columns_error(e: ColumnsError) -> ApiError {
    ApiError::internal(e)
}

/// One channel's window of the table at `path`, answered as JSON or little-endian floats.
fn read_channel(
    path: &std::path::Path,
    name: &str,
    r: &ChannelRef,
    q: &ChannelQuery,
) -> Result<Response, ApiError> {
    let table = columns::TableFile::open(path).map_err(columns_error)?;
    require_channel(&table, name, r)?;
    let axis = table.axis(r.axis).map_err(columns_error)?;
    let (from, to) = checked_window(&axis, r, q)?;
    let rows = rows_between(&axis, from, to);
    let buckets = q.points.map(|p| p as usize).filter(|&p| rows.len() > 2 * p);
    let unit = table.unit(&r.column).unwrap_or_default();
    let data = read_rows(&table, r, axis.count, rows.clone(), buckets)?;
    Ok(channel_response(
        name,
        r,
        q,
        &axis,
        ChannelWindow { rows, unit, data },
    ))
}

/// Not found, naming the table's channels, unless the table has the channel of `r`.
fn require_channel(table: &columns::TableFile, name: &str, r: &ChannelRef) -> Result<(), ApiError> {
    let names = table.names();
    if !names.iter().skip(1).any(|n| *n == r.column) {
        let prefix = if r.file == SPECTRA {
            SPECTRUM_PREFIX
        } else {
            ""
        };
        let list: Vec<String> = names
            .iter()
            .skip(1)
            .map(|n| format!("{prefix}{n}"))
            .collect();
        return Err(ApiError::NotFound(format!(
            "no channel {name:?} in this result; the channels of this table are: {}",
            list.join(", ")
        )));
    }
    Ok(())
}

/// The window's start and end on the axis (default its ends), or every bad bound named.
fn checked_window(
    axis: &columns::Axis,
    r: &ChannelRef,
    q: &ChannelQuery,
) -> Result<(f64, f64), ApiError> {
    let (lo, hi) = (axis.first, axis.last);
    let mut errors = Vec::new();
    let mut check = |key: &str, v: Option<f64>| {
        if let Some(v) = v {
            if !(lo..=hi).contains(&v) {
                errors.push(
                    FieldError::new(
                        key,
                        format!("must be from {lo} to {hi} {}, got {v}", r.unit),
                    )
                    .allowing(Allowed::between(lo, hi, r.unit)),
                );
            }
        }
    };
    check(r.from_key, q.from);
    check(r.to_key, q.to);
    let (from, to) = (q.from.unwrap_or(lo), q.to.unwrap_or(hi));
    if errors.is_empty() && from > to {
        errors.push(FieldError::new(
            r.to_key.to_string(),
            format!("must not be below {} ({from}), got {to}", r.from_key),
        ));
    }
    if !errors.is_empty() {
        return Err(ApiError::BadParameters(errors));
    }
    Ok((from, to))
}

/// Rows whose axis value lies in [from, to] (the axis is uniform).
fn rows_between(axis: &columns::Axis, from: f64, to: f64) -> std::ops::Range<usize> {
    let (lo, step) = (axis.first, axis.step);
    if step > 0.0 {
        let i0 = ((from - lo) / step - 1e-9).ceil().max(0.0) as usize;
        let i1 = ((to - lo) / step + 1e-9).floor().max(0.0) as usize;
        i0..(i1 + 1).min(axis.count)
    } else {
        0..axis.count
    }
}

/// What is read of a channel's window: every sample, or an envelope.
enum WindowData {
    /// The samples and their axis values.
    Samples(columns::ColumnWindow),
    /// The envelope so far, and the axis value at the start of each bucket.
    Envelope(EnvelopeBuilder, Vec<f64>),
}

impl WindowData {
    /// The axis value of the first sample or bucket (none for an empty window).
    fn axis_start(&self) -> Option<f64> {
        match self {
            WindowData::Envelope(_, starts) => starts.first().copied(),
            WindowData::Samples(window) => window.axis.first().copied(),
        }
    }
}

/// A channel's window as read: its rows of the table, the channel's unit and the data.
struct ChannelWindow {
    rows: std::ops::Range<usize>,
    unit: String,
    data: WindowData,
}

/// Reads the rows `rows` (of `total`) of the channel, as samples or as `buckets` buckets.
fn read_rows(
    table: &columns::TableFile,
    r: &ChannelRef,
    total: usize,
    rows: std::ops::Range<usize>,
    buckets: Option<usize>,
) -> Result<WindowData, ApiError> {
    // An envelope is built batch by batch: memory stays that of the answer.
    let mut data = match buckets {
        Some(b) => WindowData::Envelope(EnvelopeBuilder::new(rows.len(), b), Vec::new()),
        None => WindowData::Samples(columns::ColumnWindow {
            first: rows.start,
            axis: Vec::new(),
            values: Vec::new(),
        }),
    };
    let mut take = |a: &[f64], v: &[f64]| match &mut data {
        WindowData::Envelope(builder, starts) => {
            for (x, y) in a.iter().zip(v) {
                builder.push(*y);
                if builder.buckets() > starts.len() {
                    starts.push(*x);
                }
            }
        }
        WindowData::Samples(window) => {
            window.axis.extend_from_slice(a);
            window.values.extend_from_slice(v);
        }
    };
    if r.about_mean_rotation {
        // the line is fitted to the whole record (the same for every window), then the
        // window is taken from the angle about it
        let (mut t, mut phi) = (Vec::with_capacity(total), Vec::with_capacity(total));
        table
            .for_each_in_window(r.axis, &r.column, 0..total, |a, v| {
                t.extend_from_slice(a);
                phi.extend_from_slice(v);
            })
            .map_err(columns_error)?;
        let vibration = model::analysis::about_mean_rotation(&t, &phi);
        take(&t[rows.clone()], &vibration[rows]);
    } else {
        table
            .for_each_in_window(r.axis, &r.column, rows, take)
            .map_err(columns_error)?;
    }
    Ok(data)
}

/// The answer: the window as JSON, or its values as little-endian floats with headers.
fn channel_response(
    name: &str,
    r: &ChannelRef,
    q: &ChannelQuery,
    axis: &columns::Axis,
    window: ChannelWindow,
) -> Response {
    let (first, n) = (window.rows.start, window.rows.len());
    let axis_start = window.data.axis_start();
    let mut body = json!({
        "channel": name,
        "unit": window.unit,
        "axis": r.axis,
        "first_index": first,
        "sample_count": n,
        "total_count": axis.count,
    });
    let (layout, values): (&str, Vec<f64>) = match window.data {
        WindowData::Envelope(builder, starts) => {
            let e = builder.finish();
            body["envelope"] = json!(true);
            body["buckets"] = json!(e.starts.len());
            body[r.axis] = json!(starts);
            if q.format == Format::Json {
                body["min"] = json!(e.min);
                body["max"] = json!(e.max);
                return json_response(&body);
            }
            let values = e
                .min
                .iter()
                .zip(&e.max)
                .flat_map(|(a, b)| [*a, *b])
                .collect();
            ("min-max", values)
        }
        WindowData::Samples(samples) => {
            body["envelope"] = json!(false);
            if q.format == Format::Json {
                body[r.axis] = json!(samples.axis);
                body["values"] = json!(samples.values);
                return json_response(&body);
            }
            ("samples", samples.values)
        }
    };
    let (dtype, bytes) = little_endian(&values, q.format);
    let mut response = (
        [
            (header::CONTENT_TYPE, "application/octet-stream"),
            (header::CACHE_CONTROL, IMMUTABLE),
        ],
        bytes,
    )
        .into_response();
    response.headers_mut().extend(rattle_headers([
        ("x-rattle-dtype", dtype.to_string()),
        ("x-rattle-layout", layout.to_string()),
        ("x-rattle-values", values.len().to_string()),
        ("x-rattle-first-index", first.to_string()),
        ("x-rattle-window-samples", n.to_string()),
        (
            "x-rattle-axis-start",
            axis_start.unwrap_or(axis.first).to_string(),
        ),
        ("x-rattle-axis-step", axis.step.to_string()),
        ("x-rattle-unit", window.unit),
    ]));
    response
}

/// `values` as little-endian `float32` (for `f32`) or `float64`, with the type's name.
fn little_endian(values: &[f64], format: Format) -> (&'static str, Vec<u8>) {
    match format {
        Format::F32 => (
            "float32",
            values
                .iter()
                .flat_map(|v| (*v as f32).to_le_bytes())
                .collect(),
        ),
        _ => (
            "float64",
            values.iter().flat_map(|v| v.to_le_bytes()).collect(),
        ),
    }
}

/// The `X-Rattle-*` headers of a binary answer (a value not valid in a header left out).
fn rattle_headers<const N: usize>(fields: [(&'static str, String); N]) -> HeaderMap {
    let mut h = HeaderMap::new();
    for (k, v) in fields {
        if let Ok(v) = HeaderValue::from_str(&v) {
            h.insert(k, v);
        }
    }
    h
}

fn json_response(body: &Value) -> Response {
    (
        [
            (header::CONTENT_TYPE, "application/json"),
            (header::CACHE_CONTROL, IMMUTABLE),
        ],
        body.to_string(),
    )
        .into_response()
}

/// Query of a CSV export.
#[derive(Debug, Deserialize, IntoParams)]
#[into_params(parameter_in = Query)]
pub struct CsvQuery {
    /// Comma-separated channel names (default: all).
    pub channels: Option<String>,
}

async fn csv(
    state: AppState,
    id: String,
    file: &'static str,
    query: Result<Query<CsvQuery>, QueryRejection>,
    headers: HeaderMap,
) -> Result<Response, ApiError> {
    let Query(query) = query?;
    let path = artifact(&state, &id, file).await?;
    let names = {
        let path = path.clone();
        blocking(move || {
            columns::TableFile::open(&path)
                .map(|t| t.names())
                .map_err(columns_error)
        })
        .await?
    };
    let mut columns = vec![names[0].clone()];
    match query.channels {
        None => columns.extend(names.iter().skip(1).cloned()),
        Some(list) => {
            for name in list.split(',').map(str::trim).filter(|s| !s.is_empty()) {
                if !names.iter().skip(1).any(|n| n == name) {
                    return Err(ApiError::BadParameters(vec![
                        FieldError::new(
                            "channels",
                            format!(
                                "unknown channel {name:?}; the channels are: {}",
                                names[1..].join(", ")
                            ),
                        )
                        .allowing(Allowed::one_of(&names[1..])),
                    ]));
                }
                columns.push(name.to_string());
            }
        }
    }
    let gzip = accepts_gzip(&headers);
    let (tx, rx) = tokio::sync::mpsc::channel::<Result<bytes::Bytes, std::io::Error>>(2);
    tokio::task::spawn_blocking(move || {
        let sent = tx.clone();
        let outcome = csv::write_csv(path, columns, gzip, move |piece| {
            sent.blocking_send(Ok(piece)).is_ok()
        });
        if let Err(e) = outcome {
            tracing::error!(error = %e, "CSV export failed");
            let _ = tx.blocking_send(Err(std::io::Error::other(e.to_string())));
        }
    });
    let stream = futures_util::stream::unfold(rx, |mut rx| async move {
        rx.recv().await.map(|item| (item, rx))
    });
    let stem = file.trim_end_matches(".parquet");
    let disposition = format!("attachment; filename=\"rattle-{id}-{stem}.csv\"");
    let mut response = (
        [
            (header::CONTENT_TYPE, "text/csv; charset=utf-8".to_string()),
            (header::CONTENT_DISPOSITION, disposition),
            (header::CACHE_CONTROL, IMMUTABLE.to_string()),
            (header::VARY, "accept-encoding".to_string()),
        ],
        Body::from_stream(stream),
    )
        .into_response();
    if gzip {
        response
            .headers_mut()
            .insert(header::CONTENT_ENCODING, HeaderValue::from_static("gzip"));
    }
    Ok(response)
}

/// A download of the result's bulk data, by file name.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Download {
    Csv(&'static str),
    Parquet(&'static str),
}

/// The downloads, by file name.
const DOWNLOADS: [(&str, Download); 4] = [
    ("time-histories.parquet", Download::Parquet(TIME_HISTORIES)),
    ("spectra.parquet", Download::Parquet(SPECTRA)),
    ("time-histories.csv", Download::Csv(TIME_HISTORIES)),
    ("spectra.csv", Download::Csv(SPECTRA)),
];

/// The bulk data of the result, as the files themselves or as CSV.
///
/// - `time-histories.parquet`: `time_s` and a `DOUBLE` column per channel, the units in the
///   file metadata `rattle.units` (a JSON object from column to unit), the summary JSON in
///   the file metadata `rattle.summary`;
/// - `spectra.parquet`: `frequency_hz` and every spectrum at full resolution;
/// - `time-histories.csv`, `spectra.csv`: the same tables as CSV (header line, one row per
///   sample or bin), streamed; `?channels=a,b` selects channels in that order.
#[utoipa::path(
    get,
    path = "/api/v1/simulations/{id}/result/{file}",
    tag = "results",
    params(
        ("id" = String, Path, description = "Job id"),
        ("file" = String, Path, description = "`time-histories.parquet`, \
            `spectra.parquet`, `time-histories.csv` or `spectra.csv`"),
        CsvQuery
    ),
    responses(
        (status = OK, description = "Parquet (`application/vnd.apache.parquet`, ranges \
            supported) or CSV (`text/csv`)", content(
                (String = "application/vnd.apache.parquet"),
                (String = "text/csv"),
            )),
        (status = NOT_FOUND, description = "No such job or file", body = Problem,
            content_type = "application/problem+json"),
        (status = CONFLICT, description = "Not succeeded (yet)", body = Problem,
            content_type = "application/problem+json"),
        (status = BAD_REQUEST, description = "Unknown channel in `channels` (CSV), named \
            with the channels there are", body = Problem,
            content_type = "application/problem+json"),
    )
)]
async fn download(
    State(state): State<AppState>,
    Path((id, file)): Path<(String, String)>,
    query: Result<Query<CsvQuery>, QueryRejection>,
    request: Request,
) -> Result<Response, ApiError> {
    let found = DOWNLOADS.iter().find(|(name, _)| *name == file);
    match found.map(|d| d.1) {
        Some(Download::Parquet(stored)) => parquet(state, id, stored, request).await,
        Some(Download::Csv(stored)) => {
            let headers = request.headers().clone();
            csv(state, id, stored, query, headers).await
        }
        None => Err(ApiError::NotFound(format!(
            "no file {file:?}; the files of a result are: {}",
            DOWNLOADS.map(|d| d.0).join(", ")
        ))),
    }
}

async fn parquet(
    state: AppState,
    id: String,
    file: &'static str,
    request: Request,
) -> Result<Response, ApiError> {
    let path = artifact(&state, &id, file).await?;
    let served = tower_http::services::ServeFile::new(&path)
        .try_call(request)
        .await
        .map_err(ApiError::internal)?;
    let mut response = served.map(Body::new);
    let h = response.headers_mut();
    h.insert(
        header::CONTENT_TYPE,
        HeaderValue::from_static(PARQUET_MEDIA_TYPE),
    );
    h.insert(header::CACHE_CONTROL, HeaderValue::from_static(IMMUTABLE));
    if let Ok(v) = HeaderValue::from_str(&format!("attachment; filename=\"rattle-{id}-{file}\"")) {
        h.insert(header::CONTENT_DISPOSITION, v);
    }
    Ok(response)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gzip_acceptance() {
        let h = |v: &str| {
            let mut m = HeaderMap::new();
            m.insert(header::ACCEPT_ENCODING, HeaderValue::from_str(v).unwrap());
            accepts_gzip(&m)
        };
        assert!(h("gzip, deflate"));
        assert!(h("br;q=1.0, gzip;q=0.8"));
        assert!(!h("gzip;q=0"));
        assert!(!h("identity"));
        assert!(!accepts_gzip(&HeaderMap::new()));
    }
}
