"""The Python package's overhead, as ratios against the C++ calls it makes, in the same run:
atlas_bench.evaluate (static and TRD, no DSO) against BM_EvaluateRecord, and StandLoss forward +
backward (torch tensors in, the gradient out, a StandLayout kept as a training loop keeps it)
against BM_StandGradient, on one placed mesh.
The C++ anchors and the Python calls alternate `--rounds` times; each reports its median time.

Usage: python_overhead.py --benchmark-binary build/tests/atlas_benchmarks --mesh PLACED.obj
                          [--rounds 3] [--repeats 5] [--json OUT]
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import time

import numpy as np
import torch

import atlas_bench
from atlas_bench.torch import StandLoss


def cpp_medians(binary, mesh, name, repeats):
    """Median real time (ms) of BM_EvaluateRecord and BM_StandGradient on `mesh`."""
    env = dict(os.environ, ATLAS_BENCH_MESHES=mesh)
    out = subprocess.run([binary, f"--benchmark_filter=^BM_(EvaluateRecord|StandGradient)/{name}/real_time$",
                          f"--benchmark_repetitions={repeats}", "--benchmark_format=json"],
                         env=env, capture_output=True, text=True, check=True)
    doc = json.loads(out.stdout)
    times = {}
    for b in doc["benchmarks"]:
        if b.get("run_type") == "iteration":
            times.setdefault(b["run_name"].split("/")[0], []).append(b["real_time"])
    return {k: statistics.median(v) for k, v in times.items()}


def timed(call, repeats):
    """Median wall time of `call`, ms (after one call to warm up)."""
    call()
    samples = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        call()
        samples.append(1e3 * (time.perf_counter() - t0))
    return statistics.median(samples)


def python_medians(mesh_path, repeats):
    raw = atlas_bench.load_mesh(mesh_path)
    # As BM_StandGradient calls it: iterates alternating between the mesh and a copy moved by
    # 0.1 %, with the layout a training loop keeps from step to step.
    iterates = [torch.tensor(raw.V, requires_grad=True), torch.tensor(raw.V * 1.001, requires_grad=True)]
    F = torch.tensor(raw.F.astype(np.int64))
    layout = atlas_bench.losses.StandLayout()
    calls = [0]

    def stand():
        V = iterates[calls[0] % 2]
        calls[0] += 1
        V.grad = None
        StandLoss(V, F, layout=layout).backward()

    return {"BM_EvaluateRecord": timed(lambda: atlas_bench.evaluate(raw, metrics=["static", "trd"]), repeats),
            "BM_StandGradient": timed(stand, repeats)}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--benchmark-binary", required=True)
    ap.add_argument("--mesh", required=True, help="a placed OBJ (atlas-bench place)")
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--json")
    a = ap.parse_args()
    name = os.path.splitext(os.path.basename(a.mesh))[0]
    rounds = []
    for k in range(a.rounds):
        cpp = cpp_medians(a.benchmark_binary, a.mesh, name, a.repeats)
        py = python_medians(a.mesh, a.repeats)
        rounds.append({"cpp_ms": cpp, "python_ms": py, "ratio": {b: py[b] / cpp[b] for b in cpp}})
        print(f"round {k + 1}: " + ", ".join(f"{b}/{name} C++ {cpp[b]:.1f} ms, Python {py[b]:.1f} ms, "
                                            f"ratio {py[b] / cpp[b]:.3f}" for b in sorted(cpp)), file=sys.stderr)
    result = {"mesh": name, "threads": os.cpu_count(), "rounds": rounds,
              "median_ratio": {b: statistics.median(r["ratio"][b] for r in rounds) for b in rounds[0]["ratio"]},
              "provenance": atlas_bench.provenance()}
    print("| call | C++ anchor | median Python / C++ |\n|---|---|---:|")
    labels = {"BM_EvaluateRecord": "evaluate (static, TRD)", "BM_StandGradient": "StandLoss forward + backward"}
    for b, r in sorted(result["median_ratio"].items()):
        print(f"| {labels[b]} | {b}/{name} | {r:.3f} |")
    if a.json:
        tmp = a.json + ".tmp"
        with open(tmp, "w") as f:
            json.dump(result, f, indent=2)
        os.replace(tmp, a.json)


if __name__ == "__main__":
    main()
