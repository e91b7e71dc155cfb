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
cargo clippy --workspace --all-targets -- -D warnings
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
cargo test --release -p rattle-model --test ensemble   # the full-run statistics, release only
bash clients/python/check.sh   # the generated Python client is current and works
bash scripts/fuzz.sh 60   # the service fuzzed from its own OpenAPI document (schemathesis)
bash tests/browser/run.sh
