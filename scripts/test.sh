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
  xvfb-run -a -s "-screen 0 1280x1024x24" ctest --output-on-failure -j "$(nproc)"
fi
