#!/usr/bin/env bash
# End-to-end check of `phenoarm-cli calibrate dslr` against melfa-sim on loopback: a known
# mounting offset is recovered from simulated board images, degenerate pose sets and bad
# arguments are refused, and an arm alarm leaves no file.
# Usage: test_cli_calibrate.sh PHENOARM_CLI MELFA_SIM
set -euo pipefail
cli="$1"
melfa_sim="$2"
# shellcheck source=melfa_sim_fixture.sh
source "$(dirname "$0")/melfa_sim_fixture.sh"

# Runs the CLI expecting exit code $1; stderr goes to $tmp/err.txt.
expect_exit() {
  local want="$1"; shift
  set +e
  "$cli" "$@" > "$tmp/out.txt" 2> "$tmp/err.txt"; local code=$?
  set -e
  [ "$code" -eq "$want" ] || fail "'$*' should exit $want, got $code: $(cat "$tmp/err.txt")"
}

# The true mounting is off the drawing's by 4.2 mm and 1.16 deg, about what re-mounting the
# bracket does; the issue asks for recovery within 1 mm and 0.1 deg.
offset=2.5,-3,1.5
rot=0.6,-0.5,0.8
start_sim
"$cli" calibrate dslr --arm "127.0.0.1:$port" --out "$tmp/cal.json" --views 12 --seed 3 \
  --true-mounting-offset-mm "$offset" --true-mounting-rot-deg "$rot" > "$tmp/report.txt" \
  2> "$tmp/progress.txt" || fail "calibrate failed: $(cat "$tmp/progress.txt")"
# The board's place was chosen so that every planned view is reachable (sim_board_dslr.h).
! grep -q "skipping" "$tmp/progress.txt" || fail "views were skipped: $(grep skipping "$tmp/progress.txt")"
grep -q "<- chosen" "$tmp/report.txt" || fail "no method chosen in the report: $(cat "$tmp/report.txt")"
grep -q "loo mm" "$tmp/report.txt" || fail "no leave-one-out residuals in the report"
"$cli" calibration-init --out "$tmp/default.json" > /dev/null || fail "calibration-init failed"

# The truth is built here independently of the program: R = Rz Ry Rx diag(-1,-1,1) and
# t = the drawing's (5.213, 11.129, 106.025) mm + offset (the option's documented meaning).
/usr/bin/python3 - "$tmp/cal.json" "$tmp/default.json" "$offset" "$rot" <<'EOF' || fail "mounting check failed"
import json, math, sys
cal = json.load(open(sys.argv[1]))
default = json.load(open(sys.argv[2]))
off = [float(v) * 1e-3 for v in sys.argv[3].split(",")]
rx, ry, rz = [math.radians(float(v)) for v in sys.argv[4].split(",")]

def mul(a, b):
    return [[sum(a[i][k] * b[k][j] for k in range(3)) for j in range(3)] for i in range(3)]

Rx = [[1, 0, 0], [0, math.cos(rx), -math.sin(rx)], [0, math.sin(rx), math.cos(rx)]]
Ry = [[math.cos(ry), 0, math.sin(ry)], [0, 1, 0], [-math.sin(ry), 0, math.cos(ry)]]
Rz = [[math.cos(rz), -math.sin(rz), 0], [math.sin(rz), math.cos(rz), 0], [0, 0, 1]]
nominal_R = [[-1, 0, 0], [0, -1, 0], [0, 0, 1]]
nominal_t = [0.005213, 0.011129, 0.106025]
true_R = mul(mul(mul(Rz, Ry), Rx), nominal_R)
true_t = [nominal_t[i] + off[i] for i in range(3)]

def split(m):
    return [m[0:3], m[4:7], m[8:11]], [m[3], m[7], m[11]]

def error(R, t, R0, t0):
    mm = 1e3 * math.sqrt(sum((t[i] - t0[i]) ** 2 for i in range(3)))
    trace = sum(R[i][k] * R0[i][k] for i in range(3) for k in range(3))  # trace(R^T R0)
    deg = math.degrees(math.acos(max(-1.0, min(1.0, (trace - 1) / 2))))
    return mm, deg

R, t = split(cal["dslr"]["T_flange_sensor"])
mm, deg = error(R, t, true_R, true_t)
nmm, ndeg = error(R, t, nominal_R, nominal_t)
print(f"recovered vs true: {mm:.3f} mm {deg:.4f} deg; vs nominal: {nmm:.3f} mm {ndeg:.4f} deg")
ok = mm < 1.0 and deg < 0.1 and nmm > 1.0 and ndeg > 0.1
ok &= cal["dslr"]["method"].startswith("hand_eye_")
ok &= cal["dslr_intrinsics"]["method"] == "calibrate_camera"
# The ToF mounting is kept from the default calibration, untouched.
ok &= cal["tof"] == default["tof"]
sys.exit(0 if ok else 1)
EOF

# Degenerate pose set: two views cannot determine AX = XB; refused before moving, no file.
expect_exit 2 calibrate dslr --arm "127.0.0.1:$port" --out "$tmp/two.json" --views 2
grep -qi "pose" "$tmp/err.txt" || fail "the degenerate set is not explained: $(cat "$tmp/err.txt")"
[ ! -e "$tmp/two.json" ] || fail "a refused calibration wrote a file"

# Bad arguments: exit 2 naming the problem.
expect_exit 2 calibrate dslr --arm "127.0.0.1:$port" --out "$tmp/x.json" --true-mounting-offset-mm 1,2
grep -q -- "--true-mounting-offset-mm" "$tmp/err.txt" || fail "the bad offset is not named"
expect_exit 2 calibrate dslr --arm "127.0.0.1:$port"
grep -q -- "--out" "$tmp/err.txt" || fail "the missing --out is not named"
expect_exit 2 calibrate --arm "127.0.0.1:$port" --out "$tmp/x.json"
grep -q "calibrate dslr" "$tmp/err.txt" || fail "a missing sensor is not explained"
expect_exit 2 calibrate dslr --arm "127.0.0.1:$port" --out "$tmp/x.json" --override 80
grep -qi "override" "$tmp/err.txt" || fail "an unsafe override is not explained"
[ ! -e "$tmp/x.json" ] || fail "bad arguments wrote a file"

# An alarm on the fourth move: the arm stops, exit 1, no file (not even a partial one).
start_sim --alarm-on-move 4
expect_exit 1 calibrate dslr --arm "127.0.0.1:$port" --out "$tmp/alarm.json" --views 12
grep -q "nothing written" "$tmp/err.txt" || fail "the alarm is not reported: $(cat "$tmp/err.txt")"
[ -z "$(ls "$tmp" | grep alarm)" ] || fail "an aborted calibration left a file: $(ls "$tmp")"
echo "cli calibrate: 1 passed, 0 failed"
