#!/usr/bin/env bash
# `atlas-bench run` sharded over a Slurm array gives the same store as one process.
#
#   test_slurm.sh BIN [WORKDIR_PARENT]
#
# Writes a small suite of boxes into a temporary directory (under WORKDIR_PARENT, default $TMPDIR
# or /tmp), runs it once in a single process into store A, starts a private single-node Slurm
# cluster (scripts/slurm/local_cluster.sh), runs it again as a 4-task array of
# scripts/slurm/benchmark.sbatch into store B, checks every task succeeded, compares A and B
# (tests/harness/run/compare_stores.py: same files, same JSON apart from timing fields, same meshes), and
# finally reruns the suite unsharded on B, which must find everything done and leave B unchanged.
# The cluster is stopped on every exit. Exit 77 (ctest skip) when Slurm or munge is not installed
# or we are not root. The temporary directory is removed on success and kept on failure.
set -euo pipefail

SHARDS=4
RUN_ARGS="--metrics static,trd"

if [[ $# -lt 1 || $# -gt 2 ]]; then
  echo "usage: $0 ATLAS_BENCH [WORKDIR_PARENT]" >&2
  exit 2
fi
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
repo=$(cd "$here/../../.." && pwd)
cluster_sh=$repo/scripts/slurm/local_cluster.sh
sbatch_script=$repo/scripts/slurm/benchmark.sbatch
compare=$here/compare_stores.py

bin=$1
[[ $bin == /* ]] || bin=$PWD/$bin
if [[ ! -x $bin ]]; then
  echo "test_slurm: $bin is not an executable" >&2
  exit 1
fi
parent=${2:-${TMPDIR:-/tmp}}

missing=()
for cmd in munged slurmctld slurmd sbatch sinfo runuser python3; do
  command -v "$cmd" >/dev/null 2>&1 || missing+=("$cmd")
done
if [[ ${#missing[@]} -gt 0 ]]; then
  echo "test_slurm: skipped: not installed: ${missing[*]} (Debian: apt-get install slurm-wlm munge)"
  exit 77
fi
if ! id munge >/dev/null 2>&1; then
  echo "test_slurm: skipped: there is no user 'munge' (the munge package creates it)"
  exit 77
fi
if [[ $EUID -ne 0 ]]; then
  echo "test_slurm: skipped: needs root to start slurmd and munged"
  exit 77
fi

mkdir -p "$parent"
work=$(mktemp -d "$parent/slurm-shard.XXXXXX")
chmod 0755 "$work"
# munged runs as user munge and must reach the cluster directory; when some parent of
# WORKDIR_PARENT is closed to others, keep the cluster in /tmp instead.
if runuser -u munge -- test -x "$work" 2>/dev/null; then
  cluster=$work/cluster
else
  cluster=$(mktemp -d /tmp/atlas-slurm-cluster.XXXXXX)
  chmod 0755 "$cluster"
fi
ok=0
cleanup() {
  "$cluster_sh" stop "$cluster" >/dev/null 2>&1 || true
  if [[ $ok == 1 ]]; then
    rm -rf "$work"
    [[ $cluster == "$work"/* ]] || rm -rf "$cluster"
  else
    echo "test_slurm: FAILED; files kept in $work" >&2
  fi
}
trap cleanup EXIT
trap 'exit 130' INT    # so that the EXIT trap stops the cluster on ^C and on ctest's SIGTERM too
trap 'exit 143' TERM
fail() { echo "test_slurm: FAIL: $*" >&2; exit 1; }

# --- the suite: tiny closed boxes, triangles wound outwards --------------------------------
python3 - "$work" <<'EOF'
import json, os, sys

work = sys.argv[1]

def hexahedron(path, x0, x1, y0, y1, h, shear=0.0):
    """A box [x0,x1] x [y0,y1] x [0,h] whose top face is shifted by shear along x."""
    v = [(x0, y0, 0), (x1, y0, 0), (x1, y1, 0), (x0, y1, 0)]
    v += [(x + shear, y, h) for x, y, _ in v]
    tris = [(0, 2, 1), (0, 3, 2),              # bottom, normal -z
            (4, 5, 6), (4, 6, 7),              # top, +z
            (0, 1, 5), (0, 5, 4),              # y = y0, -y
            (1, 2, 6), (1, 6, 5),              # x = x1 side, +x
            (2, 3, 7), (2, 7, 6),              # y = y1, +y
            (3, 0, 4), (3, 4, 7)]              # x = x0 side, -x
    # Closed and outward: every directed edge once, its reverse once; positive signed volume.
    edges = [(t[i], t[(i + 1) % 3]) for t in tris for i in range(3)]
    assert len(set(edges)) == len(edges) and all((b, a) in set(edges) for a, b in edges)
    vol = sum(a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0])
              + a[2] * (b[0] * c[1] - b[1] * c[0]) for a, b, c in ((v[i], v[j], v[k]) for i, j, k in tris)) / 6
    assert vol > 0, path
    with open(os.path.join(work, path), "w") as fh:
        fh.write("# test_slurm.sh: %s\n" % path)
        for p in v:
            fh.write("v %.6f %.6f %.6f\n" % p)
        for t in tris:
            fh.write("f %d %d %d\n" % tuple(i + 1 for i in t))

meshes = [
    ("box", "an upright box", (-0.2, 0.2, -0.2, 0.2, 1.0, 0.0)),
    ("leaning", "a box leaning past its base", (-0.2, 0.2, -0.2, 0.2, 1.0, 0.7)),
    ("slab", "a wide flat slab", (-0.5, 0.5, -0.4, 0.4, 0.1, 0.0)),
    ("cube", "a small cube", (-0.15, 0.15, -0.15, 0.15, 0.3, 0.0)),
    ("post", "a thin tall post", (-0.06, 0.06, -0.06, 0.06, 0.8, 0.0)),
    ("tilted", "a box leaning but within its base", (-0.25, 0.25, -0.2, 0.2, 0.6, 0.2)),
]
entries = []
for mid, prompt, (x0, x1, y0, y1, h, shear) in meshes:
    hexahedron(mid + ".obj", x0, x1, y0, y1, h, shear)
    entries.append({"id": mid, "prompt": prompt, "up": "+z", "path": mid + ".obj"})
suite = {"name": "slurm-small", "methods": ["baseline"], "metrics": ["static", "trd"], "meshes": entries}
with open(os.path.join(work, "suite.json"), "w") as fh:
    json.dump(suite, fh, indent=2)
    fh.write("\n")
EOF
suite=$work/suite.json
entries=$(python3 -c 'import json,sys; print(len(json.load(open(sys.argv[1]))["meshes"]))' "$suite")
read -r -a run_args <<<"$RUN_ARGS"

count_items() {
  if [[ -d $1/items ]]; then
    find "$1/items" -type f -name '*.json' ! -name '*.tmp.*' | wc -l
  else
    echo 0
  fi
}

# --- A: one process --------------------------------------------------------------------------
t0=$SECONDS
status=0
"$bin" run "$suite" --out "$work/A" "${run_args[@]}" -q >"$work/single.log" 2>&1 || status=$?
if [[ $status -ne 0 ]]; then
  tail -n 30 "$work/single.log" >&2
  fail "single-process run exited $status"
fi
items=$(count_items "$work/A")
[[ $items -ge $entries ]] || fail "single-process store has $items item records for $entries suite entries"
echo "test_slurm: single process: $items items in $((SECONDS - t0)) s"

# --- B: a 4-task array on a private cluster -------------------------------------------------
t0=$SECONDS
exports=$("$cluster_sh" start "$cluster") || fail "could not start the local cluster"
eval "$exports"
echo "test_slurm: local cluster up in $((SECONDS - t0)) s"

mkdir -p "$work/logs"
t0=$SECONDS
status=0
(
  cd "$work"
  SUITE=$suite STORE=$work/B ATLAS_BENCH=$bin RUN_ARGS=$RUN_ARGS \
    timeout 900 sbatch --wait --array="1-$SHARDS" --cpus-per-task=1 \
      --output="$work/logs/task-%A_%a.out" "$sbatch_script"
) >"$work/sbatch.log" 2>&1 || status=$?
cat "$work/sbatch.log"
if [[ $status -ne 0 ]]; then
  for log in "$work"/logs/*.out; do
    [[ -e $log ]] || continue
    echo "----- $log -----" >&2
    tail -n 20 "$log" >&2
  done
  fail "sbatch --wait --array=1-$SHARDS exited $status"
fi
echo "test_slurm: array of $SHARDS tasks done in $((SECONDS - t0)) s"

# Every task ran its own shard and finished with status 0.
for ((k = 1; k <= SHARDS; k++)); do
  log=$(compgen -G "$work/logs/task-*_$k.out" | head -n 1) || true
  [[ -n $log ]] || fail "no output file for array task $k"
  grep -q -- "--shard $k/$SHARDS " "$log" || fail "task $k did not run --shard $k/$SHARDS (see $log)"
  grep -q "exit status 0 " "$log" || fail "task $k did not finish with status 0 (see $log)"
done

# --- same store ------------------------------------------------------------------------------
python3 "$compare" "$work/A" "$work/B" || fail "the sharded store differs from the single-process one"

# --- resume: an unsharded rerun over B finds every item done and changes nothing -------------
status=0
"$bin" run "$suite" --out "$work/B" "${run_args[@]}" -q >"$work/resume.log" 2>&1 || status=$?
[[ $status -eq 0 ]] || { tail -n 30 "$work/resume.log" >&2; fail "the unsharded rerun over B exited $status"; }
python3 "$compare" "$work/A" "$work/B" >/dev/null || fail "the unsharded rerun over B changed the store"

items=$(count_items "$work/B")
ok=1
echo "slurm shard test: $SHARDS tasks, $items items, stores identical"
