#!/usr/bin/env bash
# Speed, as ratios in one run: our Google Benchmark TRD timings (all-vertex and hull contacts) against
# NVIDIA Warp 1.0.2 on CPU, on five corpus meshes placed as the simulator sees them.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
bash scripts/setup.sh
bash scripts/build.sh
corpus="${ATLAS_BENCH_CACHE:-$HOME/.cache/atlas-bench}/cgal/data/meshes"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
for id in cow camel bear armadillo refined_elephant diplodocus; do
  ./build/atlas-bench place "$corpus/$id.off" --up=+y --extent 1 --out "$work/$id.obj"
done
mkdir -p results
bash tests/reference/run_reference.sh ../bench/warp_timing.py --benchmark-binary build/tests/atlas_benchmarks \
  --meshes "$work"/*.obj --json results/benchmark-warp-ratio.json
# The full perturbation sweep (13 x 100 trials) on a 26k-vertex mesh, 1 and 2 threads, with the
# 2 s TRD run of the same mesh as the anchor in the same run; and one L_stand gradient against one
# forward evaluation of the loss (model built, 2 s simulated) and the bare simulation, per mesh;
# and the refinement's heavy terms (centroid gradient, Chamfer pairs, fidelity budget and its bound) against the
# forward centroid of the same mesh; and the renderer (120 views at 512² of the 54k figure) next to
# its BM_Trd.
# The CLIP harness's own cost per 512² view (preprocessing, packing, cosine, tokenizer) on one core,
# beside a small test model's own time (BM_ClipModel; a real CLIP-L export costs far more).
clip_model="$(bash tests/reference/run_reference.sh ../clip/clip_models.py --out "$work/clip" --size 336 |
  python3 -c 'import json, sys; print(json.load(sys.stdin)["combined"])')"
ATLAS_CLIP_BENCH_MODEL="$clip_model" ATLAS_BENCH_MESHES="$(ls "$work"/*.obj | paste -sd, -)" ./build/tests/atlas_benchmarks \
  --benchmark_filter='BM_PerturbationSweep/armadillo|BM_Trd/hull/armadillo|BM_Trd/hull/diplodocus|BM_Trd/hull/figure-54k|BM_Stand|BM_Centroid|BM_ChamferPairs|BM_Fidelity|BM_Normal|BM_Laplacian|BM_Stable|BM_Refine/diplodocus|BM_Render|BM_Clip' \
  --benchmark_out=results/benchmark-sweep.json --benchmark_out_format=json
