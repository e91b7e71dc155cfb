//! The application: shared state, start-up (database, recovery, workers, listener) and
//! graceful shutdown.

use crate::artifacts::Artifacts;
use crate::jobs::store::{Backend, JOBS_CHANNEL, redact};
use crate::jobs::{Runner, Store, worker};
use crate::maps::MapCache;
use crate::routes;
use crate::settings::Settings;
use std::io::{IsTerminal, Write};
use std::net::SocketAddr;
use std::sync::Arc;
use std::time::Duration;
use tokio::net::TcpListener;
use tokio::sync::Mutex;
use tokio::task::JoinHandle;
use tokio_util::sync::CancellationToken;

/// Everything the request handlers and workers share.
#[derive(Debug)]
pub struct App {
    /// The settings the server was started with.
    pub settings: Settings,
    /// Jobs and results.
    pub store: Store,
    /// The runs' Parquet files.
    pub artifacts: Artifacts,
    /// Serialises the restoring of a run's files (from a result document of an earlier
    /// version, or by computing the run again): one at a time, and a second request for
    /// the same run finds it done.
    pub restoring: Mutex<()>,
    /// The time-frequency maps computed on demand: stored once per run, channel and
    /// transform, at most one computation per core at a time.
    pub maps: MapCache,
    /// Running jobs and the workers' wake-up.
    pub runner: Arc<Runner>,
    /// Serialises "is the queue full?" with the insert that follows, so that the queue
    /// never grows past its capacity.
    pub admission: Mutex<()>,
    /// Bearer tokens allowed to submit and cancel (empty: no access control).
    pub tokens: Vec<String>,
}

/// The state handed to every handler.
#[derive(Debug, Clone)]
pub struct AppState(pub Arc<App>);

impl std::ops::Deref for AppState {
    type Target = App;
    fn deref(&self) -> &App {
        &self.0
    }
}

/// Why the server could not start.
#[derive(Debug, thiserror::Error)]
pub enum StartError {
    /// The settings cannot work (an unsupported database URL, workers without a shared
    /// database, ...).
    #[error("{0}")]
    Settings(String),
    /// The database could not be opened or migrated.
    #[error("cannot open the database {url}: {source}")]
    Database {
        /// The database URL.
        url: String,
        /// The cause.
        source: sqlx::Error,
    },
    /// The address could not be bound.
    #[error("cannot listen on {addr}: {source}")]
    Bind {
        /// The address.
        addr: SocketAddr,
        /// The cause.
        source: std::io::Error,
    },
}

/// A started server: listening, with its workers running.
#[derive(Debug)]
pub struct RunningServer {
    addr: SocketAddr,
    app: Arc<App>,
    http_shutdown: CancellationToken,
    http: JoinHandle<std::io::Result<()>>,
    workers: Vec<JoinHandle<()>>,
}

/// The job side of a process (a server or a `rattle worker`): the store, the runner, the
/// runs' files, and the workers' tasks.
#[derive(Debug)]
pub struct Jobs {
    /// Jobs and results.
    pub store: Store,
    /// Running jobs and the workers' wake-up.
    pub runner: Arc<Runner>,
    /// The runs' Parquet files.
    pub artifacts: Artifacts,
    /// The workers (and the listener that wakes them).
    pub tasks: Vec<JoinHandle<()>>,
}

/// Opens the database (refusing an unsupported URL), puts jobs a previous process left
/// running back in the queue (SQLite: its one process), and starts `settings.worker_count()`
/// workers, woken by `LISTEN/NOTIFY` on PostgreSQL (with polling as the fallback).
pub async fn start_jobs(settings: &Settings) -> Result<Jobs, StartError> {
    let url = settings.database_url();
    let backend = Backend::of_url(&url).map_err(StartError::Settings)?;
    let database = |source| StartError::Database {
        url: redact(&url),
        source,
    };
    let store = Store::connect_with(&url, settings.db_connections)
        .await
        .map_err(database)?;
    if backend == Backend::Sqlite {
        match store.recover().await {
            Ok(0) => {}
            Ok(n) => tracing::info!(jobs = n, "jobs of a previous run put back in the queue"),
            Err(source) => return Err(database(source)),
        }
    }
    let runner = Arc::new(Runner::new(settings.job_timeout, settings.lease));
    let artifacts = Artifacts::new(
        settings.artifacts_dir(),
        settings.artifacts_max_mb.saturating_mul(1 << 20),
    );
    let workers = settings.worker_count();
    let mut tasks: Vec<JoinHandle<()>> = (0..workers)
        .map(|n| {
            tokio::spawn(worker::work(
                store.clone(),
                runner.clone(),
                artifacts.clone(),
                n,
            ))
        })
        .collect();
    if backend == Backend::Postgres && workers > 0 {
        // Counted by /healthz from the start.
        store
            .worker_seen(runner.process_id(), workers)
            .await
            .map_err(database)?;
        tasks.push(tokio::spawn(listen_for_jobs(url, runner.clone())));
        tasks.push(tokio::spawn(announce_workers(
            store.clone(),
            runner.clone(),
            workers,
            settings.lease,
        )));
    }
    Ok(Jobs {
        store,
        runner,
        artifacts,
        tasks,
    })
}

/// Tells the database, every third of a lease, that this process runs `threads` simulations
/// at a time (`/healthz` of every server counts them); at shutdown, that it stops.
async fn announce_workers(store: Store, runner: Arc<Runner>, threads: usize, lease: Duration) {
    let id = runner.process_id();
    loop {
        tokio::select! {
            () = tokio::time::sleep(lease / 3) => {}
            () = runner.shutdown_requested() => break,
        }
        if let Err(e) = store.worker_seen(id, threads).await {
            tracing::warn!(error = %e, "cannot announce this process's workers");
        }
    }
    let _ = store.worker_gone(id).await;
}

/// Wakes the workers on every `NOTIFY rattle_jobs` (a job queued by any process) until
/// shutdown. A lost connection is made again; the workers poll meanwhile.
async fn listen_for_jobs(url: String, runner: Arc<Runner>) {
    let mut listener: Option<sqlx::postgres::PgListener> = None;
    loop {
        if listener.is_none() {
            match sqlx::postgres::PgListener::connect(&url).await {
                Ok(mut l) => match l.listen(JOBS_CHANNEL).await {
                    Ok(()) => listener = Some(l),
                    Err(e) => tracing::warn!(error = %e, "cannot LISTEN for new jobs"),
                },
                Err(e) => tracing::warn!(error = %e, "cannot connect to LISTEN for new jobs"),
            }
        }
        let Some(l) = listener.as_mut() else {
            tokio::select! {
                () = tokio::time::sleep(Duration::from_secs(2)) => continue,
                () = runner.shutdown_requested() => return,
            }
        };
        tokio::select! {
            received = l.recv() => match received {
                Ok(_) => runner.job_queued(),
                Err(e) => {
                    tracing::warn!(error = %e, "lost the connection that listens for new jobs");
                    listener = None;
                }
            },
            () = runner.shutdown_requested() => return,
        }
    }
}

/// Opens the database, puts jobs a previous process left running back in the queue,
/// starts the workers and listens. Returns once the server accepts connections.
pub async fn start(settings: Settings) -> Result<RunningServer, StartError> {
    let listener = TcpListener::bind(settings.addr)
        .await
        .map_err(|source| StartError::Bind {
            addr: settings.addr,
            source,
        })?;
    let addr = listener.local_addr().map_err(|source| StartError::Bind {
        addr: settings.addr,
        source,
    })?;
    let Jobs {
        store,
        runner,
        artifacts,
        tasks: mut workers,
    } = start_jobs(&settings).await?;
    let worker_count = settings.worker_count();
    let app = Arc::new(App {
        tokens: settings.tokens(),
        artifacts,
        restoring: Mutex::new(()),
        maps: MapCache::new(std::thread::available_parallelism().map_or(1, |n| n.get())),
        settings,
        store,
        runner,
        admission: Mutex::new(()),
    });
    if let Some(keep) = app.settings.keep_results {
        workers.push(tokio::spawn(retention(app.clone(), keep)));
    }
    let router = routes::router(AppState(app.clone()));
    let http_shutdown = CancellationToken::new();
    let limits = crate::connections::Limits {
        header_timeout: app.settings.header_timeout,
        max_connections: app.settings.max_connections,
        send_timeout: app.settings.send_timeout,
    };
    let http = tokio::spawn(crate::connections::serve(
        listener,
        router,
        limits,
        http_shutdown.clone(),
    ));
    tracing::info!(%addr, workers = worker_count, "rattle service started");
    Ok(RunningServer {
        addr,
        app,
        http_shutdown,
        http,
        workers,
    })
}

impl RunningServer {
    /// The address actually bound (the real port when asked for port 0).
    pub fn addr(&self) -> SocketAddr {
        self.addr
    }

    /// `http://host:port` of the server.
    pub fn url(&self) -> String {
        format!("http://{}", self.addr)
    }

    /// The shared application state.
    pub fn app(&self) -> &Arc<App> {
        &self.app
    }

    /// Graceful shutdown: stops accepting requests; running simulations that can finish
    /// within `--shutdown-grace` (at their pace so far) finish and are stored, the others
    /// stop at once and go back to the queue (the next start runs them again); waits for the
    /// workers and closes the database.
    pub async fn shutdown(self) {
        let late = begin_stop(&self.app.runner, self.app.settings.shutdown_grace);
        self.http_shutdown.cancel();
        // Open connections get a moment to finish their requests.
        match tokio::time::timeout(Duration::from_secs(10), self.http).await {
            Ok(Ok(Ok(()))) => {}
            Ok(Ok(Err(e))) => tracing::error!(error = %e, "HTTP server failed"),
            Ok(Err(e)) => tracing::error!(error = %e, "HTTP server task failed"),
            Err(_) => tracing::warn!("connections still open after 10 s; closing"),
        }
        finish_stop(self.workers, late, &self.app.store).await;
        tracing::info!("rattle service stopped");
    }
}

/// Deletes results older than `keep` now and then (every quarter of `keep`, between a
/// second and an hour), until shutdown. Their jobs stay, `expired`, saying when and why.
async fn retention(app: Arc<App>, keep: Duration) {
    let every = (keep / 4).clamp(Duration::from_secs(1), Duration::from_secs(3600));
    loop {
        let now = crate::jobs::store::now_ms();
        let cutoff = now - keep.as_millis().min(i64::MAX as u128) as i64;
        let stamp = humantime::format_rfc3339_seconds(std::time::SystemTime::now());
        let reason = format!(
            "the result was deleted on {stamp} by this server's retention setting: results are \
             kept {} after their run (the configuration is still here: run it again to get \
             the same result)",
            humantime::format_duration(keep)
        );
        match app.store.expire_finished_before(cutoff, &reason).await {
            Ok(ids) => {
                for id in &ids {
                    if let Err(e) = app.artifacts.remove(id) {
                        tracing::warn!(job = %id, error = %e, "cannot remove the files");
                    }
                }
                if !ids.is_empty() {
                    tracing::info!(
                        results = ids.len(),
                        "results deleted by the retention setting"
                    );
                }
            }
            Err(e) => tracing::error!(error = %e, "retention sweep failed"),
        }
        tokio::select! {
            () = tokio::time::sleep(every) => {}
            () = app.runner.shutdown_requested() => return,
        }
    }
}

/// `rattle serve`: runs the service until SIGINT or SIGTERM. Prints
/// `rattle listening on http://HOST:PORT` on standard output once it accepts connections.
pub fn serve(settings: Settings) -> Result<(), String> {
    init_logging();
    crate::alloc::return_large_blocks_to_the_system();
    let runtime = tokio::runtime::Builder::new_multi_thread()
        .enable_all()
        // Simulations run on blocking threads, bounded by the workers; HTTP needs few.
        .worker_threads(settings.worker_count().clamp(2, 4))
        // File reads, channel windows and CSV writers run on blocking threads; a bound keeps
        // 40 downloads from spreading over hundreds of threads, each with its own allocator
        // arena (356 MB instead of 474 MB at the peak of docs/performance.md's load test).
        // Simulations have threads of their own (`jobs::worker`), so they never wait here.
        .max_blocking_threads(16)
        .build()
        .map_err(|e| format!("cannot start the async runtime: {e}"))?;
    runtime.block_on(async {
        let server = start(settings).await.map_err(|e| e.to_string())?;
        let shutdown = shutdown_signal();
        {
            let mut stdout = std::io::stdout().lock();
            writeln!(stdout, "rattle listening on {}", server.url())
                .and_then(|()| stdout.flush())
                .map_err(|e| format!("cannot write to standard output: {e}"))?;
        }
        shutdown.await;
        tracing::info!("shutdown requested");
        server.shutdown().await;
        Ok(())
    })
}

/// `rattle worker`: runs jobs of a shared PostgreSQL database until SIGINT or SIGTERM, then
/// lets the runs that can finish within the grace period finish and gives the others back
/// to the queue. Prints `rattle worker WORKER_ID running N simulations at a time` on
/// standard output once it takes jobs.
pub fn work(worker: crate::settings::WorkerSettings) -> Result<(), String> {
    init_logging();
    crate::alloc::return_large_blocks_to_the_system();
    match Backend::of_url(&worker.database_url)? {
        Backend::Postgres => {}
        Backend::Sqlite => {
            return Err(format!(
                "rattle worker needs a database shared between processes, PostgreSQL \
                 (--database postgres://...); {:?} is a SQLite file, which belongs to one \
                 `rattle serve` (run its workers there with --workers N)",
                worker.database_url
            ));
        }
    }
    let settings = worker.as_server();
    let runtime = tokio::runtime::Builder::new_multi_thread()
        .enable_all()
        .worker_threads(2)
        .build()
        .map_err(|e| format!("cannot start the async runtime: {e}"))?;
    runtime.block_on(async {
        let jobs = start_jobs(&settings).await.map_err(|e| e.to_string())?;
        let count = settings.worker_count();
        let shutdown = shutdown_signal();
        {
            let mut stdout = std::io::stdout().lock();
            writeln!(
                stdout,
                "rattle worker {} running {count} simulation{} at a time",
                jobs.runner.process_id(),
                if count == 1 { "" } else { "s" }
            )
            .and_then(|()| stdout.flush())
            .map_err(|e| format!("cannot write to standard output: {e}"))?;
        }
        tracing::info!(workers = count, "rattle worker started");
        shutdown.await;
        tracing::info!("shutdown requested");
        stop_jobs(jobs, settings.shutdown_grace).await;
        Ok(())
    })
}

/// Stops the workers: runs that can finish within `grace` (at their pace so far) finish and
/// are stored, the others stop and go back to the queue; then closes the database.
async fn stop_jobs(jobs: Jobs, grace: Duration) {
    let late = begin_stop(&jobs.runner, grace);
    finish_stop(jobs.tasks, late, &jobs.store).await;
}

/// The first half of a shutdown: workers take no new jobs, runs that will not finish within
/// `grace` stop now; the returned task stops the others when `grace` is over.
fn begin_stop(runner: &Arc<Runner>, grace: Duration) -> JoinHandle<()> {
    runner.stop_within(grace);
    let runner = runner.clone();
    tokio::spawn(async move {
        tokio::time::sleep(grace).await;
        // Whatever still runs goes back to the queue.
        runner.stop();
    })
}

/// The second half: waits for the workers (and the other tasks), then closes the database.
async fn finish_stop(tasks: Vec<JoinHandle<()>>, late: JoinHandle<()>, store: &Store) {
    for task in tasks {
        if let Err(e) = task.await {
            tracing::error!(error = %e, "worker task failed");
        }
    }
    late.abort();
    store.close().await;
}

/// Listens for SIGINT (Ctrl-C) and SIGTERM from the moment it is called, and resolves on
/// the first of them. Called before the ready line is printed: a supervisor (or a test) that
/// sends SIGTERM as soon as it has read the address then gets the graceful shutdown, not the
/// signal's default action (found when the tests ran one process per test, under load).
fn shutdown_signal() -> impl std::future::Future<Output = ()> {
    #[cfg(unix)]
    {
        use tokio::signal::unix::{SignalKind, signal};
        let interrupt = signal(SignalKind::interrupt());
        let terminate = signal(SignalKind::terminate());
        async move {
            tokio::select! {
                () = received(interrupt, "SIGINT") => {}
                () = received(terminate, "SIGTERM") => {}
            }
        }
    }
    #[cfg(not(unix))]
    {
        async {
            if let Err(e) = tokio::signal::ctrl_c().await {
                tracing::error!(error = %e, "cannot listen for Ctrl-C");
                std::future::pending::<()>().await;
            }
        }
    }
}

/// Resolves when the registered signal arrives; never, if it could not be registered.
#[cfg(unix)]
async fn received(signal: std::io::Result<tokio::signal::unix::Signal>, name: &str) {
    match signal {
        Ok(mut signal) => {
            signal.recv().await;
        }
        Err(e) => {
            tracing::error!(error = %e, "cannot listen for {name}");
            std::future::pending::<()>().await;
        }
    }
}

/// Logs to standard error (standard output carries only the "listening" line); the level
/// comes from `RUST_LOG` (default `info`).
fn init_logging() {
    let filter = tracing_subscriber::EnvFilter::try_from_default_env()
        .unwrap_or_else(|_| tracing_subscriber::EnvFilter::new("info"));
    let _ = tracing_subscriber::fmt()
        .with_env_filter(filter)
        .with_writer(std::io::stderr)
        .with_ansi(std::io::stderr().is_terminal())
        .try_init();
}
