#!/usr/bin/env bash
# `phenoarm-cli db` with a PostgreSQL trait database (the server of tests/core/postgres_fixture.sh,
# its URI in PHENOARM_TEST_POSTGRES): import twice (replaced, not duplicated), export equals
# `phenoarm-cli export` byte for byte, `process --db URI` records too, the password never
# printed, and an unreachable server named with what to check.
# Usage: test_cli_db_postgres.sh PHENOARM_CLI
set -euo pipefail
cli="$1"
uri="${PHENOARM_TEST_POSTGRES:?run through tests/core/postgres_fixture.sh exec}"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
password=$(echo "$uri" | sed -E 's|^[a-z]+://[^:@/]+:([^@]*)@.*|\1|')
[ -n "$password" ] && [ "$password" != "$uri" ] || fail "the fixture's URI has no password: $uri"

"$cli" simulate --count 2 --seed 41 --stage V2 --out "$tmp/sessions" --created 2026-12-14T10:00:00Z > /dev/null
"$cli" process --jobs 2 "$tmp/sessions" > /dev/null || fail "process failed"
"$cli" export --csv "$tmp/export.csv" "$tmp/sessions" > /dev/null || fail "export failed"

"$cli" db import --db "$uri" "$tmp/sessions" > "$tmp/import1.txt" || fail "db import failed: $(cat "$tmp/import1.txt")"
grep -q "^2 sessions imported, 0 replaced, 0 failed, in postgresql://phenoarm@127.0.0.1:" "$tmp/import1.txt" ||
  fail "first import: $(cat "$tmp/import1.txt")"
"$cli" process --jobs 2 --db "$uri" "$tmp/sessions" > "$tmp/process.txt" || fail "process --db failed"
"$cli" db import --db "$uri" "$tmp/sessions" > "$tmp/import2.txt" || fail "second db import failed"
grep -q "^0 sessions imported, 2 replaced, 0 failed" "$tmp/import2.txt" || fail "second import: $(cat "$tmp/import2.txt")"
if grep -q -- "$password" "$tmp"/*.txt; then fail "the password was printed"; fi

"$cli" db export --db "$uri" --csv "$tmp/db.csv" > /dev/null || fail "db export failed"
cmp "$tmp/export.csv" "$tmp/db.csv" || fail "db export from PostgreSQL differs from phenoarm-cli export"
"$cli" db export --db "$uri" --csv "$tmp/plant.csv" --plant SIM-42 > /dev/null || fail "db export --plant failed"
{ head -1 "$tmp/export.csv"; awk -F, 'NR > 1 && $2 == "SIM-42"' "$tmp/export.csv"; } > "$tmp/plant_expected.csv"
[ "$(wc -l < "$tmp/plant_expected.csv")" -gt 1 ] || fail "the fixture has no rows of SIM-42"
cmp "$tmp/plant.csv" "$tmp/plant_expected.csv" || fail "db export --plant is not that plant's rows"

# Nothing listens on port 1 (privileged, unused): exit 1, host and port named, what to check.
set +e
"$cli" db export --db "postgresql://station:s3cret@127.0.0.1:1/traits" --csv "$tmp/none.csv" \
  > /dev/null 2> "$tmp/err.txt"; code=$?
set -e
[ "$code" -eq 1 ] || fail "an unreachable server should exit 1, got $code"
grep -q "host 127.0.0.1 port 1 .*check that the server is running" "$tmp/err.txt" ||
  fail "unreachable server: $(cat "$tmp/err.txt")"
if grep -q s3cret "$tmp/err.txt"; then fail "the password was printed: $(cat "$tmp/err.txt")"; fi
[ ! -e "$tmp/none.csv" ] || fail "a failed export wrote a file"
echo "PASS"
