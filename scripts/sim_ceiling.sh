#!/usr/bin/env bash
# The ceiling of sim-to-truth (issue 6): plan each generated scene's TRUE shapes directly
# (`primgrasp plan truth.yaml`: the true primitives, materials and clutter, the table's support
# rules) and count the objects that get any force-closure grasp: the best a perfect perception
# could give this planner. Reuses OUT/SEED/scene from scripts/sim_to_truth.sh (generates it when
# missing). Prints per object its kind, material and force-closure count, then per kind.
# Usage: scripts/sim_ceiling.sh [FIRST [LAST [OUT]]]   (default 1 20 out/sim_to_truth)
# Environment: PRIMGRASP_BIN (default build/primgrasp), PLAN_ARGS (more `plan` options).
set -euo pipefail
first=${1:-1}
last=${2:-20}
out=${3:-out/sim_to_truth}
bin=${PRIMGRASP_BIN:-build/primgrasp}
mkdir -p "$out"
for seed in $(seq "$first" "$last"); do
  d="$out/$seed"
  [ -f "$d/scene/truth.yaml" ] ||
    "$bin" generate --seed "$seed" --objects 1-3 --out "$d/scene" > /dev/null
  "$bin" plan "$d/scene/truth.yaml" --out "$d/truth_plan" --seed "$seed" --no-pictures \
    --reproducible ${PLAN_ARGS:-} > "$d/truth_plan.txt" 2>&1 ||
    { echo "seed $seed: plan of the truth failed: $(tail -1 "$d/truth_plan.txt")"; continue; }
done
python3 - "$out" "$first" "$last" <<'PY'
import json, sys, os, re, collections
out, first, last = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
kinds = collections.defaultdict(lambda: [0, 0])
n, held = 0, 0
for seed in range(first, last + 1):
    path = os.path.join(out, str(seed), "truth_plan/grasps.json")
    if not os.path.exists(path):
        continue
    text = open(os.path.join(out, str(seed), "scene/truth.yaml")).read()
    materials = dict(re.findall(r"- name: (\S+)\n\s+material: (\S+)", text))
    for o in json.load(open(path))["objects"]:
        fc = o["stats"]["force_closure"]
        kind = re.sub(r"_\d+$", "", o["name"])
        n += 1
        held += fc > 0
        kinds[kind][0] += fc > 0
        kinds[kind][1] += 1
        print("seed %d %s (%s): %d evaluated, %d with force closure on the truth" % (
            seed, o["name"], materials.get(o["name"], "?"), len(o["grasps"]), fc))
print("objects with a force-closure grasp planned on the true shapes: %d/%d = %.0f%%" % (
    held, n, 100.0 * held / n if n else 0))
for k in sorted(kinds):
    print("  %-15s %d/%d" % (k, kinds[k][0], kinds[k][1]))
PY
