//! The stored form of a run: a small summary (gzip JSON, in the database) and the sampled
//! data as Parquet files (one directory per run under the artifacts directory, a cache of
//! bounded size: runs are deterministic, so a run whose files were evicted is computed
//! again from its stored configuration and checked against the summary's `data_sha256`):
//!
//! - `time-histories.parquet`: `time_s` and every time-history channel;
//! - `spectra.parquet`: `frequency_hz` and every spectrum at full resolution;
//! - `impacts.json`: the impact log (`{"count": n, "impacts": [...]}`, the model's
//!   [`model::metrics::Impact`] records), for runs of a model that records it;
//! - `map-{transform}-{channel}.json.gz`: a time-frequency map answered once, kept for the
//!   next request ([`crate::maps`]); written when first asked for, not with the run.
//!
//! The tables and the log are written once, when the run finishes, into a temporary
//! directory that is renamed into place, so a reader never sees half a run. The channel
//! endpoint reads one column of the row groups a window touches; the Parquet downloads are
//! the files themselves; CSV is made from them batch by batch. Everything here is blocking
//! file I/O and CPU work: call it from `spawn_blocking`.
//!
//! Results stored before this layout (one JSON document in the `results` table) are
//! converted on first access by [`RunData::from_legacy_json`].

pub mod columns;
pub mod csv;
pub mod impacts;
pub mod summary;

use columns::{ColumnsError, Table};
use flate2::Compression;
use flate2::read::GzDecoder;
use flate2::write::GzEncoder;
use model::metrics::Impact;
use model::simulate::TimeHistories;
use model::spectrum::Spectra;
use model::timefreq::TimeFrequencyMap;
use model::{MODEL_VERSION, SimulationResult};
use serde::Deserialize;
use serde_json::{Map, Value};
use std::collections::BTreeMap;
use std::io::{Read, Write};
use std::path::{Path, PathBuf};

/// File of the time histories.
pub const TIME_HISTORIES: &str = "time-histories.parquet";
/// File of the full-resolution spectra.
pub const SPECTRA: &str = "spectra.parquet";
/// File of the impact log.
pub const IMPACTS: &str = "impacts.json";
/// Media type of Parquet files.
pub const PARQUET_MEDIA_TYPE: &str = "application/vnd.apache.parquet";

/// Errors of the artifact layer.
#[derive(Debug, thiserror::Error)]
pub enum ArtifactError {
    /// A file operation failed.
    #[error("{0}")]
    Io(#[from] std::io::Error),
    /// A table could not be written or read.
    #[error("{0}")]
    Columns(#[from] ColumnsError),
    /// A JSON document could not be read or written.
    #[error("{0}")]
    Json(#[from] serde_json::Error),
}

/// A run split into its small sections and its sampled data.
#[derive(Debug, Clone)]
pub struct RunData {
    /// The small sections of the result, as JSON (`model_version`, `metrics`, ...).
    pub light: Map<String, Value>,
    /// The time histories.
    pub time_histories: TimeHistories,
    /// Every spectrum at full resolution.
    pub spectra: Spectra,
    /// The time-frequency maps as computed by the model.
    pub time_frequency: BTreeMap<String, TimeFrequencyMap>,
    /// The impact log (`None` for results stored by a version that did not record it).
    pub impacts: Option<Vec<Impact>>,
}

impl RunData {
    /// SHA-256 (hex) of the sampled data ([`model::analysis::TimeHistories::sha256`]).
    /// Equal for a recomputed run exactly when its data are bit-identical.
    pub fn data_sha256(&self) -> String {
        self.time_histories.sha256()
    }

    /// Splits a fresh result.
    pub fn from_result(result: SimulationResult) -> Result<RunData, ArtifactError> {
        let SimulationResult {
            model_version,
            metrics,
            time_histories,
            solver,
            geometry,
            spectra: _,
            full_spectra,
            peaks,
            orders,
            resonances,
            impacts,
            time_frequency,
            modal,
            modal_run_mean,
            warnings,
        } = result;
        let mut light = Map::new();
        light.insert("model_version".into(), Value::String(model_version));
        light.insert("metrics".into(), serde_json::to_value(metrics)?);
        light.insert("solver".into(), serde_json::to_value(solver)?);
        light.insert("geometry".into(), serde_json::to_value(geometry)?);
        light.insert("peaks".into(), serde_json::to_value(peaks)?);
        light.insert("orders".into(), serde_json::to_value(orders)?);
        light.insert("resonances".into(), serde_json::to_value(resonances)?);
        light.insert("modal".into(), serde_json::to_value(modal)?);
        light.insert(
            "modal_run_mean".into(),
            serde_json::to_value(modal_run_mean)?,
        );
        light.insert("warnings".into(), serde_json::to_value(warnings)?);
        Ok(RunData {
            light,
            spectra: full_spectra,
            time_histories,
            time_frequency,
            impacts: Some(impacts),
        })
    }

    /// Reads a result stored as one JSON document by an earlier version of the service
    /// (any model version: sections it lacks are simply absent; its spectra are recomputed
    /// at full resolution from its time histories).
    pub fn from_legacy_json(text: &str) -> Result<RunData, ArtifactError> {
        #[derive(Deserialize)]
        struct Histories {
            sample_rate_hz: f64,
            time_s: Vec<f64>,
            channels: BTreeMap<String, Vec<f64>>,
            #[serde(default)]
            units: BTreeMap<String, String>,
        }
        #[derive(Deserialize)]
        struct Legacy {
            time_histories: Histories,
            #[serde(default)]
            time_frequency: Map<String, Value>,
            #[serde(flatten)]
            rest: Map<String, Value>,
        }
        let Legacy {
            time_histories: h,
            time_frequency,
            mut rest,
        } = serde_json::from_str(text)?;
        rest.remove("spectra");
        // A full result of this model carries its impact log; older ones have none.
        let impacts = rest
            .remove("impacts")
            .and_then(|v| serde_json::from_value(v).ok());
        rest.entry("model_version")
            .or_insert_with(|| Value::String("unknown".into()));
        let time_histories = TimeHistories {
            sample_rate_hz: h.sample_rate_hz,
            time_s: h.time_s,
            channels: h.channels,
            units: h.units,
        };
        // Maps of a shape this version does not know are left out, not fatal.
        let time_frequency = time_frequency
            .into_iter()
            .filter_map(|(k, v)| serde_json::from_value(v).ok().map(|m| (k, m)))
            .collect();
        Ok(RunData {
            light: rest,
            // Empty when the record is too short for spectra.
            spectra: model::analysis::full_spectra(&time_histories).unwrap_or_default(),
            time_histories,
            time_frequency,
            impacts,
        })
    }
}

/// What [`Artifacts::write`] stored.
#[derive(Debug, Clone)]
pub struct Written {
    /// The summary JSON, gzip-compressed (stored in the database, served as is).
    pub summary_gz: Vec<u8>,
    /// Size of the summary JSON, bytes.
    pub summary_bytes: u64,
    /// Size of the Parquet files, bytes.
    pub artifact_bytes: u64,
}

/// Gzip of `bytes`, at level 1. The summary is written once per run, inside the run's time
/// budget for its output, and served as stored: for the reference run's 413 kB, level 6 took
/// about 5x level 1's time (26 ms against 5 ms, zlib) for a row 18 % smaller (121 kB against
/// 147 kB), far inside the 2 MB per run of the database's bar (`docs/performance.md`).
pub fn gzip(bytes: &[u8]) -> Result<Vec<u8>, std::io::Error> {
    let mut encoder = GzEncoder::new(Vec::with_capacity(bytes.len() / 3), Compression::fast());
    encoder.write_all(bytes)?;
    encoder.finish()
}

/// The bytes of a gzip stream.
pub fn gunzip(bytes: &[u8]) -> Result<Vec<u8>, std::io::Error> {
    let mut out = Vec::with_capacity(bytes.len() * 4);
    GzDecoder::new(bytes).read_to_end(&mut out)?;
    Ok(out)
}

/// The Parquet file metadata of a run's tables, but for the summary (`rattle.summary`, in
/// the time histories' file only).
fn file_metadata(data: &RunData) -> Vec<(String, String)> {
    let version = data
        .light
        .get("model_version")
        .and_then(Value::as_str)
        .unwrap_or(MODEL_VERSION);
    vec![
        ("rattle.model_version".into(), version.to_string()),
        (
            "rattle.sample_rate_hz".into(),
            data.time_histories.sample_rate_hz.to_string(),
        ),
    ]
}

/// Writes the two tables of `data`; returns the summary JSON, what `with_summary` made of
/// it, and the bytes written. Shared by the service (which gzips the summary for its
/// database row) and `rattle simulate --format parquet` (which needs nothing more).
///
/// The summary (with the SHA-256 of the data) is computed, given to `with_summary` and the
/// spectra written on a second thread while the time histories are written; the summary goes
/// into the time histories' file metadata at its end.
pub fn write_tables<T: Send>(
    data: &RunData,
    time_histories: &Path,
    spectra: &Path,
    with_summary: impl FnOnce(&str) -> Result<T, ArtifactError> + Send,
) -> Result<(String, T, u64), ArtifactError> {
    let th = &data.time_histories;
    let (sender, receiver) = std::sync::mpsc::channel::<String>();
    std::thread::scope(|scope| {
        let other = scope.spawn(move || -> Result<(String, T, u64), ArtifactError> {
            let summary_json = serde_json::to_string(&summary::summary(data))?;
            // Nobody waits any more only when the other thread failed: its error is reported.
            let _ = sender.send(summary_json.clone());
            let made = with_summary(&summary_json)?;
            let bytes = columns::write_file(
                spectra,
                Table {
                    axis_name: "frequency_hz",
                    axis: &data.spectra.frequency_hz,
                    channels: &data.spectra.channels,
                    units: &th.units,
                },
                file_metadata(data),
            )?;
            Ok((summary_json, made, bytes))
        });
        let histories = columns::write_file_then(
            time_histories,
            Table {
                axis_name: "time_s",
                axis: &th.time_s,
                channels: &th.channels,
                units: &th.units,
            },
            file_metadata(data),
            // Without a summary (its thread failed) the file is not used: that error wins.
            || {
                receiver
                    .recv()
                    .map(|json| vec![("rattle.summary".to_string(), json)])
                    .unwrap_or_default()
            },
        );
        let (summary_json, made, spectra_bytes) = other
            .join()
            .unwrap_or_else(|p| std::panic::resume_unwind(p))?;
        Ok((summary_json, made, histories? + spectra_bytes))
    })
}

/// The artifacts directory: one subdirectory per run, named by its id, at most `max_bytes`
/// in all (the least recently used runs are evicted beyond).
#[derive(Debug, Clone)]
pub struct Artifacts {
    dir: PathBuf,
    max_bytes: u64,
}

impl Artifacts {
    /// Artifacts kept under `dir` (created when the first run is written), at most
    /// `max_bytes` in all.
    pub fn new(dir: impl Into<PathBuf>, max_bytes: u64) -> Artifacts {
        Artifacts {
            dir: dir.into(),
            max_bytes,
        }
    }

    /// Marks run `id` as just used (eviction goes by the time of last use).
    pub fn touch(&self, id: &str) {
        let used = std::fs::File::options()
            .write(true)
            .open(self.path(id, TIME_HISTORIES))
            .and_then(|f| f.set_modified(std::time::SystemTime::now()));
        if let Err(e) = used {
            tracing::debug!(job = %id, error = %e, "cannot mark the files as used");
        }
    }

    /// Removes the least recently used runs (never `keep`) until the directory holds at most
    /// `max_bytes`; returns how many runs were evicted.
    pub fn evict(&self, keep: &str) -> usize {
        let Ok(entries) = std::fs::read_dir(&self.dir) else {
            return 0;
        };
        let mut runs: Vec<(std::time::SystemTime, u64, String)> = entries
            .filter_map(Result::ok)
            .filter_map(|e| {
                let name = e.file_name().into_string().ok()?;
                if name.starts_with('.') {
                    return None;
                }
                let files = std::fs::read_dir(e.path()).ok()?;
                let size = files
                    .filter_map(Result::ok)
                    .filter_map(|f| f.metadata().ok())
                    .map(|m| m.len())
                    .sum();
                let used = std::fs::metadata(e.path().join(TIME_HISTORIES))
                    .and_then(|m| m.modified())
                    .unwrap_or(std::time::UNIX_EPOCH);
                Some((used, size, name))
            })
            .collect();
        let mut total: u64 = runs.iter().map(|r| r.1).sum();
        runs.sort();
        let mut evicted = 0;
        for (_, size, name) in runs {
            if total <= self.max_bytes {
                break;
            }
            if name != keep && self.remove(&name).is_ok() {
                total -= size;
                evicted += 1;
            }
        }
        evicted
    }

    /// The file `name` of run `id`.
    pub fn path(&self, id: &str, name: &str) -> PathBuf {
        self.dir.join(id).join(name)
    }

    /// Whether run `id` has its files.
    pub fn exists(&self, id: &str) -> bool {
        self.path(id, TIME_HISTORIES).is_file()
    }

    /// Writes the files of run `id` (replacing any), atomically: into a temporary
    /// directory renamed into place.
    pub fn write(&self, id: &str, data: &RunData) -> Result<Written, ArtifactError> {
        std::fs::create_dir_all(&self.dir)?;
        let tmp = tempfile::Builder::new()
            .prefix(&format!(".{id}-"))
            .tempdir_in(&self.dir)?;
        // The gzip of the summary (the database row) is made beside the time histories.
        let (summary_json, summary_gz, mut artifact_bytes) = write_tables(
            data,
            &tmp.path().join(TIME_HISTORIES),
            &tmp.path().join(SPECTRA),
            |json| Ok(gzip(json.as_bytes())?),
        )?;
        if let Some(log) = &data.impacts {
            artifact_bytes += impacts::write_file(&tmp.path().join(IMPACTS), log)?;
        }
        let target = self.dir.join(id);
        if target.exists() {
            std::fs::remove_dir_all(&target)?;
        }
        std::fs::rename(tmp.keep(), &target)?;
        let evicted = self.evict(id);
        if evicted > 0 {
            tracing::info!(runs = evicted, "files of least recently used runs evicted");
        }
        Ok(Written {
            summary_gz,
            summary_bytes: summary_json.len() as u64,
            artifact_bytes,
        })
    }

    /// Removes the files of run `id` (nothing to do when there are none).
    pub fn remove(&self, id: &str) -> Result<(), std::io::Error> {
        match std::fs::remove_dir_all(self.dir.join(id)) {
            Err(e) if e.kind() != std::io::ErrorKind::NotFound => Err(e),
            _ => Ok(()),
        }
    }
}
