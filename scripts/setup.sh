#!/usr/bin/env bash
# Installs the Debian 12 packages primgrasp needs (skipping what is installed; `apt-get update`
# only when something is missing), then configures and builds build/ in Release with -j2.
#   PRIMGRASP_BUILD_DIR   build folder (default: build)
#   PRIMGRASP_CMAKE_ARGS  extra CMake arguments, e.g. "-DPRIMGRASP_WERROR=ON"
#   PRIMGRASP_PACKAGES    more Debian packages to install (scripts/fuzz.sh: clang)
#   PRIMGRASP_TARGETS     build only these targets (default: all)
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(
  cmake make g++ pkg-config
  libeigen3-dev libyaml-cpp-dev nlohmann-json3-dev libcli11-dev liburdfdom-dev
  libfcl-dev liboctomap-dev libqhull-dev
  libpcl-dev libopencv-dev libpng-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  python3-dev pybind11-dev python3-numpy python3-pytest
  libmujoco-dev  # the physics check (primgrasp simulate): MuJoCo 2.2
  libjs-three chromium  # the browser view: three.js inlined into view.html; headless tests of it
  slurm-wlm munge  # batch: the single-node Slurm test of scripts/slurm/batch.sbatch
  ${PRIMGRASP_PACKAGES:-}
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  echo "setup: installing ${missing[*]}" >&2
  $sudo apt-get update
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y --no-install-recommends "${missing[@]}"
fi

build="${PRIMGRASP_BUILD_DIR:-build}"
# shellcheck disable=SC2086  # PRIMGRASP_CMAKE_ARGS is a list of words on purpose
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release ${PRIMGRASP_CMAKE_ARGS:-}
# shellcheck disable=SC2086  # PRIMGRASP_TARGETS is a list of targets on purpose
cmake --build "$build" -j2 ${PRIMGRASP_TARGETS:+--target $PRIMGRASP_TARGETS}
