#!/usr/bin/env bash
# The main job: install what is missing, build, simulate three plants and open the GUI on
# them. With no display it simulates and prints where the sessions went.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh

out="${PHENOARM_DEMO_DIR:-${XDG_DATA_HOME:-$HOME/.local/share}/phenoarm/demo-sessions}"
mkdir -p "$out"
seed=$(( $(date +%s) % 100000 ))
mapfile -t sessions < <(build/bin/phenoarm-cli simulate --count 3 --seed "$seed" --out "$out")
echo "Simulated sessions:"
printf '  %s\n' "${sessions[@]}"

if [ -n "${DISPLAY:-}${WAYLAND_DISPLAY:-}" ]; then
  exec build/bin/phenoarm "${sessions[@]}"
else
  echo "No display found (DISPLAY is unset): open them later with build/bin/phenoarm SESSION_DIR"
fi
