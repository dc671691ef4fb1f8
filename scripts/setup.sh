#!/usr/bin/env bash
# Installs the Debian 12 packages phenoarm needs, skipping those already present.
# Idempotent: a second run installs nothing and exits quickly.
set -euo pipefail

packages=(
  # build
  cmake g++ ninja-build pkg-config
  # libraries (see docs/ and ../shared/docs/qt6-vtk-pcl-on-debian12.md)
  qt6-base-dev libqt6opengl6-dev qt6-charts-dev libvtk9-dev libpcl-dev libopencv-dev
  libeigen3-dev libboost-dev nlohmann-json3-dev libgtest-dev
  # the trait database (core/trait_store.cpp): SQLite, and PostgreSQL (core/pg_connection.cpp;
  # the server for its tests, tests/core/postgres_fixture.sh)
  libsqlite3-dev libpq-dev postgresql
  # the real DSLR backend (devices/dslr/gphoto2_dslr.cpp)
  libgphoto2-dev
  # GLCM reference tests and bench (scikit-image's graycomatrix/graycoprops)
  python3-skimage
  # OLS effect-test reference tests (statsmodels' ols and anova_lm, scripts/ols_reference.py)
  python3-statsmodels
  # headless GUI runs and screenshots
  xvfb xauth libgl1-mesa-dri xdotool imagemagick
  # the batch report test renders the PDF to PNG and reads its text (pdftoppm, pdftotext)
  poppler-utils
  # the Open3D comparison in bench-pipeline (bench/open3d_thesis.py)
  python3-open3d
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages present"
  exit 0
fi

echo "setup: installing ${#missing[@]} missing packages: ${missing[*]}"
sudo_cmd=()
[ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
