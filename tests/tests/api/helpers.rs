//! `spawn_app()`: the real server on port 0 with a temporary database, and a small typed
//! client for it.
//!
//! The database is a SQLite file in a temporary directory; with `RATTLE_TEST_POSTGRES` set
//! (to a superuser URL of a throwaway cluster, as `scripts/with-postgres.sh` does) it is a
//! fresh PostgreSQL database per server instead, so that the one suite runs against both
//! backends.

use rattle_server::{RunningServer, Settings};
use reqwest::{Client, Response, StatusCode};
use serde_json::{Value, json};
use std::sync::Arc;
use std::time::{Duration, Instant};
use tempfile::TempDir;

/// The page served for `/r/{id}` in tests.
pub const INDEX_HTML: &str = "<!doctype html><title>rattle test page</title>";

/// A running server with its own runtime (so a test can also kill it abruptly) and its
/// temporary data directory.
pub struct TestApp {
    /// `http://127.0.0.1:PORT`.
    pub url: String,
    /// HTTP client.
    pub client: Client,
    /// The settings it was started with (the same database survives a restart).
    pub settings: Settings,
    dir: Arc<TempDir>,
    runtime: Option<tokio::runtime::Runtime>,
    server: Option<RunningServer>,
}

/// A server with two workers and the default queue.
pub async fn spawn_app() -> TestApp {
    spawn_app_with(|_| {}).await
}

/// A server with settings adjusted by `adjust`.
pub async fn spawn_app_with(adjust: impl FnOnce(&mut Settings)) -> TestApp {
    let dir = Arc::new(tempfile::tempdir().expect("temporary directory"));
    let web = dir.path().join("web");
    std::fs::create_dir_all(&web).unwrap();
    std::fs::write(web.join("index.html"), INDEX_HTML).unwrap();
    let mut settings = Settings::new("127.0.0.1:0".parse().unwrap(), dir.path().join("data"));
    settings.workers = Some(2);
    settings.web_dir = web;
    if let Some(url) = fresh_postgres_database().await {
        settings.database_url = Some(url);
        // No start-up recovery with PostgreSQL (other processes' jobs may be running):
        // the jobs of a crashed server come back when their leases expire.
        settings.lease = Duration::from_secs(2);
    }
    adjust(&mut settings);
    start(settings, dir).await
}

/// With `RATTLE_TEST_POSTGRES` set: a new empty database in that cluster, its URL.
pub async fn fresh_postgres_database() -> Option<String> {
    let admin = std::env::var("RATTLE_TEST_POSTGRES").ok()?;
    let name = format!("rattle_{}", rattle_server::jobs::new_id().unwrap());
    sqlx::any::install_default_drivers();
    let pool = sqlx::AnyPool::connect(&admin)
        .await
        .expect("the test PostgreSQL answers");
    sqlx::query(&format!("CREATE DATABASE {name}"))
        .execute(&pool)
        .await
        .expect("create a test database");
    pool.close().await;
    let (base, _) = admin.rsplit_once('/').expect("a database URL");
    Some(format!("{base}/{name}"))
}

async fn start(settings: Settings, dir: Arc<TempDir>) -> TestApp {
    let runtime = tokio::runtime::Builder::new_multi_thread()
        .worker_threads(2)
        .enable_all()
        .build()
        .expect("server runtime");
    let server = runtime
        .spawn(rattle_server::start(settings.clone()))
        .await
        .expect("start task")
        .expect("server starts");
    TestApp {
        url: server.url(),
        client: Client::builder()
            .timeout(Duration::from_secs(60))
            .build()
            .unwrap(),
        settings,
        dir,
        runtime: Some(runtime),
        server: Some(server),
    }
}

impl TestApp {
    /// The database behind the server.
    pub fn backend(&self) -> rattle_server::jobs::store::Backend {
        self.server.as_ref().unwrap().app().store.backend()
    }

    /// Graceful shutdown (as on SIGTERM).
    pub async fn shutdown(mut self) -> Restartable {
        let runtime = self.runtime.take().unwrap();
        let server = self.server.take().unwrap();
        runtime.spawn(server.shutdown()).await.unwrap();
        runtime.shutdown_background();
        Restartable {
            settings: self.settings.clone(),
            dir: self.dir.clone(),
        }
    }

    /// Abrupt stop, like a killed process: the runtime goes away with every task on it;
    /// nothing is written to the database any more.
    pub fn crash(mut self) -> Restartable {
        self.runtime.take().unwrap().shutdown_background();
        // The runtime is gone, so nothing reaches the database any more; this only stops the
        // simulation threads left behind, to save the CPU.
        if let Some(server) = self.server.take() {
            server.app().runner.stop();
        }
        Restartable {
            settings: self.settings.clone(),
            dir: self.dir.clone(),
        }
    }

    /// POST a JSON document (any text) to the simulations endpoint.
    pub async fn post_raw(&self, path: &str, body: impl Into<reqwest::Body>) -> Response {
        self.client
            .post(format!("{}{path}", self.url))
            .header("content-type", "application/json")
            .body(body)
            .send()
            .await
            .expect("request")
    }

    /// Submits a configuration.
    pub async fn submit(&self, config: &Value) -> Response {
        self.post_raw("/api/v1/simulations", config.to_string())
            .await
    }

    /// Submits and expects `202`; returns the id.
    pub async fn submit_ok(&self, config: &Value) -> String {
        accepted_id(self.submit(config).await).await
    }

    /// A request to a path of the app with the bearer token `token` (`None`: without one).
    pub async fn with_token(
        &self,
        method: reqwest::Method,
        path: &str,
        token: Option<&str>,
        body: Option<&Value>,
    ) -> Response {
        let mut request = self.client.request(method, format!("{}{path}", self.url));
        if let Some(token) = token {
            request = request.bearer_auth(token);
        }
        if let Some(body) = body {
            request = request.json(body);
        }
        request.send().await.expect("request")
    }

    /// GET a path.
    pub async fn get(&self, path: &str) -> Response {
        self.client
            .get(format!("{}{path}", self.url))
            .send()
            .await
            .expect("request")
    }

    /// A connection to the app's database (SQLite or PostgreSQL), for a test that writes
    /// rows as another version of the service would have; close it when done.
    pub async fn database(&self) -> sqlx::AnyPool {
        sqlx::any::install_default_drivers();
        sqlx::AnyPool::connect(&self.settings.database_url())
            .await
            .expect("the app's database answers")
    }

    /// GET a path accepting a gzip-encoded answer (the client does not decode it).
    pub async fn get_gzip(&self, path: &str) -> Response {
        self.client
            .get(format!("{}{path}", self.url))
            .header("accept-encoding", "gzip")
            .send()
            .await
            .expect("request")
    }

    /// GET a path and expect 200 with JSON.
    pub async fn get_json(&self, path: &str) -> Value {
        let r = self.get(path).await;
        assert_eq!(r.status(), StatusCode::OK, "GET {path}");
        r.json().await.unwrap()
    }

    /// The job's status document.
    pub async fn status(&self, id: &str) -> Value {
        self.get_json(&format!("/api/v1/simulations/{id}")).await
    }

    /// Cancels a job.
    pub async fn cancel(&self, id: &str) -> Response {
        self.client
            .post(format!("{}/api/v1/simulations/{id}/cancel", self.url))
            .send()
            .await
            .expect("request")
    }

    /// Polls until the job's status is final; returns the status document.
    pub async fn wait_final(&self, id: &str, timeout: Duration) -> Value {
        let start = Instant::now();
        loop {
            let s = self.status(id).await;
            let status = s["status"].as_str().unwrap().to_string();
            if ["succeeded", "failed", "cancelled"].contains(&status.as_str()) {
                return s;
            }
            assert!(
                start.elapsed() < timeout,
                "job {id} still {status} after {timeout:?}: {s}"
            );
            tokio::time::sleep(Duration::from_millis(50)).await;
        }
    }

    /// Polls until `pred` holds of the status document.
    pub async fn wait_until(&self, id: &str, timeout: Duration, pred: impl Fn(&Value) -> bool) {
        let start = Instant::now();
        loop {
            let s = self.status(id).await;
            if pred(&s) {
                return;
            }
            assert!(
                start.elapsed() < timeout,
                "job {id}: condition not met: {s}"
            );
            tokio::time::sleep(Duration::from_millis(20)).await;
        }
    }
}

impl Drop for TestApp {
    fn drop(&mut self) {
        if let Some(runtime) = self.runtime.take() {
            if let Some(server) = self.server.take() {
                server.app().runner.stop();
            }
            runtime.shutdown_background();
        }
    }
}

/// What is left of a stopped server: enough to start it again on the same database.
pub struct Restartable {
    settings: Settings,
    dir: Arc<TempDir>,
}

impl Restartable {
    /// Starts a new server (new port) on the same database.
    pub async fn restart(self) -> TestApp {
        let mut settings = self.settings;
        settings.addr = "127.0.0.1:0".parse().unwrap();
        start(settings, self.dir).await
    }
}

/// The reference gearbox, shortened to `duration_s` (10 ms of it discarded) so that tests
/// run quickly; `name` makes configurations distinct.
pub fn config(name: &str, duration_s: f64) -> Value {
    let mut c = serde_json::to_value(model::reference_config()).unwrap();
    c["name"] = json!(name);
    c["simulation"]["duration_s"] = json!(duration_s);
    c["simulation"]["discard_s"] = json!(0.01);
    c
}

/// Generous limit for a short job in a debug build on a busy machine.
pub const JOB_WAIT: Duration = Duration::from_secs(120);

/// Panics at the first array that mixes numbers with `null`: serde_json writes a NaN or an
/// infinity as `null`, so a non-finite value in a series shows as exactly that. The one
/// exception is the levels in dB (`levels.*`), where `null` is the documented level of a
/// zero amplitude and the A-weighting at 0 Hz (minus infinity; docs/service.md). Returns the
/// number of numbers seen (so that a caller can check the walk found the data).
pub fn assert_series_finite(v: &Value, path: &str) -> usize {
    match v {
        Value::Number(_) => 1,
        Value::Array(items) => {
            let numbers = items.iter().filter(|x| x.is_number()).count();
            if numbers > 0 && !path.contains(".levels.") {
                if let Some(i) = items.iter().position(Value::is_null) {
                    panic!("{path}[{i}] is null among numbers: a non-finite value");
                }
            }
            items
                .iter()
                .enumerate()
                .map(|(i, x)| assert_series_finite(x, &format!("{path}[{i}]")))
                .sum()
        }
        Value::Object(map) => map
            .iter()
            .map(|(k, x)| assert_series_finite(x, &format!("{path}.{k}")))
            .sum(),
        _ => 0,
    }
}

/// The id of an accepted job, after asserting the answer's `202`.
pub async fn accepted_id(r: Response) -> String {
    let status = r.status();
    let body = r.text().await.unwrap();
    assert_eq!(status, StatusCode::ACCEPTED, "{body}");
    let body: Value = serde_json::from_str(&body).unwrap();
    body["id"].as_str().expect("an id").to_string()
}

/// Whether an answer's media type is `prefix` or starts with it (`text/csv` matches
/// `text/csv; charset=utf-8`).
pub fn has_media_type(r: &Response, prefix: &str) -> bool {
    r.headers()["content-type"]
        .to_str()
        .is_ok_and(|t| t.starts_with(prefix))
}

/// Whether a problem document has an error whose field `names` accepts.
pub fn names_field(problem: &Value, names: impl Fn(&str) -> bool) -> bool {
    problem["errors"].as_array().is_some_and(|errors| {
        errors
            .iter()
            .any(|e| e["field"].as_str().is_some_and(&names))
    })
}

/// The first of a problem document's field errors that names `field`.
pub fn error_of<'a>(problem: &'a Value, field: &str) -> Option<&'a Value> {
    problem["errors"]
        .as_array()?
        .iter()
        .find(|e| e["field"] == field)
}

/// Whether an answer is a problem document (`application/problem+json`, RFC 9457).
pub fn is_problem(r: &Response) -> bool {
    r.headers()["content-type"] == "application/problem+json"
}

/// The problem document of a refused request, after asserting its status and media type.
pub async fn problem(r: Response, status: StatusCode) -> Value {
    assert_eq!(r.status(), status, "{}", r.url());
    assert!(is_problem(&r), "{:?}", r.headers().get("content-type"));
    r.json().await.expect("a problem document")
}

/// Asserts that `r` is a problem document with `status` whose first error names `field`
/// with a message that contains `says` (`context` goes into the failure messages).
pub async fn assert_first_error(
    r: Response,
    status: StatusCode,
    (field, says): (&str, &str),
    context: &str,
) {
    assert_eq!(r.status(), status, "{context}");
    assert!(
        is_problem(&r),
        "{context}: {:?}",
        r.headers().get("content-type")
    );
    let body: Value = r.json().await.expect("a problem document");
    let (got, message) = first_error(&body);
    assert_eq!(got, field, "{context}: {body}");
    assert!(message.contains(says), "{context}: {body}");
}

/// The first error of a problem document: its field and its message.
pub fn first_error(body: &Value) -> (&str, &str) {
    let e = &body["errors"][0];
    match (e["field"].as_str(), e["message"].as_str()) {
        (Some(field), Some(message)) => (field, message),
        _ => panic!("no error with a field and a message in {body}"),
    }
}
