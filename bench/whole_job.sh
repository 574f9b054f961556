#!/bin/bash
# The whole job as a user runs it, side by side in one run: the plain-PCL pipeline of PCL's
# cylinder segmentation tutorial (build/pcl_cylinder_pipeline: read, pass-through, normals, RANSAC
# plane, RANSAC cylinder, write) against `primgrasp plan` (read, fit, obstacles, plan every object,
# write grasps.json, scene.yaml, meshes, obstacles.bt and, unless --no-pictures, the pictures),
# each a whole process (start-up and loading count), on the PCL mug scene and on the generated
# 3-object frame (`primgrasp generate --seed 11 --objects 1-3`). The commands run alternately,
# RUNS times each; prints each one's best and median wall time and its ratio to the plain-PCL
# pipeline's best on the same cloud; then the start-up alone (`primgrasp --version`, and the
# plain-PCL program's usage message: loading the libraries each needs).
#   bench/whole_job.sh [--runs N] [--threads T] [BUILD_DIR]      (default: 5 runs, 2 threads, build)
set -euo pipefail
cd "$(dirname "$0")/.."
runs=5
threads=2
build=build
while [ $# -gt 0 ]; do
  case "$1" in
    --runs) runs=$2; shift 2 ;;
    --threads) threads=$2; shift 2 ;;
    *) build=$1; shift ;;
  esac
done
mug=../shared/data/clouds/pcl_table_scene_mug_stereo_textured.pcd
if [ ! -f "$mug" ]; then
  echo "whole_job.sh: the PCL mug scene $mug is absent (../shared/data/clouds)" >&2
  exit 1
fi
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
"$build/primgrasp" generate --seed 11 --objects 1-3 --out "$out/frame" > /dev/null
mkdir -p "$out/pcl"

# shellcheck source=bench/seconds.sh
source bench/seconds.sh

summary() {  # best and median of the numbers on stdin
  sort -g | awk '{v[NR] = $1} END {printf "%.3f %.3f\n", v[1], v[int((NR + 1) / 2)]}'
}

for cloud in "$mug" "$out/frame/cloud.pcd"; do
  name=$(basename "$(dirname "$cloud")")/$(basename "$cloud")
  [ "$cloud" = "$mug" ] && name=$(basename "$cloud")
  commands=(
    "plain PCL (tutorial)|$build/pcl_cylinder_pipeline $cloud $out/pcl"
    "primgrasp plan|$build/primgrasp plan $cloud --out $out/plan --threads $threads"
    "primgrasp plan --no-pictures|$build/primgrasp plan $cloud --out $out/plan --threads $threads --no-pictures"
  )
  for c in "${commands[@]}"; do : > "$out/${c%%|*}.times"; done
  for ((r = 0; r < runs; ++r)); do
    for c in "${commands[@]}"; do
      # shellcheck disable=SC2086
      { seconds "$out/last.log" ${c#*|}; echo; } >> "$out/${c%%|*}.times"
    done
  done
  echo "$name ($(grep -a -m1 -o '^POINTS [0-9]*' "$cloud" | tr A-Z a-z); $runs runs each, $threads threads)"
  printf "  %-30s %8s %8s %8s\n" "command" "best s" "median s" "ratio"
  base=""
  for c in "${commands[@]}"; do
    read -r best median < <(summary < "$out/${c%%|*}.times")
    [ -z "$base" ] && base=$best
    printf "  %-30s %8s %8s %8.2f\n" "${c%%|*}" "$best" "$median" "$(awk -v a="$best" -v b="$base" 'BEGIN {print a / b}')"
  done
done

# The start-up alone: a process that loads its libraries and exits.
: > "$out/startup_primgrasp.times"
: > "$out/startup_pcl.times"
for ((r = 0; r < runs; ++r)); do
  { seconds "$out/last.log" "$build/primgrasp" --version; echo; } >> "$out/startup_primgrasp.times"
  { seconds "$out/last.log" sh -c "'$build/pcl_cylinder_pipeline' 2> /dev/null; true"; echo; } \
    >> "$out/startup_pcl.times"
done
echo "start-up alone ($runs runs each)"
printf "  %-30s %8s %8s\n" "command" "best s" "median s"
read -r best median < <(summary < "$out/startup_pcl.times")
printf "  %-30s %8s %8s\n" "pcl_cylinder_pipeline (usage)" "$best" "$median"
read -r best median < <(summary < "$out/startup_primgrasp.times")
printf "  %-30s %8s %8s\n" "primgrasp --version" "$best" "$median"
