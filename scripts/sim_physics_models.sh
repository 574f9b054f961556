#!/usr/bin/env bash
# Physics check of the paper's four models (data/models: mug, phone, flask, airplane) on a table:
# each model with an obstacle `table` added (a wooden box whose top is the plane z = 0, on which the
# models rest), so that the planner uses its support rules and `primgrasp simulate` its table;
# `primgrasp plan` of it, then `primgrasp simulate --top TOP`. Prints each simulated grasp's rank,
# rule, epsilon and verdict, then per model the top-1 verdict and the fraction of the TOP held.
# Usage: scripts/sim_physics_models.sh [OUT [TOP]]   (default out/sim_physics_models 10)
# Environment: PRIMGRASP_BIN (default build/primgrasp), HAND (a bundled hand, e.g. franka, or a hand
# folder: --hand for every plan and simulate).
set -euo pipefail
out=${1:-out/sim_physics_models}
top=${2:-10}
bin=${PRIMGRASP_BIN:-build/primgrasp}
hand=()
[ -n "${HAND:-}" ] && hand=(--hand "$HAND")
models="$(cd "$(dirname "$0")/../data/models" && pwd)"
mkdir -p "$out"
for m in mug phone flask airplane; do
  # The model's mesh path is relative to its folder: written absolute in the copy.
  sed -e "s|^obstacles: \[\]$|obstacles:\n  - name: table\n    material: wood\n    primitives:\n      - {name: top, type: box, position: [0, 0, -0.02], orientation: [0, 0, 0, 1], size: [1, 1, 0.04]}|" \
      -e "s|^\(    mesh: \)\(.*\)$|\1$models/\2|" "$models/$m.yaml" > "$out/$m.yaml"
  "$bin" plan "$out/$m.yaml" "${hand[@]}" --out "$out/$m" --no-pictures --reproducible \
    > "$out/$m.txt"
  "$bin" simulate "$out/$m/grasps.json" --model "$out/$m.yaml" "${hand[@]}" --top "$top" --json \
    > "$out/$m/simulate.json"
done
python3 - "$out" <<'PY'
import json, os, sys
out = sys.argv[1]
for m in ["mug", "phone", "flask", "airplane"]:
    plan = json.load(open(os.path.join(out, m, "grasps.json")))["objects"][0]["grasps"]
    sim = json.load(open(os.path.join(out, m, "simulate.json")))["objects"][0]["grasps"]
    for p, s in zip(plan, sim):
        print(f"{m} rank {p['rank']}: {p['rule']} {p['preshape']} epsilon {p['epsilon']:.3f}: "
              f"{'held' if s['held'] else 'not held'} (slip {1000 * s['slip']:.1f} mm, "
              f"{s['slip_deg']:.1f} deg, {s['phase']}, stopped by {s['stopped_by']}, "
              f"{s['contacts']} contacts)")
    print(f"{m}: top-1 {'held' if sim[0]['held'] else 'not held'}; "
          f"{sum(s['held'] for s in sim)} of {len(sim)} held")
PY
