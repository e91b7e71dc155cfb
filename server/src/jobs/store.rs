//! Durable storage of jobs and results: SQLite (the default, one process) or PostgreSQL
//! (shared by any number of servers and `rattle worker` processes), through sqlx's `Any`
//! driver so that both run the same code.
//!
//! Every query is plain runtime SQL with numbered placeholders (`$1`), portable between
//! SQLite and PostgreSQL; status changes are guarded in the `WHERE` clause so that two
//! actors (a worker and a cancel request, or two workers) can never both move a job. A
//! claimed job carries its worker's id and a lease that the worker renews with its progress
//! ([`Store::renew`]); a running job whose lease expired is claimed again by the next worker
//! (its worker died or lost the database), and every later write of the first worker is
//! refused because the job is no longer its own.

use crate::artifacts::Written;
use serde::Serialize;
use sqlx::any::AnyPoolOptions;
use sqlx::any::AnyRow;
use sqlx::migrate::Migrator;
use sqlx::postgres::PgConnectOptions;
use sqlx::sqlite::{SqliteConnectOptions, SqliteJournalMode};
use sqlx::{AnyPool, ConnectOptions, Connection, Executor, FromRow, Row};
use std::str::FromStr;
use std::sync::Arc;
use std::time::{Duration, SystemTime, UNIX_EPOCH};
use utoipa::ToSchema;

/// The database behind a store.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Backend {
    /// A SQLite file: one process (`rattle serve`) uses it; a lock file keeps others out.
    Sqlite,
    /// A PostgreSQL database shared by servers and workers.
    Postgres,
}

impl Backend {
    /// The backend of a database URL, or why the URL is refused.
    pub fn of_url(url: &str) -> Result<Backend, String> {
        let scheme = url.split_once(':').map_or("", |(scheme, _)| scheme);
        let backend = match scheme {
            "sqlite" => Backend::Sqlite,
            "postgres" | "postgresql" => Backend::Postgres,
            _ => {
                return Err(format!(
                    "unsupported database URL {:?}: expected {EXPECTED_URLS}",
                    redact(url)
                ));
            }
        };
        let parsed = match backend {
            Backend::Sqlite => SqliteConnectOptions::from_str(url).map(|_| ()),
            Backend::Postgres if !url.contains("://") => Err(sqlx::Error::Configuration(
                "a PostgreSQL URL is postgres://USER:PASSWORD@HOST:PORT/DATABASE".into(),
            )),
            Backend::Postgres => PgConnectOptions::from_str(url).map(|_| ()),
        };
        parsed.map_err(|e| {
            format!(
                "malformed database URL {:?}: {e}; expected {EXPECTED_URLS}",
                redact(url)
            )
        })?;
        Ok(backend)
    }
}

/// The database URLs a store takes, for messages.
const EXPECTED_URLS: &str = "sqlite://PATH (the default, one server) or \
                             postgres://USER:PASSWORD@HOST:PORT/DATABASE (shared by servers and \
                             workers)";

/// `url` without its password, for messages and logs (also when the URL is malformed).
pub fn redact(url: &str) -> String {
    let Some((scheme, rest)) = url.split_once("://") else {
        return url.to_string();
    };
    let authority_end = rest.find(['/', '?']).unwrap_or(rest.len());
    match rest[..authority_end].rsplit_once('@') {
        Some((user_info, host)) if user_info.contains(':') => {
            let user = user_info.split(':').next().unwrap_or_default();
            format!("{scheme}://{user}:***@{host}{}", &rest[authority_end..])
        }
        _ => url.to_string(),
    }
}

/// The state of a job.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, ToSchema)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    /// Waiting for a worker.
    Queued,
    /// A worker is simulating it.
    Running,
    /// Finished; the result is stored.
    Succeeded,
    /// Stopped by an error, a panic or the time limit; `error` says which.
    Failed,
    /// Cancelled on request.
    Cancelled,
    /// Succeeded, and its result was deleted by the retention setting; `error` says when.
    /// The job and its configuration stay, so its link can say what happened.
    Expired,
}

impl Status {
    /// The name stored in the database and shown in the API.
    pub fn as_str(self) -> &'static str {
        match self {
            Status::Queued => "queued",
            Status::Running => "running",
            Status::Succeeded => "succeeded",
            Status::Failed => "failed",
            Status::Cancelled => "cancelled",
            Status::Expired => "expired",
        }
    }

    /// Whether the job will not change any more.
    pub fn is_final(self) -> bool {
        matches!(
            self,
            Status::Succeeded | Status::Failed | Status::Cancelled | Status::Expired
        )
    }
}

impl FromStr for Status {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Ok(match s {
            "queued" => Status::Queued,
            "running" => Status::Running,
            "succeeded" => Status::Succeeded,
            "failed" => Status::Failed,
            "cancelled" => Status::Cancelled,
            "expired" => Status::Expired,
            other => return Err(format!("unknown job status {other:?}")),
        })
    }
}

impl Status {
    /// The text of a `status` column as a status; a text no status has is sqlx's decode error
    /// naming the column.
    pub(super) fn from_column(text: &str) -> Result<Status, sqlx::Error> {
        text.parse().map_err(|e: String| sqlx::Error::ColumnDecode {
            index: "status".to_string(),
            source: e.into(),
        })
    }
}

/// A job as stored (without its configuration and result).
#[derive(Debug, Clone, PartialEq)]
pub struct Job {
    /// Random id (128 bits, hex).
    pub id: String,
    /// Current state.
    pub status: Status,
    /// Hash of model version and configuration.
    pub config_hash: String,
    /// Model version the job was submitted under.
    pub model_version: String,
    /// The client's idempotency key, if any.
    pub idempotency_key: Option<String>,
    /// Stored progress (0 queued, 1 succeeded; live progress is kept in memory).
    pub progress: f64,
    /// Why a failed job failed.
    pub error: Option<String>,
    /// Runs of the job that ended by themselves (succeeded or failed), or the one running.
    pub attempts: i64,
    /// Runs cut short because the process died (found `running` at start-up).
    pub interruptions: i64,
    /// Submission time, ms since the epoch.
    pub created_at: i64,
    /// Start of the last attempt, ms since the epoch.
    pub started_at: Option<i64>,
    /// End, ms since the epoch.
    pub finished_at: Option<i64>,
}

/// A job from the columns of [`JOB_COLUMNS`], by name.
impl FromRow<'_, AnyRow> for Job {
    fn from_row(row: &AnyRow) -> Result<Self, sqlx::Error> {
        let status: String = row.try_get("status")?;
        Ok(Job {
            id: row.try_get("id")?,
            status: Status::from_column(&status)?,
            config_hash: row.try_get("config_hash")?,
            model_version: row.try_get("model_version")?,
            idempotency_key: row.try_get("idempotency_key")?,
            progress: row.try_get("progress")?,
            error: row.try_get("error")?,
            attempts: row.try_get("attempts")?,
            interruptions: row.try_get("interruptions")?,
            created_at: row.try_get("created_at")?,
            started_at: row.try_get("started_at")?,
            finished_at: row.try_get("finished_at")?,
        })
    }
}

const JOB_COLUMNS: &str = "id, status, config_hash, model_version, idempotency_key, progress, \
                           error, attempts, interruptions, created_at, started_at, finished_at";

/// A job to insert.
#[derive(Debug, Clone)]
pub struct NewJob {
    /// Random id.
    pub id: String,
    /// Validated configuration JSON.
    pub config: String,
    /// Hash of model version and configuration.
    pub config_hash: String,
    /// Model version.
    pub model_version: String,
    /// The client's idempotency key, if any.
    pub idempotency_key: Option<String>,
}

/// What [`Store::insert`] did.
#[derive(Debug)]
pub enum Inserted {
    /// The job is stored.
    Created(Job),
    /// A job with the same idempotency key exists already (a concurrent retry).
    KeyTaken,
}

/// A job a worker has claimed, with its configuration.
#[derive(Debug, Clone)]
pub struct Claimed {
    /// The job, now `running`.
    pub job: Job,
    /// Its configuration JSON.
    pub config: String,
}

/// A claimed job from the columns of [`JOB_COLUMNS`] and `config`.
impl FromRow<'_, AnyRow> for Claimed {
    fn from_row(row: &AnyRow) -> Result<Self, sqlx::Error> {
        Ok(Claimed {
            job: Job::from_row(row)?,
            config: row.try_get("config")?,
        })
    }
}

/// Milliseconds since the Unix epoch, now.
pub fn now_ms() -> i64 {
    SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .map_or(0, |d| d.as_millis() as i64)
}

/// Takes the lock file of a SQLite database (`FILE.lock`), waiting up to 5 s for a process
/// that is stopping; refuses while another process holds it. (`:memory:` needs no lock.)
async fn lock_sqlite_file(file: &std::path::Path) -> Result<Option<std::fs::File>, String> {
    if file.to_string_lossy().starts_with(':') {
        return Ok(None);
    }
    let mut name = file.as_os_str().to_owned();
    name.push(".lock");
    let path = std::path::PathBuf::from(name);
    let lock = std::fs::OpenOptions::new()
        .create(true)
        .truncate(false)
        .write(true)
        .open(&path)
        .map_err(|e| format!("cannot open the lock file {}: {e}", path.display()))?;
    let deadline = std::time::Instant::now() + Duration::from_secs(5);
    loop {
        match fs4::fs_std::FileExt::try_lock_exclusive(&lock) {
            Ok(true) => return Ok(Some(lock)),
            Ok(false) if std::time::Instant::now() < deadline => {
                tokio::time::sleep(Duration::from_millis(100)).await;
            }
            Ok(false) => {
                return Err(format!(
                    "the database {} is in use by another rattle process (it holds {}): a \
                     SQLite database belongs to one server; to share jobs between processes \
                     or machines use PostgreSQL (--database postgres://...)",
                    file.display(),
                    path.display()
                ));
            }
            Err(e) => return Err(format!("cannot lock {}: {e}", path.display())),
        }
    }
}

/// How long a worker may go without renewing the lease of a job it runs (by default) before
/// another worker may take the job over.
pub const DEFAULT_LEASE: Duration = Duration::from_secs(30);

/// Database connections a process opens at most, by default.
pub const DEFAULT_POOL_SIZE: u32 = 8;

/// The PostgreSQL channel on which a new job is announced (`LISTEN rattle_jobs`).
pub const JOBS_CHANNEL: &str = "rattle_jobs";

/// The job store.
#[derive(Debug, Clone)]
pub struct Store {
    pool: AnyPool,
    backend: Backend,
    /// The lock that keeps a second process off a SQLite file, held while the store lives.
    _lock: Option<Arc<std::fs::File>>,
}

impl Store {
    /// Opens the database at `url` (a SQLite file is created if missing, with its directory)
    /// and runs the migrations of its backend.
    ///
    /// A SQLite file belongs to one process: its lock file (`rattle.db.lock` beside it) is
    /// taken here, and a second process is refused (with PostgreSQL, any number share it).
    pub async fn connect(url: &str) -> Result<Store, sqlx::Error> {
        Store::connect_with(url, DEFAULT_POOL_SIZE).await
    }

    /// [`Store::connect`] with at most `connections` open database connections.
    pub async fn connect_with(url: &str, connections: u32) -> Result<Store, sqlx::Error> {
        let backend = Backend::of_url(url).map_err(|e| sqlx::Error::Configuration(e.into()))?;
        sqlx::any::install_default_drivers();
        let connections = connections.max(1);
        match backend {
            Backend::Sqlite => Store::connect_sqlite(url, connections).await,
            Backend::Postgres => {
                let pool = AnyPoolOptions::new()
                    .max_connections(connections)
                    // A lost database shows as an error within seconds (the worker carries
                    // on and retries) rather than a request hanging for the default 30 s.
                    .acquire_timeout(Duration::from_secs(5))
                    .connect(url)
                    .await?;
                Migrator::new(super::migrations::POSTGRES)
                    .await?
                    .run(&pool)
                    .await?;
                Ok(Store {
                    pool,
                    backend,
                    _lock: None,
                })
            }
        }
    }

    async fn connect_sqlite(url: &str, connections: u32) -> Result<Store, sqlx::Error> {
        let options = SqliteConnectOptions::from_str(url)?
            .create_if_missing(true)
            // WAL is a property of the file: set once here, it holds for every connection.
            .journal_mode(SqliteJournalMode::Wal);
        let file = options.get_filename().to_path_buf();
        let config = |e: String| sqlx::Error::Configuration(e.into());
        if let Some(dir) = file.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir).map_err(|e| {
                config(format!(
                    "cannot create the database directory {}: {e}",
                    dir.display()
                ))
            })?;
        }
        let lock = lock_sqlite_file(&file).await.map_err(config)?;
        options.connect().await?.close().await?;
        let pool = AnyPoolOptions::new()
            .max_connections(connections)
            .after_connect(|conn, _| {
                Box::pin(async move {
                    for pragma in [
                        "PRAGMA synchronous = FULL",
                        "PRAGMA busy_timeout = 10000",
                        "PRAGMA foreign_keys = ON",
                    ] {
                        conn.execute(pragma).await?;
                    }
                    Ok(())
                })
            })
            .connect(url)
            .await?;
        Migrator::new(super::migrations::SQLITE)
            .await?
            .run(&pool)
            .await?;
        Ok(Store {
            pool,
            backend: Backend::Sqlite,
            _lock: lock.map(Arc::new),
        })
    }

    /// The database behind the store.
    pub fn backend(&self) -> Backend {
        self.backend
    }

    /// The connection pool (for the study tables, `studies.rs`).
    pub(crate) fn pool(&self) -> &AnyPool {
        &self.pool
    }

    /// Tells listening workers of other processes that jobs were queued (PostgreSQL; a
    /// no-op on SQLite, whose one process wakes its workers directly).
    pub(crate) async fn announce<'e, E>(&self, executor: E) -> Result<(), sqlx::Error>
    where
        E: sqlx::Executor<'e, Database = sqlx::Any>,
    {
        if self.backend == Backend::Postgres {
            sqlx::query("SELECT pg_notify($1, '')")
                .bind(JOBS_CHANNEL)
                .execute(executor)
                .await?;
        }
        Ok(())
    }

    /// Closes every connection.
    pub async fn close(&self) {
        self.pool.close().await;
    }

    /// Checks that the database answers.
    pub async fn ping(&self) -> Result<(), sqlx::Error> {
        sqlx::query("SELECT 1")
            .execute(&self.pool)
            .await
            .map(|_| ())
    }

    /// Stores a new queued job.
    pub async fn insert(&self, new: NewJob) -> Result<Inserted, sqlx::Error> {
        let now = now_ms();
        let inserted = sqlx::query(
            "INSERT INTO simulations (id, status, config, config_hash, model_version, \
             idempotency_key, progress, attempts, created_at) \
             VALUES ($1, 'queued', $2, $3, $4, $5, 0, 0, $6)",
        )
        .bind(&new.id)
        .bind(&new.config)
        .bind(&new.config_hash)
        .bind(&new.model_version)
        .bind(&new.idempotency_key)
        .bind(now)
        .execute(&self.pool)
        .await;
        if inserted.is_ok() {
            self.announce(&self.pool).await?;
        }
        match inserted {
            Ok(_) => Ok(Inserted::Created(Job {
                id: new.id,
                status: Status::Queued,
                config_hash: new.config_hash,
                model_version: new.model_version,
                idempotency_key: new.idempotency_key,
                progress: 0.0,
                error: None,
                attempts: 0,
                interruptions: 0,
                created_at: now,
                started_at: None,
                finished_at: None,
            })),
            Err(sqlx::Error::Database(e))
                if e.is_unique_violation() && new.idempotency_key.is_some() =>
            {
                Ok(Inserted::KeyTaken)
            }
            Err(e) => Err(e),
        }
    }

    /// The job with this id.
    pub async fn get(&self, id: &str) -> Result<Option<Job>, sqlx::Error> {
        let sql = format!("SELECT {JOB_COLUMNS} FROM simulations WHERE id = $1");
        sqlx::query_as(&sql)
            .bind(id)
            .fetch_optional(&self.pool)
            .await
    }

    /// The configuration JSON a job was submitted with.
    pub async fn config(&self, id: &str) -> Result<Option<String>, sqlx::Error> {
        let row: Option<(String,)> = sqlx::query_as("SELECT config FROM simulations WHERE id = $1")
            .bind(id)
            .fetch_optional(&self.pool)
            .await?;
        Ok(row.map(|(config,)| config))
    }

    /// The job submitted with this idempotency key.
    pub async fn find_by_key(&self, key: &str) -> Result<Option<Job>, sqlx::Error> {
        let sql = format!("SELECT {JOB_COLUMNS} FROM simulations WHERE idempotency_key = $1");
        sqlx::query_as(&sql)
            .bind(key)
            .fetch_optional(&self.pool)
            .await
    }

    /// The oldest succeeded job with this configuration hash (its result can be reused).
    pub async fn find_succeeded(&self, config_hash: &str) -> Result<Option<Job>, sqlx::Error> {
        let sql = format!(
            "SELECT {JOB_COLUMNS} FROM simulations WHERE config_hash = $1 \
             AND status = 'succeeded' ORDER BY created_at LIMIT 1"
        );
        sqlx::query_as(&sql)
            .bind(config_hash)
            .fetch_optional(&self.pool)
            .await
    }

    /// The oldest queued or running job with this configuration hash (an identical
    /// submission joins it instead of computing the same thing again).
    pub async fn find_live(&self, config_hash: &str) -> Result<Option<Job>, sqlx::Error> {
        let sql = format!(
            "SELECT {JOB_COLUMNS} FROM simulations WHERE config_hash = $1 \
             AND status IN ('queued', 'running') ORDER BY created_at LIMIT 1"
        );
        sqlx::query_as(&sql)
            .bind(config_hash)
            .fetch_optional(&self.pool)
            .await
    }

    /// The most recent jobs, newest first.
    pub async fn list(&self, limit: u32) -> Result<Vec<Job>, sqlx::Error> {
        let sql =
            format!("SELECT {JOB_COLUMNS} FROM simulations ORDER BY created_at DESC, id LIMIT $1");
        sqlx::query_as(&sql)
            .bind(i64::from(limit))
            .fetch_all(&self.pool)
            .await
    }

    /// Number of jobs in `status`.
    pub async fn count(&self, status: Status) -> Result<u64, sqlx::Error> {
        let (n,): (i64,) = sqlx::query_as("SELECT COUNT(*) FROM simulations WHERE status = $1")
            .bind(status.as_str())
            .fetch_one(&self.pool)
            .await?;
        Ok(n.max(0) as u64)
    }

    /// Takes the oldest job that is queued, or running under an expired lease, for
    /// `worker` with a lease of `lease`. A queued job counts one attempt more; a job taken
    /// over from an expired lease counts an interruption instead (its run did not end by
    /// itself). One statement: PostgreSQL skips the rows other workers are claiming at the
    /// same moment (`FOR UPDATE SKIP LOCKED`), SQLite serialises writers.
    pub async fn claim_next(
        &self,
        worker: &str,
        lease: Duration,
    ) -> Result<Option<Claimed>, sqlx::Error> {
        let skip_locked = match self.backend {
            Backend::Postgres => "FOR UPDATE SKIP LOCKED",
            Backend::Sqlite => "",
        };
        let sql = format!(
            "UPDATE simulations SET status = 'running', worker_id = $1, lease_until = $2, \
             started_at = $3, progress = 0, \
             attempts = CASE WHEN status = 'queued' THEN attempts + 1 ELSE attempts END, \
             interruptions = CASE WHEN status = 'queued' THEN interruptions \
             ELSE interruptions + 1 END \
             WHERE id = (SELECT id FROM simulations \
             WHERE status = 'queued' OR (status = 'running' AND lease_until < $3) \
             ORDER BY created_at, id LIMIT 1 {skip_locked}) \
             RETURNING {JOB_COLUMNS}, config"
        );
        let now = now_ms();
        sqlx::query_as(&sql)
            .bind(worker)
            .bind(now.saturating_add(lease.as_millis() as i64))
            .bind(now)
            .fetch_optional(&self.pool)
            .await
    }

    /// The worker's heartbeat for a job it runs: extends the lease to `lease` from now and
    /// stores the progress. False when the job is no longer this worker's to run (cancelled,
    /// or taken over after its lease expired): the run is to stop and store nothing.
    pub async fn renew(
        &self,
        id: &str,
        worker: &str,
        lease: Duration,
        progress: f64,
    ) -> Result<bool, sqlx::Error> {
        let updated = sqlx::query(
            "UPDATE simulations SET lease_until = $1, progress = $2 \
             WHERE id = $3 AND worker_id = $4 AND status = 'running'",
        )
        .bind(now_ms().saturating_add(lease.as_millis() as i64))
        .bind(progress.clamp(0.0, 1.0))
        .bind(id)
        .bind(worker)
        .execute(&self.pool)
        .await?;
        Ok(updated.rows_affected() == 1)
    }

    /// Says that the process `id` runs `threads` simulations at a time, now.
    pub async fn worker_seen(&self, id: &str, threads: usize) -> Result<(), sqlx::Error> {
        sqlx::query(
            "INSERT INTO workers (id, threads, seen_at) VALUES ($1, $2, $3) \
             ON CONFLICT (id) DO UPDATE SET threads = excluded.threads, seen_at = excluded.seen_at",
        )
        .bind(id)
        .bind(threads as i64)
        .bind(now_ms())
        .execute(&self.pool)
        .await
        .map(|_| ())
    }

    /// The process `id` stops (graceful shutdown): it no longer counts.
    pub async fn worker_gone(&self, id: &str) -> Result<(), sqlx::Error> {
        sqlx::query("DELETE FROM workers WHERE id = $1")
            .bind(id)
            .execute(&self.pool)
            .await
            .map(|_| ())
    }

    /// Simulations that the processes seen within `within` run at a time, together (and
    /// the rows of processes not seen for ten times that are deleted).
    pub async fn workers_alive(&self, within: Duration) -> Result<u64, sqlx::Error> {
        let now = now_ms();
        let window = within.as_millis() as i64;
        sqlx::query("DELETE FROM workers WHERE seen_at < $1")
            .bind(now - 10 * window)
            .execute(&self.pool)
            .await?;
        // SUM of BIGINT is NUMERIC in PostgreSQL: cast back for the `Any` driver.
        let (n,): (i64,) = sqlx::query_as(
            "SELECT CAST(COALESCE(SUM(threads), 0) AS BIGINT) FROM workers WHERE seen_at >= $1",
        )
        .bind(now - window)
        .fetch_one(&self.pool)
        .await?;
        Ok(n.max(0) as u64)
    }

    /// Stores the summary of a running job's result and marks it succeeded (its Parquet
    /// files are written before). Returns false (and stores nothing) if the job is no longer
    /// running, e.g. cancelled meanwhile.
    pub async fn succeed(
        &self,
        id: &str,
        worker: &str,
        summary: &Written,
    ) -> Result<bool, sqlx::Error> {
        let mut tx = self.pool.begin().await?;
        let updated = sqlx::query(
            "UPDATE simulations SET status = 'succeeded', progress = 1, error = NULL, \
             finished_at = $1 WHERE id = $2 AND status = 'running' AND worker_id = $3",
        )
        .bind(now_ms())
        .bind(id)
        .bind(worker)
        .execute(&mut *tx)
        .await?;
        if updated.rows_affected() != 1 {
            tx.rollback().await?;
            return Ok(false);
        }
        insert_summary(&mut tx, id, summary).await?;
        tx.commit().await?;
        Ok(true)
    }

    /// Stores the summary of a result document of an earlier version (which stays: it is
    /// the source of the run's files when they are evicted).
    pub async fn add_legacy_summary(&self, id: &str, summary: &Written) -> Result<(), sqlx::Error> {
        let mut tx = self.pool.begin().await?;
        insert_summary(&mut tx, id, summary).await?;
        tx.commit().await
    }

    /// Marks a job that `worker` runs failed.
    pub async fn fail(&self, id: &str, worker: &str, error: &str) -> Result<bool, sqlx::Error> {
        let updated = sqlx::query(
            "UPDATE simulations SET status = 'failed', error = $1, finished_at = $2 \
             WHERE id = $3 AND status = 'running' AND worker_id = $4",
        )
        .bind(error)
        .bind(now_ms())
        .bind(id)
        .bind(worker)
        .execute(&self.pool)
        .await?;
        Ok(updated.rows_affected() == 1)
    }

    /// Puts a running job back in the queue (graceful shutdown: this attempt does not count).
    pub async fn requeue(&self, id: &str, worker: &str) -> Result<bool, sqlx::Error> {
        let updated = sqlx::query(
            "UPDATE simulations SET status = 'queued', progress = 0, started_at = NULL, \
             lease_until = NULL, attempts = attempts - 1 \
             WHERE id = $1 AND status = 'running' AND worker_id = $2",
        )
        .bind(id)
        .bind(worker)
        .execute(&self.pool)
        .await?;
        if updated.rows_affected() == 1 {
            self.announce(&self.pool).await?;
        }
        Ok(updated.rows_affected() == 1)
    }

    /// Cancels a queued or running job; returns whether it was.
    pub async fn cancel(&self, id: &str) -> Result<bool, sqlx::Error> {
        let updated = sqlx::query(
            "UPDATE simulations SET status = 'cancelled', finished_at = $1 \
             WHERE id = $2 AND status IN ('queued', 'running')",
        )
        .bind(now_ms())
        .bind(id)
        .execute(&self.pool)
        .await?;
        Ok(updated.rows_affected() == 1)
    }

    /// On start-up of the one process of a SQLite database: jobs left `running` by a
    /// previous process go back to the queue at once (no need to wait for their leases).
    /// Their run was cut short by the process dying, not by the job: it counts as an
    /// interruption, not as an attempt. (With PostgreSQL other processes' jobs run on: the
    /// leases of a dead process's jobs expire instead.)
    pub async fn recover(&self) -> Result<u64, sqlx::Error> {
        let updated = sqlx::query(
            "UPDATE simulations SET status = 'queued', progress = 0, started_at = NULL, \
             attempts = attempts - 1, interruptions = interruptions + 1 \
             WHERE status = 'running'",
        )
        .execute(&self.pool)
        .await?;
        Ok(updated.rows_affected())
    }

    /// Retention: the succeeded jobs that finished before `cutoff_ms` become `expired` with
    /// `reason`, and their summaries and result documents are deleted (the job rows and
    /// their configurations stay). Returns the ids, whose files are to be removed.
    pub async fn expire_finished_before(
        &self,
        cutoff_ms: i64,
        reason: &str,
    ) -> Result<Vec<String>, sqlx::Error> {
        let ids: Vec<(String,)> = sqlx::query_as(
            "SELECT id FROM simulations WHERE status = 'succeeded' AND finished_at < $1",
        )
        .bind(cutoff_ms)
        .fetch_all(&self.pool)
        .await?;
        let mut expired = Vec::with_capacity(ids.len());
        for (id,) in ids {
            let mut tx = self.pool.begin().await?;
            let updated = sqlx::query(
                "UPDATE simulations SET status = 'expired', error = $1 \
                 WHERE id = $2 AND status = 'succeeded'",
            )
            .bind(reason)
            .bind(&id)
            .execute(&mut *tx)
            .await?;
            if updated.rows_affected() == 1 {
                for table in ["summaries", "results"] {
                    sqlx::query(&format!("DELETE FROM {table} WHERE simulation_id = $1"))
                        .bind(&id)
                        .execute(&mut *tx)
                        .await?;
                }
                expired.push(id);
            }
            tx.commit().await?;
        }
        Ok(expired)
    }

    /// The gzip-compressed summary JSON of a succeeded job.
    pub async fn summary(&self, id: &str) -> Result<Option<Vec<u8>>, sqlx::Error> {
        let row: Option<(Vec<u8>,)> =
            sqlx::query_as("SELECT body FROM summaries WHERE simulation_id = $1")
                .bind(id)
                .fetch_optional(&self.pool)
                .await?;
        Ok(row.map(|r| r.0))
    }

    /// The result JSON of a job that succeeded under an earlier version of the service
    /// (before summaries).
    pub async fn legacy_result(&self, id: &str) -> Result<Option<String>, sqlx::Error> {
        let row: Option<(String,)> =
            sqlx::query_as("SELECT body FROM results WHERE simulation_id = $1")
                .bind(id)
                .fetch_optional(&self.pool)
                .await?;
        Ok(row.map(|r| r.0))
    }
}

async fn insert_summary(
    tx: &mut sqlx::Transaction<'_, sqlx::Any>,
    id: &str,
    summary: &Written,
) -> Result<(), sqlx::Error> {
    sqlx::query(
        "INSERT INTO summaries (simulation_id, body, summary_bytes, artifact_bytes) \
         VALUES ($1, $2, $3, $4)",
    )
    .bind(id)
    .bind(&summary.summary_gz)
    .bind(summary.summary_bytes as i64)
    .bind(summary.artifact_bytes as i64)
    .execute(&mut **tx)
    .await?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn new_job(id: &str, key: Option<&str>) -> NewJob {
        NewJob {
            id: id.to_string(),
            config: "{}".to_string(),
            config_hash: format!("hash-{id}"),
            model_version: "test".to_string(),
            idempotency_key: key.map(str::to_string),
        }
    }

    fn written(body: &[u8]) -> Written {
        Written {
            summary_gz: body.to_vec(),
            summary_bytes: 1,
            artifact_bytes: 2,
        }
    }

    #[tokio::test]
    async fn transitions_are_guarded_and_the_queue_is_fifo() {
        let dir = tempfile::tempdir().unwrap();
        let url = format!("sqlite://{}", dir.path().join("a/b/test.db").display());
        let store = Store::connect(&url).await.unwrap();
        for id in ["first", "second"] {
            assert!(matches!(
                store.insert(new_job(id, Some(id))).await.unwrap(),
                Inserted::Created(_)
            ));
            // Keep created_at strictly ordered.
            tokio::time::sleep(Duration::from_millis(2)).await;
        }
        assert!(matches!(
            store.insert(new_job("third", Some("first"))).await.unwrap(),
            Inserted::KeyTaken
        ));
        assert_eq!(store.count(Status::Queued).await.unwrap(), 2);

        let lease = Duration::from_secs(30);
        let a = store.claim_next("w1", lease).await.unwrap().unwrap();
        assert_eq!(
            (a.job.id.as_str(), a.job.status, a.job.attempts),
            ("first", Status::Running, 1)
        );
        let b = store.claim_next("w2", lease).await.unwrap().unwrap();
        assert_eq!(b.job.id, "second");
        assert!(store.claim_next("w1", lease).await.unwrap().is_none());

        // Cancelled while running: the late result is not stored.
        assert!(store.cancel("second").await.unwrap());
        assert!(!store.renew("second", "w2", lease, 0.5).await.unwrap());
        assert!(
            !store
                .succeed("second", "w2", &written(b"late"))
                .await
                .unwrap()
        );
        assert_eq!(
            store.get("second").await.unwrap().unwrap().status,
            Status::Cancelled
        );
        assert!(store.summary("second").await.unwrap().is_none());
        assert!(!store.cancel("second").await.unwrap());

        // Only the worker that holds the job may store its outcome.
        assert!(store.renew("first", "w1", lease, 0.5).await.unwrap());
        assert!(!store.renew("first", "w2", lease, 0.5).await.unwrap());
        assert!(
            !store
                .succeed("first", "w2", &written(b"not mine"))
                .await
                .unwrap()
        );
        assert!(store.succeed("first", "w1", &written(b"ok")).await.unwrap());
        assert_eq!(
            store.summary("first").await.unwrap().as_deref(),
            Some(&b"ok"[..])
        );
        assert_eq!(
            store
                .find_succeeded("hash-first")
                .await
                .unwrap()
                .unwrap()
                .id,
            "first"
        );
        assert!(!store.fail("first", "w1", "too late").await.unwrap());
        // A second process is kept off the file while this one has it.
        let refused = Store::connect(&url).await.unwrap_err().to_string();
        assert!(
            refused.contains("in use by another rattle process"),
            "{refused}"
        );
        store.close().await;
        drop(store);

        // Reopening (the lock is free again) runs the migrations again harmlessly and
        // keeps everything.
        let store = Store::connect(&url).await.unwrap();
        assert_eq!(store.list(10).await.unwrap().len(), 2);
        assert_eq!(
            store.get("first").await.unwrap().unwrap().status,
            Status::Succeeded
        );
    }

    /// A store in `dir` holding one queued job, `j`.
    async fn store_with_one_job(dir: &tempfile::TempDir) -> Store {
        let url = format!("sqlite://{}", dir.path().join("test.db").display());
        let store = Store::connect(&url).await.unwrap();
        store.insert(new_job("j", None)).await.unwrap();
        store
    }

    #[tokio::test]
    async fn an_expired_lease_lets_another_worker_take_the_job_over() {
        let dir = tempfile::tempdir().unwrap();
        let store = store_with_one_job(&dir).await;
        let short = Duration::from_millis(50);
        let first = store.claim_next("w1", short).await.unwrap().unwrap();
        assert_eq!((first.job.attempts, first.job.interruptions), (1, 0));
        // Within the lease nobody else gets it.
        assert!(store.claim_next("w2", short).await.unwrap().is_none());
        tokio::time::sleep(Duration::from_millis(80)).await;
        let second = store.claim_next("w2", short).await.unwrap().unwrap();
        // Taken over: an interruption, not an attempt.
        assert_eq!((second.job.attempts, second.job.interruptions), (1, 1));
        // The first worker comes back: its heartbeat and its result are refused.
        assert!(!store.renew("j", "w1", short, 0.9).await.unwrap());
        assert!(!store.succeed("j", "w1", &written(b"stale")).await.unwrap());
        assert!(store.succeed("j", "w2", &written(b"fresh")).await.unwrap());
        assert_eq!(
            store.summary("j").await.unwrap().as_deref(),
            Some(&b"fresh"[..])
        );
    }

    #[tokio::test]
    async fn a_status_no_job_has_is_a_decode_error_naming_the_column() {
        let dir = tempfile::tempdir().unwrap();
        let store = store_with_one_job(&dir).await;
        assert_eq!(Status::from_column("running").unwrap(), Status::Running);
        sqlx::query("UPDATE simulations SET status = 'paused' WHERE id = 'j'")
            .execute(store.pool())
            .await
            .unwrap();
        match store.get("j").await {
            Err(sqlx::Error::ColumnDecode { index, source }) => {
                assert_eq!(index, "status");
                assert!(source.to_string().contains("\"paused\""), "{source}");
            }
            other => panic!("expected a decode error, got {other:?}"),
        }
    }
}
