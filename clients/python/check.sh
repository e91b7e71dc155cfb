#!/usr/bin/env bash
# CI check of the generated Python client: regenerates it from a live server's
# /api/openapi.json with the pinned openapi-python-client, fails if it differs from the
# committed clients/python/rattle_client, then runs example.py against that server.
#
#   bash clients/python/check.sh            # uses target/debug/rattle (RATTLE_BIN overrides)
#   bash clients/python/check.sh --update   # regenerates the committed client
#   bash clients/python/check.sh --install  # only installs the generator and pandas
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
"$root/scripts/ensure-packages.sh" --pip openapi-python-client==0.29.1 pandas
[ "${1:-}" = --install ] && exit 0

bin="${RATTLE_BIN:-$root/target/debug/rattle}"
[ -x "$bin" ] || (cd "$root" && cargo build -p rattle-server --bin rattle)
work="$(mktemp -d)"
trap 'kill "$server" 2>/dev/null || true; rm -rf "$work"' EXIT
"$bin" serve --addr 127.0.0.1:0 --data-dir "$work/data" --web-dir "$work" --workers 1 \
  > "$work/out" 2> "$work/log" &
server=$!
for _ in $(seq 100); do grep -q "listening" "$work/out" 2>/dev/null && break; sleep 0.1; done
url="$(sed -n 's/^rattle listening on //p' "$work/out")"
[ -n "$url" ] || { cat "$work/log"; echo "the server did not start"; exit 1; }

curl -fsS "$url/api/openapi.json" > "$work/openapi.json"
(cd "$work" && openapi-python-client generate --path openapi.json --meta none \
  --output-path rattle_client >/dev/null)
if [ "${1:-}" = "--update" ]; then
  rm -rf "$here/rattle_client" "$work/rattle_client/.ruff_cache" && cp -r "$work/rattle_client" "$here/rattle_client"
  echo "clients/python/rattle_client regenerated"
elif ! diff -r -x __pycache__ -x .ruff_cache "$work/rattle_client" "$here/rattle_client" > "$work/diff"; then
  head -40 "$work/diff"
  echo "clients/python/rattle_client is out of date: run bash clients/python/check.sh --update"
  exit 1
fi
python3 "$here/example.py" "$url"
