//! Servers and `rattle worker` processes sharing one PostgreSQL database (issue 12): the real
//! binary, real processes, a real PostgreSQL. They need a cluster, so they are ignored by a
//! plain `cargo test`; the README's test command runs them as
//! `scripts/with-postgres.sh cargo test -p rattle-server --test workers -- --ignored`.

mod common;

use common::Rattle;
use serde_json::{Value, json};
use sqlx::AnyPool;
use std::net::SocketAddr;
use std::process::Stdio;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};
use tokio::net::{TcpListener, TcpStream};

/// The page the servers serve at `/r/{id}`.
const PAGE: &str = "<!doctype html><title>rattle test page</title>";

/// `rattle serve --workers N` on a free port, with a page of its own; its base URL.
fn serve_on(database: &str, workers: usize, data: &std::path::Path) -> (Rattle, String) {
    let web = data.join("web");
    std::fs::create_dir_all(&web).unwrap();
    std::fs::write(web.join("index.html"), PAGE).unwrap();
    let workers = workers.to_string();
    let (r, addr) = Rattle::serve(&[
        "--database",
        database,
        "--workers",
        &workers,
        "--data-dir",
        data.to_str().unwrap(),
        "--web-dir",
        web.to_str().unwrap(),
        "--lease",
        "2s",
    ]);
    let url = format!("http://{addr}");
    (r, url)
}

/// `rattle worker --threads 1` on `database`; with the id its workers' ids start with.
fn worker_on(database: &str, artifacts: &std::path::Path) -> (Rattle, String) {
    let r = Rattle::start(
        &[
            "worker",
            "--database",
            database,
            "--threads",
            "1",
            "--lease",
            "2s",
            "--artifacts-dir",
            artifacts.to_str().unwrap(),
        ],
        "error",
        Stdio::inherit(),
    );
    let id = r
        .first_line
        .strip_prefix("rattle worker ")
        .and_then(|rest| rest.split_whitespace().next())
        .unwrap_or_else(|| panic!("unexpected first line {:?}", r.first_line))
        .to_string();
    (r, id)
}

/// A new empty database in the cluster of `RATTLE_TEST_POSTGRES`; its URL.
async fn fresh_database() -> String {
    let admin = std::env::var("RATTLE_TEST_POSTGRES").expect(
        "RATTLE_TEST_POSTGRES: run these tests with scripts/with-postgres.sh (see the top)",
    );
    sqlx::any::install_default_drivers();
    let pool = AnyPool::connect(&admin).await.expect("PostgreSQL answers");
    // The tests of this binary run in parallel: a counter, not the clock, keeps their names
    // apart (two calls within one clock tick once asked for the same database).
    static NEXT: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);
    let n = NEXT.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let name = format!("rattle_w{}_{n}", std::process::id());
    sqlx::query(&format!("CREATE DATABASE {name}"))
        .execute(&pool)
        .await
        .unwrap();
    pool.close().await;
    let (base, _) = admin.rsplit_once('/').unwrap();
    format!("{base}/{name}")
}

fn config(name: &str, duration_s: f64) -> Value {
    let mut c = serde_json::to_value(model::reference_config()).unwrap();
    c["name"] = json!(name);
    c["simulation"]["duration_s"] = json!(duration_s);
    c["simulation"]["discard_s"] = json!(0.01);
    c
}

async fn post(url: &str, body: &Value) -> Value {
    let r = reqwest::Client::new()
        .post(url)
        .json(body)
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), 202, "POST {url}");
    r.json().await.unwrap()
}

async fn get(url: &str) -> Value {
    let r = reqwest::get(url).await.unwrap();
    assert_eq!(r.status(), 200, "GET {url}");
    r.json().await.unwrap()
}

/// Polls `probe` every 100 ms until it gives a value, for at most `timeout`.
async fn wait_for<T, F, Fut>(what: &str, timeout: Duration, mut probe: F) -> T
where
    F: FnMut() -> Fut,
    Fut: std::future::Future<Output = Option<T>>,
{
    let start = Instant::now();
    loop {
        if let Some(v) = probe().await {
            return v;
        }
        assert!(start.elapsed() < timeout, "timed out waiting for {what}");
        tokio::time::sleep(Duration::from_millis(100)).await;
    }
}

/// (status, worker_id, attempts, interruptions) of every simulation.
async fn jobs(pool: &AnyPool) -> Vec<JobRow> {
    sqlx::query_as(
        "SELECT id, status, worker_id, attempts, interruptions FROM simulations ORDER BY id",
    )
    .fetch_all(pool)
    .await
    .unwrap()
}

/// A job as the tests read it: (id, status, worker_id, attempts, interruptions).
type JobRow = (String, String, Option<String>, i64, i64);

/// Whether `job` was (last) claimed by a worker of the process `process`.
fn run_by(job: &JobRow, process: &str) -> bool {
    job.2.as_deref().is_some_and(|w| w.starts_with(process))
}

/// Polls the jobs until one satisfies `pred`; that one.
async fn wait_for_job(
    pool: &AnyPool,
    what: &str,
    timeout: Duration,
    pred: impl Fn(&JobRow) -> bool,
) -> JobRow {
    let pred = &pred;
    wait_for(what, timeout, || async move {
        jobs(pool).await.into_iter().find(pred)
    })
    .await
}

async fn count(pool: &AnyPool, sql: &str) -> i64 {
    sqlx::query_scalar(sql).fetch_one(pool).await.unwrap()
}

#[tokio::test(flavor = "multi_thread")]
#[ignore = "needs PostgreSQL: scripts/with-postgres.sh cargo test -p rattle-server --test workers -- --ignored"]
async fn a_study_runs_on_two_worker_processes_and_killing_one_loses_no_member() {
    let db = fresh_database().await;
    let dir = tempfile::tempdir().unwrap();
    let artifacts = dir.path().join("shared-artifacts");
    let (_server, url) = serve_on(&db, 0, &dir.path().join("server"));
    let (mut first, first_id) = worker_on(&db, &artifacts);
    let (_second, second_id) = worker_on(&db, &artifacts);
    assert_ne!(first_id, second_id);
    let pool = AnyPool::connect(&db).await.unwrap();
    // The server without workers counts the workers of the two processes.
    wait_for(
        "/healthz to count two workers",
        Duration::from_secs(20),
        || {
            let url = url.clone();
            async move { (get(&format!("{url}/healthz")).await["workers"] == 2).then_some(()) }
        },
    )
    .await;

    let speeds: Vec<f64> = (0..40).map(|i| 600.0 + 10.0 * f64::from(i)).collect();
    let study = post(
        &format!("{url}/api/v1/studies"),
        &json!({"name": "forty", "kind": "grid", "base": config("forty", 0.05),
                "parameters": [{"path": "excitation.mean_speed_rpm", "values": speeds}]}),
    )
    .await;
    let study_id = study["id"].as_str().unwrap().to_string();

    // Once the first worker has finished a few members and runs another: kill -9 it.
    let victim: String = wait_for(
        "the first worker to run its third member",
        Duration::from_secs(120),
        || {
            let pool = pool.clone();
            let first_id = first_id.clone();
            async move {
                let done = jobs(&pool)
                    .await
                    .into_iter()
                    .filter(|j| j.1 == "succeeded" && run_by(j, &first_id))
                    .count();
                let running = jobs(&pool)
                    .await
                    .into_iter()
                    .find(|j| j.1 == "running" && run_by(j, &first_id));
                running.filter(|_| done >= 2).map(|j| j.0)
            }
        },
    )
    .await;
    first.kill();

    let s = wait_for("the study to finish", Duration::from_secs(300), || {
        let url = url.clone();
        let study_id = study_id.clone();
        async move {
            let s = get(&format!("{url}/api/v1/studies/{study_id}")).await;
            (s["status"] != "running" && s["status"] != "queued").then_some(s)
        }
    })
    .await;
    assert_eq!(s["status"], "succeeded", "{s}");
    assert_eq!(s["progress"]["done"], 40, "{s}");
    // The killed process is no longer counted once its announcement is a lease old.
    wait_for(
        "/healthz to count one worker",
        Duration::from_secs(20),
        || {
            let url = url.clone();
            async move { (get(&format!("{url}/healthz")).await["workers"] == 1).then_some(()) }
        },
    )
    .await;

    let all = jobs(&pool).await;
    assert_eq!(all.len(), 40);
    // Every member succeeded once: one stored result each, one counted attempt each (the
    // killed run is an interruption, not an attempt).
    assert!(all.iter().all(|j| j.1 == "succeeded"), "{all:?}");
    assert_eq!(count(&pool, "SELECT COUNT(*) FROM summaries").await, 40);
    assert_eq!(all.iter().map(|j| j.3).sum::<i64>(), 40, "{all:?}");
    // Both processes ran members; the killed one's job was finished by the other.
    let by = |id: &str| {
        all.iter()
            .filter(|j| j.2.as_deref().unwrap().starts_with(id))
            .count()
    };
    assert!(by(&first_id) >= 2 && by(&second_id) >= 1, "{all:?}");
    let taken_over = all.iter().find(|j| j.0 == victim).unwrap();
    assert!(
        taken_over.2.as_deref().unwrap().starts_with(&second_id),
        "{taken_over:?}"
    );
    assert_eq!(taken_over.4, 1, "{taken_over:?}");
}

/// A TCP proxy to PostgreSQL that can be cut: while cut, its connections are closed and new
/// ones refused (a worker that lost the network).
struct Proxy {
    addr: SocketAddr,
    cut: Arc<AtomicBool>,
}

impl Proxy {
    async fn start(target: SocketAddr) -> Proxy {
        let listener = TcpListener::bind("127.0.0.1:0").await.unwrap();
        let addr = listener.local_addr().unwrap();
        let cut = Arc::new(AtomicBool::new(false));
        let flag = cut.clone();
        tokio::spawn(async move {
            loop {
                let Ok((mut inbound, _)) = listener.accept().await else {
                    return;
                };
                if flag.load(Ordering::SeqCst) {
                    continue;
                }
                let flag = flag.clone();
                tokio::spawn(async move {
                    let Ok(mut outbound) = TcpStream::connect(target).await else {
                        return;
                    };
                    let copy = tokio::io::copy_bidirectional(&mut inbound, &mut outbound);
                    let watch = async {
                        while !flag.load(Ordering::SeqCst) {
                            tokio::time::sleep(Duration::from_millis(20)).await;
                        }
                    };
                    tokio::select! {
                        _ = copy => {}
                        () = watch => {}
                    }
                });
            }
        });
        Proxy { addr, cut }
    }
}

#[tokio::test(flavor = "multi_thread")]
#[ignore = "needs PostgreSQL: scripts/with-postgres.sh cargo test -p rattle-server --test workers -- --ignored"]
async fn a_worker_cut_off_from_the_database_for_10_s_gives_its_job_up_and_carries_on() {
    let db = fresh_database().await;
    let target: SocketAddr = {
        let u = url::Url::parse(&db).unwrap();
        format!("{}:{}", u.host_str().unwrap(), u.port().unwrap())
            .parse()
            .unwrap()
    };
    let proxy = Proxy::start(target).await;
    let via_proxy = db.replacen(&target.to_string(), &proxy.addr.to_string(), 1);
    let dir = tempfile::tempdir().unwrap();
    let artifacts = dir.path().join("artifacts");
    let (_server, url) = serve_on(&db, 0, &dir.path().join("server"));
    let (mut cut_off, cut_id) = worker_on(&via_proxy, &artifacts);
    let pool = AnyPool::connect(&db).await.unwrap();

    // A job long enough to be running when the connection goes.
    let job = post(&format!("{url}/api/v1/simulations"), &config("long", 1.5)).await;
    let id = job["id"].as_str().unwrap().to_string();
    wait_for_job(
        &pool,
        "the worker behind the proxy to run the job",
        Duration::from_secs(60),
        |j| j.0 == id && j.1 == "running" && run_by(j, &cut_id),
    )
    .await;
    proxy.cut.store(true, Ordering::SeqCst);
    let cut_at = Instant::now();
    let (mut other, other_id) = worker_on(&db, &artifacts);

    // Within the 10 s: the lease (2 s) expires and the other worker takes the job over; no
    // job stays `running` under an expired lease for longer than a poll of the workers.
    let taken = wait_for_job(
        &pool,
        "the other worker to take the job over",
        Duration::from_secs(10),
        |j| j.0 == id && run_by(j, &other_id),
    )
    .await;
    assert_eq!(taken.4, 1, "taken over after an expired lease: {taken:?}");
    while cut_at.elapsed() < Duration::from_secs(10) {
        let stale = count(
            &pool,
            &format!(
                "SELECT COUNT(*) FROM simulations WHERE status = 'running' AND lease_until < {}",
                now_ms() - 3_000
            ),
        )
        .await;
        assert_eq!(
            stale, 0,
            "a job is stuck in running after its lease expired"
        );
        tokio::time::sleep(Duration::from_millis(200)).await;
    }
    proxy.cut.store(false, Ordering::SeqCst);

    let done = wait_for_job(&pool, "the job to succeed", Duration::from_secs(120), |j| {
        j.0 == id && j.1 == "succeeded"
    })
    .await;
    assert!(
        done.2.as_deref().unwrap().starts_with(&other_id),
        "{done:?}"
    );
    assert_eq!(
        (done.3, done.4),
        (1, 1),
        "one attempt, one interruption: {done:?}"
    );
    assert_eq!(count(&pool, "SELECT COUNT(*) FROM summaries").await, 1);

    // The cut-off worker carried on: it is alive and runs the next jobs (alone now).
    assert!(
        cut_off.is_running(),
        "the worker died when its connection dropped"
    );
    other.kill();
    for n in 0..6 {
        post(
            &format!("{url}/api/v1/simulations"),
            &config(&format!("after {n}"), 0.05),
        )
        .await;
    }
    wait_for_job(
        &pool,
        "the cut-off worker to run a job again",
        Duration::from_secs(120),
        |j| j.1 == "succeeded" && run_by(j, &cut_id),
    )
    .await;
}

fn now_ms() -> i64 {
    std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .unwrap()
        .as_millis() as i64
}

#[tokio::test(flavor = "multi_thread")]
#[ignore = "needs PostgreSQL: scripts/with-postgres.sh cargo test -p rattle-server --test workers -- --ignored"]
async fn two_servers_on_one_database_answer_the_same_views_and_share_links() {
    let db = fresh_database().await;
    let dir = tempfile::tempdir().unwrap();
    let (_a, a) = serve_on(&db, 1, &dir.path().join("a"));
    let (_b, b) = serve_on(&db, 0, &dir.path().join("b"));
    // Submitted to the server without workers, run by the other one.
    let job = post(&format!("{b}/api/v1/simulations"), &config("shared", 0.05)).await;
    let id = job["id"].as_str().unwrap().to_string();
    let done = wait_for("the job to succeed", Duration::from_secs(120), || {
        let b = b.clone();
        let id = id.clone();
        async move {
            let s = get(&format!("{b}/api/v1/simulations/{id}")).await;
            (s["status"] == "succeeded").then_some(s)
        }
    })
    .await;
    assert_eq!(get(&format!("{a}/api/v1/simulations/{id}")).await, done);
    let summary_a = get(&format!("{a}/api/v1/simulations/{id}/result")).await;
    let summary_b = get(&format!("{b}/api/v1/simulations/{id}/result")).await;
    assert_eq!(summary_a, summary_b);
    assert!(summary_a["metrics"]["gears"]["3rd"]["rattle_ratio"].is_number());
    // A channel: B has no files of the run (its artifacts directory is its own), so it
    // computes them again from the configuration; the samples are the same.
    let channel = |base: &str| format!("{base}/api/v1/simulations/{id}/channels/x1?points=200");
    assert_eq!(get(&channel(&a)).await, get(&channel(&b)).await);
    // The share link opens on both.
    for base in [&a, &b] {
        let page = reqwest::get(format!("{base}/r/{id}")).await.unwrap();
        assert_eq!(page.status(), 200);
        assert!(page.text().await.unwrap().contains("rattle test page"));
    }
    // The job list (no tokens set) is the same on both.
    assert_eq!(
        get(&format!("{a}/api/v1/simulations")).await,
        get(&format!("{b}/api/v1/simulations")).await
    );
}

#[tokio::test(flavor = "multi_thread")]
#[ignore = "needs PostgreSQL: scripts/with-postgres.sh cargo test -p rattle-server --test workers -- --ignored"]
async fn progress_and_cancel_reach_across_processes() {
    let db = fresh_database().await;
    let dir = tempfile::tempdir().unwrap();
    let (_server, url) = serve_on(&db, 0, &dir.path().join("server"));
    let (_worker, worker_id) = worker_on(&db, &dir.path().join("artifacts"));
    let pool = AnyPool::connect(&db).await.unwrap();
    let long = post(&format!("{url}/api/v1/simulations"), &config("long", 20.0)).await;
    let id = long["id"].as_str().unwrap().to_string();
    // The server, which runs nothing, shows the worker's progress as it grows.
    let first: f64 = wait_for("progress above 5 %", Duration::from_secs(60), || {
        let (url, id) = (url.clone(), id.clone());
        async move {
            let s = get(&format!("{url}/api/v1/simulations/{id}")).await;
            let p = s["progress"].as_f64().unwrap();
            (s["status"] == "running" && p > 0.05).then_some(p)
        }
    })
    .await;
    wait_for("the progress to grow", Duration::from_secs(60), || {
        let (url, id) = (url.clone(), id.clone());
        async move {
            let p = get(&format!("{url}/api/v1/simulations/{id}")).await["progress"]
                .as_f64()
                .unwrap();
            (p > first).then_some(())
        }
    })
    .await;
    // Cancelled on the server: the worker stops the run (its next renewal is refused) and
    // is free for the next job at once, long before the cancelled run would have ended.
    let r = reqwest::Client::new()
        .post(format!("{url}/api/v1/simulations/{id}/cancel"))
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), 200);
    let cancelled_at = Instant::now();
    let next = post(&format!("{url}/api/v1/simulations"), &config("next", 0.05)).await;
    let next_id = next["id"].as_str().unwrap().to_string();
    wait_for_job(
        &pool,
        "the next job to run on the same worker",
        Duration::from_secs(60),
        |j| j.0 == next_id && j.1 == "succeeded" && run_by(j, &worker_id),
    )
    .await;
    let status = get(&format!("{url}/api/v1/simulations/{id}")).await;
    assert_eq!(status["status"], "cancelled", "{status}");
    assert_eq!(count(&pool, "SELECT COUNT(*) FROM summaries").await, 1);
    println!(
        "cancelled run stopped and the next job done {:.1} s after the cancel",
        cancelled_at.elapsed().as_secs_f64()
    );
}
