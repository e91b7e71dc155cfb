//! What the tests of the `rattle` binary share: the binary as a command (without the
//! environment's database URL and tokens), a process of it that is killed when dropped, the
//! address `serve` prints, and plain HTTP/1.1 over a socket. Each test binary uses a part.
#![allow(dead_code, reason = "each test binary uses a part of this module")]

use std::io::{BufRead, BufReader, Read, Write};
use std::net::TcpStream;
use std::process::{Child, Command, Stdio};
use std::time::Duration;

/// The `rattle` binary of this build, as a command that does not see the environment's
/// `RATTLE_DATABASE_URL` and `RATTLE_API_TOKENS`.
pub fn rattle() -> Command {
    let mut command = Command::new(env!("CARGO_BIN_EXE_rattle"));
    command
        .env_remove("RATTLE_DATABASE_URL")
        .env_remove("RATTLE_API_TOKENS");
    command
}

/// A new empty directory for one test (`tag` and `name` in its name), removed with what it
/// holds when dropped, whether the test passed or not.
pub fn temp_dir(tag: &str, name: &str) -> tempfile::TempDir {
    tempfile::Builder::new()
        .prefix(&format!("rattle-{tag}-{name}-"))
        .tempdir()
        .unwrap()
}

/// A `rattle` process, killed (SIGKILL) and reaped when dropped.
pub struct Rattle {
    pub child: Child,
    /// Its first line of standard output, without the line end.
    pub first_line: String,
}

impl Rattle {
    /// `rattle ARGS` with `RUST_LOG` at `log` and standard error to `stderr`, once it has
    /// printed its first line.
    pub fn start(args: &[&str], log: &str, stderr: Stdio) -> Rattle {
        let mut child = rattle()
            .args(args)
            .env("RUST_LOG", log)
            .stdout(Stdio::piped())
            .stderr(stderr)
            .spawn()
            .expect("rattle starts");
        let mut first_line = String::new();
        BufReader::new(child.stdout.take().unwrap())
            .read_line(&mut first_line)
            .unwrap();
        assert!(!first_line.is_empty(), "rattle {args:?} printed nothing");
        let first_line = first_line.trim_end().to_string();
        Rattle { child, first_line }
    }

    /// `rattle serve --addr 127.0.0.1:0 ARGS` (errors only in the log, on this process's
    /// standard error); with the address it listens on (`127.0.0.1:PORT`), from the line it
    /// prints.
    pub fn serve(args: &[&str]) -> (Rattle, String) {
        let args = [&["serve", "--addr", "127.0.0.1:0"], args].concat();
        let r = Rattle::start(&args, "error", Stdio::inherit());
        let addr = r
            .first_line
            .strip_prefix("rattle listening on http://")
            .unwrap_or_else(|| panic!("unexpected first line {:?}", r.first_line))
            .to_string();
        (r, addr)
    }

    /// SIGKILL, then reaped.
    pub fn kill(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }

    /// Whether the process has not exited.
    pub fn is_running(&mut self) -> bool {
        self.child.try_wait().unwrap().is_none()
    }
}

impl Drop for Rattle {
    fn drop(&mut self) {
        self.kill();
    }
}

/// One HTTP/1.1 request to `addr` (`Connection: close`; a JSON body when `body` is given):
/// the status code and the body of the answer.
pub fn http(addr: &str, method: &str, path: &str, body: Option<&str>) -> (u16, String) {
    let mut stream = TcpStream::connect(addr).expect("connect");
    stream
        .set_read_timeout(Some(Duration::from_secs(30)))
        .unwrap();
    let mut request = format!("{method} {path} HTTP/1.1\r\nHost: {addr}\r\nConnection: close\r\n");
    if let Some(body) = body {
        request += &format!(
            "Content-Type: application/json\r\nContent-Length: {}\r\n\r\n{body}",
            body.len()
        );
    } else {
        request += "\r\n";
    }
    stream.write_all(request.as_bytes()).unwrap();
    let mut response = String::new();
    stream.read_to_string(&mut response).unwrap();
    let status = response
        .strip_prefix("HTTP/1.1 ")
        .and_then(|rest| rest.get(..3))
        .and_then(|code| code.parse().ok())
        .unwrap_or_else(|| panic!("not an HTTP answer: {response:?}"));
    let body = response
        .split_once("\r\n\r\n")
        .map_or("", |(_, body)| body)
        .to_string();
    (status, body)
}
