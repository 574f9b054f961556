#!/usr/bin/env bash
# Sim-to-truth (issue 6, 17): plan grasps from synthetic clouds, then re-execute them on the true
# shapes. For seeds FIRST..LAST: `primgrasp generate --objects 1-3`, `primgrasp plan` on the
# cloud, `primgrasp evaluate` of its grasps.json against truth.yaml, and `primgrasp plan` of
# truth.yaml itself (the ceiling: the true objects that get a force-closure grasp). Prints, per
# scene, each fitted object with the true object its top grasp closed on and whether its top-1 and
# top-5 grasps still have force closure; then the fractions, overall and per true object kind:
# top-1 and top-5 success, the ceiling, top-1 success over the ceiling's objects, the precision
# of the plan's force-closure claims (top-1 grasps the plan calls force closure that hold on the
# truth) and how the objects the plan calls not graspable compare with the ceiling. Needs python3.
# Usage: scripts/sim_to_truth.sh [FIRST [LAST [OUT]]]   (default 1 20 out/sim_to_truth)
# Environment: PRIMGRASP_BIN (default build/primgrasp), PLAN_ARGS (more `plan` options),
# HAND (a bundled hand, e.g. franka, or a hand folder: --hand for every plan and evaluate),
# HAND_MATERIAL (e.g. rubber: --hand-material for every plan and evaluate), GENERATE_ARGS (more
# `generate` options), TALLY_ONLY=1 (only count the results already in OUT), REUSE_TRUTH=1 (keep
# a seed's generated scene and the plan of its truth when OUT has them: they do not depend on
# PLAN_ARGS's ranking options; scripts/ranking_ablation.sh).
set -euo pipefail
first=${1:-1}
last=${2:-20}
out=${3:-out/sim_to_truth}
bin=${PRIMGRASP_BIN:-build/primgrasp}
hand=()
[ -n "${HAND:-}" ] && hand=(--hand "$HAND")
[ -n "${HAND_MATERIAL:-}" ] && hand+=(--hand-material "$HAND_MATERIAL")
mkdir -p "$out"
for seed in $(seq "$first" "$last"); do
  [ -n "${TALLY_ONLY:-}" ] && break  # TALLY_ONLY=1: count an earlier run again
  d="$out/$seed"
  if [ -z "${REUSE_TRUTH:-}" ] || [ ! -f "$d/truth_plan/grasps.json" ]; then
    "$bin" generate --seed "$seed" --objects 1-3 ${GENERATE_ARGS:-} --out "$d/scene" > /dev/null
    "$bin" plan "$d/scene/truth.yaml" --out "$d/truth_plan" --seed "$seed" --no-pictures \
      --reproducible "${hand[@]}" ${PLAN_ARGS:-} > "$d/truth_plan.txt" 2>&1 ||
      echo "seed $seed: plan of the truth failed: $(tail -1 "$d/truth_plan.txt")"
  fi
  "$bin" plan "$d/scene/cloud.pcd" --out "$d/plan" --seed "$seed" --no-pictures --reproducible "${hand[@]}" ${PLAN_ARGS:-} \
    > "$d/plan.txt" 2>&1 || { echo "seed $seed: plan failed: $(tail -1 "$d/plan.txt")"; continue; }
  "$bin" evaluate "$d/plan/grasps.json" --model "$d/scene/truth.yaml" "${hand[@]}" --json > "$d/evaluate.json"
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

import collections
kind_of = lambda name: re.sub(r"_\d+$", "", name)
per = collections.defaultdict(collections.Counter)  # true kind -> counts
n = {"objects": 0, "matched": 0, "top1": 0, "top1_matched": 0, "no_fc_in_plan": 0,
     "fc_in_plan_fails": 0, "false_positive": 0, "top5": 0, "top5_n": 0, "truth": 0}
for seed in range(first, last + 1):
    d = os.path.join(out, str(seed))
    if not os.path.exists(os.path.join(d, "evaluate.json")):
        continue
    truth = centres(os.path.join(d, "scene/truth.yaml"))
    # The ceiling: true objects with a force-closure grasp planned on the true shapes.
    ceiling = {}
    tp = os.path.join(d, "truth_plan/grasps.json")
    if os.path.exists(tp):
        for t in json.load(open(tp))["objects"]:
            ceiling[t["name"]] = t["stats"]["force_closure"] > 0
            per[kind_of(t["name"])]["truth"] += 1
            per[kind_of(t["name"])]["ceiling"] += ceiling[t["name"]]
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
        po = plan[o["name"]]
        graspable = po.get("graspable", True)
        claim = bool(po["grasps"]) and po["grasps"][0]["force_closure"]
        if matched:
            k = per[kind_of(near)]
            in_ceiling = ceiling.get(near, False)
            k["matched"] += 1
            k["top1"] += ok1
            k["top5"] += sum(x["force_closure"] for x in g[:5])
            k["top5_n"] += len(g[:5])
            k["in_ceiling"] += in_ceiling
            k["top1_ceiling"] += in_ceiling and ok1
            k["claims"] += claim
            k["claims_hold"] += claim and ok1
            k["ungraspable"] += not graspable
            k["ungraspable_outside"] += not graspable and not in_ceiling
            k["outside_reported"] += not in_ceiling and not graspable
            k["outside"] += not in_ceiling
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
print("per true kind (matched objects): top-1 holds; top-5 hold; ceiling (true objects with a force-closure grasp on the truth); top-1 holds over the ceiling's matched objects; top-1 force-closure claims that hold; objects reported not graspable (of them outside the ceiling); objects outside the ceiling reported not graspable")
tot = collections.Counter()
for kind in sorted(per):
    k = per[kind]
    tot.update(k)
    print("  %-15s top-1 %s  top-5 %s  ceiling %s  top-1|ceiling %s  claims %s  not graspable %d (%d outside)  outside reported %s" % (
        kind, pct(k["top1"], k["matched"]), pct(k["top5"], k["top5_n"]), pct(k["ceiling"], k["truth"]),
        pct(k["top1_ceiling"], k["in_ceiling"]), pct(k["claims_hold"], k["claims"]), k["ungraspable"],
        k["ungraspable_outside"], pct(k["outside_reported"], k["outside"])))
k = tot
print("  %-15s top-1 %s  top-5 %s  ceiling %s  top-1|ceiling %s  claims %s  not graspable %d (%d outside)  outside reported %s" % (
    "all", pct(k["top1"], k["matched"]), pct(k["top5"], k["top5_n"]), pct(k["ceiling"], k["truth"]),
    pct(k["top1_ceiling"], k["in_ceiling"]), pct(k["claims_hold"], k["claims"]), k["ungraspable"],
    k["ungraspable_outside"], pct(k["outside_reported"], k["outside"])))
PY
