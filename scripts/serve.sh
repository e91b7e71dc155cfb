#!/usr/bin/env bash
# Runs the service on a fresh machine: installs the page's npm packages (from the lockfile)
# when they are missing, builds the release binary and starts `rattle serve`. The database is
# an embedded SQLite file (default data/rattle.db); arguments are passed to `rattle serve`
# (e.g. --addr 127.0.0.1:9000).
set -euo pipefail
cd "$(dirname "$0")/.."
if [ ! -f web/vendor/uPlot.esm.js ]; then
  scripts/ensure-packages.sh nodejs npm
  (cd web && npm ci --no-audit --no-fund --loglevel=error)
fi
exec cargo run --release -p rattle-server --bin rattle -- serve "$@"
