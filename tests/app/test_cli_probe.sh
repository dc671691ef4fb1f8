#!/usr/bin/env bash
# `phenoarm-cli probe` against melfa-sim on loopback: refusals (no --leaf, unprocessed session,
# no such leaf, uncalibrated gripper, a leaf beyond reach at the scan station) and a probe of a
# processed plant moved within the gripper's reach.
# Usage: test_cli_probe.sh PHENOARM_CLI MELFA_SIM
set -euo pipefail
cli="$1"
melfa_sim="$2"
# shellcheck source=melfa_sim_fixture.sh
source "$(dirname "$0")/melfa_sim_fixture.sh"

expect_exit() {  # CODE PATTERN COMMAND...: the command exits CODE and its stderr matches PATTERN
  local code_wanted="$1" pattern="$2"
  shift 2
  set +e
  "$@" > "$tmp/out.txt" 2> "$tmp/err.txt"
  local code=$?
  set -e
  [ "$code" -eq "$code_wanted" ] || fail "'$*' exited $code, not $code_wanted: $(cat "$tmp/err.txt")"
  grep -q -- "$pattern" "$tmp/err.txt" || fail "'$*' did not say '$pattern': $(cat "$tmp/err.txt")"
}

# Seed 3 is a V5 plant: five collared leaves.
"$cli" simulate --count 1 --seed 3 --out "$tmp/s" > "$tmp/sim.txt" || fail "simulate failed"
session=$(head -n 1 "$tmp/sim.txt")
expect_exit 2 "--leaf" "$cli" probe "$session" --plan-only
expect_exit 2 "phenoarm-cli process" "$cli" probe "$session" --leaf 1 --plan-only
"$cli" process "$session" > /dev/null 2>&1 || fail "process failed"
expect_exit 2 "no leaf 99" "$cli" probe "$session" --leaf 99 --plan-only
# calibration-init writes the thesis's mountings, whose gripper is identity (not calibrated).
"$cli" calibration-init --out "$tmp/cal.json" > /dev/null || fail "calibration-init failed"
expect_exit 2 "identity" "$cli" probe "$session" --leaf 1 --plan-only --calibration "$tmp/cal.json"
# At the scan station the lowest leaf lies about 0.6 m below the shoulder (J2), beyond the
# RV-3SD's 0.547 m reach before the 150 mm gripper is added.
expect_exit 2 "Leaf 1 cannot be probed" "$cli" probe "$session" --leaf 1 --plan-only

# The same plant, moved by (-0.35, 0, +0.20) m (pot at x = 0.45 m, table 0.2 m higher, as
# bench-probing places it): its leaves are rewritten in results/traits.json.
python3 - "$session/results/traits.json" <<'EOF'
import json, sys
path = sys.argv[1]
d = json.load(open(path))
shift = [-0.35, 0.0, 0.20]
move = lambda p: [p[i] + shift[i] for i in range(3)]
for leaf in d["leaves"]:
    for key in ("base_base", "tip_base", "center_base"):
        leaf[key] = move(leaf[key])
    leaf["skeleton_base"] = [move(p) for p in leaf["skeleton_base"]]
d["plant"]["soil_height_base_m"] += shift[2]
json.dump(d, open(path, "w"))
EOF
start_sim
probed=""
for leaf in 1 2 3 4 5; do
  if "$cli" probe "$session" --leaf "$leaf" --arm "127.0.0.1:$port" --pot-x 0.45 --plan-only 2> /dev/null; then
    probed="$leaf"
    break
  fi
done
[ -n "$probed" ] || fail "no leaf of the moved plant is reachable"
"$cli" probe "$session" --leaf "$probed" --arm "127.0.0.1:$port" --pot-x 0.45 --hold-ms 0 \
  > "$tmp/probe.txt" 2> "$tmp/probe_err.txt" || fail "probe failed: $(cat "$tmp/probe_err.txt")"
grep -q "leaf $probed probed" "$tmp/probe.txt" || fail "no probe report: $(cat "$tmp/probe.txt")"
# The TCP read back from melfa-sim is the target within the number format (well under 0.1 mm).
apart=$(sed -n 's/.*, \([0-9.]*\) mm apart.*/\1/p' "$tmp/probe.txt")
awk -v a="$apart" 'BEGIN { exit !(a != "" && a < 0.1) }' || fail "TCP $apart mm from the target"
for step in "opening the gripper" "moving to the approach" "moving to the touch" "closing the gripper" "retreating"; do
  grep -q "$step" "$tmp/probe_err.txt" || fail "step '$step' not reported: $(cat "$tmp/probe_err.txt")"
done
cat "$tmp/probe.txt"; echo "probe CLI ok (leaf $probed)"
