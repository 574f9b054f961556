#!/usr/bin/env bash
# Sim-to-truth (issue 6): plan grasps from synthetic clouds, then re-execute them on the true
# shapes. For seeds FIRST..LAST: `primgrasp generate --objects 1-3`, `primgrasp plan` on the
# cloud, `primgrasp evaluate` of its grasps.json against truth.yaml. Prints, per scene, each fitted
# object with the true object its top grasp closed on and whether its top-1 and top-5 grasps
# still have force closure; then the fractions. Needs python3 for the tally (Debian: python3).
# Usage: scripts/sim_to_truth.sh [FIRST [LAST [OUT]]]   (default 1 20 out/sim_to_truth)
# Environment: PRIMGRASP_BIN (default build/primgrasp), PLAN_ARGS (more `plan` options),
# TALLY_ONLY=1 (only count the results already in OUT).
set -euo pipefail
first=${1:-1}
last=${2:-20}
out=${3:-out/sim_to_truth}
bin=${PRIMGRASP_BIN:-build/primgrasp}
mkdir -p "$out"
for seed in $(seq "$first" "$last"); do
  [ -n "${TALLY_ONLY:-}" ] && break  # TALLY_ONLY=1: count an earlier run again
  d="$out/$seed"
  "$bin" generate --seed "$seed" --objects 1-3 --out "$d/scene" > /dev/null
  "$bin" plan "$d/scene/cloud.pcd" --out "$d/plan" --seed "$seed" --no-pictures --reproducible ${PLAN_ARGS:-} \
    > "$d/plan.txt" 2>&1 || { echo "seed $seed: plan failed: $(tail -1 "$d/plan.txt")"; continue; }
  "$bin" evaluate "$d/plan/grasps.json" --model "$d/scene/truth.yaml" --json > "$d/evaluate.json"
done
python3 - "$out" "$first" "$last" <<'PY'
import json, sys, os, re
out, first, last = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])

def centres(path, section="objects"):
    """name -> mean of the primitives' positions, for the entries of one section of a scene."""
    text = open(path).read()
    part = text.split("\nobstacles:")[0] if section == "objects" else text
    result, name = {}, None
    for line in part.splitlines():
        m = re.match(r"\s+- name: (\S+)$", line)
        if m and line.startswith("  - "):
            name = m.group(1)
            result[name] = []
        m = re.search(r"position: \[([^\]]+)\]", line)
        if m and name:
            result[name].append([float(v) for v in m.group(1).split(",")])
    return {k: [sum(c[i] for c in v) / len(v) for i in range(3)] for k, v in result.items() if v}

n = {"objects": 0, "matched": 0, "top1": 0, "top1_matched": 0, "no_fc_in_plan": 0,
     "fc_in_plan_fails": 0, "false_positive": 0, "top5": 0, "top5_n": 0, "truth": 0}
for seed in range(first, last + 1):
    d = os.path.join(out, str(seed))
    if not os.path.exists(os.path.join(d, "evaluate.json")):
        continue
    truth = centres(os.path.join(d, "scene/truth.yaml"))
    fitted = centres(os.path.join(d, "plan/scene.yaml"))
    n["truth"] += len(truth)
    plan = {o["name"]: o for o in json.load(open(os.path.join(d, "plan/grasps.json")))["objects"]}
    for o in json.load(open(os.path.join(d, "evaluate.json")))["objects"]:
        g = o["grasps"]
        n["objects"] += 1
        c = fitted.get(o["name"])
        near = min(truth, key=lambda t: sum((truth[t][i] - c[i]) ** 2 for i in range(3))) if c and truth else None
        dist = sum((truth[near][i] - c[i]) ** 2 for i in range(3)) ** 0.5 if near else 1e9
        matched = dist < 0.05
        ok1 = bool(g) and g[0]["force_closure"]
        fc_plan = plan[o["name"]]["stats"]["force_closure"] > 0
        n["top1"] += ok1
        n["matched"] += matched
        n["top1_matched"] += ok1 and matched
        n["false_positive"] += not matched
        n["no_fc_in_plan"] += matched and not fc_plan
        n["fc_in_plan_fails"] += matched and fc_plan and not ok1
        n["top5"] += sum(x["force_closure"] for x in g[:5])
        n["top5_n"] += len(g[:5])
        print("seed %d %s (%s): %d grasps, %d with force closure in the plan; top-1 %s on the truth (closed on %s), top-5 %d/%d" % (
            seed, o["name"], near if matched else "no true object within 5 cm", len(g),
            plan[o["name"]]["stats"]["force_closure"], "holds" if ok1 else "fails",
            g[0]["closed_on"] if g else "-", sum(x["force_closure"] for x in g[:5]), len(g[:5])))
pct = lambda a, b: "%d/%d = %.0f%%" % (a, b, 100.0 * a / b) if b else "-"
print("true objects %d; fitted objects %d, of which %d match a true object (5 cm)" % (n["truth"], n["objects"], n["matched"]))
print("top-1 grasp holds on the true shapes, over fitted objects: " + pct(n["top1"], n["objects"]))
print("top-1 grasp holds on the true shapes, over matched objects: " + pct(n["top1_matched"], n["matched"]))
print("top-5 grasps that hold on the true shapes: " + pct(n["top5"], n["top5_n"]))
print("failures: %d fitted objects match no true object; %d matched objects have no force-closure grasp in the plan; %d have one but their top-1 fails on the truth" % (
    n["false_positive"], n["no_fc_in_plan"], n["fc_in_plan_fails"]))
PY
