//! The time-frequency maps computed on demand (`GET .../time-frequency/{name}`).
//!
//! A map is computed from a run's stored samples, which never change, so each is computed
//! once per run, channel and transform and kept as a gzip JSON file beside the run's Parquet
//! files (`map-{transform}-{channel}.json.gz`, counted in the artifacts' size and evicted
//! with them). A Morlet map of a long record takes seconds of one core (about 10-17 s for
//! 2e6 samples), so:
//!
//! - at most as many maps are computed at once as the machine has cores, the other requests
//!   wait their turn (they used to take a thread of the blocking pool each, unbounded);
//! - requests for a map that is being computed wait for that computation and are answered
//!   from its file, so a shared link opened by a whole team computes the map once.

use crate::error::ApiError;
use crate::routes::results::blocking;
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex as StdMutex};
use tokio::sync::{Mutex, Semaphore};

/// Whether an answer came from a map's file or was computed for the request.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Source {
    /// Read from the file of an earlier computation.
    Stored,
    /// Computed for this request (and stored).
    Computed,
}

impl Source {
    /// The value of the `X-Rattle-Map` response header.
    pub fn as_str(self) -> &'static str {
        match self {
            Source::Stored => "stored",
            Source::Computed => "computed",
        }
    }
}

/// The maps being computed and the limit on how many at once.
#[derive(Debug)]
pub struct MapCache {
    permits: Semaphore,
    in_flight: StdMutex<HashMap<PathBuf, Arc<Mutex<()>>>>,
}

impl MapCache {
    /// At most `concurrent` computations at once (at least one).
    pub fn new(concurrent: usize) -> MapCache {
        MapCache {
            permits: Semaphore::new(concurrent.max(1)),
            in_flight: StdMutex::new(HashMap::new()),
        }
    }

    /// The file name of the map of `channel` by `transform`, or `None` for a name that is
    /// not a plain channel name (it cannot be stored under the run's directory; such a
    /// request is computed, and refused, without a file).
    pub fn file_name(transform: &str, channel: &str) -> Option<String> {
        let plain = !channel.is_empty()
            && !channel.starts_with('.')
            && channel
                .bytes()
                .all(|b| b.is_ascii_alphanumeric() || b"_-:.".contains(&b));
        plain.then(|| format!("map-{transform}-{channel}.json.gz"))
    }

    /// The gzip JSON of a map: read from `file` when an earlier request computed it, else
    /// computed by `compute` (on the blocking pool, under the concurrency limit) and written
    /// to `file`. Concurrent requests for the same `file` compute it once.
    pub async fn get_or_compute(
        &self,
        file: Option<PathBuf>,
        compute: impl FnOnce() -> Result<Vec<u8>, ApiError> + Send + 'static,
    ) -> Result<(Vec<u8>, Source), ApiError> {
        let Some(file) = file else {
            let _permit = self.permits.acquire().await.map_err(ApiError::internal)?;
            return Ok((blocking(compute).await?, Source::Computed));
        };
        if let Some(gz) = read(&file).await? {
            return Ok((gz, Source::Stored));
        }
        let same_map = self.lock_for(&file);
        let _same_map = same_map.lock().await;
        let _done = InFlight {
            cache: self,
            file: &file,
        };
        if let Some(gz) = read(&file).await? {
            return Ok((gz, Source::Stored));
        }
        let _permit = self.permits.acquire().await.map_err(ApiError::internal)?;
        let path = file.clone();
        let gz = blocking(move || {
            let gz = compute()?;
            store(&path, &gz);
            Ok(gz)
        })
        .await?;
        Ok((gz, Source::Computed))
    }

    /// The lock of the computation of `file`, shared by the requests that wait for it.
    fn lock_for(&self, file: &Path) -> Arc<Mutex<()>> {
        let mut in_flight = self.in_flight.lock().unwrap_or_else(|e| e.into_inner());
        in_flight.entry(file.to_path_buf()).or_default().clone()
    }
}

/// Removes the entry of a computation when its request is done (or dropped): requests that
/// already hold the lock's `Arc` still wait for it, later ones find the file.
struct InFlight<'a> {
    cache: &'a MapCache,
    file: &'a Path,
}

impl Drop for InFlight<'_> {
    fn drop(&mut self) {
        let mut in_flight = self
            .cache
            .in_flight
            .lock()
            .unwrap_or_else(|e| e.into_inner());
        in_flight.remove(self.file);
    }
}

/// The stored map, or `None` when there is none.
async fn read(file: &Path) -> Result<Option<Vec<u8>>, ApiError> {
    match tokio::fs::read(file).await {
        Ok(gz) => Ok(Some(gz)),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(None),
        Err(e) => Err(ApiError::internal(e)),
    }
}

/// Writes the map atomically (a temporary file in the run's directory, renamed into place).
/// A failure costs only a later recomputation: it is logged, not answered.
fn store(file: &Path, gz: &[u8]) {
    use std::io::Write;
    let Some(dir) = file.parent() else { return };
    let written = tempfile::NamedTempFile::new_in(dir).and_then(|mut tmp| {
        tmp.write_all(gz)?;
        tmp.persist(file).map_err(|e| e.error)?;
        Ok(())
    });
    if let Err(e) = written {
        // The run's files may have been evicted meanwhile.
        tracing::warn!(file = %file.display(), error = %e, "cannot store the map");
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_plain_channel_names_name_a_file() {
        assert_eq!(
            MapCache::file_name("morlet", "accel_x1").as_deref(),
            Some("map-morlet-accel_x1.json.gz")
        );
        for bad in ["", "../x1", ".x1", "a/b", "x1\0", "x 1"] {
            assert_eq!(MapCache::file_name("stft", bad), None, "{bad:?}");
        }
    }
}
