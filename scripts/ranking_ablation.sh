#!/usr/bin/env bash
# The ranking ablation (issue 17): scripts/sim_to_truth.sh on seeds FIRST..LAST with the robust
# ranking whole, then with each of its keys left out in turn (`plan --ranking-without KEY`:
# check, bare, clear, critical, epsilon, friction, shifted; docs/planner.md). The scenes and the
# plans of their truths are made once (the ranking does not change them). Prints a line per
# variant: top-1 holds on the truth over the fitted objects, over the ceiling's objects, the top-1
# force-closure claims that hold, and the top-5 grasps that hold.
# Usage: scripts/ranking_ablation.sh [FIRST [LAST [OUT]]]   (default 101 120 out/ranking_ablation)
# Environment: as scripts/sim_to_truth.sh (PRIMGRASP_BIN, PLAN_ARGS, HAND, HAND_MATERIAL), and
# ALSO: more variants, each a comma-separated list of keys left out together ("bare,shifted").
# A variant already counted in OUT is not run again.
set -euo pipefail
cd "$(dirname "$0")/.."
first=${1:-101}
last=${2:-120}
out=${3:-out/ranking_ablation}
# shellcheck disable=SC2206  # ALSO is a list of variants on purpose
variants=(all check bare clear critical epsilon friction shifted ${ALSO:-})
mkdir -p "$out"
for v in "${variants[@]}"; do
  d="$out/$v"
  args=""
  if [ "$v" != all ]; then
    args="--ranking-without $v"
    # The scenes and the truths' plans of the whole ranking's run.
    for seed in $(seq "$first" "$last"); do
      mkdir -p "$d/$seed"
      for f in scene truth_plan truth_plan.txt; do
        [ -e "$d/$seed/$f" ] || ln -s "$(realpath "$out/all/$seed/$f")" "$d/$seed/$f"
      done
    done
  fi
  [ -s "$out/$v.txt" ] && continue
  echo "ranking ablation: $v" >&2
  REUSE_TRUTH=1 PLAN_ARGS="${PLAN_ARGS:-} $args" bash scripts/sim_to_truth.sh "$first" "$last" "$d" \
    > "$out/$v.txt"
done
python3 - "$out" "${variants[@]}" <<'PY'
import re, sys
out, variants = sys.argv[1], sys.argv[2:]
print("%-22s %-18s %-18s %-18s %-20s" % ("left out", "top-1 holds", "top-1 | ceiling", "claims that hold",
                                         "top-5 hold"))
for v in variants:
    line = [l for l in open("%s/%s.txt" % (out, v)) if l.startswith("  all ")][-1]
    field = lambda name: re.search(name + r" (\d+/\d+ = \d+%)", line).group(1)
    print("%-22s %-18s %-18s %-18s %-20s" % ("none" if v == "all" else v, field("top-1"),
                                             field(r"top-1\|ceiling"), field("claims"),
                                             field("top-5")))
PY
