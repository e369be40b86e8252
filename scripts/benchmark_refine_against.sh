#!/usr/bin/env bash
# This tree against an earlier version: `atlas-bench refine --method atlas3d` of a placed mesh (default
# the 24k-vertex diplodocus), or with --sweep the perturbation sweep of `evaluate` (13 x 100 trials),
# with this tree's binary and with OLD (an atlas-bench binary, or a git revision that is built first,
# cached under the cache folder), PAIRS times in alternating order. Prints each pair's seconds and the
# ratio this / OLD, checks that both wrote the same result (OBJ, or the sweep's success rates), and
# writes results/benchmark-refine-against.json (with --sweep, benchmark-sweep-against.json).
#   bash scripts/benchmark_refine_against.sh [--sweep] [--mesh FILE --up AXIS] OLD [PAIRS]
#   (FILE: a corpus mesh name such as armadillo.off, or a path)
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
sweep=0
mesh_name="diplodocus.off"
mesh_up="+y"
while [ $# -gt 0 ]; do
  case "$1" in
    --sweep) sweep=1; shift ;;
    --mesh) mesh_name="${2:?--mesh needs a file}"; shift 2 ;;
    --up) mesh_up="${2:?--up needs an axis}"; shift 2 ;;
    *) break ;;
  esac
done
if [ "${1:-}" = "-h" ] || [ "${1:-}" = "--help" ] || [ -z "${1:-}" ]; then
  sed -n '2,9p' "$0" | sed 's/^# \{0,1\}//'
  [ -n "${1:-}" ] && exit 0 || exit 2
fi
old="$1"
pairs="${2:-5}"
case "$pairs" in
  ''|*[!0-9]*|0*) echo "benchmark_refine_against.sh: PAIRS must be a positive whole number, got '$pairs' (--help)" >&2; exit 2 ;;
esac
[ -x build/atlas-bench ] || bash scripts/build.sh
cache="${ATLAS_BENCH_CACHE:-$HOME/.cache/atlas-bench}"
if [ -f "$old" ] && [ -x "$old" ]; then
  old_binary="$old"
  old_label="$old"
else
  rev="$(git rev-parse --verify --quiet "$old^{commit}" || true)"
  if [ -z "$rev" ]; then
    echo "benchmark_refine_against.sh: '$old' is neither an executable atlas-bench nor a git revision of this repository" >&2
    exit 2
  fi
  tree="$cache/old-builds/$rev"
  if [ ! -x "$tree/build/atlas-bench" ]; then
    echo "building atlas-bench at ${rev:0:12} in $tree (once; later runs reuse it)"
    rm -rf "$tree"
    mkdir -p "$cache/old-builds"
    git clone --quiet --no-checkout . "$tree" && git -C "$tree" checkout --quiet --detach "$rev"
    (cd "$tree" && cmake --preset release > /dev/null && cmake --build --preset release --target atlas-bench -- -j"$(nproc)" > "$tree/build.log" 2>&1) ||
      { echo "benchmark_refine_against.sh: building ${rev:0:12} failed; see $tree/build.log" >&2; exit 1; }
  fi
  old_binary="$tree/build/atlas-bench"
  old_label="git ${rev:0:12}"
fi
corpus="$cache/cgal/data/meshes"
mesh_file="$mesh_name"
[ -f "$mesh_file" ] || mesh_file="$corpus/$mesh_name"
[ -f "$mesh_file" ] || { echo "benchmark_refine_against.sh: no mesh $mesh_name (a path, or a file of $corpus)" >&2; exit 2; }
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
./build/atlas-bench place "$mesh_file" --up="$mesh_up" --extent 1 --out "$work/placed.obj" > /dev/null
refine() {  # refine BINARY NAME: one refinement, its log and mesh in $work/NAME.*
  "$1" refine "$work/placed.obj" --method atlas3d --out "$work/$2.obj" --log "$work/$2.log.json" -q > /dev/null
}
sweep_run() {  # sweep_run BINARY NAME: one sweep, its record in $work/NAME.json and its seconds in NAME.seconds
  local t0 t1
  t0=$(date +%s.%N)
  "$1" evaluate "$work/placed.obj" --metrics perturbation --no-dso -q --json "$work/$2.json" > /dev/null 2>&1
  t1=$(date +%s.%N)
  awk "BEGIN { print $t1 - $t0 }" > "$work/$2.seconds"
}
step=refine
out=results/benchmark-refine-against.json
if [ "$sweep" -eq 1 ]; then step=sweep_run; out=results/benchmark-sweep-against.json; fi
for k in $(seq 1 "$pairs"); do
  if [ $((k % 2)) -eq 1 ]; then $step "$old_binary" "old-$k"; $step build/atlas-bench "new-$k"
  else $step build/atlas-bench "new-$k"; $step "$old_binary" "old-$k"; fi
done
mkdir -p results
python3 - "$work" "$pairs" "$old_binary" "$old_label" "$(./build/atlas-bench --version)" "$("$old_binary" --version)" \
  "$out" "$sweep" "$mesh_name" <<'PY'
import filecmp, hashlib, json, os, statistics, sys
work, pairs, old_binary, old_label, new_version, old_version, out, sweep, mesh = sys.argv[1:10]
pairs, sweep = int(pairs), sweep == "1"
rows = []
for k in range(1, pairs + 1):
    if sweep:  # the sweep's seconds, and its success rates (the result)
        t = {v: float(open(os.path.join(work, f"{v}-{k}.seconds")).read()) for v in ("old", "new")}
        rates = {v: json.load(open(os.path.join(work, f"{v}-{k}.json")))["meshes"][0]["perturbation"]["success_rate"]
                 for v in ("old", "new")}
        same = rates["old"] == rates["new"]
        rows.append({"pair": k, "first": "old" if k % 2 else "new", "old_s": t["old"], "new_s": t["new"],
                     "ratio": t["new"] / t["old"], "same_result": same, "success_rate": rates["new"]})
        print(f"pair {k}: old {t['old']:.2f} s, new {t['new']:.2f} s, new / old {rows[-1]['ratio']:.3f}"
              f"{'' if same else ', the success rates differ'}")
        continue
    t, result = {}, {}
    for v in ("old", "new"):
        with open(os.path.join(work, f"{v}-{k}.log.json")) as f:
            log = json.load(f)
        t[v] = log["total_seconds"]
        metrics = log.get("metrics", {})  # what the result is, for when the OBJs differ
        result[v] = {"iterations": log.get("iteration_count", log.get("iterations")),
                     "chamfer_fraction_of_diagonal": metrics.get("chamfer_fraction_of_diagonal"),
                     "hausdorff_fraction_of_diagonal": metrics.get("hausdorff_fraction_of_diagonal"),
                     "stop_reason": log.get("stop_reason")}
    same = filecmp.cmp(os.path.join(work, f"old-{k}.obj"), os.path.join(work, f"new-{k}.obj"), shallow=False)
    rows.append({"pair": k, "first": "old" if k % 2 else "new", "old_s": t["old"], "new_s": t["new"],
                 "ratio": t["new"] / t["old"], "same_result": same, "old_result": result["old"], "new_result": result["new"]})
    print(f"pair {k}: old {t['old']:.2f} s, new {t['new']:.2f} s, new / old {rows[-1]['ratio']:.3f}"
          f"{'' if same else ', the OBJs differ (Chamfer %.3g against %.3g of the diagonal)' % (result['old']['chamfer_fraction_of_diagonal'] or float('nan'), result['new']['chamfer_fraction_of_diagonal'] or float('nan'))}")
digest = lambda p: hashlib.sha256(open(p, "rb").read()).hexdigest()
summary = {
    "benchmark": ("atlas-bench evaluate --metrics perturbation --no-dso" if sweep else "atlas-bench refine --method atlas3d")
                 + " of the placed mesh, this tree against an earlier version, alternating order",
    "mesh": mesh + ", placed with --extent 1",
    "old": {"binary": old_label, "version": old_version, "sha256": digest(old_binary)},
    "new": {"binary": "build/atlas-bench", "version": new_version, "sha256": digest("build/atlas-bench")},
    "pairs": rows,
    "median_old_s": statistics.median(r["old_s"] for r in rows),
    "median_new_s": statistics.median(r["new_s"] for r in rows),
    "median_ratio": statistics.median(r["ratio"] for r in rows),
    "same_result_every_pair": all(r["same_result"] for r in rows),
}
tmp = out + ".tmp"
with open(tmp, "w") as f:
    json.dump(summary, f, indent=1)
os.replace(tmp, out)
print(f"median over {pairs} pairs: old {summary['median_old_s']:.2f} s, new {summary['median_new_s']:.2f} s, "
      f"new / old {summary['median_ratio']:.3f}; the same result in every pair: {summary['same_result_every_pair']}; wrote {out}")
PY
