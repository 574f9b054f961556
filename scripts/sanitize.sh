#!/usr/bin/env bash
# Builds build-asan (AddressSanitizer + UndefinedBehaviorSanitizer, RelWithDebInfo, warnings as
# errors, no benchmarks) with scripts/setup.sh and runs the whole test suite under it. Any
# sanitizer report fails its test. Exits non-zero when any test fails.
#   PRIMGRASP_CMAKE_ARGS  extra CMake arguments, e.g. "-DCMAKE_CXX_COMPILER_LAUNCHER=ccache"
#   arguments             passed to ctest, e.g. `scripts/sanitize.sh -R 'Fit|Planner'`
set -euo pipefail
cd "$(dirname "$0")/.."

export PRIMGRASP_BUILD_DIR=build-asan
# No Python module: a sanitized extension cannot load into the plain python3 interpreter (the
# sanitizer runtime must come first in the process).
export PRIMGRASP_CMAKE_ARGS="-DPRIMGRASP_SANITIZE=address;undefined -DCMAKE_BUILD_TYPE=RelWithDebInfo \
-DPRIMGRASP_WERROR=ON -DPRIMGRASP_BUILD_BENCH=OFF -DPRIMGRASP_BUILD_PYTHON=OFF ${PRIMGRASP_CMAKE_ARGS:-}"
# UBSan reports carry their stack too (both sanitizers stop the test at the first report).
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1}"
bash scripts/setup.sh
ctest --test-dir build-asan --output-on-failure -j2 "$@"
