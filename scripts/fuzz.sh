#!/usr/bin/env bash
# Fuzzes the service from its own OpenAPI document with schemathesis (property-based: it
# generates requests from /api/openapi.json, valid and invalid, follows the links between
# operations, and checks every answer):
#   - not_a_server_error: no 5xx;
#   - status_code_conformance, content_type_conformance, response_schema_conformance: every
#     answer's status, content type and body are the ones the document gives;
#   - positive_data_acceptance: a request the document calls valid is accepted (its ranges,
#     lengths and choices are the server's).
# The relations between fields that no JSON Schema can state (the meshing geometry, a film
# inside its backlash, ...) are kept by scripts/fuzz_hooks.py on the valid requests only; each
# names the rule of validation it stands for.
#
#   bash scripts/fuzz.sh [SECONDS]     # default 60; builds target/debug/rattle (or RATTLE_BIN)
#   bash scripts/fuzz.sh --install     # only installs schemathesis (scripts/test.sh, early)
#
# The default binary is the test build (the dev profile, optimised, with debug assertions and
# overflow checks: a panic they raise is a 5xx the fuzzer reports), so that the test command
# compiles the server once; the 10-minute runs of docs/service.md set RATTLE_BIN to a release
# build, which generates more cases in the time.
#
# The server runs with one worker, a short queue and a 2 s job time limit, so that the valid
# configurations it accepts (some would run for hours) hold the machine for seconds; the
# compute budget is raised so that it does not refuse what the document allows (the budget
# is a server setting, not part of the document). Validation is the server's own.
set -euo pipefail
seconds="${1:-60}"
root="$(cd "$(dirname "$0")/.." && pwd)"
version=4.32.5
"$root/scripts/ensure-packages.sh" --pip "schemathesis==$version"
[ "$seconds" = --install ] && exit 0
if [ -z "${RATTLE_BIN:-}" ]; then  # the current code, not a stale binary
  (cd "$root" && cargo build --quiet -p rattle-server --bin rattle)
fi
bin="${RATTLE_BIN:-$root/target/debug/rattle}"
work="$(mktemp -d)"
trap 'kill "$server" 2>/dev/null || true; wait "$server" 2>/dev/null || true; rm -rf "$work"' EXIT
"$bin" serve --addr 127.0.0.1:0 --data-dir "$work/data" --web-dir "$root/web" --workers 1 \
  --queue-capacity 4 --job-timeout 2s --job-budget 1000h --max-study-members 4 \
  > "$work/out" 2> "$work/log" &
server=$!
for _ in $(seq 100); do grep -q "listening" "$work/out" 2>/dev/null && break; sleep 0.1; done
url="$(sed -n 's/^rattle listening on //p' "$work/out")"
[ -n "$url" ] || { cat "$work/log"; echo "fuzz: the server did not start"; exit 1; }

report="${FUZZ_REPORT_DIR:-$work/report}"
status=0
# Run from the temporary directory: schemathesis keeps a cache in the working directory.
cd "$work"
RATTLE_FUZZ_URL="$url" SCHEMATHESIS_HOOKS=fuzz_hooks PYTHONPATH="$root/scripts" \
  schemathesis --no-color run "$url/api/openapi.json" \
  --checks not_a_server_error,status_code_conformance,content_type_conformance,response_schema_conformance,positive_data_acceptance \
  --max-time "$seconds" --workers 1 --request-timeout 30 \
  --report json --report-dir "$report" > "$work/fuzz.txt" 2>&1 || status=$?
if [ "$status" -ne 0 ]; then
  cat "$work/fuzz.txt"
  grep -iE "panic|error" "$work/log" | tail -20 || true
  echo "fuzz: schemathesis found failures (above)"
  exit 1
fi
sed -n '/SUMMARY/,$p' "$work/fuzz.txt"
