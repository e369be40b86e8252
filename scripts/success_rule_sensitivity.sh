#!/usr/bin/env bash
# The success rule's sensitivity (docs/commands.md): success at phi_max = 0.02 (100 trials) under each
# --success-rule, for the embedded corpus as given and for the refined meshes of a results store
# (default results/figurines, written by scripts/run_benchmark.sh). Prints a markdown table.
#   bash scripts/success_rule_sensitivity.sh [STORE]
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
store=${1:-results/figurines}
refined_dir="$store/meshes/given/atlas3d"
if [ ! -d "$refined_dir" ]; then
  echo "success_rule_sensitivity: $refined_dir not found: run scripts/run_benchmark.sh first" >&2
  exit 2
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for rule in upright-end tilted-end tilted-all; do
  ./build/atlas-bench evaluate --manifest prompts/figurines.json --metrics perturbation --phi-max 0.02 --no-dso \
    --success-rule "$rule" --json "$work/given-$rule.json" -q >/dev/null || true
  # The refined meshes are written upright (z up, metres); their ids are the file stems.
  ./build/atlas-bench evaluate "$refined_dir"/*.obj --metrics perturbation --phi-max 0.02 --no-dso \
    --success-rule "$rule" --json "$work/refined-$rule.json" -q >/dev/null || true
done
python3 - "$work" <<'PY'
import json, os, sys
work = sys.argv[1]
rules = ["upright-end", "tilted-end", "tilted-all"]
rows = {}
for source in ("given", "refined"):
    for rule in rules:
        with open(os.path.join(work, f"{source}-{rule}.json"), encoding="utf-8") as fh:
            for m in json.load(fh)["meshes"]:
                p = m.get("perturbation")
                rows.setdefault(m["id"], {})[(source, rule)] = p["success_rate"][0] if p else None
def cell(v):
    return "-" if v is None else f"{v:.2f}"
print("| mesh | " + " | ".join(f"given {r}" for r in rules) + " | " + " | ".join(f"refined {r}" for r in rules) + " |")
print("|---|" + "---:|" * 6)
for mesh_id in sorted(rows):
    r = rows[mesh_id]
    print(f"| {mesh_id} | " + " | ".join(cell(r.get((s, k))) for s in ("given", "refined") for k in rules) + " |")
means = []
for s in ("given", "refined"):
    for k in rules:
        vals = [r[(s, k)] for r in rows.values() if r.get((s, k)) is not None]
        means.append(f"{sum(vals) / len(vals):.3f} (n={len(vals)})" if vals else "-")
print("| **mean** | " + " | ".join(means) + " |")
PY
