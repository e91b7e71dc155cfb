//! The `rattle serve` binary: prints the line the browser tests parse, answers HTTP, stops
//! cleanly on SIGTERM (also when it comes the moment the line is read), and a job survives
//! the process being killed (`SIGKILL`, no chance to clean up) three times while it runs,
//! and then succeeds: the kills are counted as interruptions, not as attempts (issue 15,
//! "Attempts that count failures, not process deaths"; the API tests' kill test crashes an
//! in-process server, this one kills the binary).

mod common;

use common::{Rattle, http};
use std::path::Path;
use std::process::Command;
use std::time::{Duration, Instant};

/// The server, started on a free port over `data` with one worker.
struct Server {
    process: Rattle,
    addr: String,
}

impl Server {
    fn start(data: &Path) -> Server {
        let data = data.to_str().unwrap();
        let (process, addr) =
            Rattle::serve(&["--workers", "1", "--data-dir", data, "--web-dir", data]);
        Server { process, addr }
    }

    /// `SIGKILL` (what `Child::kill` sends on Unix), then reaped.
    fn kill(mut self) {
        self.process.kill();
    }

    /// Status code and JSON body of a request.
    fn request(&self, method: &str, path: &str, body: &str) -> (u16, serde_json::Value) {
        let body = (!body.is_empty()).then_some(body);
        let (status, json) = http(&self.addr, method, path, body);
        (status, serde_json::from_str(&json).unwrap_or_default())
    }

    fn job(&self, id: &str) -> serde_json::Value {
        self.request("GET", &format!("/api/v1/simulations/{id}"), "")
            .1
    }

    /// The job's state once `done` holds (within two minutes).
    fn wait(&self, id: &str, done: impl Fn(&serde_json::Value) -> bool) -> serde_json::Value {
        let start = Instant::now();
        loop {
            let s = self.job(id);
            if done(&s) {
                return s;
            }
            assert!(start.elapsed() < Duration::from_secs(120), "waited for {s}");
            std::thread::sleep(Duration::from_millis(50));
        }
    }
}

#[test]
fn serve_prints_its_address_answers_and_stops_on_sigterm() {
    let dir = tempfile::tempdir().unwrap();
    let server = Server::start(&dir.path().join("nested/data"));
    let addr = server.addr.clone();
    let port: u16 = addr.strip_prefix("127.0.0.1:").unwrap().parse().unwrap();
    assert_ne!(port, 0, "the real port is printed");

    let (status, health) = http(&addr, "GET", "/healthz", None);
    assert_eq!(status, 200, "{health}");
    assert!(health.contains("\"status\":\"ok\""), "{health}");
    // The database was created in the (missing) data directory.
    assert!(dir.path().join("nested/data/rattle.db").exists());

    let killed = Command::new("kill")
        .args(["-TERM", &server.process.child.id().to_string()])
        .status()
        .unwrap();
    assert!(killed.success());
    let mut server = server;
    let start = Instant::now();
    let status = loop {
        if let Some(status) = server.process.child.try_wait().unwrap() {
            break status;
        }
        assert!(
            start.elapsed() < Duration::from_secs(20),
            "no exit after SIGTERM"
        );
        std::thread::sleep(Duration::from_millis(50));
    };
    assert!(status.success(), "exit status {status}");
}

#[test]
fn a_job_survives_three_kills_of_the_binary_and_then_succeeds() {
    let dir = tempfile::tempdir().unwrap();
    let mut config = serde_json::to_value(model::reference_config()).unwrap();
    config["name"] = "killed three times".into();
    // Long enough to be caught running after every restart (seconds with this build).
    config["simulation"]["duration_s"] = 10.0.into();
    config["simulation"]["discard_s"] = 0.2.into();
    config["simulation"]["sample_rate_hz"] = 1000.0.into();
    let mut server = Server::start(dir.path());
    let (status, job) = server.request("POST", "/api/v1/simulations", &config.to_string());
    assert_eq!(status, 202, "{job}");
    let id = job["id"].as_str().unwrap().to_string();
    for kill in 1..=3 {
        let s = server.wait(&id, |s| {
            s["status"] == "running" && s["progress"].as_f64().unwrap_or(0.0) > 0.0
        });
        assert_eq!(s["interruptions"], kill - 1, "{s}");
        server.kill();
        server = Server::start(dir.path());
    }
    let s = server.wait(&id, |s| {
        !matches!(s["status"].as_str(), Some("queued" | "running"))
    });
    assert_eq!(s["status"], "succeeded", "{s}");
    assert_eq!(s["attempts"], 1, "{s}");
    assert_eq!(s["interruptions"], 3, "{s}");
    server.kill();
}

/// SIGTERM sent the moment the "listening" line is read (as a supervisor may) is a graceful
/// shutdown, not the signal's default action: the server listens for it before it prints the
/// line. (It used to print first; under load a signal in between killed the process.) The
/// signal is sent with kill(2) itself: the `kill` program would take about a millisecond to
/// start, longer than the gap it looks for.
#[test]
#[allow(unsafe_code)]
fn sigterm_as_soon_as_the_address_is_printed_shuts_down_gracefully() {
    for attempt in 0..20 {
        let dir = tempfile::tempdir().unwrap();
        let mut server = Server::start(dir.path());
        let pid = libc::pid_t::try_from(server.process.child.id()).unwrap();
        // SAFETY: kill(2) sends a signal to our own child; it touches no memory of ours.
        assert_eq!(unsafe { libc::kill(pid, libc::SIGTERM) }, 0);
        let status = server.process.child.wait().unwrap();
        assert!(status.success(), "attempt {attempt}: exit status {status}");
    }
}
