#!/usr/bin/env bash
# Sim-to-truth (issue 6): plan grasps from synthetic clouds, then re-execute them on the true
# shapes. For seeds FIRST..LAST: `primgrasp generate --objects 1-3`, `primgrasp plan` on the
# cloud, `primgrasp evaluate` of its grasps.json against truth.yaml. Prints, per scene, each fitted
# object with the true object its top grasp closed on and whether its top-1 and top-5 grasps
# still have force closure; then the fractions. Needs python3 for the tally (Debian: python3).
# Usage: scripts/sim_to_truth.sh [FIRST [LAST [OUT]]]   (default 1 20 out/sim_to_truth)
set -euo pipefail
first=${1:-1}
last=${2:-20}
out=${3:-out/sim_to_truth}
bin=${PRIMGRASP_BIN:-build/primgrasp}
mkdir -p "$out"
for seed in $(seq "$first" "$last"); do
  d="$out/$seed"
  "$bin" generate --seed "$seed" --objects 1-3 --out "$d/scene" > /dev/null
  "$bin" plan "$d/scene/cloud.pcd" --out "$d/plan" --seed "$seed" --no-pictures --reproducible ${PLAN_ARGS:-} \
    > "$d/plan.txt" 2>&1 || { echo "seed $seed: plan failed: $(tail -1 "$d/plan.txt")"; continue; }
  "$bin" evaluate "$d/plan/grasps.json" --model "$d/scene/truth.yaml" --json > "$d/evaluate.json"
done
python3 - "$out" "$first" "$last" <<'PY'
import json, sys, os
out, first, last = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
objects = top1 = top5 = top5_n = truth_objects = 0
for seed in range(first, last + 1):
    p = os.path.join(out, str(seed), "evaluate.json")
    if not os.path.exists(p):
        continue
    truth = open(os.path.join(out, str(seed), "scene/truth.yaml")).read()
    truth_objects += truth.split("obstacles:")[0].count("\n  - name:")
    for o in json.load(open(p))["objects"]:
        g = o["grasps"]
        objects += 1
        ok1 = bool(g) and g[0]["force_closure"]
        top1 += ok1
        top5 += sum(x["force_closure"] for x in g[:5])
        top5_n += len(g[:5])
        print("seed %d %s: %d grasps, top-1 %s on %s, top-5 %d/%d with force closure" % (
            seed, o["name"], len(g), "holds" if ok1 else "fails",
            g[0]["closed_on"] if g else "-", sum(x["force_closure"] for x in g[:5]), len(g[:5])))
print("true objects %d, fitted objects %d" % (truth_objects, objects))
if objects:
    print("top-1 grasp has force closure on the true shapes: %d/%d = %.0f%%" % (top1, objects, 100.0 * top1 / objects))
if top5_n:
    print("top-5 grasps with force closure on the true shapes: %d/%d = %.0f%%" % (top5, top5_n, 100.0 * top5 / top5_n))
PY
