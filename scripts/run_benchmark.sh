#!/usr/bin/env bash
# The main job on a fresh machine: set up, build, run the embedded suite (prompts/figurines.json)
# with the baseline and the Atlas3D refinement and every CPU metric into results/figurines, then
# judge baseline against atlas3d with the automatic physics proxy (the Elo column, labelled as a
# proxy), and write its report. Prints where index.html is. Extra arguments go to `atlas-bench run`
# (e.g. -j 4, --force). A second call reuses every unchanged row of the store.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
bash scripts/setup.sh
bash scripts/build.sh
store=${ATLAS_BENCH_STORE:-results/figurines}
status=0
./build/atlas-bench run prompts/figurines.json --out "$store" --methods baseline,atlas3d "$@" || status=$?
if [ "$status" -eq 2 ]; then exit 2; fi
# Pairwise judging under the physics proxy (a stand-in for a VLM or human judge; see docs/commands.md: Elo).
./build/atlas-bench judge plan "$store" --pairs baseline:atlas3d --seed 0 >&2
./build/atlas-bench judge run "$store" --judge physics 2>/dev/null || status=1
./build/atlas-bench elo "$store" --judge proxy:physics --seed 0
./build/atlas-bench report "$store"
echo "report: $store/report/index.html"
exit "$status"
