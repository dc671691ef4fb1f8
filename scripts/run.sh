#!/usr/bin/env bash
# The main job, all simulated: install what is missing, build, and
# - with a display: open the workstation in simulation mode (the simulated RV-3SD controller
#   on a free loopback port, the demo queue of three plants, connected): press Scan plant;
# - without one: start melfa-sim, scan three simulated plants through it with phenoarm-cli (the
#   arm moves to each planned view over the controller's TCP protocol, the virtual SR4000
#   renders from the pose the arm reached), process them and print where the sessions went.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh

if [ -n "${DISPLAY:-}${WAYLAND_DISPLAY:-}" ]; then
  exec build/bin/phenoarm --simulate "$@"
fi

out="${PHENOARM_DEMO_DIR:-${XDG_DATA_HOME:-$HOME/.local/share}/phenoarm/demo-sessions}"
mkdir -p "$out"
log=$(mktemp)
build/bin/melfa-sim --port 0 --time-scale 5 > "$log" 2>&1 &
sim_pid=$!
trap 'kill "$sim_pid" 2>/dev/null || true; rm -f "$log"' EXIT
port=""
for _ in $(seq 50); do
  port=$(sed -n 's/.*listening on [0-9.]*:\([0-9]*\).*/\1/p' "$log" 2>/dev/null || true)
  [ -n "$port" ] && break
  sleep 0.1
done
[ -n "$port" ] || { echo "melfa-sim did not start: $(cat "$log")" >&2; exit 1; }
echo "Simulated controller on 127.0.0.1:$port"

seed=$(( $(date +%s) % 100000 ))
sessions=()
for i in 0 1 2; do
  session=$(build/bin/phenoarm-cli acquire --arm "127.0.0.1:$port" --seed $((seed + i)) --out "$out")
  sessions+=("$session")
done
build/bin/phenoarm-cli process "${sessions[@]}"
echo "Scanned sessions:"
printf '  %s\n' "${sessions[@]}"
echo "No display found (DISPLAY is unset): open them later with build/bin/phenoarm SESSION_DIR"
