//! Nothing accepted is lost: jobs survive a crash and a graceful shutdown, finished results
//! survive restarts.

use crate::helpers::{JOB_WAIT, config, spawn_app, spawn_app_with};
use serde_json::{Value, json};

/// A job long enough to be surely caught running by 20-ms polls: 2 s of simulated time take
/// about 0.4 s even in a debug build (a 0.06 s run, about 12 ms, could finish between two
/// polls), with a coarse output grid to keep the result small.
fn long_run(name: &str) -> Value {
    let mut c = config(name, 2.0);
    c["simulation"]["sample_rate_hz"] = json!(2000.0);
    c
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn jobs_survive_a_crash_mid_run_and_results_stay() {
    let app = spawn_app_with(|s| s.workers = Some(1)).await;
    let done = app
        .submit_ok(&config("finished before the crash", 0.03))
        .await;
    assert_eq!(app.wait_final(&done, JOB_WAIT).await["status"], "succeeded");
    let result_before = app
        .get(&format!("/api/v1/simulations/{done}/result"))
        .await
        .text()
        .await
        .unwrap();

    let mut pending = Vec::new();
    for i in 0..3 {
        // The first one long enough to be surely caught mid-run.
        let c = if i == 0 {
            long_run("in flight 0")
        } else {
            config(&format!("in flight {i}"), 0.04)
        };
        pending.push(app.submit_ok(&c).await);
    }
    app.wait_until(&pending[0], JOB_WAIT, |s| {
        s["status"] == "running" && s["progress"].as_f64().unwrap() > 0.0
    })
    .await;

    // Kill it mid-run.
    let app = app.crash().restart().await;

    for (i, id) in pending.iter().enumerate() {
        let s = app.wait_final(id, JOB_WAIT).await;
        assert_eq!(s["status"], "succeeded", "{s}");
        // The first was interrupted mid-run and run again: an interruption, not an attempt.
        assert_eq!(s["attempts"], 1, "{s}");
        assert_eq!(s["interruptions"], if i == 0 { 1 } else { 0 }, "{s}");
        let r: Value = app
            .get_json(&format!("/api/v1/simulations/{id}/result"))
            .await;
        assert!(r["time_histories"]["sample_count"].as_u64().unwrap() > 1);
    }
    let result_after = app
        .get(&format!("/api/v1/simulations/{done}/result"))
        .await
        .text()
        .await
        .unwrap();
    assert_eq!(result_before, result_after);
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn graceful_shutdown_puts_running_jobs_back_in_the_queue() {
    // No grace period: the run cannot finish in it, so it goes back to the queue at once.
    let app = spawn_app_with(|s| {
        s.workers = Some(1);
        s.shutdown_grace = std::time::Duration::ZERO;
    })
    .await;
    let id = app.submit_ok(&long_run("interrupted")).await;
    let queued = app.submit_ok(&config("waiting", 0.03)).await;
    app.wait_until(&id, JOB_WAIT, |s| {
        s["status"] == "running" && s["progress"].as_f64().unwrap() > 0.0
    })
    .await;
    let stopped = app.shutdown().await;
    let app = stopped.restart().await;
    for id in [&id, &queued] {
        let s = app.wait_final(id, JOB_WAIT).await;
        assert_eq!(s["status"], "succeeded", "{s}");
        // An attempt stopped by a graceful shutdown does not count.
        assert_eq!(s["attempts"], 1, "{s}");
        assert_eq!(s["interruptions"], 0, "{s}");
    }
}

#[tokio::test]
async fn the_suite_runs_on_the_backend_it_is_asked_for() {
    use rattle_server::jobs::store::Backend;
    let app = spawn_app().await;
    let expected = if std::env::var_os("RATTLE_TEST_POSTGRES").is_some() {
        Backend::Postgres
    } else {
        Backend::Sqlite
    };
    assert_eq!(app.backend(), expected);
    assert!(app.settings.database_url().starts_with(match expected {
        Backend::Postgres => "postgres://",
        Backend::Sqlite => "sqlite://",
    }));
}
