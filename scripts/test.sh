#!/usr/bin/env bash
# All checks and tests of the project, as CI runs them. Installs what a fresh machine lacks
# (Debian's chromium and postgresql, the npm packages from their lockfiles, pyarrow from PyPI).
set -euo pipefail
cd "$(dirname "$0")/.."
# The Parquet read-back test (server/tests/cli.rs) reads files with pyarrow.
if ! python3 -c 'import pyarrow' 2>/dev/null; then
  echo "tests: installing pyarrow with pip"
  if ! command -v python3 >/dev/null; then
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -qq && apt-get install -y -qq python3 python3-pip >/dev/null
  fi
  python3 -m pip install --quiet pyarrow 2>/dev/null \
    || python3 -m pip install --quiet --break-system-packages pyarrow
fi
cargo fmt --all -- --check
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
# Most of the end-to-end tests wait (for a run, a timeout, a process) rather than compute:
# four at a time on the two cores took the API suite from 21-24 s to 14-16 s, and on
# PostgreSQL from 30 s to 23 s, with the same CPU time (docs/performance.md, "Test time").
export RUST_TEST_THREADS="${RUST_TEST_THREADS:-4}"
cargo test --workspace --all-targets --no-run
cargo test --workspace
# Every later stage reuses that build. Cargo unifies the features of the shared dependencies
# over the packages it builds, so `-p` (one package) instead of `--workspace` selects other
# features and compiles sqlx, the model and the server again (6-7 minutes on a clean clone);
# the binary is the one `cargo test --workspace` left in target/debug.
export RATTLE_BIN="$PWD/target/debug/rattle"
# The same API suite against PostgreSQL, and the servers-and-workers tests (issue 12), beside
# a throwaway cluster (Debian's postgresql is installed when missing).
scripts/with-postgres.sh bash -c 'cargo test --workspace --test api \
  && cargo test --workspace --test workers -- --ignored'
# The full-run statistics against the reference ensemble (71 full runs, ignored by default):
# the test build's binary, no release build of its own.
cargo test --workspace --test ensemble -- --ignored
bash clients/python/check.sh   # the generated Python client is current and works
bash scripts/fuzz.sh 60   # the service fuzzed from its own OpenAPI document (schemathesis)
bash tests/browser/run.sh
