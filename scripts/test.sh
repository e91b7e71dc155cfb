#!/usr/bin/env bash
# All checks and tests of the project, as CI runs them. Installs what a fresh machine lacks
# (Debian's chromium-headless-shell and postgresql, the npm packages from their lockfiles,
# pyarrow, schemathesis, openapi-python-client and pandas from PyPI).
set -euo pipefail
cd "$(dirname "$0")/.."
cargo fmt --all -- --check
logs="$(mktemp -d)"
# A stage's processes end with the script, also when it stops early (a failed compile).
stop_tree() {
  local child
  for child in $(pgrep -P "$1" 2>/dev/null); do stop_tree "$child"; done
  kill "$1" 2>/dev/null || true
}
trap 'for job in $(jobs -p); do stop_tree "$job"; done; rm -rf "$logs"' EXIT
# When each stage ended, in seconds from the start (printed at the end: which chain is the
# long one, docs/performance.md "Test time").
mark() { echo "$1 ${SECONDS}s" >> "$logs/marks"; }
# What the later stages need installs while the workspace compiles (on a fresh machine
# apt-get takes a minute or more, and pip tens of seconds, mostly waiting on the network and
# the disk): the system packages, pyarrow (the Parquet read-back test, server/tests/cli.rs,
# reads files with it), schemathesis (the fuzzer), and openapi-python-client and pandas (the
# Python client's check).
# Its exit status goes to a file: the service's chain (below) waits for it there.
{
  (
    set -e
    scripts/ensure-packages.sh python3 python3-pip chromium-headless-shell postgresql nodejs npm
    scripts/ensure-packages.sh --pip pyarrow
    bash scripts/fuzz.sh --install
    bash clients/python/check.sh --install
  ) > "$logs/packages" 2>&1
  echo $? > "$logs/packages.status"
} &
packages=$!
# Clippy lints the workspace's crates while the test build compiles them: clippy-driver (a
# full rustc with the lints) is the workspace's compiler, and CLIPPY_ARGS is how `cargo
# clippy -- -D warnings` passes its arguments to it. The same lints on the same targets as
# `cargo clippy --workspace --all-targets -- -D warnings`, without clippy's separate check
# build of every dependency (6 m 56 s less on a clean clone: docs/performance.md, "Test
# time"). Exported for every later stage, so that none compiles the workspace again.
RUSTC_WORKSPACE_WRAPPER="$(rustup which clippy-driver 2>/dev/null || command -v clippy-driver || true)"
if [ ! -x "$RUSTC_WORKSPACE_WRAPPER" ]; then
  echo "tests: clippy-driver not found (rustup component add clippy)" >&2
  exit 1
fi
export RUSTC_WORKSPACE_WRAPPER
export CLIPPY_ARGS="-D__CLIPPY_HACKERY__warnings__CLIPPY_HACKERY__"
# A clean clone gains nothing from incremental compilation, and its bookkeeping cost the
# workspace's crates 10-15 % of their compile (2026-12-23: 108-118 s against 114-137 s of
# wall time, two alternations; docs/performance.md, "Test time"). Plain `cargo test` in a
# working tree keeps it (this script's clippy-driver builds are its own anyway).
export CARGO_INCREMENTAL="${CARGO_INCREMENTAL:-0}"
# For what `cargo test` runs (the doc tests; every test where cargo-nextest is missing): most
# of the end-to-end tests wait (for a run, a timeout, a process) rather than compute, and four
# at a time on the two cores took the API suite from 21-24 s to 14-16 s, and on PostgreSQL
# from 30 s to 23 s, with the same CPU time (docs/performance.md, "Test time"). Under
# cargo-nextest a process runs one test; `.config/nextest.toml` sets how many run at once.
export RUST_TEST_THREADS="${RUST_TEST_THREADS:-4}"
# The tests run under cargo-nextest, which this kind of machine has: one process per test,
# the tests of all binaries side by side, four at a time (.config/nextest.toml), a hung test
# stopped. It does not run doc tests, so `cargo test --doc` runs them. Without it, `cargo
# test` runs them one binary after another (about 10 s longer after the compile;
# docs/performance.md, "Test time").
if cargo nextest --version > /dev/null 2>&1; then
  workspace_tests() { cargo nextest run --workspace && cargo test --workspace --doc; }
  # The API suite again, and the servers-and-workers tests, which are ignored without a
  # cluster (the API suite's ignored child_server is a process that another test starts).
  postgres_tests() {
    cargo nextest run --workspace --run-ignored all \
      -E 'binary_id(rattle-server::workers) | (binary_id(rattle-e2e::api) & !test(=connections::child_server))'
  }
else
  echo "tests: cargo-nextest not found (cargo install cargo-nextest --locked): cargo test runs the tests"
  workspace_tests() { cargo test --workspace; }
  postgres_tests() {
    cargo test --workspace --test api && cargo test --workspace --test workers -- --ignored
  }
fi
export -f postgres_tests
# The binary first: the service's chain (the Python client, the browser tests, the fuzzer)
# needs nothing else, so it starts 1.5-2.5 minutes before the compile ends and runs beside
# it; after the compile, with the chains started only then, the two cores were about 70 %
# busy (docs/performance.md, "Test time"). A target selection of `cargo test --workspace`
# resolves the features as the whole selection does, so this is the same build as the one
# below, not a second one. Every later stage reuses it.
# Cargo unifies the features of the shared dependencies over the packages it builds, so `-p`
# (one package) instead of `--workspace` selects other features and compiles sqlx, the model
# and the server again (6-7 minutes on a clean clone); the binary is the one the test build
# leaves in target/debug.
cargo test --workspace --no-run --test serve_binary
mark "binary compiled:"
export RATTLE_BIN="$PWD/target/debug/rattle"
# Three chains of stages run side by side (this one, the PostgreSQL stages and cargo's tests,
# below): most of their time is spent waiting (for a run, a browser, a timeout), and one
# after the other they took 4.5-5.5 minutes (docs/performance.md, "Test time"). The service's
# chain talks to the binary only; it waits for the packages, and its output is printed when
# it ends, after the other chains'. The fuzzer comes last, when the compile is done, so that
# it has more of the cores for its 60 s.
(
  set -e
  until [ -e "$logs/packages.status" ]; do sleep 1; done
  [ "$(cat "$logs/packages.status")" = 0 ] || { echo "(the packages did not install)"; exit 1; }
  mark "packages installed:"
  bash clients/python/check.sh   # the generated Python client is current and works
  bash tests/browser/run.sh
  mark "browser tests ended:"
  bash scripts/fuzz.sh 60   # the service fuzzed from its own OpenAPI document (schemathesis)
  mark "fuzzer ended:"
) > "$logs/service" 2>&1 &
service=$!
# The targets of `--all-targets` in two selections: `cargo test --workspace` below builds the
# examples as programs, and `--all-targets` would build them as tests first and then again
# (3-4 s); the benchmark is built as a test (it is linted, and not run).
cargo test --workspace --no-run
cargo test --workspace --benches --no-run
mark "compile ended:"
wait "$packages"
cat "$logs/packages"
[ "$(cat "$logs/packages.status")" = 0 ] || { echo "tests: installing the packages failed"; exit 1; }
# The same API suite against PostgreSQL and the servers-and-workers tests (issue 12) beside
# a throwaway cluster, as a third chain: Cargo's lock on the build directory is held while
# it compiles, not while tests run, and these tests mostly wait on runs and processes.
( scripts/with-postgres.sh bash -c postgres_tests && mark "PostgreSQL stages ended:" ) \
  > "$logs/postgres" 2>&1 &
postgres=$!
cargo_status=0
# The tests (the full-run statistics against the stored reference ensemble among them).
workspace_tests || cargo_status=$?
mark "cargo tests ended:"
postgres_status=0
wait "$postgres" || postgres_status=$?
echo "== the API suite on PostgreSQL and the workers"
cat "$logs/postgres"
service_status=0
wait "$service" || service_status=$?
echo "== the Python client, the browser tests and the fuzzer"
cat "$logs/service"
echo "== when the stages ended"
sort -t: -k2 -n "$logs/marks" 2>/dev/null | sed 's/^/  /'
[ "$cargo_status" -eq 0 ] || echo "tests: the cargo tests failed (exit $cargo_status, above)"
[ "$postgres_status" -eq 0 ] || echo "tests: the PostgreSQL stages failed (exit $postgres_status, above)"
[ "$service_status" -eq 0 ] || echo "tests: the service stages failed (exit $service_status, above)"
[ "$cargo_status" -eq 0 ] && [ "$postgres_status" -eq 0 ] && [ "$service_status" -eq 0 ]
