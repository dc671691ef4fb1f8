#!/usr/bin/env bash
# A throwaway PostgreSQL server for the trait store tests: initdb into a temporary folder,
# listening on 127.0.0.1 only (a free port, chosen at start) with its socket in that folder,
# password login, and an empty database phenoarm_test. The server runs as the user `postgres`
# when started by root (the server refuses to run as root).
# Usage: postgres_fixture.sh start STATE_DIR    start it; STATE_DIR/uri holds its URI
#        postgres_fixture.sh exec STATE_DIR CMD...  run CMD with PHENOARM_TEST_POSTGRES=<uri>
#        postgres_fixture.sh stop STATE_DIR     stop it and remove its files
# PHENOARM_PG_BIN names the server's programs (default: the newest /usr/lib/postgresql/*/bin).
set -euo pipefail
action="${1:-}"
state="${2:-}"
[ -n "$action" ] && [ -n "$state" ] || { echo "usage: $0 start|exec|stop STATE_DIR [CMD...]" >&2; exit 2; }

bin="${PHENOARM_PG_BIN:-$(ls -d /usr/lib/postgresql/*/bin 2>/dev/null | sort -V | tail -1)}"
as_server=()
[ "$(id -u)" -ne 0 ] || as_server=(runuser -u postgres --)

case "$action" in
start)
  [ -x "$bin/initdb" ] || { echo "no PostgreSQL server programs in '$bin'; install the Debian package postgresql" >&2; exit 1; }
  if [ -f "$state/data" ]; then "$0" stop "$state" || true; fi  # a run that never stopped
  mkdir -p "$state"
  data=$(mktemp -d /tmp/phenoarm_pg.XXXXXX)
  echo "$data" > "$state/data"
  password=$(od -An -N12 -tx1 /dev/urandom | tr -d ' \n')
  printf '%s\n' "$password" > "$data/pwfile"
  chmod 600 "$data/pwfile"
  [ "$(id -u)" -ne 0 ] || chown -R postgres:postgres "$data"
  # An ICU locale where possible: its collation does not sort by bytes, so a query that
  # forgets COLLATE "C" sorts differently from SQLite and the tests see it.
  if ! "${as_server[@]}" "$bin/initdb" -D "$data/db" -U phenoarm --auth=scram-sha-256 \
      --pwfile="$data/pwfile" -E UTF8 --locale=C.UTF-8 --locale-provider=icu --icu-locale=en-US \
      > "$data/initdb.log" 2>&1; then
    rm -rf "$data/db"
    "${as_server[@]}" "$bin/initdb" -D "$data/db" -U phenoarm --auth=scram-sha-256 \
      --pwfile="$data/pwfile" -E UTF8 --locale=C.UTF-8 >> "$data/initdb.log" 2>&1 ||
      { cat "$data/initdb.log" >&2; exit 1; }
  fi
  # A busy port makes the start fail: try others. fsync off: a test server keeps nothing.
  started=""
  for _ in $(seq 1 20); do
    port=$((20000 + RANDOM % 30000))
    if "${as_server[@]}" "$bin/pg_ctl" -D "$data/db" -l "$data/server.log" -w -t 30 \
        -o "-c listen_addresses=127.0.0.1 -p $port -k $data -c fsync=off" start > /dev/null; then
      started=yes
      break
    fi
  done
  [ -n "$started" ] || { echo "the test PostgreSQL server did not start:" >&2; cat "$data/server.log" >&2; exit 1; }
  PGPASSWORD="$password" "$bin/createdb" -h 127.0.0.1 -p "$port" -U phenoarm phenoarm_test
  echo "postgresql://phenoarm:$password@127.0.0.1:$port/phenoarm_test" > "$state/uri"
  echo "PostgreSQL test server on 127.0.0.1:$port, data in $data"
  ;;
exec)
  shift 2
  [ -f "$state/uri" ] || { echo "no test PostgreSQL server: run '$0 start $state' first" >&2; exit 1; }
  PHENOARM_TEST_POSTGRES=$(cat "$state/uri")
  export PHENOARM_TEST_POSTGRES
  exec "$@"
  ;;
stop)
  [ -f "$state/data" ] || exit 0
  data=$(cat "$state/data")
  if [ -d "$data/db" ]; then
    "${as_server[@]}" "$bin/pg_ctl" -D "$data/db" -m fast -w stop > /dev/null 2>&1 || true
  fi
  rm -rf "$data"
  rm -f "$state/data" "$state/uri"
  ;;
*)
  echo "usage: $0 start|exec|stop STATE_DIR [CMD...]" >&2
  exit 2
  ;;
esac
