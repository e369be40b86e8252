#!/usr/bin/env bash
# The main job on a fresh machine: set up, build, evaluate every mesh of the embedded corpus.
# Prints the table; writes results/evaluate-figurines.json. Extra arguments go to `evaluate`.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
bash scripts/setup.sh
bash scripts/build.sh
./build/atlas-bench evaluate --manifest prompts/figurines.json "$@"
