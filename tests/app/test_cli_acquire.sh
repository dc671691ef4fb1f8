#!/usr/bin/env bash
# End-to-end check of `phenoarm-cli acquire` against melfa-sim on loopback: a session that
# processes, an alarm mid-sequence that leaves only marked partial data, and bad input.
# Usage: test_cli_acquire.sh PHENOARM_CLI MELFA_SIM
set -euo pipefail
cli="$1"
melfa_sim="$2"
# shellcheck source=melfa_sim_fixture.sh
source "$(dirname "$0")/melfa_sim_fixture.sh"

start_sim
"$cli" acquire --arm "127.0.0.1:$port" --plant-id A1 --out "$tmp/s" --settle-ms 0 \
  --created 2026-12-14T10:00:00Z > "$tmp/acq.txt" || fail "acquire failed"
session=$(cat "$tmp/acq.txt")
[ "$session" = "$tmp/s/2026-12-14T10-00-00Z_A1" ] || fail "acquire printed '$session'"
[ -s "$session/session.json" ] || fail "no session.json"
[ "$(ls "$session/views" | wc -l)" -eq 5 ] || fail "expected 5 views (the default plan)"
"$cli" process "$session" > /dev/null || fail "the acquired session does not process"
[ -s "$session/results/traits.json" ] || fail "no traits.json"

# Alarm on the second move: exit 1, a .partial folder with incomplete.json and no session.json.
start_sim --alarm-on-move 2
set +e
"$cli" acquire --arm "127.0.0.1:$port" --plant-id B2 --out "$tmp/f" --settle-ms 0 \
  --created 2026-12-14T10:00:00Z > /dev/null 2> "$tmp/err.txt"; code=$?
set -e
[ "$code" -eq 1 ] || fail "an alarm should exit 1, got $code"
grep -q "View 2 of 5" "$tmp/err.txt" || fail "the failed view is not named: $(cat "$tmp/err.txt")"
partial="$tmp/f/2026-12-14T10-00-00Z_B2.partial"
[ -s "$partial/incomplete.json" ] || fail "no incomplete.json in $partial"
[ ! -e "$partial/session.json" ] || fail "a failed acquisition left a session.json"
[ ! -e "$tmp/f/2026-12-14T10-00-00Z_B2" ] || fail "a failed acquisition left a complete-looking folder"

# Bad input: exit 2 with a message.
set +e
"$cli" acquire --arm "127.0.0.1:$port" --views 0 2> "$tmp/err2.txt"; code=$?
set -e
[ "$code" -eq 2 ] || fail "--views 0 should exit 2, got $code"
grep -q -- "--views" "$tmp/err2.txt" || fail "the bad option is not named"

# The calibration in force is recorded in the session; a broken file is refused before moving.
"$cli" calibration-init --out "$tmp/cal.json" > /dev/null || fail "calibration-init failed"
start_sim
"$cli" acquire --arm "127.0.0.1:$port" --plant-id C3 --out "$tmp/c" --settle-ms 0 \
  --created 2026-12-14T10:00:00Z --calibration "$tmp/cal.json" > /dev/null || fail "acquire --calibration failed"
grep -q "cal.json" "$tmp/c/2026-12-14T10-00-00Z_C3/session.json" || fail "the session does not name its calibration file"
echo '{"schema": "phenoarm.calibration/1", "tof": {' > "$tmp/bad.json"
set +e
"$cli" acquire --arm "127.0.0.1:$port" --plant-id D4 --out "$tmp/d" --calibration "$tmp/bad.json" \
  > /dev/null 2> "$tmp/err3.txt"; code=$?
set -e
[ "$code" -eq 2 ] || fail "a malformed calibration file should exit 2, got $code"
grep -q "bad.json" "$tmp/err3.txt" || fail "the bad calibration file is not named: $(cat "$tmp/err3.txt")"
[ ! -e "$tmp/d" ] || [ -z "$(ls -A "$tmp/d")" ] || fail "a refused calibration left data behind"
# run: acquire then process in one command.
"$cli" run --arm "127.0.0.1:$port" --plant-id E5 --out "$tmp/r" --settle-ms 0 \
  --created 2026-12-14T10:00:00Z > "$tmp/run.txt" 2> /dev/null || fail "run failed"
[ "$(cat "$tmp/run.txt")" = "$tmp/r/2026-12-14T10-00-00Z_E5" ] || fail "run printed '$(cat "$tmp/run.txt")'"
[ -s "$tmp/r/2026-12-14T10-00-00Z_E5/results/traits.json" ] || fail "run did not process the session"
# Integration: the traits of a plant scanned through the arm are within the pipeline's
# benchmark bounds (64 plants: leaf recall 96 %, leaf length 75th percentile 9 %); these
# bounds (75 %, median 15 %) fail when views are merged with wrong poses.
"$cli" evaluate "$tmp/r/2026-12-14T10-00-00Z_E5" > "$tmp/eval.txt" || fail "evaluate failed"
recall=$(sed -n 's/.*leaf recall \([0-9.]*\) %.*/\1/p' "$tmp/eval.txt")
length=$(awk '$1 == "leaf" && $2 == "length" {print $4}' "$tmp/eval.txt")
awk -v r="$recall" -v l="$length" 'BEGIN { exit !(r >= 75 && l != "" && l <= 15) }' ||
  fail "scanned plant outside the bounds: recall $recall %, leaf length median $length %: $(cat "$tmp/eval.txt")"
echo "cli acquire: 1 passed, 0 failed"
