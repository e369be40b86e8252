#!/usr/bin/env bash
# The Python package's overhead as ratios in one run (tests/bench/python_overhead.py):
# atlas_bench.evaluate and StandLoss forward + backward against the C++ calls they make
# (BM_EvaluateRecord, BM_StandGradient), on the placed refined_elephant (44k vertices).
# Writes results/benchmark-python-overhead.json.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
bash scripts/setup.sh
bash scripts/build.sh
venv="$(bash scripts/setup_python.sh | tail -n 1)"
"$venv/bin/python" -m pip install --quiet --disable-pip-version-check --no-build-isolation --no-deps .
corpus="${ATLAS_BENCH_CACHE:-$HOME/.cache/atlas-bench}/cgal/data/meshes"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
./build/atlas-bench place "$corpus/refined_elephant.off" --up=+y --extent 1 --out "$work/refined_elephant.obj"
mkdir -p results
"$venv/bin/python" tests/bench/python_overhead.py --benchmark-binary build/tests/atlas_benchmarks \
  --mesh "$work/refined_elephant.obj" --json results/benchmark-python-overhead.json "$@"
