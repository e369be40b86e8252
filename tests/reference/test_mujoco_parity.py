#!/usr/bin/env python3
"""Parity test: our `dso` numbers (MuJoCo's C API, linked) against DSO's protocol in MuJoCo's Python
bindings (`mujoco_dso.py`), the same pinned MuJoCo version.

For the analytic shapes of test_warp_parity.py and every corpus mesh of the manifest it runs
    atlas-bench place MESH --up AXIS --out placed/<id>.obj [--extent E]
    atlas-bench evaluate placed/<id>.obj --up +z --profile atlas3d --json ours/<id>.json
then `mujoco_dso.py` on all placed OBJs, prints a markdown table (with our native simulator's
angle beside MuJoCo's, and whether its verdict agrees) and fails unless, on every compared mesh,
the angles agree within 0.1° and the "unstable" verdicts (2·acos(w) > 20°) are the same, and at
least 10 corpus meshes were compared. A record whose TRD run was flagged integration_unstable
still carries its DSO numbers and is compared.
Diagnosis only (not gated): MuJoCo is run a second time with mesh inertia "exact" (the
signed-volume mass properties our profile uses); a row's note says when that flips MuJoCo's
verdict, and a disagreement's note gives the horizontal offset between MuJoCo's default ("legacy")
centre of mass and ours.

Run it with the reference venv's python:
    bash tests/reference/run_reference.sh test_mujoco_parity.py --atlas-bench build/atlas-bench \
        --corpus prompts/figurines.json [--report mujoco_parity.md]
If the manifest or the corpus is missing, the analytic shapes still run; the test then exits 77
unless they already failed.
"""

import argparse
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from test_warp_parity import collect_cases, file_stem, fmt, run_ours_all, write_report  # noqa: E402

MUJOCO_SCRIPT = os.path.join(HERE, "mujoco_dso.py")
MIN_AGREEMENT = 1.0
MAX_ANGLE_DIFF_DEG = 0.1
MIN_CORPUS = 10
EXIT_SKIP = 77


def run_mujoco(cases, work, python, timeout, mesh_inertia=None):
    """Runs mujoco_dso.py on every placed mesh; returns {id: MuJoCo entry}."""
    placed = [c for c in cases if c.get("placed")]
    if not placed:
        return {}
    tag = mesh_inertia or "default"
    manifest = os.path.join(work, "meshes.json")
    out = os.path.join(work, f"mujoco-{tag}.json")
    with open(manifest, "w", encoding="utf-8") as fh:
        json.dump({"meshes": [{"id": c["id"], "obj": c["placed"]} for c in placed]}, fh, indent=2)
    cmd = [python, MUJOCO_SCRIPT, "--in", manifest, "--out", out]
    if mesh_inertia:
        cmd += ["--mesh-inertia", mesh_inertia]
    try:
        proc = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=None, text=True, timeout=timeout)
        failure = None if proc.returncode == 0 else f"mujoco_dso.py exit {proc.returncode}"
    except subprocess.TimeoutExpired:
        failure = f"mujoco_dso.py timed out after {timeout} s"
    if failure:
        return {c["id"]: {"error": failure} for c in placed}
    with open(out, "r", encoding="utf-8") as fh:
        return json.load(fh)


def verdict_ours(entry):
    """'unstable' / 'stable' from our record, 'diverged' on dso_error, 'error' when evaluation failed."""
    if entry is None or (entry.get("error") and entry.get("error_kind") != "integration_unstable"):
        return "error"
    if entry.get("dso_error"):
        return "diverged"
    if entry.get("dso_unstable") is None:
        return "error"
    return "unstable" if entry["dso_unstable"] else "stable"


def verdict_mujoco(entry):
    """'unstable' / 'stable' from a MuJoCo entry, 'error' when it failed."""
    if entry is None or entry.get("error") or entry.get("unstable") is None:
        return "error"
    return "unstable" if entry["unstable"] else "stable"


def com_offset_mm(ours, mj):
    """Horizontal distance (mm, in DSO's normalised frame) between MuJoCo's centre of mass and ours, or None."""
    norm = (mj or {}).get("normalisation")
    if not norm or not (ours or {}).get("com") or not mj.get("com"):
        return None
    ours_xy = [(ours["com"][i] - norm["mean"][i]) * norm["scale"] for i in (0, 1)]
    return 1000.0 * math.hypot(ours_xy[0] - mj["com"][0], ours_xy[1] - mj["com"][1])


def compare(case, ours, mj, mj_exact):
    """Returns (status, note) for one mesh; status is 'agree', 'disagree', 'diverged' or 'excluded'."""
    vo, vm = verdict_ours(ours), verdict_mujoco(mj)
    notes = []
    if vo == "diverged":
        status = "diverged"
        notes.append(str(ours["dso_error"]))
    elif vo == "error" and vm == "error" and case["kind"] == "corpus":
        status = "excluded"
        notes.append("both reject the mesh")
    elif vo == "error" or vm == "error":
        status = "disagree"
        for side, entry, v in (("ours", ours, vo), ("mujoco", mj, vm)):
            if v == "error":
                notes.append(f"{side}: {(entry or {}).get('error') or 'no result'}")
    else:
        diff = abs(float(ours["dso_angle_deg"]) - float(mj["angle_deg"]))
        status = "agree" if vo == vm and diff <= MAX_ANGLE_DIFF_DEG else "disagree"
        if diff > MAX_ANGLE_DIFF_DEG:
            notes.append(f"angles {diff:.3f} deg apart")
    if status == "disagree":
        offset = com_offset_mm(ours, mj)
        if offset is not None:
            notes.append(f"MuJoCo COM {offset:.1f} mm from ours (horizontal)")
    ve = verdict_mujoco(mj_exact)
    if vm != "error" and ve != vm:
        if ve == "error":
            reason = str((mj_exact or {}).get("error") or "no result").splitlines()[0]
            notes.append(f"inertia=exact: MuJoCo rejects the mesh ({reason})")
        else:
            notes.append(f"inertia=exact: {mj_exact['angle_deg']:.1f} deg, {ve}")
    if mj and mj.get("over_dso_timeout"):
        notes.append(f"MuJoCo took {mj['seconds']:.1f} s > DSO's 5 s timeout")
    return status, "; ".join(notes)


def n_vertices(ours, mj):
    """Vertex count after welding: MuJoCo's, else our validation's."""
    if mj and mj.get("n_vertices") is not None:
        return mj["n_vertices"]
    return ((ours or {}).get("validation") or {}).get("welded_vertices")


def native_cell(o):
    """Our native simulator's DSO angle and whether its verdict matches MuJoCo's, for the table."""
    if o.get("dso_native_angle_deg") is None:
        return "-"
    agree = o.get("dso_engines_agree")
    return f"{o['dso_native_angle_deg']:.2f}, {'same verdict' if agree else 'OTHER verdict' if agree is not None else '-'}"


def table(rows):
    """Renders the comparison rows as a markdown table."""
    lines = ["| id | #verts | DSO angle ours / MuJoCo (deg) | tilt ours / MuJoCo (deg) | verdict ours / MuJoCo "
             "| native angle (deg), verdict | agree |",
             "|---|---:|---|---|---|---|---|"]
    label = {"agree": "yes", "disagree": "NO", "diverged": "ours diverged", "excluded": "excluded"}
    for r in rows:
        o, m = r["ours"] or {}, r["mujoco"] or {}
        n = n_vertices(o, m)
        note = (": " + " ".join(r["note"].split()).replace("|", "/")) if r["note"] else ""
        lines.append(
            f"| {r['id']} | {n if n is not None else '-'} "
            f"| {fmt(o.get('dso_angle_deg'), '.2f')} / {fmt(m.get('angle_deg'), '.2f')} "
            f"| {fmt(o.get('dso_tilt_deg'), '.2f')} / {fmt(m.get('tilt_deg'), '.2f')} "
            f"| {verdict_ours(r['ours'])} / {verdict_mujoco(r['mujoco'])} "
            f"| {native_cell(o)} "
            f"| {label[r['status']]}{note} |")
    return "\n".join(lines)


def main(argv=None):
    """Command line entry point; returns the exit status."""
    ap = argparse.ArgumentParser(description="Parity of atlas-bench's DSO numbers with DSO's protocol in MuJoCo.")
    ap.add_argument("--atlas-bench", required=True, help="path to the atlas-bench binary")
    ap.add_argument("--corpus", help="corpus manifest (e.g. prompts/figurines.json)")
    ap.add_argument("--limit", type=int, default=None, help="corpus entries to take (default: all)")
    ap.add_argument("--report", help="also write the markdown table to this file")
    ap.add_argument("--workdir", help="keep intermediate files here instead of a temporary folder")
    ap.add_argument("--python", default=sys.executable, help="interpreter with mujoco (default: this one)")
    ap.add_argument("--timeout", type=float, default=600.0, help="per-command timeout, seconds")
    args = ap.parse_args(argv)

    started = time.perf_counter()
    binary = os.path.abspath(args.atlas_bench)
    if not os.access(binary, os.X_OK):
        print(f"test_mujoco_parity: {binary} is not an executable", file=sys.stderr)
        return 2
    work = os.path.abspath(args.workdir) if args.workdir else tempfile.mkdtemp(prefix="mujoco-parity-")
    try:
        cases, corpus_problem = collect_cases("test_mujoco_parity", work, args.corpus, args.limit)
        if len({file_stem(c["id"]) for c in cases}) != len(cases):
            print("test_mujoco_parity: mesh ids collide after making them file names", file=sys.stderr)
            return 2

        ours = run_ours_all("test_mujoco_parity", binary, cases, work, args.timeout)
        mujoco = run_mujoco(cases, work, args.python, args.timeout * max(1, len(cases)))
        mujoco_exact = run_mujoco(cases, work, args.python, args.timeout * max(1, len(cases)), "exact")

        rows = []
        for case in cases:
            o, m, e = ours.get(case["id"]), mujoco.get(case["id"]), mujoco_exact.get(case["id"])
            status, note = compare(case, o, m, e)
            rows.append({"id": case["id"], "kind": case["kind"], "ours": o, "mujoco": m,
                         "status": status, "note": note})
        compared = [r for r in rows if r["status"] in ("agree", "disagree")]
        agreed = [r for r in compared if r["status"] == "agree"]
        diverged = [r["id"] for r in rows if r["status"] == "diverged"]
        corpus_compared = sum(1 for r in compared if r["kind"] == "corpus")
        fraction = len(agreed) / len(compared) if compared else 0.0
        text = table(rows)
        native_agree = sum(1 for r in compared if (r["ours"] or {}).get("dso_engines_agree"))
        summary = (f"agreement {len(agreed)}/{len(compared)} = {100.0 * fraction:.1f} % "
                   f"(angles within {MAX_ANGLE_DIFF_DEG} deg and the same verdict); native engine's verdict "
                   f"matches MuJoCo's on {native_agree}/{len(compared)}; "
                   f"(required {100.0 * MIN_AGREEMENT:.0f} %); {corpus_compared} corpus meshes compared; "
                   f"ours diverged (not counted): {', '.join(diverged) if diverged else 'none'}; "
                   f"wall time {time.perf_counter() - started:.1f} s")
        print(text)
        print()
        print(summary)
        if args.report:
            write_report(args.report, "Parity: atlas-bench `dso` numbers vs DSO's stability protocol in MuJoCo",
                         "Verdict: unstable when 2·acos(w) of the final quaternion exceeds 20 deg (10 s, dt 1 ms). "
                         "Tilt: angle between the body z axis and world z. Notes marked inertia=exact "
                         "are a diagnostic MuJoCo rerun with exact mesh inertia.",
                         text, summary, corpus_problem)
        enough_corpus = corpus_compared >= MIN_CORPUS or corpus_problem
        if fraction < MIN_AGREEMENT or not compared or not enough_corpus:
            disagree = [r["id"] for r in rows if r["status"] == "disagree"]
            print(f"test_mujoco_parity: FAILED: agreement {100.0 * fraction:.1f} %, "
                  f"{corpus_compared} corpus meshes compared; disagreements: {', '.join(disagree) or 'none'}",
                  file=sys.stderr)
            return 1
        if corpus_problem and args.corpus:
            print("test_mujoco_parity: analytic shapes agree; corpus unavailable, reporting a skip", file=sys.stderr)
            return EXIT_SKIP
        return 0
    finally:
        if not args.workdir:
            shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
