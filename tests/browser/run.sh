#!/usr/bin/env bash
# The browser end-to-end test, from a fresh machine: installs Debian's headless Chromium
# (chromium-headless-shell) when it is missing, the page's and the test's npm packages (from
# their lockfiles), builds the server, and runs the tests (the page, the Study tab) against it
# in headless Chromium.
#
#   bash tests/browser/run.sh
#
# Environment: CHROMIUM (default /usr/bin/chromium-headless-shell; /usr/bin/chromium for the
# full browser), RATTLE_BIN (default: the debug build).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
cd "$root"

scripts/ensure-packages.sh chromium-headless-shell nodejs npm

# page assets (uPlot into web/vendor/ by the postinstall script) and the test driver
(cd web && npm ci --no-audit --no-fund --loglevel=error)
(cd tests/browser && npm ci --no-audit --no-fund --loglevel=error)

if [ -z "${RATTLE_BIN:-}" ]; then
  cargo build -p rattle-server --bin rattle
  export RATTLE_BIN="$root/target/debug/rattle"
fi

cd tests/browser
node --test --test-concurrency=2 units.test.mjs export-units.test.mjs page.test.mjs lifecycle.test.mjs input.test.mjs explain.test.mjs compare.test.mjs a11y.test.mjs study.test.mjs nvh.test.mjs limits.test.mjs
