#!/usr/bin/env python3
"""Times NVIDIA Warp 1.0.2 (CPU) against our Google Benchmark binary on the same meshes, in one run.

    <venv>/bin/python tests/bench/warp_timing.py --benchmark-binary build/atlas-bench-bench \
        --meshes placed/a.obj placed/b.obj [--json timing.json]

Our side: the binary is run with --benchmark_format=json --benchmark_filter=BM_Trd and
ATLAS_BENCH_MESHES=<comma-separated OBJ paths>; its benchmarks are named
BM_Trd/<contacts>/<mesh-stem> with contacts "all" (every vertex a contact candidate, as Warp) or
"hull" (convex-hull vertices only), one iteration being one full T = 2 s TRD simulation.
Warp's side: the Atlas3D setup of tests/reference/warp_atlas3d.py, timed over the stepping loop
only (kernels compiled and loaded by a warm-up run first; model building not included).
The two sides run one after the other, never at the same time, so neither steals the other's core.
"""

import argparse
import contextlib
import json
import os
import statistics
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, os.pardir, "reference"))

import warp_atlas3d  # noqa: E402  (the reference run lives next to the parity test)

TO_MS = {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}


def log(msg):
    """Writes one progress line to stderr."""
    print(f"warp_timing: {msg}", file=sys.stderr, flush=True)


def parse_benchmark_name(name):
    """Splits 'BM_Trd/<contacts>/<stem>[/suffix:...]' into (contacts, stem), or None for other names."""
    parts = [p for p in name.split("/") if ":" not in p and p not in ("real_time", "manual_time")]
    if len(parts) < 3 or parts[0] != "BM_Trd":
        return None
    return parts[1], "/".join(parts[2:])


def benchmark_times(doc):
    """Returns {(contacts, stem): ms per iteration} from Google Benchmark JSON (median/mean aggregates preferred)."""
    iterations, aggregates = {}, {}
    for bench in doc.get("benchmarks", []):
        key = parse_benchmark_name(bench.get("run_name") or bench.get("name", ""))
        if key is None or "real_time" not in bench:
            continue
        if bench.get("error_occurred"):
            log(f"benchmark {bench.get('name')} reported an error: {bench.get('error_message')}")
            continue
        ms = float(bench["real_time"]) * TO_MS[bench.get("time_unit", "ns")]
        if bench.get("run_type") == "aggregate":
            aggregates.setdefault(key, {})[bench.get("aggregate_name", "")] = ms
        else:
            iterations.setdefault(key, []).append(ms)
    times = {key: statistics.median(values) for key, values in iterations.items()}
    for key, by_name in aggregates.items():
        for name in ("median", "mean"):
            if name in by_name:
                times[key] = by_name[name]
                break
    return times


def run_benchmark(binary, meshes, extra_args, timeout):
    """Runs our benchmark binary on the meshes; returns (its JSON document, {(contacts, stem): ms})."""
    env = dict(os.environ)
    env["ATLAS_BENCH_MESHES"] = ",".join(meshes)
    cmd = [binary, "--benchmark_format=json", "--benchmark_filter=BM_Trd"] + list(extra_args)
    log(f"running {' '.join(cmd)} on {len(meshes)} meshes")
    proc = subprocess.run(cmd, env=env, stdout=subprocess.PIPE, stderr=None, text=True, timeout=timeout)
    if proc.returncode != 0:
        raise RuntimeError(f"{binary} exited with {proc.returncode}")
    doc = json.loads(proc.stdout)
    return doc, benchmark_times(doc)


def time_warp(mesh, dt, T, repeats):
    """Times Warp's T-second run on one OBJ (median of `repeats` runs); returns a result dict."""
    V, F = warp_atlas3d.read_obj(mesh)
    seconds = []
    trd = None
    for _ in range(repeats):
        model, _com = warp_atlas3d.build_model(V, F)
        samples, _final, elapsed, _contacts = warp_atlas3d.simulate(model, dt, T)
        seconds.append(elapsed)
        ups = [warp_atlas3d.up_of_quat(q[3:7]) for q in samples]
        trd = float(sum(((u[0] ** 2 + u[1] ** 2 + (u[2] - 1.0) ** 2) ** 0.5 for u in ups)) / len(ups))
    return {"n_vertices": int(len(V)), "warp_ms": 1e3 * statistics.median(seconds),
            "warp_ms_all": [1e3 * s for s in seconds], "warp_trd": trd}


def ratio(a, b):
    """a / b, or None when either is missing or b is zero."""
    if a is None or b is None or b == 0.0:
        return None
    return a / b


def fmt(value, spec):
    """Formats a number with spec, or '-' when it is missing."""
    return "-" if value is None else format(value, spec)


def table(rows):
    """Renders the timing rows as a markdown table."""
    lines = ["| mesh | #verts | warp ms | ours-all ms | ours-hull ms | warp / ours-all | warp / ours-hull |",
             "|---|---:|---:|---:|---:|---:|---:|"]
    for r in rows:
        lines.append(f"| {r['mesh']} | {fmt(r['n_vertices'], 'd')} | {fmt(r['warp_ms'], '.1f')} "
                     f"| {fmt(r['ours_all_ms'], '.2f')} | {fmt(r['ours_hull_ms'], '.2f')} "
                     f"| {fmt(r['ratio_all'], '.1f')} | {fmt(r['ratio_hull'], '.1f')} |")
    return "\n".join(lines)


def main(argv=None):
    """Command line entry point; returns the exit status."""
    ap = argparse.ArgumentParser(description="Warp 1.0.2 CPU vs our BM_Trd benchmarks, same meshes, same run.")
    ap.add_argument("--benchmark-binary", required=True, help="our Google Benchmark binary")
    ap.add_argument("--meshes", nargs="+", required=True, help="placed OBJs (z up, lowest vertex at z = 0)")
    ap.add_argument("--json", help="also write the results to this JSON file")
    ap.add_argument("--dt", type=float, default=1e-3, help="Warp time step (default 1e-3)")
    ap.add_argument("--T", type=float, default=2.0, help="Warp simulated time (default 2.0)")
    ap.add_argument("--warp-repeats", type=int, default=1, help="Warp runs per mesh, median reported (default 1)")
    ap.add_argument("--benchmark-arg", action="append", default=[],
                    help="extra argument for the benchmark binary (repeatable), e.g. --benchmark_repetitions=3")
    ap.add_argument("--timeout", type=float, default=3600.0, help="timeout for the benchmark binary, seconds")
    args = ap.parse_args(argv)

    meshes = [os.path.abspath(m) for m in args.meshes]
    missing = [m for m in meshes if not os.path.isfile(m)]
    if missing:
        log(f"missing meshes: {', '.join(missing)}")
        return 2
    stems = [os.path.splitext(os.path.basename(m))[0] for m in meshes]
    if len(set(stems)) != len(stems):
        log("two meshes share a file stem; the benchmark names could not tell them apart")
        return 2

    bench_doc, ours = run_benchmark(os.path.abspath(args.benchmark_binary), meshes, args.benchmark_arg, args.timeout)

    with contextlib.redirect_stdout(sys.stderr):  # Warp prints its warnings to stdout
        rows = time_all(meshes, stems, ours, args)
    print(table(rows))
    if args.json:
        warp = warp_atlas3d.warp_module()
        doc = {"warp_version": warp.config.version, "device": "cpu", "dt": args.dt, "T": args.T,
               "warp_repeats": args.warp_repeats, "benchmark_context": bench_doc.get("context", {}),
               "meshes": rows}
        with open(args.json, "w", encoding="utf-8") as fh:
            json.dump(doc, fh, indent=2)
    return 1 if any(r["error"] for r in rows) else 0


def time_all(meshes, stems, ours, args):
    """Warms Warp up, times it on every mesh and joins our times; returns the table rows."""
    log("warming Warp up (kernel compilation/loading)")
    warp_atlas3d.warm_up()
    rows = []
    for mesh, stem in zip(meshes, stems):
        try:
            w = time_warp(mesh, args.dt, args.T, args.warp_repeats)
            error = None
        except Exception as exc:  # one unreadable mesh must not stop the others
            w = {"n_vertices": None, "warp_ms": None, "warp_ms_all": [], "warp_trd": None}
            error = f"{type(exc).__name__}: {exc}"
        all_ms, hull_ms = ours.get(("all", stem)), ours.get(("hull", stem))
        row = {"mesh": stem, "path": mesh, **w, "ours_all_ms": all_ms, "ours_hull_ms": hull_ms,
               "ratio_all": ratio(w["warp_ms"], all_ms), "ratio_hull": ratio(w["warp_ms"], hull_ms),
               "error": error}
        log(f"{stem}: warp {fmt(w['warp_ms'], '.1f')} ms, ours all {fmt(all_ms, '.2f')} ms, "
            f"hull {fmt(hull_ms, '.2f')} ms" + (f" ({error})" if error else ""))
        rows.append(row)
    return rows


if __name__ == "__main__":
    sys.exit(main())
