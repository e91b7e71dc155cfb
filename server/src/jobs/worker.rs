//! Workers: each takes the oldest queued job from the store, runs the simulation on a
//! blocking thread and stores the outcome. The number of workers bounds the concurrency.
//!
//! A run stops early through its progress closure: on a cancel request, at the job's time
//! limit, or at shutdown (then the job goes back to the queue, to be resumed by the next
//! process). A panic inside the model is caught and fails only that job.
//!
//! Each worker has an id (`HOST-PID-RANDOM/N`) and renews the lease of the job it runs every
//! second, storing its progress at the same time ([`Store::renew`]); when the job turns out
//! to be no longer its own (cancelled by any server, or taken over by another worker after
//! the lease expired) the run stops and stores nothing. The same loop runs inside
//! `rattle serve` and in `rattle worker` processes.

use super::store::{Claimed, Store};
use crate::artifacts::{Artifacts, RunData, Written};
use model::{Gearbox, SimulationError};
use std::collections::HashMap;
use std::ops::ControlFlow;
use std::panic::AssertUnwindSafe;
use std::sync::atomic::{AtomicBool, AtomicU8, AtomicU64, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};
use tokio::sync::Notify;
use tokio_util::sync::CancellationToken;

/// After this many runs cut short by the process dying, a job is given up: it may be what
/// kills the process. (A process killed from outside, kill -9 or a crash elsewhere, costs
/// the job no attempt; so the limit is generous.)
pub const MAX_INTERRUPTIONS: i64 = 10;

/// Why a run was asked to stop.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u8)]
enum Stop {
    None = 0,
    Cancel = 1,
    Timeout = 2,
    Shutdown = 3,
}

/// Live state of one running job, shared with its blocking thread.
#[derive(Debug)]
pub struct RunControl {
    progress: AtomicU64,
    stop: AtomicU8,
    started: Instant,
}

impl RunControl {
    fn new() -> RunControl {
        RunControl {
            progress: AtomicU64::new(0f64.to_bits()),
            stop: AtomicU8::new(Stop::None as u8),
            started: Instant::now(),
        }
    }

    /// Fraction done, 0..1.
    pub fn progress(&self) -> f64 {
        f64::from_bits(self.progress.load(Ordering::Relaxed))
    }

    /// Time left at the pace so far (`None` before the first percent: no pace yet).
    fn remaining(&self) -> Option<Duration> {
        let p = self.progress();
        (p >= 0.01).then(|| self.started.elapsed().mul_f64((1.0 - p).max(0.0) / p))
    }

    /// Asks the run to stop for `reason`, unless it was already asked for another.
    fn request_stop(&self, reason: Stop) {
        let _ = self.stop.compare_exchange(
            Stop::None as u8,
            reason as u8,
            Ordering::SeqCst,
            Ordering::SeqCst,
        );
    }

    fn stop_reason(&self) -> Stop {
        match self.stop.load(Ordering::SeqCst) {
            1 => Stop::Cancel,
            2 => Stop::Timeout,
            3 => Stop::Shutdown,
            _ => Stop::None,
        }
    }
}

/// The in-memory side of the job system: wakes workers, tracks running jobs.
#[derive(Debug)]
pub struct Runner {
    /// This process's part of its workers' ids.
    process_id: String,
    /// The lease a worker takes on a job, renewed every second.
    lease: Duration,
    wake: Notify,
    running: Mutex<HashMap<String, Arc<RunControl>>>,
    stopping: AtomicBool,
    shutdown: CancellationToken,
    job_timeout: Duration,
    /// Smoothed run time of recent jobs, ms (for `Retry-After`).
    typical_run_ms: AtomicU64,
}

impl Runner {
    /// A runner whose jobs get `job_timeout` of wall-clock time each and whose workers take
    /// leases of `lease` on them.
    pub fn new(job_timeout: Duration, lease: Duration) -> Runner {
        Runner {
            process_id: process_id(),
            lease,
            wake: Notify::new(),
            running: Mutex::new(HashMap::new()),
            stopping: AtomicBool::new(false),
            shutdown: CancellationToken::new(),
            job_timeout,
            typical_run_ms: AtomicU64::new(5_000),
        }
    }

    /// Jobs were queued: wake the idle workers (and leave a wake-up for one that is about
    /// to wait).
    pub fn job_queued(&self) {
        self.wake.notify_waiters();
        self.wake.notify_one();
    }

    /// `HOST-PID-RANDOM`: this process, the part of its workers' ids before the `/`.
    pub fn process_id(&self) -> &str {
        &self.process_id
    }

    /// The id of this process's worker number `n`.
    pub fn worker_id(&self, n: usize) -> String {
        format!("{}/{n}", self.process_id)
    }

    /// Live progress of a running job, if this process runs it.
    pub fn progress(&self, id: &str) -> Option<f64> {
        self.lock().get(id).map(|c| c.progress())
    }

    /// Asks the run of `id` to stop because it was cancelled.
    pub fn cancel(&self, id: &str) {
        if let Some(control) = self.lock().get(id) {
            control.request_stop(Stop::Cancel);
        }
    }

    /// Number of jobs running in this process.
    pub fn running_count(&self) -> usize {
        self.lock().len()
    }

    /// Typical run time of a job, s (smoothed over recent jobs).
    pub fn typical_run_s(&self) -> f64 {
        self.typical_run_ms.load(Ordering::Relaxed) as f64 / 1000.0
    }

    /// Seconds until a worker is likely to take the next queued job (a place in the queue
    /// frees): the least time left of the running jobs at their pace so far, else the typical
    /// run time; 1 to 3600.
    pub fn next_free_s(&self) -> u64 {
        let typical = Duration::from_secs_f64(self.typical_run_s());
        let soonest = self
            .lock()
            .values()
            .map(|c| c.remaining().unwrap_or(typical))
            .min()
            .unwrap_or(typical);
        soonest.as_secs_f64().ceil().clamp(1.0, 3600.0) as u64
    }

    /// Resolves once shutdown was asked for.
    pub async fn shutdown_requested(&self) {
        self.shutdown.cancelled().await;
    }

    /// Shutdown: workers take no new jobs, running jobs stop and go back to the queue.
    pub fn stop(&self) {
        self.stop_within(Duration::ZERO);
    }

    /// Shutdown with a grace period: workers take no new jobs; running jobs that will not
    /// finish within `grace` at their pace so far stop now and go back to the queue, the
    /// others may finish (call [`Runner::stop`] when the grace period is over).
    pub fn stop_within(&self, grace: Duration) {
        self.stopping.store(true, Ordering::SeqCst);
        for control in self.lock().values() {
            if control.remaining().is_none_or(|left| left > grace) {
                control.request_stop(Stop::Shutdown);
            }
        }
        self.shutdown.cancel();
    }

    fn lock(&self) -> std::sync::MutexGuard<'_, HashMap<String, Arc<RunControl>>> {
        // The map holds no invariant a panicking holder could break.
        self.running.lock().unwrap_or_else(|e| e.into_inner())
    }

    fn register(&self, id: &str) -> Arc<RunControl> {
        let control = Arc::new(RunControl::new());
        if self.stopping.load(Ordering::SeqCst) {
            control.request_stop(Stop::Shutdown);
        }
        self.lock().insert(id.to_string(), control.clone());
        control
    }

    fn unregister(&self, id: &str) {
        self.lock().remove(id);
    }

    fn record_run_time(&self, elapsed: Duration) {
        let old = self.typical_run_ms.load(Ordering::Relaxed) as f64;
        let new = 0.8 * old + 0.2 * elapsed.as_millis() as f64;
        self.typical_run_ms
            .store(new.max(1.0) as u64, Ordering::Relaxed);
    }
}

/// `HOST-PID-RANDOM`: which machine and process a worker runs in, unique across restarts.
fn process_id() -> String {
    let host = std::fs::read_to_string("/proc/sys/kernel/hostname")
        .ok()
        .or_else(|| std::env::var("HOSTNAME").ok())
        .map(|h| h.trim().to_string())
        .filter(|h| !h.is_empty())
        .unwrap_or_else(|| "host".into());
    let random = super::new_id().map_or_else(|_| "0".into(), |id| id[..8].to_string());
    format!("{host}-{}-{random}", std::process::id())
}

/// Worker number `n`: runs jobs until shutdown, writing their artifacts to `artifacts`.
pub async fn work(store: Store, runner: Arc<Runner>, artifacts: Artifacts, n: usize) {
    let me = runner.worker_id(n);
    loop {
        if runner.stopping.load(Ordering::SeqCst) {
            return;
        }
        match store.claim_next(&me, runner.lease).await {
            Ok(Some(claimed)) => run_job(&store, &runner, &artifacts, &me, claimed).await,
            Ok(None) => {
                tokio::select! {
                    () = runner.wake.notified() => {}
                    // Also poll now and then: another process may share the database.
                    () = tokio::time::sleep(Duration::from_secs(2)) => {}
                    () = runner.shutdown.cancelled() => return,
                }
            }
            Err(e) => {
                tracing::error!(error = %e, "cannot take a job from the store");
                tokio::select! {
                    () = tokio::time::sleep(Duration::from_secs(1)) => {}
                    () = runner.shutdown.cancelled() => return,
                }
            }
        }
    }
}

/// How a run ended.
enum Outcome {
    Succeeded(Box<model::SimulationResult>),
    Failed(String),
    Cancelled,
    Requeue,
}

/// Runs `f` on a thread of its own and awaits its value. Simulations and the writing of
/// their files run this way, not on tokio's blocking pool: that pool (bounded, see
/// `app::serve`) serves downloads, and a slow reader holding one of its threads must never
/// delay a simulation. Their number is bounded by the workers.
async fn on_own_thread<T: Send + 'static>(
    f: impl FnOnce() -> T + Send + 'static,
) -> Result<T, String> {
    let (tx, rx) = tokio::sync::oneshot::channel();
    std::thread::Builder::new()
        .name("rattle-run".into())
        .spawn(move || {
            let _ = tx.send(f());
        })
        .map_err(|e| e.to_string())?;
    rx.await
        .map_err(|_| "the thread ended without an answer".to_string())
}

/// Writes the artifacts of a finished run off the async threads; a failure (or a panic)
/// fails the job.
async fn store_artifacts(
    artifacts: &Artifacts,
    id: &str,
    result: Box<model::SimulationResult>,
) -> Result<Written, String> {
    let (artifacts, id) = (artifacts.clone(), id.to_string());
    on_own_thread(move || {
        std::panic::catch_unwind(AssertUnwindSafe(|| {
            let start = std::time::Instant::now();
            let data = RunData::from_result(*result).map_err(|e| e.to_string())?;
            let split = start.elapsed();
            let written = artifacts.write(&id, &data).map_err(|e| e.to_string());
            tracing::debug!(
                split_s = split.as_secs_f64(),
                write_s = (start.elapsed() - split).as_secs_f64(),
                "result split and its files written"
            );
            written
        }))
        .map_err(|p| format!("panicked: {}", panic_message(p.as_ref())))?
    })
    .await?
    .map_err(|e| format!("the result could not be stored: {e}"))
}

/// Renews the lease of job `id` (and stores its progress) every second, or three times a
/// lease when that is shorter, until dropped; asks the run to stop when the job is no longer
/// `worker`'s. A database that does not answer is retried: the run carries on meanwhile.
async fn heartbeat(
    store: Store,
    id: String,
    worker: String,
    lease: Duration,
    control: Arc<RunControl>,
) {
    let every = (lease / 3).min(Duration::from_secs(1));
    loop {
        tokio::time::sleep(every).await;
        match store.renew(&id, &worker, lease, control.progress()).await {
            Ok(true) => {}
            Ok(false) => {
                tracing::info!(job = %id, "the job is no longer this worker's (cancelled or \
                    taken over): stopping its run");
                control.request_stop(Stop::Cancel);
                return;
            }
            Err(e) => tracing::warn!(job = %id, error = %e, "cannot renew the lease"),
        }
    }
}

/// Retries `write` (the storing of a job's outcome) while the database does not answer,
/// for up to two minutes: a worker cut off from the database for a while still delivers
/// its result, unless its lease was taken meanwhile (then the write answers false).
async fn with_retries<F, Fut>(id: &str, mut write: F) -> Result<bool, sqlx::Error>
where
    F: FnMut() -> Fut,
    Fut: std::future::Future<Output = Result<bool, sqlx::Error>>,
{
    let deadline = Instant::now() + Duration::from_secs(120);
    loop {
        match write().await {
            Err(e) if Instant::now() < deadline => {
                tracing::warn!(job = %id, error = %e, "cannot store the outcome yet; retrying");
                tokio::time::sleep(Duration::from_secs(1)).await;
            }
            other => return other,
        }
    }
}

async fn run_job(
    store: &Store,
    runner: &Runner,
    artifacts: &Artifacts,
    me: &str,
    claimed: Claimed,
) {
    let id = claimed.job.id.clone();
    let outcome = if claimed.job.interruptions >= MAX_INTERRUPTIONS {
        Outcome::Failed(format!(
            "given up after {MAX_INTERRUPTIONS} runs cut short by the server process dying \
             (it may be this job that kills it)"
        ))
    } else {
        match Gearbox::from_json(&claimed.config) {
            // Stored configurations were validated on submission; a newer model may be
            // stricter.
            Err(errors) => Outcome::Failed(errors.to_string()),
            Ok(gearbox) => {
                tracing::info!(job = %id, interruptions = claimed.job.interruptions,
                    "simulation started");
                let control = runner.register(&id);
                let beat = tokio::spawn(heartbeat(
                    store.clone(),
                    id.clone(),
                    me.to_string(),
                    runner.lease,
                    control.clone(),
                ));
                let started = Instant::now();
                let outcome = simulate(
                    gearbox,
                    control.clone(),
                    runner.job_timeout,
                    |g, progress| model::simulate_with(g, progress),
                )
                .await;
                beat.abort();
                runner.unregister(&id);
                if matches!(outcome, Outcome::Succeeded(_)) {
                    runner.record_run_time(started.elapsed());
                }
                outcome
            }
        }
    };
    let (stored, done) = match outcome {
        Outcome::Succeeded(result) => match store_artifacts(artifacts, &id, result).await {
            Ok(written) => {
                let stored = with_retries(&id, || store.succeed(&id, me, &written)).await;
                if !matches!(stored, Ok(true)) {
                    // Cancelled meanwhile (or the database failed): the files go too.
                    let _ = artifacts.remove(&id);
                }
                (stored, "simulation succeeded".to_string())
            }
            Err(error) => (
                with_retries(&id, || store.fail(&id, me, &error)).await,
                format!("simulation failed: {error}"),
            ),
        },
        Outcome::Failed(error) => (
            with_retries(&id, || store.fail(&id, me, &error)).await,
            format!("simulation failed: {error}"),
        ),
        Outcome::Requeue => (
            store.requeue(&id, me).await,
            "simulation put back in queue".into(),
        ),
        // The cancel request has marked the job already (or another worker has it now).
        Outcome::Cancelled => (Ok(true), "simulation cancelled".into()),
    };
    log_outcome(&id, stored, &done);
}

fn log_outcome(id: &str, stored: Result<bool, sqlx::Error>, done: &str) {
    match stored {
        Err(e) => tracing::error!(job = %id, error = %e, "cannot store the outcome"),
        Ok(false) => tracing::info!(job = %id, "job changed meanwhile (cancelled?)"),
        Ok(true) => tracing::info!(job = %id, "{done}"),
    }
}

/// The signature of `model::simulate_with` with the progress closure made a trait object.
type Progress<'a> = &'a mut dyn FnMut(f64) -> ControlFlow<()>;

/// Runs `run` (the model) on a blocking thread; a panic becomes a failure.
async fn simulate<R>(
    gearbox: Gearbox,
    control: Arc<RunControl>,
    timeout: Duration,
    run: R,
) -> Outcome
where
    R: FnOnce(&Gearbox, Progress<'_>) -> Result<model::SimulationResult, SimulationError>
        + Send
        + 'static,
{
    let thread_control = control.clone();
    let task = on_own_thread(move || {
        let deadline = Instant::now() + timeout;
        std::panic::catch_unwind(AssertUnwindSafe(|| {
            run(&gearbox, &mut |fraction| {
                let c = &thread_control;
                c.progress
                    .store(fraction.clamp(0.0, 1.0).to_bits(), Ordering::Relaxed);
                if Instant::now() > deadline {
                    c.request_stop(Stop::Timeout);
                }
                if c.stop_reason() == Stop::None {
                    ControlFlow::Continue(())
                } else {
                    ControlFlow::Break(())
                }
            })
        }))
    });
    match task.await {
        Ok(Ok(Ok(result))) => Outcome::Succeeded(Box::new(result)),
        Ok(Ok(Err(SimulationError::Cancelled { time }))) => match control.stop_reason() {
            Stop::Shutdown => Outcome::Requeue,
            Stop::Timeout => Outcome::Failed(format!(
                "the simulation exceeded the time limit of {} (stopped at t = {time:.4} s)",
                humantime::format_duration(timeout)
            )),
            Stop::Cancel | Stop::None => Outcome::Cancelled,
        },
        Ok(Ok(Err(e))) => Outcome::Failed(e.to_string()),
        Ok(Err(panic)) => Outcome::Failed(format!(
            "the simulation panicked: {}",
            panic_message(panic.as_ref())
        )),
        Err(e) => Outcome::Failed(format!("the simulation thread failed: {e}")),
    }
}

fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "(no message)".to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn gearbox() -> Gearbox {
        model::reference_gearbox()
    }

    /// A stand-in for the model that reports progress until told to stop.
    fn until_stopped(
        _: &Gearbox,
        progress: Progress<'_>,
    ) -> Result<model::SimulationResult, SimulationError> {
        let mut t = 0.0_f64;
        loop {
            t += 1e-3;
            if progress(t.min(0.99)).is_break() {
                return Err(SimulationError::Cancelled { time: t });
            }
            std::thread::sleep(Duration::from_millis(1));
        }
    }

    /// A running job `fraction` done after `elapsed`.
    fn paced(runner: &Runner, id: &str, fraction: f64, elapsed: Duration) -> Arc<RunControl> {
        let control = Arc::new(RunControl {
            progress: AtomicU64::new(fraction.to_bits()),
            stop: AtomicU8::new(Stop::None as u8),
            started: Instant::now() - elapsed,
        });
        runner.lock().insert(id.to_string(), control.clone());
        control
    }

    #[test]
    fn retry_after_is_the_least_time_left_and_the_grace_period_spares_who_can_finish() {
        let runner = Runner::new(Duration::from_secs(60), Duration::from_secs(30));
        // Nothing running: the typical run time (5 s before any run).
        assert_eq!(runner.next_free_s(), 5);
        // 10 s left and 20 s left: a place frees in 10 s.
        let soon = paced(&runner, "soon", 0.5, Duration::from_secs(10));
        let late = paced(&runner, "late", 0.8, Duration::from_secs(80));
        let s = runner.next_free_s();
        assert!((10..=11).contains(&s), "{s}");
        // A 15 s grace period: the first may finish, the second goes back to the queue.
        runner.stop_within(Duration::from_secs(15));
        assert_eq!(soon.stop_reason(), Stop::None);
        assert_eq!(late.stop_reason(), Stop::Shutdown);
        runner.stop();
        assert_eq!(soon.stop_reason(), Stop::Shutdown);
    }

    #[tokio::test]
    async fn a_panic_fails_the_job_with_its_message() {
        let outcome = simulate(
            gearbox(),
            Arc::new(RunControl::new()),
            Duration::from_secs(5),
            |_, _| panic!("boom in the model"),
        )
        .await;
        match outcome {
            Outcome::Failed(e) => assert_eq!(e, "the simulation panicked: boom in the model"),
            _ => panic!("a panic must fail the job"),
        }
    }

    #[tokio::test]
    async fn a_model_error_fails_the_job() {
        let outcome = simulate(
            gearbox(),
            Arc::new(RunControl::new()),
            Duration::from_secs(5),
            |_, _| {
                Err(SimulationError::NonFinite {
                    time: 0.5,
                    what: "film 3rd drive".into(),
                })
            },
        )
        .await;
        match outcome {
            Outcome::Failed(e) => assert!(e.contains("film 3rd drive"), "{e}"),
            _ => panic!("an error must fail the job"),
        }
    }

    #[tokio::test]
    async fn the_time_limit_stops_the_run() {
        let outcome = simulate(
            gearbox(),
            Arc::new(RunControl::new()),
            Duration::from_millis(50),
            until_stopped,
        )
        .await;
        match outcome {
            Outcome::Failed(e) => assert!(e.contains("time limit of 50ms"), "{e}"),
            _ => panic!("the time limit must fail the job"),
        }
    }

    #[tokio::test]
    async fn cancel_and_shutdown_stop_the_run() {
        for (stop, expect_requeue) in [(Stop::Cancel, false), (Stop::Shutdown, true)] {
            let control = Arc::new(RunControl::new());
            let remote = control.clone();
            let run = tokio::spawn(simulate(
                gearbox(),
                control,
                Duration::from_secs(60),
                until_stopped,
            ));
            while remote.progress() == 0.0 {
                tokio::time::sleep(Duration::from_millis(2)).await;
            }
            remote.request_stop(stop);
            match run.await.unwrap() {
                Outcome::Requeue => assert!(expect_requeue),
                Outcome::Cancelled => assert!(!expect_requeue),
                _ => panic!("unexpected outcome for {stop:?}"),
            }
        }
    }
}
