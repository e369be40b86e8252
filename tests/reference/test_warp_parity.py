#!/usr/bin/env python3
"""Parity test: our `atlas3d` profile against Atlas3D's setup run in NVIDIA Warp 1.0.2 (CPU).

For analytic shapes (an upright box, a box tilted past its toppling angle, a cone on its apex,
a squat cylinder, an open-topped box off the file's origin) and the first corpus meshes of the
manifest, it runs
    atlas-bench place MESH --up AXIS --frame atlas3d --out placed/<id>.obj
    atlas-bench evaluate placed/<id>.obj --up +z --profile atlas3d --json ours/<id>.json
then `warp_atlas3d.py` on all placed OBJs, prints a markdown table and fails unless
  * both sides give the same verdict ("stands": TRD <= 0.1, else "falls") on every mesh, and
  * for the meshes that stand, the final up axes are within 1 degree of each other and the TRDs
    within 0.01.

Run it with the reference venv's python (scripts/setup_reference.sh prints its path):
    <venv>/bin/python tests/reference/test_warp_parity.py --atlas-bench build/atlas-bench \
        --corpus prompts/figurines.json [--report parity.md]
The corpus manifest lists {"id", "prompt", "path", "up"} entries, "path" relative to the corpus
folder "${ATLAS_BENCH_CACHE:-$HOME/.cache/atlas-bench}/cgal". If the manifest or the corpus is
missing, the analytic shapes still run; the test then exits 77 (ctest: SKIP_RETURN_CODE 77)
unless they already failed.
"""

import argparse
import json
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
WARP_SCRIPT = os.path.join(HERE, "warp_atlas3d.py")

STAND_TRD = 0.1  # verdict threshold on TRD
MAX_UP_DEG = 1.0  # allowed angle between the final up axes of a standing mesh
MAX_TRD_DIFF = 0.01  # allowed |TRD ours - TRD warp| of a standing mesh
EXIT_SKIP = 77


# ---------------------------------------------------------------- analytic shapes

def rot_x(deg):
    """3x3 rotation matrix (nested lists) about the x axis by deg degrees."""
    a = math.radians(deg)
    c, s = math.cos(a), math.sin(a)
    return [[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]]


def apply(R, V):
    """Applies the 3x3 matrix R to every vertex of V."""
    return [[sum(R[i][k] * v[k] for k in range(3)) for i in range(3)] for v in V]


def box(wx, wy, h):
    """Closed box with its base on z = 0, centred on the z axis; returns (V, F) with outward winding."""
    x, y = wx / 2.0, wy / 2.0
    V = [[-x, -y, 0.0], [x, -y, 0.0], [x, y, 0.0], [-x, y, 0.0],
         [-x, -y, h], [x, -y, h], [x, y, h], [-x, y, h]]
    F = [[0, 2, 1], [0, 3, 2], [4, 5, 6], [4, 6, 7], [0, 1, 5], [0, 5, 4],
         [1, 2, 6], [1, 6, 5], [2, 3, 7], [2, 7, 6], [3, 0, 4], [3, 4, 7]]
    return V, F


def cone_on_apex(radius, height, segments):
    """Closed cone with its apex at the origin and its base disc at z = height (outward winding)."""
    V = [[0.0, 0.0, 0.0]]
    for i in range(segments):
        a = 2.0 * math.pi * i / segments
        V.append([radius * math.cos(a), radius * math.sin(a), height])
    top = len(V)
    V.append([0.0, 0.0, height])
    F = []
    for i in range(segments):
        r0, r1 = 1 + i, 1 + (i + 1) % segments
        F.append([0, r1, r0])  # side, normal pointing outwards and down
        F.append([top, r0, r1])  # base cap, normal +z
    return V, F


def cylinder(radius, height, segments):
    """Closed cylinder standing on z = 0 with centre vertices on both caps (outward winding)."""
    V = []
    for z in (0.0, height):
        for i in range(segments):
            a = 2.0 * math.pi * i / segments
            V.append([radius * math.cos(a), radius * math.sin(a), z])
    cb, ct = len(V), len(V) + 1
    V += [[0.0, 0.0, 0.0], [0.0, 0.0, height]]
    F = []
    for i in range(segments):
        b0, b1 = i, (i + 1) % segments
        t0, t1 = segments + b0, segments + b1
        F += [[cb, b1, b0], [ct, t0, t1], [b0, b1, t1], [b0, t1, t0]]
    return V, F


def signed_volume(V, F):
    """Signed volume of a closed triangle mesh (positive for outward winding)."""
    total = 0.0
    for f in F:
        a, b, c = V[f[0]], V[f[1]], V[f[2]]
        cross = [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
        total += (cross[0] * c[0] + cross[1] * c[1] + cross[2] * c[2]) / 6.0
    return total


def write_obj(path, V, F):
    """Writes V and F (0-based) as an OBJ file."""
    with open(path, "w", encoding="utf-8") as fh:
        for v in V:
            fh.write("v %.17g %.17g %.17g\n" % tuple(v))
        for f in F:
            fh.write("f %d %d %d\n" % (f[0] + 1, f[1] + 1, f[2] + 1))


def analytic_cases(folder):
    """Writes the analytic shapes as OBJs into folder; returns their cases (id, source, up)."""
    shapes = []
    V, F = box(0.4, 0.4, 0.8)
    shapes.append(("box-upright", V, F))
    shapes.append(("box-tilted-35deg", apply(rot_x(35.0), V), F))  # past atan(0.5) = 26.6 deg
    V, F = cone_on_apex(0.3, 0.8, 64)
    shapes.append(("cone-on-apex-tilted-2deg", apply(rot_x(2.0), V), F))
    V, F = cylinder(0.3, 0.2, 64)
    shapes.append(("cylinder-squat", V, F))
    # An open surface: a box without its top, off the file's origin, so the atlas3d centroid's point
    # (the ground point under the origin) decides its centre of mass. Warp gets it in that frame.
    V, F = box(0.4, 0.3, 0.6)
    shapes.append(("open-box-off-origin", [[x + 0.12, y - 0.05, z] for x, y, z in V], F[:2] + F[4:]))
    cases = []
    for mesh_id, V, F in shapes:
        if not mesh_id.startswith("open-") and signed_volume(V, F) <= 0.0:
            raise AssertionError(f"{mesh_id}: analytic mesh is not wound outwards")
        path = os.path.join(folder, mesh_id + ".obj")
        write_obj(path, V, F)
        cases.append({"id": mesh_id, "source": path, "up": "+z", "kind": "analytic"})
    return cases


# ---------------------------------------------------------------- corpus

def corpus_dir():
    """The folder the manifest's paths are relative to: $ATLAS_BENCH_CACHE/cgal."""
    cache = os.environ.get("ATLAS_BENCH_CACHE") or os.path.join(os.path.expanduser("~"), ".cache", "atlas-bench")
    return os.path.join(cache, "cgal")


def manifest_entries(doc):
    """Returns the list of {"id", "path", ...} entries of a manifest (a list, or the first such list in an object)."""
    if isinstance(doc, list):
        return doc
    if isinstance(doc, dict):
        for key in ("entries", "meshes", "figurines", "items", "prompts"):
            if isinstance(doc.get(key), list):
                return doc[key]
        for value in doc.values():
            if isinstance(value, list) and value and isinstance(value[0], dict) and "path" in value[0]:
                return value
    raise ValueError("manifest holds no list of {id, path, up} entries")


def corpus_cases(manifest_path, limit):
    """Returns (cases, problem): the first `limit` corpus entries as cases, or a reason they are unavailable."""
    if not os.path.isfile(manifest_path):
        return [], f"corpus manifest {manifest_path} does not exist"
    with open(manifest_path, "r", encoding="utf-8") as fh:
        doc = json.load(fh)
    entries = manifest_entries(doc)[:limit]
    extent = doc.get("normalize_extent") if isinstance(doc, dict) else None
    place_args = [f"--extent={extent}"] if extent else []
    root = corpus_dir()
    cases, missing = [], []
    for entry in entries:
        path = entry["path"] if os.path.isabs(entry["path"]) else os.path.join(root, entry["path"])
        if not os.path.isfile(path):
            missing.append(path)
        cases.append({"id": str(entry["id"]), "source": path, "up": entry.get("up", "+z"), "kind": "corpus",
                      "place_args": place_args})
    if missing:
        return [], f"{len(missing)} corpus meshes missing (first: {missing[0]}); run scripts/setup.sh"
    return cases, None


# ---------------------------------------------------------------- running both sides

def file_stem(mesh_id):
    """A file-name-safe version of a mesh id."""
    return re.sub(r"[^A-Za-z0-9._-]+", "_", mesh_id) or "mesh"


def run(cmd, timeout):
    """Runs cmd; returns None on success, else an error message with the tail of its output."""
    try:
        proc = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        return f"timed out after {timeout} s: {' '.join(cmd)}"
    except OSError as exc:
        return f"cannot run {cmd[0]}: {exc}"
    if proc.returncode != 0:
        tail = (proc.stderr or proc.stdout or "").strip().splitlines()[-3:]
        return f"exit {proc.returncode}" + (f": {' / '.join(tail)}" if tail else "")
    return None


def run_ours(binary, case, work, timeout, place_args=()):
    """Places and evaluates one case with atlas-bench; sets case["placed"] and returns our result entry."""
    stem = file_stem(case["id"])
    placed = os.path.join(work, "placed", stem + ".obj")
    ours_json = os.path.join(work, "ours", stem + ".json")
    # The atlas3d frame: the centroid's point at the origin, as Warp (Atlas3D's code) takes it.
    err = run([binary, "place", case["source"], f"--up={case['up']}", "--frame=atlas3d", "--out", placed]
              + list(place_args), timeout)
    if err:
        return {"error": f"place: {err}"}
    case["placed"] = placed
    err = run([binary, "evaluate", placed, "--up=+z", "--profile", "atlas3d", "--json", ours_json], timeout)
    # Exit 1 is "evaluated, and the record says what failed" (e.g. integration_unstable): read it.
    if err and not (err.startswith("exit 1") and os.path.exists(ours_json)):
        return {"error": f"evaluate: {err}"}
    try:
        with open(ours_json, "r", encoding="utf-8") as fh:
            return json.load(fh)["meshes"][0]
    except (OSError, ValueError, KeyError, IndexError) as exc:
        return {"error": f"evaluate wrote no readable result: {exc}"}


def run_warp(cases, work, python, dt, T, timeout):
    """Runs warp_atlas3d.py on every placed mesh; returns {id: warp entry}."""
    placed = [c for c in cases if c.get("placed")]
    if not placed:
        return {}
    manifest = os.path.join(work, "meshes.json")
    out = os.path.join(work, "warp.json")
    with open(manifest, "w", encoding="utf-8") as fh:
        json.dump({"meshes": [{"id": c["id"], "obj": c["placed"]} for c in placed]}, fh, indent=2)
    cmd = [python, WARP_SCRIPT, "--in", manifest, "--out", out, "--dt", repr(dt), "--T", repr(T)]
    try:
        proc = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=None, text=True, timeout=timeout)
        failure = None if proc.returncode == 0 else f"warp_atlas3d.py exit {proc.returncode}"
    except subprocess.TimeoutExpired:
        failure = f"warp_atlas3d.py timed out after {timeout} s"
    if failure:
        return {c["id"]: {"error": failure} for c in placed}
    with open(out, "r", encoding="utf-8") as fh:
        doc = json.load(fh)
    return {m["id"]: m for m in doc["meshes"]}


# ---------------------------------------------------------------- comparison and report

def verdict(entry):
    """'stands' when TRD <= 0.1, 'falls' otherwise, 'error' when the side failed."""
    if entry is None or entry.get("error") or entry.get("trd") is None:
        return "error"
    trd = float(entry["trd"])
    if not math.isfinite(trd):
        return "error"
    return "stands" if trd <= STAND_TRD else "falls"


def angle_deg(a, b):
    """Angle between two 3-vectors in degrees."""
    dot = sum(x * y for x, y in zip(a, b))
    na = math.sqrt(sum(x * x for x in a))
    nb = math.sqrt(sum(x * x for x in b))
    return math.degrees(math.acos(max(-1.0, min(1.0, dot / (na * nb)))))


def failure_reason(entry):
    """Why a side has no usable result: its error message, a missing run, or a non-finite TRD."""
    if entry is None:
        return "not run"
    if entry.get("error"):
        return str(entry["error"])
    return f"TRD is {entry.get('trd')}"


def compare(case, ours, warp):
    """Returns (ok, note) for one mesh under the parity criteria."""
    ok, note = compare_results(case, ours, warp)
    if warp and warp.get("diverged"):
        note = (note + "; " if note else "") + "warp diverged"
    return ok, note


def compare_results(case, ours, warp):
    """Applies the verdict, final-up and TRD criteria to one mesh; returns (ok, note)."""
    vo, vw = verdict(ours), verdict(warp)
    if ours and ours.get("error_kind") == "integration_unstable" and warp and warp.get("diverged"):
        return True, "both unstable: ours flags integration_unstable, Warp's state diverged"
    if vo == "error" or vw == "error":
        if vo == vw == "error" and case["kind"] == "corpus":
            return True, "both reject the mesh"
        reasons = [f"{side}: {failure_reason(e)}" for side, e, v in
                   (("ours", ours, vo), ("warp", warp, vw)) if v == "error"]
        return False, "; ".join(reasons)
    if vo != vw:
        return False, f"verdicts differ ({vo} vs {vw})"
    if vo == "falls":
        return True, ""
    up_diff = angle_deg(ours["final_up"], warp["final_up"])
    trd_diff = abs(float(ours["trd"]) - float(warp["trd"]))
    problems = []
    if up_diff > MAX_UP_DEG:
        problems.append(f"final up axes {up_diff:.3f} deg apart")
    if trd_diff > MAX_TRD_DIFF:
        problems.append(f"dTRD {trd_diff:.4f} > {MAX_TRD_DIFF}")
    note = f"up {up_diff:.3f} deg, dTRD {trd_diff:.2e}"
    return (not problems), ("; ".join(problems) if problems else note)


def fmt(value, spec):
    """Formats a number with spec, or '-' when it is missing."""
    if value is None:
        return "-"
    try:
        return format(float(value), spec)
    except (TypeError, ValueError):
        return "-"


def table(rows):
    """Renders the comparison rows as a markdown table."""
    lines = ["| id | #verts | mass ours / warp (kg) | TRD ours / warp | final tilt ours / warp (deg) "
             "| verdict ours / warp | parity |",
             "|---|---:|---|---|---|---|---|"]
    for r in rows:
        o, w = r["ours"] or {}, r["warp"] or {}
        n = w.get("n_vertices") or o.get("n_vertices")
        lines.append(
            f"| {r['id']} | {n if n is not None else '-'} "
            f"| {fmt(o.get('mass'), '.6g')} / {fmt(w.get('mass'), '.6g')} "
            f"| {fmt(o.get('trd'), '.5f')} / {fmt(w.get('trd'), '.5f')} "
            f"| {fmt(o.get('final_tilt_deg'), '.3f')} / {fmt(w.get('final_tilt_deg'), '.3f')} "
            f"| {verdict(r['ours'])} / {verdict(r['warp'])} "
            f"| {'ok' if r['ok'] else 'FAIL'}{': ' + r['note'].replace('|', '/') if r['note'] else ''} |")
    return "\n".join(lines)


def collect_cases(tag, work, corpus, limit):
    """Makes the work folders; returns the analytic and corpus cases and why the corpus was skipped (or None)."""
    for sub in ("shapes", "placed", "ours"):
        os.makedirs(os.path.join(work, sub), exist_ok=True)
    cases = analytic_cases(os.path.join(work, "shapes"))
    corpus_list, problem = ([], "no --corpus given") if not corpus else corpus_cases(corpus, limit)
    if problem:
        print(f"{tag}: corpus skipped: {problem}", file=sys.stderr)
    return cases + corpus_list, problem


def run_ours_all(tag, binary, cases, work, timeout, corpus_place_args=()):
    """Runs `atlas-bench place` and `evaluate` on every case with progress on stderr; returns {id: record}."""
    ours = {}
    for i, case in enumerate(cases, 1):
        print(f"{tag}: [{i}/{len(cases)}] atlas-bench place + evaluate {case['id']}", file=sys.stderr, flush=True)
        place_args = case.get("place_args", []) + (list(corpus_place_args) if case["kind"] == "corpus" else [])
        ours[case["id"]] = run_ours(binary, case, work, timeout, place_args)
    return ours


def write_report(path, title, preamble, text, summary, corpus_problem):
    """Writes the markdown report: title, what the verdict means, the table, the summary line."""
    with open(path, "w", encoding="utf-8") as fh:
        fh.write(f"# {title}\n\n{preamble}\n\n")
        fh.write(text + "\n\n" + summary + "\n")
        if corpus_problem:
            fh.write(f"\nCorpus skipped: {corpus_problem}\n")


def main(argv=None):
    """Command line entry point; returns the exit status."""
    ap = argparse.ArgumentParser(description="Parity of atlas-bench's atlas3d profile with Warp 1.0.2.")
    ap.add_argument("--atlas-bench", required=True, help="path to the atlas-bench binary")
    ap.add_argument("--corpus", help="corpus manifest (e.g. prompts/figurines.json)")
    ap.add_argument("--limit", type=int, default=12, help="corpus entries to take (default 12)")
    ap.add_argument("--report", help="also write the markdown table to this file")
    ap.add_argument("--workdir", help="keep intermediate files here instead of a temporary folder")
    ap.add_argument("--python", default=sys.executable, help="interpreter with warp-lang 1.0.2 (default: this one)")
    ap.add_argument("--dt", type=float, default=1e-3, help="Warp time step (atlas3d profile: 1e-3)")
    ap.add_argument("--T", type=float, default=2.0, help="Warp simulated time (atlas3d profile: 2.0)")
    ap.add_argument("--timeout", type=float, default=1800.0, help="per-command timeout, seconds")
    ap.add_argument("--corpus-place-arg", action="append", default=[],
                    help="extra argument for `atlas-bench place` on corpus meshes only (repeatable), "
                         "e.g. a scale normalisation")
    args = ap.parse_args(argv)

    binary = os.path.abspath(args.atlas_bench)
    if not os.access(binary, os.X_OK):
        print(f"test_warp_parity: {binary} is not an executable", file=sys.stderr)
        return 2
    work = os.path.abspath(args.workdir) if args.workdir else tempfile.mkdtemp(prefix="warp-parity-")
    try:
        cases, corpus_problem = collect_cases("test_warp_parity", work, args.corpus, args.limit)
        ours = run_ours_all("test_warp_parity", binary, cases, work, args.timeout, args.corpus_place_arg)
        warp = run_warp(cases, work, args.python, args.dt, args.T, args.timeout * max(1, len(cases)))

        rows = []
        for case in cases:
            o, w = ours.get(case["id"]), warp.get(case["id"])
            ok, note = compare(case, o, w)
            rows.append({"id": case["id"], "ours": o, "warp": w, "ok": ok, "note": note})
        text = table(rows)
        failed = [r["id"] for r in rows if not r["ok"]]
        summary = f"{len(rows) - len(failed)} passed, {len(failed)} failed"
        print(text)
        print()
        print(summary)
        if args.report:
            write_report(args.report, "Parity: atlas-bench `atlas3d` profile vs Warp 1.0.2 (CPU)",
                         f"Verdict: stands when TRD <= {STAND_TRD}. Standing meshes must agree on the final "
                         f"up axis within {MAX_UP_DEG} deg and on TRD within {MAX_TRD_DIFF}.",
                         text, summary, corpus_problem)
        if failed:
            print(f"test_warp_parity: FAILED: {', '.join(failed)}", file=sys.stderr)
            return 1
        if corpus_problem and args.corpus:
            print("test_warp_parity: analytic shapes agree; corpus unavailable, reporting a skip",
                  file=sys.stderr)
            return EXIT_SKIP
        return 0
    finally:
        if not args.workdir:
            shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
