//! `--database` and `--workers 0` (issue 12): an unsupported or malformed URL is refused at
//! start with a message that names it; a worker refuses SQLite; a server without workers
//! answers the API and leaves jobs queued.

use std::io::{BufRead, BufReader, Read, Write};
use std::net::TcpStream;
use std::process::{Command, Stdio};

/// Runs `rattle ARGS` to its end (they must fail at once, with exit code 2: the CLI's code
/// for an error); its exit code and stderr.
fn refused(args: &[&str]) -> (Option<i32>, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_rattle"))
        .args(args)
        .env_remove("RATTLE_DATABASE_URL")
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

fn http(addr: &str, request: &str) -> String {
    let mut stream = TcpStream::connect(addr).unwrap();
    stream.write_all(request.as_bytes()).unwrap();
    let mut response = String::new();
    stream.read_to_string(&mut response).unwrap();
    response
}

#[test]
fn a_server_with_no_workers_answers_and_leaves_jobs_queued() {
    let dir = tempfile::tempdir().unwrap();
    let mut child = Command::new(env!("CARGO_BIN_EXE_rattle"))
        .args([
            "serve",
            "--addr",
            "127.0.0.1:0",
            "--workers",
            "0",
            "--data-dir",
        ])
        .arg(dir.path())
        .env_remove("RATTLE_DATABASE_URL")
        .env_remove("RATTLE_API_TOKENS")
        .env("RUST_LOG", "off")
        .stdout(Stdio::piped())
        .spawn()
        .unwrap();
    let mut line = String::new();
    BufReader::new(child.stdout.take().unwrap())
        .read_line(&mut line)
        .unwrap();
    let addr = line
        .trim()
        .strip_prefix("rattle listening on http://")
        .unwrap()
        .to_string();
    let body = serde_json::to_string(&model::reference_config()).unwrap();
    let submitted = http(
        &addr,
        &format!(
            "POST /api/v1/simulations HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n\
             Content-Length: {}\r\nConnection: close\r\n\r\n{body}",
            body.len()
        ),
    );
    assert!(submitted.starts_with("HTTP/1.1 202"), "{submitted}");
    let id = submitted.split("\"id\":\"").nth(1).unwrap()[..32].to_string();
    std::thread::sleep(std::time::Duration::from_secs(3));
    let status = http(
        &addr,
        &format!("GET /api/v1/simulations/{id} HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n"),
    );
    assert!(status.contains("\"status\":\"queued\""), "{status}");
    let health = http(
        &addr,
        "GET /healthz HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n",
    );
    assert!(health.contains("\"workers\":0"), "{health}");
    let _ = child.kill();
    let _ = child.wait();
}
