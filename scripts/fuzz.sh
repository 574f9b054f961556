#!/usr/bin/env bash
# Builds the fuzz targets (libFuzzer, AddressSanitizer + UndefinedBehaviorSanitizer, clang 14)
# in build-fuzz, and runs them (docs/fuzzing.md).
#   scripts/fuzz.sh                          install clang if missing, build build-fuzz
#   scripts/fuzz.sh --test [CTEST ARGS...]   also build the perception and planning tests there and
#                                            run them with every target's seeds and regressions
#                                            (default: ctest -L 'perception|planning|fuzz')
#   scripts/fuzz.sh --run SECONDS [TARGET...]  run each target (all by default) for SECONDS from
#                                            its seeds; exits non-zero at the first finding
#   PRIMGRASP_CMAKE_ARGS  extra CMake arguments, e.g. "-DCMAKE_CXX_COMPILER_LAUNCHER=ccache"
#   FUZZ_FLAGS            extra libFuzzer flags for --run, e.g. "-jobs=2 -workers=2"
set -euo pipefail
cd "$(dirname "$0")/.."

mode=build
seconds=""
case "${1:-}" in
  --run) mode=run; seconds="${2:?--run needs SECONDS}"; shift 2 ;;
  --test) mode=test; shift ;;
esac

# clang 14 and its libFuzzer runtime, installed by setup.sh with the rest when missing.
export PRIMGRASP_PACKAGES="clang-14 libclang-rt-14-dev"
export PRIMGRASP_BUILD_DIR=build-fuzz
# The library and the targets, not the command line; with --test the two modules' tests too.
export PRIMGRASP_TARGETS=fuzz_targets
[ "$mode" = test ] && PRIMGRASP_TARGETS="fuzz_targets tests_perception tests_planning"
export PRIMGRASP_CMAKE_ARGS="-DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 \
-DPRIMGRASP_FUZZ=ON -DPRIMGRASP_SANITIZE=address;undefined -DCMAKE_BUILD_TYPE=RelWithDebInfo \
-DPRIMGRASP_BUILD_TESTS=ON -DPRIMGRASP_BUILD_BENCH=OFF -DPRIMGRASP_BUILD_PYTHON=OFF \
${PRIMGRASP_CMAKE_ARGS:-}"
bash scripts/setup.sh

if [ "$mode" = test ]; then
  # UBSan reports carry their stack too (both sanitizers stop the test at the first report).
  export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1}"
  [ $# -gt 0 ] || set -- -L 'perception|planning|fuzz'
  exec ctest --test-dir build-fuzz --output-on-failure -j2 "$@"
fi
[ "$mode" = run ] || exit 0

targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
  for f in fuzz/*_fuzz.cc; do t=$(basename "$f" _fuzz.cc); targets+=("$t"); done
fi
shared="../shared/data/clouds"
for t in "${targets[@]}"; do
  [ -x "build-fuzz/fuzz_$t" ] || { echo "fuzz: no target '$t' (fuzz/${t}_fuzz.cc)" >&2; exit 2; }
  work="build-fuzz/corpus/$t"
  mkdir -p "$work"
  # The shared clouds' headers (and their first points) seed the cloud targets.
  if [ -d "$shared" ] && { [ "$t" = cloud_pcd ] || [ "$t" = cloud_ply ]; }; then
    for c in "$shared"/*."${t#cloud_}"; do head -c 4096 "$c" > "$work/shared-$(basename "$c")"; done
  fi
  seeds=("fuzz/corpus/$t")
  [ -d "fuzz/regressions/$t" ] && seeds+=("fuzz/regressions/$t")
  echo "fuzz: $t for ${seconds} s" >&2
  # New inputs go to the work corpus; a finding is written as build-fuzz/TARGET-crash-*
  # (-leak-, -oom-, -timeout-) and stops the run. stderr of the loaders (PCL's reader talks) is
  # closed.
  # shellcheck disable=SC2086  # FUZZ_FLAGS is a list of flags on purpose
  "build-fuzz/fuzz_$t" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
    -malloc_limit_mb=2048 -close_fd_mask=2 -print_final_stats=1 \
    -artifact_prefix="build-fuzz/$t-" ${FUZZ_FLAGS:-} "$work" "${seeds[@]}"
done
