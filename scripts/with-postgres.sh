#!/usr/bin/env bash
# Runs a command beside a throwaway PostgreSQL cluster: installs Debian's `postgresql` when
# missing, creates a cluster in a temporary directory (initdb; as the unprivileged
# `postgres` user when run as root), starts it on a free port of 127.0.0.1, runs the
# command with RATTLE_TEST_POSTGRES=postgres://rattle@127.0.0.1:PORT/postgres (superuser,
# trust authentication: the tests create a database each), then stops and removes it.
#
#   scripts/with-postgres.sh cargo test --workspace --test api
set -euo pipefail
"$(dirname "$0")/ensure-packages.sh" postgresql
bin=$(dirname "$(ls -d /usr/lib/postgresql/*/bin/initdb | sort -V | tail -1)")
dir=$(mktemp -d /tmp/rattle-pg.XXXXXX)
port=$(python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
as_owner=()
if [ "$(id -u)" = 0 ]; then
  id postgres >/dev/null 2>&1 || useradd --system --no-create-home postgres
  chown postgres "$dir"
  as_owner=(runuser -u postgres --)
fi
cleanup() {
  "${as_owner[@]}" "$bin/pg_ctl" -D "$dir/data" -m immediate stop >/dev/null 2>&1 || true
  rm -rf "$dir"
}
trap cleanup EXIT
"${as_owner[@]}" "$bin/initdb" -D "$dir/data" -U rattle -A trust -E UTF8 --no-sync >/dev/null
# Throwaway: no fsync; enough connections for the test suite's servers and workers.
"${as_owner[@]}" "$bin/pg_ctl" -D "$dir/data" -l "$dir/log" -w \
  -o "-p $port -k $dir -c listen_addresses=127.0.0.1 -c fsync=off -c max_connections=400" start >/dev/null
export RATTLE_TEST_POSTGRES="postgres://rattle@127.0.0.1:$port/postgres"
echo "with-postgres: PostgreSQL $("$bin/postgres" --version | awk '{print $3}') on port $port"
"$@"
