#!/usr/bin/env bash
# The main job on a fresh machine: set up, build, run the embedded suite (prompts/figurines.json)
# with the baseline and the Atlas3D refinement and every CPU metric into results/figurines, then
# write its report. Prints where index.html is. Extra arguments go to `atlas-bench run`
# (e.g. -j 4, --force). A second call reuses every unchanged row of the store.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
bash scripts/setup.sh
bash scripts/build.sh
store=${ATLAS_BENCH_STORE:-results/figurines}
status=0
./build/atlas-bench run prompts/figurines.json --out "$store" --methods baseline,atlas3d "$@" || status=$?
if [ "$status" -eq 2 ]; then exit 2; fi
./build/atlas-bench report "$store"
echo "report: $store/report/index.html"
exit "$status"
