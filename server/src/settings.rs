//! Typed settings of `rattle serve`, built once from flags and environment variables and
//! passed down explicitly.

use clap::Args;
use std::net::SocketAddr;
use std::path::PathBuf;
use std::time::Duration;

/// Settings of the HTTP service. Every flag can also be given by the environment variable
/// named beside it.
#[derive(Debug, Clone, Args)]
pub struct Settings {
    /// Address to listen on; port 0 picks a free port (printed on start-up).
    #[arg(long, env = "RATTLE_ADDR", default_value = "127.0.0.1:8080")]
    pub addr: SocketAddr,

    /// Database URL: `sqlite:///var/lib/rattle/rattle.db` (created if missing; one server
    /// per file) or `postgres://USER:PASSWORD@HOST/DATABASE` (shared by any number of servers
    /// and `rattle worker` processes). Default: `rattle.db` in the data directory.
    #[arg(long = "database", env = "RATTLE_DATABASE_URL")]
    pub database_url: Option<String>,

    /// Directory of the default database.
    #[arg(long, env = "RATTLE_DATA_DIR", default_value = "data")]
    pub data_dir: PathBuf,

    /// Most database connections this process opens (its pool). With PostgreSQL, the
    /// servers' and workers' pools together must stay below the server's `max_connections`.
    #[arg(long, env = "RATTLE_DB_CONNECTIONS", default_value_t = crate::jobs::store::DEFAULT_POOL_SIZE)]
    pub db_connections: u32,

    /// Directory of the stored result artifacts (the Parquet files of every run).
    /// Default: `artifacts` in the data directory.
    #[arg(long, env = "RATTLE_ARTIFACTS_DIR")]
    pub artifacts_dir: Option<PathBuf>,

    /// Most megabytes of run files kept in the artifacts directory (a cache: the least
    /// recently used runs are evicted beyond, and computed again when asked for).
    #[arg(long, env = "RATTLE_ARTIFACTS_MAX_MB", default_value_t = 4096)]
    pub artifacts_max_mb: u64,

    /// How long results are kept after their run finished, e.g. `90d` or `30days` (unset:
    /// for ever). An older result is deleted with its files; its job stays as `expired`,
    /// with its configuration, so that its share link says when and why it went.
    #[arg(long, env = "RATTLE_KEEP_RESULTS", value_parser = parse_duration)]
    pub keep_results: Option<Duration>,

    /// Number of simulations run at the same time in this process (default: the number of
    /// cores); 0: none, the server only answers the API (with PostgreSQL, `rattle worker`
    /// processes run the jobs).
    #[arg(long, env = "RATTLE_WORKERS")]
    pub workers: Option<usize>,

    /// How long a worker's claim on a running job lasts without renewal (it renews every
    /// second), e.g. `30s`; a job whose worker died or lost the database for longer is then
    /// run by another worker. Matters with PostgreSQL (SQLite's one process takes its jobs
    /// back at start-up).
    #[arg(long, env = "RATTLE_LEASE", default_value = "30s", value_parser = parse_lease)]
    pub lease: Duration,

    /// Most jobs waiting in the queue; further submissions get `429 Too Many Requests`.
    #[arg(long, env = "RATTLE_QUEUE_CAPACITY", default_value_t = 64)]
    pub queue_capacity: usize,

    /// Wall-clock limit of one simulation, e.g. `600` (seconds) or `10m`.
    #[arg(long, env = "RATTLE_JOB_TIMEOUT", default_value = "15m", value_parser = parse_duration)]
    pub job_timeout: Duration,

    /// Directory of the web page, served at `/` (`/r/{id}` answers its `index.html`).
    #[arg(long, env = "RATTLE_WEB_DIR", default_value = "web")]
    pub web_dir: PathBuf,

    /// Largest accepted request body, bytes (larger: `413 Payload Too Large`).
    #[arg(long, env = "RATTLE_MAX_BODY_BYTES", default_value_t = 256 * 1024)]
    pub max_body_bytes: usize,

    /// Most output samples per channel a submitted simulation may record,
    /// `(duration_s - discard_s) x sample_rate_hz` (results grow by about 1 kB per sample).
    #[arg(long, env = "RATTLE_MAX_OUTPUT_SAMPLES", default_value_t = 240_000)]
    pub max_output_samples: u64,

    /// Most members a study submitted to this server may have (more: `422` naming the limit).
    #[arg(long, env = "RATTLE_MAX_STUDY_MEMBERS", default_value_t = 1000)]
    pub max_study_members: usize,

    /// Longest time a client may take to send a request's headers (also the longest a
    /// connection may sit idle between requests), e.g. `10s`; beyond, the connection is
    /// closed.
    #[arg(long, env = "RATTLE_HEADER_TIMEOUT", default_value = "10s", value_parser = parse_duration)]
    pub header_timeout: Duration,

    /// Longest time a client may take to send a request body, e.g. `30s`; beyond, `408`.
    #[arg(long, env = "RATTLE_BODY_TIMEOUT", default_value = "30s", value_parser = parse_duration)]
    pub body_timeout: Duration,

    /// Longest time a client may accept no byte of an answer (a stalled download), e.g.
    /// `60s`; beyond, the connection is closed.
    #[arg(long, env = "RATTLE_SEND_TIMEOUT", default_value = "60s", value_parser = parse_duration)]
    pub send_timeout: Duration,

    /// Most connections open at once; further clients wait in the listen backlog until one
    /// closes (keep it below the process's file descriptor limit).
    #[arg(long, env = "RATTLE_MAX_CONNECTIONS", default_value_t = 512)]
    pub max_connections: usize,

    /// Most estimated compute time a submitted simulation may need (from its integrator,
    /// step or tolerance and duration; see docs/service.md), e.g. `15m`; beyond, `422`.
    #[arg(long, env = "RATTLE_JOB_BUDGET", default_value = "15m", value_parser = parse_duration)]
    pub job_budget: Duration,

    /// On SIGTERM, how long running simulations may take to finish; those that cannot
    /// finish in time (by their progress so far) go back to the queue at once.
    #[arg(long, env = "RATTLE_SHUTDOWN_GRACE", default_value = "8s", value_parser = parse_duration)]
    pub shutdown_grace: Duration,

    /// Bearer tokens allowed to submit and cancel simulations and to list them,
    /// comma-separated. Unset or empty: anyone may. Reading a run by its id stays open.
    #[arg(
        long,
        env = "RATTLE_API_TOKENS",
        value_delimiter = ',',
        hide_env_values = true
    )]
    pub api_tokens: Vec<String>,
}

impl Settings {
    /// Settings for a server on `addr` keeping its database in `data_dir`, otherwise the
    /// defaults of the command line (handy for tests and embedding).
    pub fn new(addr: SocketAddr, data_dir: impl Into<PathBuf>) -> Settings {
        Settings {
            addr,
            database_url: None,
            artifacts_dir: None,
            artifacts_max_mb: 4096,
            keep_results: None,
            data_dir: data_dir.into(),
            db_connections: crate::jobs::store::DEFAULT_POOL_SIZE,
            workers: None,
            lease: crate::jobs::store::DEFAULT_LEASE,
            queue_capacity: 64,
            job_timeout: Duration::from_secs(15 * 60),
            web_dir: PathBuf::from("web"),
            max_body_bytes: 256 * 1024,
            max_output_samples: 240_000,
            max_study_members: 1000,
            header_timeout: Duration::from_secs(10),
            body_timeout: Duration::from_secs(30),
            max_connections: 512,
            send_timeout: Duration::from_secs(60),
            job_budget: Duration::from_secs(15 * 60),
            shutdown_grace: Duration::from_secs(8),
            api_tokens: Vec::new(),
        }
    }

    /// The database URL in effect.
    pub fn database_url(&self) -> String {
        match &self.database_url {
            Some(url) => url.clone(),
            None => format!("sqlite://{}", self.data_dir.join("rattle.db").display()),
        }
    }

    /// The artifacts directory in effect.
    pub fn artifacts_dir(&self) -> PathBuf {
        self.artifacts_dir
            .clone()
            .unwrap_or_else(|| self.data_dir.join("artifacts"))
    }

    /// The number of workers in effect (0: API only).
    pub fn worker_count(&self) -> usize {
        self.workers
            .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
    }

    /// The tokens in effect (blank entries dropped).
    pub fn tokens(&self) -> Vec<String> {
        self.api_tokens
            .iter()
            .map(|t| t.trim().to_string())
            .filter(|t| !t.is_empty())
            .collect()
    }
}

/// Settings of `rattle worker`: a process without HTTP that runs the jobs of a shared
/// PostgreSQL database.
#[derive(Debug, Clone, Args)]
pub struct WorkerSettings {
    /// The shared database, `postgres://USER:PASSWORD@HOST/DATABASE`.
    #[arg(long = "database", env = "RATTLE_DATABASE_URL")]
    pub database_url: String,

    /// Number of simulations run at the same time (default: the number of cores).
    #[arg(long, env = "RATTLE_WORKER_THREADS")]
    pub threads: Option<usize>,

    /// Most database connections this process opens (each running simulation needs one now
    /// and then, for its heartbeat, plus one that listens for new jobs).
    #[arg(long, env = "RATTLE_DB_CONNECTIONS", default_value_t = 4)]
    pub db_connections: u32,

    /// Directory of the runs' Parquet files: best the one the servers read (a shared
    /// volume), else the servers compute a run's files again when asked for them.
    #[arg(long, env = "RATTLE_ARTIFACTS_DIR", default_value = "data/artifacts")]
    pub artifacts_dir: PathBuf,

    /// As for `rattle serve`.
    #[arg(long, env = "RATTLE_ARTIFACTS_MAX_MB", default_value_t = 4096)]
    pub artifacts_max_mb: u64,

    /// As for `rattle serve`.
    #[arg(long, env = "RATTLE_JOB_TIMEOUT", default_value = "15m", value_parser = parse_duration)]
    pub job_timeout: Duration,

    /// As for `rattle serve`.
    #[arg(long, env = "RATTLE_LEASE", default_value = "30s", value_parser = parse_lease)]
    pub lease: Duration,

    /// As for `rattle serve`.
    #[arg(long, env = "RATTLE_SHUTDOWN_GRACE", default_value = "8s", value_parser = parse_duration)]
    pub shutdown_grace: Duration,
}

impl WorkerSettings {
    /// The settings of a server with these workers' job settings (the worker shares the
    /// server's start-up of store, runner and artifacts).
    pub fn as_server(&self) -> Settings {
        let mut s = Settings::new(([127, 0, 0, 1], 0).into(), "data");
        s.database_url = Some(self.database_url.clone());
        s.db_connections = self.db_connections;
        s.artifacts_dir = Some(self.artifacts_dir.clone());
        s.artifacts_max_mb = self.artifacts_max_mb;
        s.job_timeout = self.job_timeout;
        s.lease = self.lease;
        s.shutdown_grace = self.shutdown_grace;
        // Unset: one per core, as for the server (`Settings::worker_count`); never none.
        s.workers = self.threads.map(|t| t.max(1));
        s
    }
}

/// A lease: a duration of at least 1 s (renewed every second, it must outlast a renewal).
fn parse_lease(text: &str) -> Result<Duration, String> {
    let lease = parse_duration(text)?;
    if lease < Duration::from_secs(1) {
        return Err(format!("{text:?} is shorter than the 1 s between renewals"));
    }
    Ok(lease)
}

/// Parses `600`, `1.5` (seconds) or a humantime duration such as `10m`, `1h 30m`.
fn parse_duration(text: &str) -> Result<Duration, String> {
    let text = text.trim();
    if let Ok(seconds) = text.parse::<f64>() {
        return Duration::try_from_secs_f64(seconds).map_err(|e| e.to_string());
    }
    humantime::parse_duration(text).map_err(|e| e.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn durations_in_seconds_or_humantime() {
        assert_eq!(parse_duration("600").unwrap(), Duration::from_secs(600));
        assert_eq!(parse_duration("0.5").unwrap(), Duration::from_millis(500));
        assert_eq!(parse_duration("10m").unwrap(), Duration::from_secs(600));
        assert!(parse_duration("-1").is_err());
        assert!(parse_duration("soon").is_err());
    }

    #[test]
    fn default_database_lives_in_the_data_directory() {
        let s = Settings::new("127.0.0.1:0".parse().unwrap(), "/tmp/x");
        assert_eq!(s.database_url(), "sqlite:///tmp/x/rattle.db");
    }
}
