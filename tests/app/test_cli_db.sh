#!/usr/bin/env bash
# The trait database from the command line: simulate and process two sessions, `db import`
# them twice (replaced, not duplicated), `db export` must equal `phenoarm-cli export` byte for
# byte, selections, `process --db`, and bad input failing with a message.
# Usage: test_cli_db.sh PHENOARM_CLI
set -euo pipefail
cli="$1"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
# The default database lives under XDG_DATA_HOME: keep it inside the temporary folder.
export XDG_DATA_HOME="$tmp/xdg"

"$cli" simulate --count 2 --seed 31 --stage V2 --out "$tmp/sessions" --created 2026-12-14T10:00:00Z > "$tmp/sim.txt"
"$cli" process --jobs 2 "$tmp/sessions" > /dev/null || fail "process failed"
"$cli" export --csv "$tmp/export.csv" "$tmp/sessions" > /dev/null || fail "export failed"

db="$tmp/traits.sqlite"
"$cli" db import --db "$db" "$tmp/sessions" > "$tmp/import1.txt" || fail "db import failed"
grep -q "^2 sessions imported, 0 replaced, 0 failed" "$tmp/import1.txt" || fail "first import: $(cat "$tmp/import1.txt")"
"$cli" db import --db "$db" "$tmp/sessions" > "$tmp/import2.txt" || fail "second db import failed"
grep -q "^0 sessions imported, 2 replaced, 0 failed" "$tmp/import2.txt" || fail "second import: $(cat "$tmp/import2.txt")"

"$cli" db export --db "$db" --csv "$tmp/db.csv" > /dev/null || fail "db export failed"
cmp "$tmp/export.csv" "$tmp/db.csv" || fail "db export differs from phenoarm-cli export"

# Selections: one plant gives the header and exactly that plant's rows of the full table.
"$cli" db export --db "$db" --csv "$tmp/plant.csv" --plant SIM-32 > /dev/null || fail "db export --plant failed"
{ head -1 "$tmp/export.csv"; awk -F, 'NR > 1 && $2 == "SIM-32"' "$tmp/export.csv"; } > "$tmp/plant_expected.csv"
[ "$(wc -l < "$tmp/plant_expected.csv")" -gt 1 ] || fail "the fixture has no rows of SIM-32"
cmp "$tmp/plant.csv" "$tmp/plant_expected.csv" || fail "db export --plant is not that plant's rows"
"$cli" db export --db "$db" --csv "$tmp/dates.csv" --batch sim --from 2026-12-14 --to 2026-12-14 > /dev/null
cmp "$tmp/export.csv" "$tmp/dates.csv" || fail "the sessions' own day should select all of them"
"$cli" db export --db "$db" --csv "$tmp/later.csv" --from 2026-12-15 > /dev/null 2> "$tmp/later_err.txt"
[ "$(wc -l < "$tmp/later.csv")" -eq 1 ] || fail "nothing was created after 2026-12-14: header only"
grep -q "no stored session matches" "$tmp/later_err.txt" || fail "an empty selection is not reported"

# process --db records as it goes; without --db, db import uses the default database.
"$cli" process --db "$tmp/processed.sqlite" "$tmp/sessions" > /dev/null || fail "process --db failed"
"$cli" db export --db "$tmp/processed.sqlite" --csv "$tmp/processed.csv" > /dev/null
cmp "$tmp/export.csv" "$tmp/processed.csv" || fail "process --db did not record what export shows"
"$cli" db import "$tmp/sessions" > /dev/null || fail "db import into the default database failed"
[ -s "$XDG_DATA_HOME/phenoarm/traits.sqlite" ] || fail "no default database under XDG_DATA_HOME"

# A session without results among good ones: named, told to process, the others imported.
cp -r "$(head -1 "$tmp/sim.txt")" "$tmp/sessions/unprocessed"
rm -rf "$tmp/sessions/unprocessed/results"
set +e
"$cli" db import --db "$db" "$tmp/sessions" > "$tmp/out3.txt" 2> "$tmp/err3.txt"; code=$?
set -e
[ "$code" -eq 1 ] || fail "db import with an unprocessed session should exit 1, got $code"
grep -q "unprocessed.*phenoarm-cli process" "$tmp/err3.txt" || fail "no hint to process: $(cat "$tmp/err3.txt")"
grep -q "0 sessions imported, 2 replaced, 1 failed" "$tmp/out3.txt" || fail "the good sessions: $(cat "$tmp/out3.txt")"

# Bad arguments: exit 2 with a message.
expect_usage_error() {
  set +e
  "$cli" "$@" > /dev/null 2> "$tmp/err.txt"; local code=$?
  set -e
  [ "$code" -eq 2 ] || fail "'$*' should exit 2, got $code"
  grep -q "phenoarm-cli db" "$tmp/err.txt" || fail "'$*' printed no message"
}
expect_usage_error db
expect_usage_error db frobnicate
expect_usage_error db import --db "$db"
expect_usage_error db import --db "$db" "$tmp/no-such-folder"
expect_usage_error db import --bogus "$tmp/sessions"
expect_usage_error db export --db "$db"
expect_usage_error db export --db "$db" --csv "$tmp/x.csv" --from 2026-13-01
expect_usage_error db export --db "$db" --csv "$tmp/x.csv" --from 2026-12-20 --to 2026-12-10
grep -q "after" "$tmp/err.txt" || fail "a backwards date range is not explained"

# A file that is no database is refused and left alone; a missing one is not created by export.
echo "not a database" > "$tmp/notes.txt"
set +e
"$cli" db import --db "$tmp/notes.txt" "$tmp/sessions" > /dev/null 2> "$tmp/err4.txt"; code=$?
"$cli" db export --db "$tmp/missing.sqlite" --csv "$tmp/x.csv" > /dev/null 2> "$tmp/err5.txt"; code5=$?
set -e
[ "$code" -eq 1 ] || fail "db import into a text file should exit 1, got $code"
grep -q "not an SQLite database" "$tmp/err4.txt" || fail "text file: $(cat "$tmp/err4.txt")"
[ "$(cat "$tmp/notes.txt")" = "not a database" ] || fail "the text file was changed"
[ "$code5" -eq 1 ] && [ ! -e "$tmp/missing.sqlite" ] || fail "export from a missing database should fail, not create it"
grep -q "db import" "$tmp/err5.txt" || fail "missing database: $(cat "$tmp/err5.txt")"
echo "cli db: 1 passed, 0 failed"
