//! Connections (issue 15): slow and idle clients cannot hold the server. Each test would
//! hang or time out against plain `axum::serve` (no header or body timeout, no cap).

use crate::helpers::{config, spawn_app_with};
use std::io::{BufRead, BufReader, Read, Write};
use std::net::TcpStream;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// Reads until the server closes the connection (or `limit` passes); returns what arrived
/// and when the connection was closed.
fn read_until_closed(stream: &mut TcpStream, limit: Duration) -> (String, Option<Duration>) {
    let start = Instant::now();
    stream
        .set_read_timeout(Some(Duration::from_millis(200)))
        .unwrap();
    let mut got = Vec::new();
    let mut buf = [0u8; 4096];
    while start.elapsed() < limit {
        match stream.read(&mut buf) {
            Ok(0) => return (String::from_utf8_lossy(&got).into(), Some(start.elapsed())),
            Ok(n) => got.extend_from_slice(&buf[..n]),
            Err(e)
                if matches!(
                    e.kind(),
                    std::io::ErrorKind::WouldBlock | std::io::ErrorKind::TimedOut
                ) => {}
            // A reset is a close too.
            Err(_) => return (String::from_utf8_lossy(&got).into(), Some(start.elapsed())),
        }
    }
    (String::from_utf8_lossy(&got).into(), None)
}

fn addr(url: &str) -> String {
    url.trim_start_matches("http://").to_string()
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn slow_loris_connection_is_closed_within_the_header_timeout() {
    let app = spawn_app_with(|s| s.header_timeout = Duration::from_secs(1)).await;
    let addr = addr(&app.url);
    let closed = tokio::task::spawn_blocking(move || {
        // Half a request head, then nothing: the slow-loris client.
        let mut half = TcpStream::connect(&addr).unwrap();
        half.write_all(b"GET /healthz HTTP/1.1\r\nHost: rattle\r\nX-Slow: ")
            .unwrap();
        // And one that connects and sends nothing at all.
        let mut silent = TcpStream::connect(&addr).unwrap();
        let a = read_until_closed(&mut half, Duration::from_secs(8));
        let b = read_until_closed(&mut silent, Duration::from_secs(8));
        (a, b)
    })
    .await
    .unwrap();
    for (what, (text, when)) in [("half-sent head", closed.0), ("silent", closed.1)] {
        let when = when.unwrap_or_else(|| panic!("{what}: connection still open after 8 s"));
        // Closed after the 1 s timeout, with a margin for a loaded machine.
        assert!(
            when < Duration::from_secs(4),
            "{what}: closed after {when:?}"
        );
        assert!(!text.starts_with("HTTP/1.1 200"), "{what}: {text}");
    }
    // The server still answers.
    assert_eq!(app.get_json("/healthz").await["status"], "ok");
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn body_announced_large_with_one_byte_sent_gets_408() {
    let app = spawn_app_with(|s| s.body_timeout = Duration::from_secs(1)).await;
    let addr = addr(&app.url);
    let (text, when) = tokio::task::spawn_blocking(move || {
        let mut s = TcpStream::connect(&addr).unwrap();
        s.write_all(
            b"POST /api/v1/simulations HTTP/1.1\r\nHost: rattle\r\n\
              Content-Type: application/json\r\nContent-Length: 200000\r\n\r\n{",
        )
        .unwrap();
        read_until_closed(&mut s, Duration::from_secs(8))
    })
    .await
    .unwrap();
    assert!(text.starts_with("HTTP/1.1 408"), "{text}");
    assert!(text.contains("application/problem+json"), "{text}");
    assert!(
        text.contains("urn:rattle:problem:request-timeout"),
        "{text}"
    );
    let when = when.expect("the connection is closed after the answer");
    assert!(when < Duration::from_secs(4), "answered after {when:?}");
    // A normal submission still goes through.
    let r = app.submit(&config("after a slow body", 0.03)).await;
    assert_eq!(r.status(), 202);
}

/// Not a test of its own: the server process of
/// `idle_connections_beyond_the_descriptor_limit_do_not_stop_healthz`, run as a child of
/// this test binary (under `prlimit`) when `RATTLE_TEST_CHILD_DIR` is set.
#[test]
#[ignore = "started as a child process by idle_connections_beyond_..."]
fn child_server() {
    let Ok(dir) = std::env::var("RATTLE_TEST_CHILD_DIR") else {
        return;
    };
    let runtime = tokio::runtime::Builder::new_multi_thread()
        .worker_threads(2)
        .enable_all()
        .build()
        .unwrap();
    runtime.block_on(async {
        let mut settings =
            rattle_server::Settings::new("127.0.0.1:0".parse().unwrap(), format!("{dir}/data"));
        settings.workers = Some(1);
        settings.web_dir = dir.clone().into();
        settings.header_timeout = Duration::from_secs(2);
        let server = rattle_server::start(settings).await.unwrap();
        println!("CHILD LISTENING {}", server.url());
        // Runs until the parent closes our standard input.
        let _ = tokio::task::spawn_blocking(|| {
            let mut line = String::new();
            std::io::stdin().read_line(&mut line)
        })
        .await;
    });
}

/// The case: a server process with 1024 file descriptors and 1100 idle
/// connections. Without a cap, `accept` fails with "Too many open files" and `/healthz`
/// times out; with the default cap (512) the rest wait in the backlog and idle connections
/// are closed after the header timeout, so `/healthz` is answered.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn idle_connections_beyond_the_descriptor_limit_do_not_stop_healthz() {
    let dir = tempfile::tempdir().unwrap();
    let mut child = Command::new("prlimit")
        .arg("--nofile=1024:1024")
        .arg("--")
        .arg(std::env::current_exe().unwrap())
        .args([
            "connections::child_server",
            "--exact",
            "--ignored",
            "--nocapture",
            "--test-threads=1",
        ])
        .env("RATTLE_TEST_CHILD_DIR", dir.path())
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .expect("prlimit (util-linux) runs the child server");
    let mut lines = BufReader::new(child.stdout.take().unwrap()).lines();
    let url = loop {
        let line = lines.next().expect("the child prints its address").unwrap();
        // libtest prints "test connections::child_server ... " before it, on the same line.
        if let Some((_, url)) = line.split_once("CHILD LISTENING ") {
            break url.trim().to_string();
        }
    };
    let addr = addr(&url);
    let idle: Vec<TcpStream> = (0..1100)
        .map(|_| TcpStream::connect(&addr).expect("connect"))
        .collect();
    let client = reqwest::Client::builder()
        .timeout(Duration::from_secs(30))
        .build()
        .unwrap();
    let health = client.get(format!("{url}/healthz")).send().await;
    drop(idle);
    drop(child.stdin.take());
    let _ = child.wait();
    let health = health.expect("/healthz answers despite 1100 idle connections");
    assert_eq!(health.status(), 200);
}

/// A client that stops reading a large answer is disconnected after the send timeout (a
/// stalled CSV download held its connection and a blocking thread for ever; with the
/// timeout at an hour this test sees the whole 71 MB arrive).
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_client_that_stops_reading_is_disconnected_after_the_send_timeout() {
    let app = spawn_app_with(|s| s.send_timeout = Duration::from_secs(1)).await;
    // Long enough that its CSV (tens of MB) cannot sit in the sockets' buffers.
    let mut c = config("a large CSV", 3.0);
    c["simulation"]["sample_rate_hz"] = serde_json::json!(20_000.0);
    let id = app.submit_ok(&c).await;
    let s = app.wait_final(&id, crate::helpers::JOB_WAIT).await;
    assert_eq!(s["status"], "succeeded", "{s}");
    let addr = addr(&app.url);
    let (text_len, complete) = tokio::task::spawn_blocking(move || {
        let mut stream = TcpStream::connect(&addr).unwrap();
        write!(
            stream,
            "GET /api/v1/simulations/{id}/result/time-histories.csv HTTP/1.1\r\n\
             Host: rattle\r\nConnection: close\r\n\r\n"
        )
        .unwrap();
        // Read the head, then stop reading for well beyond the send timeout.
        let mut head = [0u8; 1024];
        let _ = stream.read(&mut head).unwrap();
        std::thread::sleep(Duration::from_secs(6));
        let mut rest = Vec::new();
        stream
            .set_read_timeout(Some(Duration::from_secs(20)))
            .unwrap();
        let _ = stream.read_to_end(&mut rest);
        // Chunked: a complete answer ends with the last, empty chunk.
        (rest.len(), rest.ends_with(b"0\r\n\r\n"))
    })
    .await
    .unwrap();
    assert!(
        !complete,
        "the whole answer ({text_len} bytes) was still sent"
    );
    assert_eq!(app.get_json("/healthz").await["status"], "ok");
}
