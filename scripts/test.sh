#!/usr/bin/env bash
# All checks and tests of the project, as CI runs them. Installs what a fresh machine lacks
# (Debian's chromium, the npm packages from their lockfiles).
set -euo pipefail
cd "$(dirname "$0")/.."
cargo fmt --all -- --check
cargo clippy --workspace --all-targets -- -D warnings
cargo test --workspace
cargo test --release -p rattle-model --test ensemble   # the full-run statistics, release only
bash tests/browser/run.sh
