#!/usr/bin/env bash
# Issue 17 §4: the whole atlas3d refinement of the placed 24k-vertex diplodocus (BM_Refine) against
# its 2 s TRD run (BM_Trd/hull/diplodocus, the anchor), each pair in one process, PAIRS times
# (this machine's speed drifts within minutes, so one pair says little). Prints every pair and the
# median ratio, and writes results/benchmark-refine.json.
#   bash scripts/benchmark_refine.sh [PAIRS] [BENCHMARK_BINARY]
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
if [ "${1:-}" = "-h" ] || [ "${1:-}" = "--help" ]; then
  sed -n '2,6p' "$0" | sed 's/^# \{0,1\}//'
  exit 0
fi
pairs="${1:-5}"
binary="${2:-build/tests/atlas_benchmarks}"
case "$pairs" in
  ''|*[!0-9]*|0*) echo "benchmark_refine.sh: PAIRS must be a positive whole number, got '$pairs' (--help)" >&2; exit 2 ;;
esac
if [ -n "${2:-}" ] && [ ! -x "$binary" ]; then
  echo "benchmark_refine.sh: $binary is not an executable benchmark binary" >&2
  exit 2
fi
[ -x "$binary" ] || bash scripts/build.sh
corpus="${ATLAS_BENCH_CACHE:-$HOME/.cache/atlas-bench}/cgal/data/meshes"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
./build/atlas-bench place "$corpus/diplodocus.off" --up=+y --extent 1 --out "$work/diplodocus.obj" > /dev/null
for k in $(seq 1 "$pairs"); do
  ATLAS_BENCH_MESHES="$work/diplodocus.obj" "$binary" --benchmark_filter='BM_Trd/hull/diplodocus/|BM_Refine/diplodocus' \
    --benchmark_out="$work/pair-$k.json" --benchmark_out_format=json > /dev/null
done
mkdir -p results
# The mesh is placed by this tree's atlas-bench; the binary timed may be another build.
placed_by="$(./build/atlas-bench --version)"
python3 - "$work" "$pairs" "$binary" results/benchmark-refine.json "$placed_by" <<'PY'
import hashlib, json, statistics, sys, os
work, pairs, binary, out, placed_by = sys.argv[1], int(sys.argv[2]), sys.argv[3], sys.argv[4], sys.argv[5]
unit = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}
rows = []
for k in range(1, pairs + 1):
    with open(os.path.join(work, f"pair-{k}.json")) as f:
        bench = json.load(f)["benchmarks"]
    t = {("refine" if b["name"].startswith("BM_Refine") else "anchor"): b["real_time"] * unit[b["time_unit"]] for b in bench}
    if set(t) != {"refine", "anchor"}:
        sys.exit(f"benchmark_refine.sh: {binary} ran {sorted(b['name'] for b in bench)}, not BM_Refine/diplodocus and BM_Trd/hull/diplodocus")
    rows.append({"pair": k, "refine_s": t["refine"], "anchor_s": t["anchor"], "ratio": t["refine"] / t["anchor"]})
    print(f"pair {k}: BM_Refine/diplodocus {t['refine']:.2f} s, BM_Trd/hull/diplodocus {t['anchor'] * 1e3:.2f} ms, ratio {rows[-1]['ratio']:.0f}")
summary = {
    "benchmark": "BM_Refine/diplodocus against BM_Trd/hull/diplodocus, each pair in one process",
    "binary": binary,
    "binary_sha256": hashlib.sha256(open(binary, "rb").read()).hexdigest(),
    "mesh_placed_by": placed_by,
    "mesh": "CGAL's diplodocus.off, placed with --up=+y --extent 1",
    "pairs": rows,
    "median_refine_s": statistics.median(r["refine_s"] for r in rows),
    "median_ratio": statistics.median(r["ratio"] for r in rows),
}
tmp = out + ".tmp"
with open(tmp, "w") as f:
    json.dump(summary, f, indent=1)
os.replace(tmp, out)
print(f"median over {pairs} pairs: BM_Refine/diplodocus {summary['median_refine_s']:.2f} s, "
      f"{summary['median_ratio']:.0f} times BM_Trd/hull/diplodocus; wrote {out}")
PY
