//! `--database` and `--workers 0` (issue 12): an unsupported or malformed URL is refused at
//! start with a message that names it; a worker refuses SQLite; a server without workers
//! answers the API and leaves jobs queued.

mod common;

use common::{Rattle, http, rattle};
use std::process::Stdio;

/// Runs `rattle ARGS` to its end (they must fail at once, with exit code 2: the CLI's code
/// for an error); its exit code and stderr.
fn refused(args: &[&str]) -> (Option<i32>, String) {
    let out = rattle()
        .args(args)
        .env("RUST_LOG", "off")
        .stdin(Stdio::null())
        .output()
        .expect("rattle runs");
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn unsupported_and_malformed_database_urls_are_refused_at_start() {
    let dir = tempfile::tempdir().unwrap();
    let data = dir.path().to_str().unwrap();
    for (url, says) in [
        ("mysql://localhost/rattle", "unsupported database URL"),
        ("postgres:relative", "malformed database URL"),
        ("postgres://host:notaport/db", "malformed database URL"),
        ("/var/lib/rattle.db", "unsupported database URL"),
    ] {
        let (code, stderr) = refused(&[
            "serve",
            "--addr",
            "127.0.0.1:0",
            "--data-dir",
            data,
            "--database",
            url,
        ]);
        assert_eq!(code, Some(2), "{url}: {stderr}");
        assert!(stderr.contains(says), "{url}: {stderr}");
        assert!(
            stderr.contains("sqlite://") && stderr.contains("postgres://"),
            "{stderr}"
        );
    }
    // Nothing was created for them (the old behaviour: a folder named `postgres:`).
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
    // A password is not repeated in the message.
    let (_, stderr) = refused(&[
        "serve",
        "--addr",
        "127.0.0.1:0",
        "--database",
        "postgres://u:secret@host:x/db",
    ]);
    assert!(!stderr.contains("secret"), "{stderr}");
}

#[test]
fn a_worker_needs_postgresql() {
    let dir = tempfile::tempdir().unwrap();
    let url = format!("sqlite://{}", dir.path().join("r.db").display());
    let (code, stderr) = refused(&["worker", "--database", &url]);
    assert_eq!(code, Some(2), "{stderr}");
    assert!(
        stderr.contains("needs a database shared between processes"),
        "{stderr}"
    );
}

#[test]
fn a_server_with_no_workers_answers_and_leaves_jobs_queued() {
    let dir = tempfile::tempdir().unwrap();
    let data = dir.path().to_str().unwrap();
    let (_server, addr) = Rattle::serve(&["--workers", "0", "--data-dir", data]);
    let body = serde_json::to_string(&model::reference_config()).unwrap();
    let (status, submitted) = http(&addr, "POST", "/api/v1/simulations", Some(&body));
    assert_eq!(status, 202, "{submitted}");
    let id = serde_json::from_str::<serde_json::Value>(&submitted).unwrap()["id"]
        .as_str()
        .unwrap()
        .to_string();
    std::thread::sleep(std::time::Duration::from_secs(3));
    let (_, status) = http(&addr, "GET", &format!("/api/v1/simulations/{id}"), None);
    assert!(status.contains("\"status\":\"queued\""), "{status}");
    let (_, health) = http(&addr, "GET", "/healthz", None);
    assert!(health.contains("\"workers\":0"), "{health}");
}
