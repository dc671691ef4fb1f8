#!/usr/bin/env bash
# Installs what is missing, builds, and runs every test (GUI tests under a private Xvfb).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
cd build
if [ -n "${DISPLAY:-}" ] && [ -z "${CI:-}" ]; then
  ctest --output-on-failure -j "$(nproc)"
else
  # -noreset: by default Xvfb resets when its last client leaves, and a GUI test starting
  # during that reset cannot connect ("could not connect to display"), seen once in CI.
  xvfb-run -a -s "-screen 0 1280x1024x24 -noreset" ctest --output-on-failure -j "$(nproc)"
fi
