#!/usr/bin/env bash
# End-to-end check of `phenoarm-cli calibrate tof` against melfa-sim on loopback: a known ToF
# mounting offset is recovered from simulated SR4000 frames of the large board, a degenerate
# pose set and bad arguments are refused, and an arm alarm leaves no file.
# Usage: test_cli_calibrate_tof.sh PHENOARM_CLI MELFA_SIM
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

# The true mounting is off the drawing's by 5.4 mm and 1.4 deg, about what re-mounting the
# bracket does.
offset=3,-4,2
rot=0.8,-0.6,1.0
start_sim
"$cli" calibrate tof --arm "127.0.0.1:$port" --out "$tmp/cal.json" --views 12 --seed 5 \
  --true-mounting-offset-mm "$offset" --true-mounting-rot-deg "$rot" > "$tmp/report.txt" \
  2> "$tmp/progress.txt" || fail "calibrate tof failed: $(cat "$tmp/progress.txt")"
cat "$tmp/report.txt"
# The board stands where the DSLR's does, and the ToF plan's tilts are smaller: all reachable.
! grep -q "skipping" "$tmp/progress.txt" || fail "views were skipped: $(grep skipping "$tmp/progress.txt")"
grep -q "<- chosen" "$tmp/report.txt" || fail "no method chosen in the report: $(cat "$tmp/report.txt")"
grep -q "^joint" "$tmp/report.txt" || fail "no joint solve in the report"
grep -q "recovered vs dimension method" "$tmp/report.txt" || fail "no comparison with the dimension method"
"$cli" calibration-init --out "$tmp/default.json" > /dev/null || fail "calibration-init failed"

# The truth is built here from the stored dimension-method mounting: R = Rz Ry Rx R_drawing and
# t = t_drawing + offset (the option's documented meaning).
/usr/bin/python3 - "$tmp/cal.json" "$tmp/default.json" "$offset" "$rot" <<'PY' || fail "mounting check failed"
import json, math, sys
cal = json.load(open(sys.argv[1]))
default = json.load(open(sys.argv[2]))
off = [float(v) * 1e-3 for v in sys.argv[3].split(",")]
rx, ry, rz = [math.radians(float(v)) for v in sys.argv[4].split(",")]

def mul(a, b):
    return [[sum(a[i][k] * b[k][j] for k in range(3)) for j in range(3)] for i in range(3)]

def split(m):
    return [m[0:3], m[4:7], m[8:11]], [m[3], m[7], m[11]]

Rx = [[1, 0, 0], [0, math.cos(rx), -math.sin(rx)], [0, math.sin(rx), math.cos(rx)]]
Ry = [[math.cos(ry), 0, math.sin(ry)], [0, 1, 0], [-math.sin(ry), 0, math.cos(ry)]]
Rz = [[math.cos(rz), -math.sin(rz), 0], [math.sin(rz), math.cos(rz), 0], [0, 0, 1]]
nominal_R, nominal_t = split(default["tof"]["T_flange_sensor"])
true_R = mul(mul(mul(Rz, Ry), Rx), nominal_R)
true_t = [nominal_t[i] + off[i] for i in range(3)]

def error(R, t, R0, t0):
    mm = 1e3 * math.sqrt(sum((t[i] - t0[i]) ** 2 for i in range(3)))
    trace = sum(R[i][k] * R0[i][k] for i in range(3) for k in range(3))  # trace(R^T R0)
    deg = math.degrees(math.acos(max(-1.0, min(1.0, (trace - 1) / 2))))
    return mm, deg

R, t = split(cal["tof"]["T_flange_sensor"])
mm, deg = error(R, t, true_R, true_t)
nmm, ndeg = error(R, t, nominal_R, nominal_t)
print(f"recovered vs true: {mm:.3f} mm {deg:.4f} deg; vs dimension method: {nmm:.3f} mm {ndeg:.4f} deg")
# The unit tests' tolerance (tests/calibration/test_tof_hand_eye.cpp): 2 mm and 0.25 deg, with
# the 5.4 mm / 1.4 deg offset clearly measured.
ok = mm < 2.0 and deg < 0.25 and nmm > 3.0 and ndeg > 1.0
ok &= cal["tof"]["method"].startswith("hand_eye_")
res = cal["tof"]["residuals"]
ok &= all(k in res for k in ("loo_translation_rms_mm", "loo_rotation_rms_deg", "vs_dimension_mm",
                             "vs_dimension_deg", "plane_rms_mm", "views_used"))
ok &= abs(res["vs_dimension_mm"] - nmm) < 1e-3
# The DSLR mounting and intrinsics are kept from the default calibration, untouched.
ok &= cal["dslr"] == default["dslr"] and cal["dslr_intrinsics"] == default["dslr_intrinsics"]
sys.exit(0 if ok else 1)
PY

# Degenerate pose set: two views cannot determine AX = XB; refused before moving, no file.
expect_exit 2 calibrate tof --arm "127.0.0.1:$port" --out "$tmp/two.json" --views 2
grep -qi "pose" "$tmp/err.txt" || fail "the degenerate set is not explained: $(cat "$tmp/err.txt")"
[ ! -e "$tmp/two.json" ] || fail "a refused calibration wrote a file"

# Bad arguments: exit 2 naming the problem.
expect_exit 2 calibrate tof --arm "127.0.0.1:$port" --out "$tmp/x.json" --board-distance 2
grep -q -- "--board-distance" "$tmp/err.txt" || fail "the bad distance is not named"
[ ! -e "$tmp/x.json" ] || fail "bad arguments wrote a file"

# An alarm on the fourth move: the arm stops, exit 1, no file.
start_sim --alarm-on-move 4
expect_exit 1 calibrate tof --arm "127.0.0.1:$port" --out "$tmp/alarm.json" --views 12
grep -q "nothing written" "$tmp/err.txt" || fail "the alarm is not reported: $(cat "$tmp/err.txt")"
[ ! -e "$tmp/alarm.json" ] || fail "an aborted calibration left a file"
echo "cli calibrate tof: 1 passed, 0 failed"
