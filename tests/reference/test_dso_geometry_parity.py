"""Parity of `fscore_dso` and `chamfer_dso` (metrics/dso_geometry, through `atlas-bench fidelity`)
with DSO's geometry measure written from its published function (dso_geometry_reference.py:
trimesh's sampling, scipy's cKDTree, open3d's point-to-point ICP in numpy).

Pairs: the first corpus meshes of the suite, each placed upright, against its cut-plane refinement
where that method changes it (a real refinement of the registry: a horizontal cut of the bottom),
and against a copy changed the way a refinement changes a mesh, by a different amount each: the bottom flattened, the body bent sideways
by 1-6.4 % of its height, and turned 2-4 degrees and moved 1 % (so that ICP has work). The two sides
draw their samples differently (our Mersenne Twister, numpy's generator), so the reference is the
mean over five sampling seeds, and the report shows how far its own seeds spread: F-score's shares
are binomial over 10,000 samples (sd at most 0.005, far less near 1) and each mean distance varies by
about 1 % between seeds, so the tolerances (F-score within 0.01, Chamfer within 2 %) are about two
such spreads. Larger changes (bends of 3-12 %, cuts of 12 % and more) make the ICP's end depend on
the samples: there the reference's own seeds differ by up to 0.04 in F-score and 10 % in Chamfer,
and no tolerance this tight could hold, so a pair whose reference seeds spread more than 0.02 in F
or 5 % in Chamfer is shown but not judged; at least 10 pairs must be judged.
Exit 77 (skipped) without the corpus, unless CI=true.

Usage: test_dso_geometry_parity.py --atlas-bench BIN --corpus prompts/figurines.json [--pairs 10] [--report F]
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from dso_geometry_reference import dso_geometry  # noqa: E402
from mujoco_dso import read_obj  # noqa: E402

F_TOLERANCE = 0.01
CHAMFER_TOLERANCE = 0.02  # relative
# A pair whose reference seeds spread more than this (in F, or relatively in Chamfer) is one where
# the ICP's end depends on the samples: reported, not judged (a big cut, a strong bend).
F_SPREAD_JUDGED = 0.02
CHAMFER_SPREAD_JUDGED = 0.05
SEEDS = (11, 23, 37, 41, 53)


def write_obj(path, vertices, faces):
    with open(path, "w", encoding="utf-8") as f:
        for v in vertices:
            f.write(f"v {v[0]:.17g} {v[1]:.17g} {v[2]:.17g}\n")
        for t in faces:
            f.write(f"f {t[0] + 1} {t[1] + 1} {t[2] + 1}\n")


def changed(vertices, k):
    """A refinement-like change of the k-th pair's mesh: flattened bottom, sideways bend, small motion."""
    v = vertices.copy()
    lo, hi = v.min(axis=0), v.max(axis=0)
    h = hi[2] - lo[2]
    amount = 0.01 + 0.006 * k
    v[:, 2] = np.maximum(v[:, 2], lo[2] + 0.03 * h)
    v[:, 0] += amount * h * np.sin(np.pi * (v[:, 2] - lo[2]) / h)
    a = np.radians(2.0 + 0.2 * k)
    rot = np.array([[np.cos(a), -np.sin(a), 0], [np.sin(a), np.cos(a), 0], [0, 0, 1]])
    return v @ rot.T + 0.01 * h * np.array([1.0, 0.5, 0.0])


def compare(binary, reference, generated, label):
    """(table row, within tolerance) of `atlas-bench fidelity reference generated` against the reference."""
    ours = json.loads(subprocess.run([binary, "fidelity", reference, generated], check=True,
                                     capture_output=True, text=True).stdout)
    refs = [dso_geometry(generated, reference, seed) for seed in SEEDS]
    f_ref = float(np.mean([r[0] for r in refs]))
    c_ref = float(np.mean([r[1] for r in refs]))
    f_spread = max(r[0] for r in refs) - min(r[0] for r in refs)
    c_spread = (max(r[1] for r in refs) - min(r[1] for r in refs)) / c_ref
    df = abs(ours["fscore_dso"] - f_ref)
    dc = abs(ours["chamfer_dso"] - c_ref) / c_ref
    judged = f_spread <= F_SPREAD_JUDGED and c_spread <= CHAMFER_SPREAD_JUDGED
    ok = df <= F_TOLERANCE and dc <= CHAMFER_TOLERANCE
    verdict = ("ok" if ok else "FAIL") if judged else "not judged: the ICP's end depends on the samples"
    return (f"| {label} | {ours['fscore_dso']:.4f} | {f_ref:.4f} | {df:.4f} | {f_spread:.4f} | "
            f"{ours['chamfer_dso']:.5f} | {c_ref:.5f} | {100 * dc:.2f} | {100 * c_spread:.2f} | "
            f"{verdict} |"), (ok if judged else None)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--atlas-bench", required=True)
    ap.add_argument("--corpus", required=True)
    ap.add_argument("--pairs", type=int, default=10)
    ap.add_argument("--report")
    args = ap.parse_args(argv)
    cache = os.environ.get("ATLAS_BENCH_CACHE", os.path.join(os.path.expanduser("~"), ".cache", "atlas-bench"))
    with open(args.corpus, encoding="utf-8") as f:
        suite = json.load(f)
    entries = [e for e in suite["meshes"] if os.path.exists(os.path.join(cache, "cgal", e["path"]))]
    if len(entries) < args.pairs:
        why = f"only {len(entries)} corpus meshes found under {cache}/cgal (run scripts/setup.sh)"
        if os.environ.get("CI") == "true":
            print(f"test_dso_geometry_parity: FAILED: CI=true and {why}", file=sys.stderr)
            return 1
        print(f"test_dso_geometry_parity: skipped: {why}")
        return 77
    rows, failed, unjudged = [], [], []
    with tempfile.TemporaryDirectory(prefix="dso-geometry-") as work:
        for k, e in enumerate(entries[: args.pairs]):
            placed = os.path.join(work, f"{e['id']}.obj")
            extent = e.get("normalize_extent", suite.get("normalize_extent", 0)) or 0
            subprocess.run([args.atlas_bench, "place", os.path.join(cache, "cgal", e["path"]), "--up",
                            e.get("up", "+z"), "--extent", repr(extent), "--out", placed], check=True)
            v, faces = read_obj(placed)
            after = os.path.join(work, f"{e['id']}.changed.obj")
            write_obj(after, changed(v, k), faces)
            pairs = [(e["id"] + " changed", after)]
            cut = os.path.join(work, f"{e['id']}.cut-plane.obj")
            subprocess.run([args.atlas_bench, "refine", placed, "--method", "cut-plane", "--out", cut, "-q"],
                           check=True, capture_output=True)
            with open(os.path.join(work, f"{e['id']}.cut-plane.log.json"), encoding="utf-8") as fh:
                if "not cut" not in json.load(fh)["stop_reason"]:
                    pairs.append((e["id"] + " cut-plane", cut))
            for label, mesh in pairs:
                row, ok = compare(args.atlas_bench, placed, mesh, label)
                rows.append(row)
                if ok is None:
                    unjudged.append(label)
                elif not ok:
                    failed.append(label)
                print(row, flush=True)
    table = ("| pair | F ours | F reference (5 seeds) | abs diff | reference seed spread | Chamfer ours | "
             "Chamfer reference | rel diff % | reference seed spread % | |\n|---|---:|---:|---:|---:|---:|---:|---:|---:|---|\n"
             + "\n".join(rows) + "\n")
    judged = len(rows) - len(unjudged)
    summary = (f"\n{judged - len(failed)} of {judged} judged pairs within F {F_TOLERANCE} and Chamfer "
               f"{100 * CHAMFER_TOLERANCE:g} %; {len(unjudged)} not judged (the reference's own seeds spread more "
               f"than {F_SPREAD_JUDGED} in F or {100 * CHAMFER_SPREAD_JUDGED:g} % in Chamfer)\n")
    if args.report:
        with open(args.report, "w", encoding="utf-8") as f:
            f.write("# DSO geometry parity\n\n" + table + summary)
    print(summary.strip())
    return 1 if failed or judged < 10 else 0


if __name__ == "__main__":
    sys.exit(main())
