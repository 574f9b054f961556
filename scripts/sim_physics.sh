#!/usr/bin/env bash
# Physics check of sim-to-truth: for seeds FIRST..LAST, `primgrasp generate --objects 1-3`, `primgrasp
# plan` on the cloud, `primgrasp evaluate` of its grasps.json on truth.yaml (force closure and epsilon
# on the true shapes) and `primgrasp simulate --top TOP` of the same grasps on truth.yaml (held in
# physics). Prints, per scene and fitted object, the top-1 grasp's epsilon on the truth and whether
# it is held; then the fraction of top-1 grasps held among those with force closure on the truth
# and among those without, and of every simulated grasp held without force closure on the truth
# and by epsilon bin with it.
# Usage: scripts/sim_physics.sh [FIRST [LAST [OUT [TOP]]]]   (default 1 10 out/sim_physics 1)
# Environment: PRIMGRASP_BIN (default build/primgrasp), PLAN_ARGS (more `plan` options, e.g.
# "--ranking-without weight"), TALLY_ONLY=1 (only count OUT again),
# SIMULATE_ARGS (more options of `simulate`, e.g. "--gear-hold 0 --close-freely"), RESIMULATE=1
# (keep OUT's scenes and plans; run `simulate` again), HAND (a bundled hand, e.g. franka, or a hand
# folder: --hand for every plan, evaluate and simulate).
set -euo pipefail
first=${1:-1}
last=${2:-10}
out=${3:-out/sim_physics}
top=${4:-1}
bin=${PRIMGRASP_BIN:-build/primgrasp}
hand=()
[ -n "${HAND:-}" ] && hand=(--hand "$HAND")
mkdir -p "$out"
for seed in $(seq "$first" "$last"); do
  [ -n "${TALLY_ONLY:-}" ] && break
  d="$out/$seed"
  if [ -z "${RESIMULATE:-}" ]; then
    "$bin" generate --seed "$seed" --objects 1-3 --out "$d/scene" > /dev/null
    # shellcheck disable=SC2086 # PLAN_ARGS is a list of options
    "$bin" plan "$d/scene/cloud.pcd" "${hand[@]}" --out "$d/plan" --seed "$seed" --no-pictures \
      --reproducible ${PLAN_ARGS:-} > "$d/plan.txt" 2>&1 || { echo "seed $seed: plan failed: $(tail -1 "$d/plan.txt")"; continue; }
    "$bin" evaluate "$d/plan/grasps.json" --model "$d/scene/truth.yaml" "${hand[@]}" --json \
      > "$d/evaluate.json"
  fi
  [ -f "$d/plan/grasps.json" ] || continue
  # shellcheck disable=SC2086 # SIMULATE_ARGS is a list of options
  "$bin" simulate "$d/plan/grasps.json" --model "$d/scene/truth.yaml" "${hand[@]}" --top "$top" \
    --json ${SIMULATE_ARGS:-} > "$d/simulate.json"
done
python3 - "$out" "$first" "$last" <<'PY'
import json, os, sys
out, first, last = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
top1 = {True: [0, 0], False: [0, 0]}  # force closure on the truth -> [held, all]
bins = [0, 0.05, 0.1, 0.2, 1e9]  # epsilon bins of the grasps with force closure on the truth
by_bin = [[0, 0] for _ in bins[:-1]]
no_closure = [0, 0]
for seed in range(first, last + 1):
    d = os.path.join(out, str(seed))
    try:
        ev = json.load(open(os.path.join(d, "evaluate.json")))
        sim = json.load(open(os.path.join(d, "simulate.json")))
    except (OSError, ValueError):
        continue
    for eo, so in zip(ev["objects"], sim["objects"]):
        for k, sg in enumerate(so["grasps"]):
            eg = eo["grasps"][k]
            eps = eg["epsilon"]
            cell = no_closure
            if eg["force_closure"]:
                cell = by_bin[max(i for i in range(len(bins) - 1) if eps >= bins[i])]
            cell[0] += sg["held"]
            cell[1] += 1
            if k == 0:
                fc = bool(eg["force_closure"])
                top1[fc][0] += sg["held"]
                top1[fc][1] += 1
                print(f"seed {seed} {eo['name']}: closed on {eg['closed_on']}, force closure {fc}, "
                      f"epsilon {eps:.3f}; physics: {'held' if sg['held'] else 'not held'} "
                      f"(slip {1000 * sg['slip']:.1f} mm, {sg['slip_deg']:.1f} deg, {sg['phase']})")
for fc in (True, False):
    h, n = top1[fc]
    print(f"top-1 with force closure on the truth = {fc}: {h} of {n} held"
          + (f" ({100 * h / n:.0f}%)" if n else ""))
h, n = no_closure
print(f"no force closure on the truth: {h} of {n} held" + (f" ({100 * h / n:.0f}%)" if n else ""))
for i, (h, n) in enumerate(by_bin):
    hi = "" if bins[i + 1] > 1e8 else f"{bins[i + 1]:.2f}"
    print(f"epsilon [{bins[i]:.2f}, {hi}): {h} of {n} held" + (f" ({100 * h / n:.0f}%)" if n else ""))
PY
