#!/usr/bin/env bash
# Installs the build into a prefix, moves the prefix, and uses it from there: the binary and the
# Python module find the installed data (not the source tree's), and a project of its own
# (consumer/) finds the package, builds against it and plans the bundled mug.
#   install_test.sh BUILD_DIR SOURCE_DIR PYTHON PYTHON_INSTALL_DIR (relative to the prefix; empty:
#   no Python module)
set -euo pipefail
build=$1 source=$2 python=$3 python_dir=${4:-}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

cmake --install "$build" --prefix "$work/staged" > /dev/null
mv "$work/staged" "$work/prefix"
prefix="$work/prefix"
unset PRIMGRASP_DATA_DIR

dir=$(cd / && "$prefix/bin/primgrasp" hand --json | "$python" -c 'import json, sys; print(json.load(sys.stdin)["dir"])')
[ "$dir" = "$prefix/share/primgrasp/hands/barrett" ] || { echo "installed binary uses $dir"; exit 1; }
echo "installed binary: hand from $dir"
dir=$(cd / && PRIMGRASP_DATA_DIR="$source/data" "$prefix/bin/primgrasp" hand --json |
  "$python" -c 'import json, sys; print(json.load(sys.stdin)["dir"])')
[ "$dir" = "$source/data/hands/barrett" ] || { echo "PRIMGRASP_DATA_DIR ignored: $dir"; exit 1; }

if [ -n "$python_dir" ]; then
  dir=$(cd / && PYTHONPATH="$prefix/$python_dir" "$python" -c \
    'import primgrasp; print(primgrasp.bundled_hand_dir())')
  [ "$dir" = "$prefix/share/primgrasp/hands/barrett" ] || { echo "installed module uses $dir"; exit 1; }
  echo "installed Python module: hand from $dir"
fi

cmake -S "$source/tests/install/consumer" -B "$work/consumer" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$prefix" > /dev/null
cmake --build "$work/consumer" > /dev/null
out=$(cd / && "$work/consumer/plan_mug")
echo "consumer: $out"
[[ "$out" =~ ^mug:\ [1-9][0-9]*\ grasps ]] || { echo "consumer printed no grasps"; exit 1; }
