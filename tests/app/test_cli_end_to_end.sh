#!/usr/bin/env bash
# End-to-end check of phenoarm-cli: simulate -> process -> export -> evaluate, and that bad
# input fails with a message instead of a crash. Usage: test_cli_end_to_end.sh PHENOARM_CLI
set -euo pipefail
cli="$1"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

"$cli" simulate --count 2 --seed 21 --out "$tmp/sessions" --created 2026-12-14T10:00:00Z > "$tmp/sim.txt"
[ "$(wc -l < "$tmp/sim.txt")" -eq 2 ] || fail "simulate did not print two session folders"

"$cli" process --jobs 2 "$tmp/sessions" > "$tmp/process.txt" || fail "process failed: $(cat "$tmp/process.txt")"
for s in $(cat "$tmp/sim.txt"); do
  [ -s "$s/results/traits.json" ] || fail "no traits.json in $s"
  [ -s "$s/results/segmented.pcd" ] || fail "no segmented.pcd in $s"
done

"$cli" export --csv "$tmp/traits.csv" "$tmp/sessions" > /dev/null || fail "export failed"
head -1 "$tmp/traits.csv" | grep -q "leaf_length_mm" || fail "CSV header lacks units"
[ "$(grep -c ',plant,' "$tmp/traits.csv")" -eq 2 ] || fail "CSV should have one plant row per session"
grep -q ',leaf,' "$tmp/traits.csv" || fail "CSV has no leaf rows"
# The diagnosis columns come last (readers by position keep working); the sessions were never
# diagnosed, so each plant row says not_run with no probability and no basis.
head -1 "$tmp/traits.csv" |
  grep -q ',leaf_points,diagnosis_call,infected_probability,diagnosis_colour_only$' ||
  fail "CSV header does not end with the diagnosis columns: $(head -1 "$tmp/traits.csv")"
[ "$(grep -c ',plant,.*,not_run,,$' "$tmp/traits.csv")" -eq 2 ] || fail "plant rows should say not_run"

"$cli" evaluate "$tmp/sessions" > "$tmp/eval.txt" || fail "evaluate failed"
grep -q "leaf recall" "$tmp/eval.txt" || fail "evaluate printed no accuracy table"

# Bad input: a folder that is no session fails with a message naming it, and exit code 2.
mkdir -p "$tmp/empty"
set +e
"$cli" process "$tmp/empty" 2> "$tmp/err.txt"; code=$?
set -e
[ "$code" -eq 2 ] || fail "process on a non-session folder should exit 2, got $code"
grep -q "$tmp/empty" "$tmp/err.txt" || fail "error message does not name the folder"

# A corrupt session among good ones: reported and counted, the others still processed.
cp -r "$(head -1 "$tmp/sim.txt")" "$tmp/sessions/broken"
echo '{"schema": ' > "$tmp/sessions/broken/session.json"
set +e
"$cli" process "$tmp/sessions" > "$tmp/out2.txt" 2> "$tmp/err2.txt"; code=$?
set -e
[ "$code" -eq 1 ] || fail "process with one corrupt session should exit 1, got $code"
grep -q "broken" "$tmp/err2.txt" || fail "the corrupt session is not named"
[ "$(grep -c 'leaves' "$tmp/out2.txt")" -eq 2 ] || fail "the good sessions were not processed"
echo "cli end-to-end: 1 passed, 0 failed"
