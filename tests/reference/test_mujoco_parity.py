#!/usr/bin/env python3
"""Parity test: our `dso` numbers (MuJoCo's C API, linked) against DSO's protocol in MuJoCo's Python
bindings (`mujoco_dso.py`), the same pinned MuJoCo version.

For the analytic shapes of test_warp_parity.py and every corpus mesh of the manifest it runs
    atlas-bench place MESH --up AXIS --frame atlas3d --out placed/<id>.obj [--extent E]
    atlas-bench evaluate placed/<id>.obj --up +z --profile atlas3d --dso-engine mujoco --json ours/<id>.json
then `mujoco_dso.py` on all placed OBJs. Besides, for the corpus meshes named by --original
(default: cow, +y up, closed, with an unreferenced vertex in the file; pig_lowpoly, -y up, open)
MuJoCo does NOT get our `place` output: test_warp_parity.place_reference reads the ORIGINAL file,
turns its up axis to +z, scales it to a 1 m largest side and places it, and ours evaluates the
original file itself (`evaluate FILE --up AXIS --extent 1`).
It prints a markdown table and fails unless, on EVERY mesh (none is dropped: a mesh our DSO run
failed on, or that either side rejects, is a failure),
  * our DSO angle, which MuJoCo's C API computes (record dso_engine "mujoco", dso_angle_deg), and
    the Python bindings' angle agree within MAX_ANGLE_DIFF_DEG = 0.1 deg, with the same "unstable"
    verdict (2·acos(w) > 20 deg);
  * both sides ran the same MuJoCo version;
  * an original-file case's two placements hold the same vertices (test_warp_parity.PLACEMENT_TOL_M);
and at least 10 corpus meshes were compared. A record whose TRD run was flagged
integration_unstable still carries its DSO numbers and is compared.
Reported, not gated: our native simulator's approximation of the protocol (dso_native_angle_deg):
how many of its verdicts match MuJoCo's. Diagnosis only: MuJoCo is run a second time with mesh
inertia "exact" (the signed-volume mass properties our profile uses); a row's note says when that
flips MuJoCo's verdict, and a disagreement's note gives the horizontal offset between MuJoCo's
default ("legacy") centre of mass and ours.

Run it with the reference venv's python:
    bash tests/reference/run_reference.sh test_mujoco_parity.py --atlas-bench build/atlas-bench \
        --corpus prompts/figurines.json [--report mujoco_parity.md]
If the manifest or the corpus is missing, the analytic shapes still run; the test then exits 77
unless they already failed, or unless CI=true, where a missing corpus is a failure.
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
from test_warp_parity import (PLACEMENT_TOL_M, collect_cases, file_stem, fmt, in_ci, run_ours_all,  # noqa: E402
                               write_report)

MUJOCO_SCRIPT = os.path.join(HERE, "mujoco_dso.py")
# Both sides build the same MJCF text and step the same MuJoCo version: on our placed files the angles
# agree to <= 1.5e-14 deg; on the original-file cases (vertices read in double here, in float32 by
# Assimp for ours, then printed "%.6f" into the MJCF) to <= 3.6e-5 deg. The bound is 0.1 deg on every
# mesh; a 1 % stiffer MuJoCo contact (solref time constant 0.02 -> 0.0199) moves the angles by up to
# 0.22 deg (elephant, bear_bis, lion-head beyond 0.1 deg; 11 meshes beyond 1e-3 deg). The report
# prints the largest difference seen.
MAX_ANGLE_DIFF_DEG = 0.1
THRESHOLD_DEG = 20.0  # DSO's verdict: unstable above this angle
MIN_CORPUS = 10
DEFAULT_ORIGINAL = ("cow", "pig_lowpoly")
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


def native_verdict_agrees(ours, mj):
    """Whether our native simulator's DSO angle gives MuJoCo's (Python) verdict; None when either is missing."""
    native = (ours or {}).get("dso_native_angle_deg")
    if native is None or verdict_mujoco(mj) == "error":
        return None
    return (float(native) > THRESHOLD_DEG) == bool(mj["unstable"])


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
    """Returns (status, note, angle difference or None) for one mesh; status is 'agree', 'disagree' (a
    failure) or 'diverged' (ours has no DSO angle: also a failure, no mesh is dropped)."""
    vo, vm = verdict_ours(ours), verdict_mujoco(mj)
    notes, diff = [], None
    if case["kind"] == "original":
        placement = (ours or {}).get("placement_diff_m")
        if placement is None or not placement <= PLACEMENT_TOL_M:
            notes.append(f"our placement and the reference's differ by {fmt(placement, '.3g')} m "
                         f"> {PLACEMENT_TOL_M:g} m (or in vertex count)")
    if vo == "diverged":
        status = "diverged"
        notes.append(str(ours["dso_error"]))
    elif vo == "error" or vm == "error":
        status = "disagree"
        for side, entry, v in (("ours", ours, vo), ("mujoco", mj, vm)):
            if v == "error":
                notes.append(f"{side}: {(entry or {}).get('error') or 'no result'}")
    elif (ours or {}).get("dso_engine") != "mujoco":
        status = "disagree"
        notes.append(f"our DSO angle comes from engine {ours.get('dso_engine')!r}, not mujoco")
    else:
        diff = abs(float(ours["dso_angle_deg"]) - float(mj["angle_deg"]))
        status = "agree" if vo == vm and diff <= MAX_ANGLE_DIFF_DEG and not notes else "disagree"
        if diff > MAX_ANGLE_DIFF_DEG:
            notes.append(f"angles {diff:.3f} deg apart > {MAX_ANGLE_DIFF_DEG}")
        if vo != vm:
            notes.append(f"verdicts differ ({vo} vs {vm})")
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
    return status, "; ".join(notes), diff


def n_vertices(ours, mj):
    """Vertex count after welding: MuJoCo's, else our validation's."""
    if mj and mj.get("n_vertices") is not None:
        return mj["n_vertices"]
    return ((ours or {}).get("validation") or {}).get("welded_vertices")


def native_cell(o, m):
    """Our native simulator's DSO angle and whether its verdict matches MuJoCo's (Python), for the table."""
    if o.get("dso_native_angle_deg") is None:
        return "-"
    agree = native_verdict_agrees(o, m)
    return f"{o['dso_native_angle_deg']:.2f}, {'same verdict' if agree else 'OTHER verdict' if agree is not None else '-'}"


def table(rows):
    """Renders the comparison rows as a markdown table."""
    lines = ["| id | #verts | DSO angle ours / MuJoCo (deg) | difference (deg) | tilt ours / MuJoCo (deg) "
             "| verdict ours / MuJoCo | native angle (deg), verdict (reported only) | agree |",
             "|---|---:|---|---|---|---|---|---|"]
    label = {"agree": "yes", "disagree": "NO", "diverged": "NO: ours diverged"}
    for r in rows:
        o, m = r["ours"] or {}, r["mujoco"] or {}
        n = n_vertices(o, m)
        note = (": " + " ".join(r["note"].split()).replace("|", "/")) if r["note"] else ""
        lines.append(
            f"| {r['id']} | {n if n is not None else '-'} "
            f"| {fmt(o.get('dso_angle_deg'), '.4f')} / {fmt(m.get('angle_deg'), '.4f')} "
            f"| {fmt(r['diff'], '.2e')} "
            f"| {fmt(o.get('dso_tilt_deg'), '.2f')} / {fmt(m.get('tilt_deg'), '.2f')} "
            f"| {verdict_ours(r['ours'])} / {verdict_mujoco(r['mujoco'])} "
            f"| {native_cell(o, m)} "
            f"| {label[r['status']]}{note} |")
    return "\n".join(lines)


def main(argv=None):
    """Command line entry point; returns the exit status."""
    ap = argparse.ArgumentParser(description="Parity of atlas-bench's DSO numbers with DSO's protocol in MuJoCo.")
    ap.add_argument("--atlas-bench", required=True, help="path to the atlas-bench binary")
    ap.add_argument("--corpus", help="corpus manifest (e.g. prompts/figurines.json)")
    ap.add_argument("--limit", type=int, default=None, help="corpus entries to take (default: all)")
    ap.add_argument("--original", action="append", default=None,
                    help="corpus id whose ORIGINAL file the reference loads and places itself (repeatable; "
                         "default: cow, pig_lowpoly)")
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
        original_ids = args.original if args.original is not None else list(DEFAULT_ORIGINAL)
        cases, corpus_problem = collect_cases("test_mujoco_parity", work, args.corpus, args.limit, original_ids)
        if len({file_stem(c["id"]) for c in cases}) != len(cases):
            print("test_mujoco_parity: mesh ids collide after making them file names", file=sys.stderr)
            return 2

        ours = run_ours_all("test_mujoco_parity", binary, cases, work, args.timeout,
                            evaluate_args=["--dso-engine=mujoco"])
        mujoco = run_mujoco(cases, work, args.python, args.timeout * max(1, len(cases)))
        mujoco_exact = run_mujoco(cases, work, args.python, args.timeout * max(1, len(cases)), "exact")

        rows = []
        for case in cases:
            o, m, e = ours.get(case["id"]), mujoco.get(case["id"]), mujoco_exact.get(case["id"])
            status, note, diff = compare(case, o, m, e)
            rows.append({"id": case["id"], "kind": case["kind"], "ours": o, "mujoco": m,
                         "status": status, "note": note, "diff": diff})
        agreed = [r for r in rows if r["status"] == "agree"]
        failed = [r["id"] for r in rows if r["status"] != "agree"]
        corpus_compared = sum(1 for r in agreed if r["kind"] == "corpus")
        text = table(rows)
        native = [native_verdict_agrees(r["ours"], r["mujoco"]) for r in rows]
        native_known = [a for a in native if a is not None]
        ours_versions = {(r["ours"] or {}).get("mujoco_version") for r in rows} - {None}
        mj_versions = {(r["mujoco"] or {}).get("mujoco_version") for r in rows} - {None}
        versions_ok = len(ours_versions) == 1 and ours_versions == mj_versions
        diffs = [(r["diff"], r["id"]) for r in rows if r["diff"] is not None]
        worst = max(diffs) if diffs else (None, None)
        summary = (f"agreement {len(agreed)}/{len(rows)} (required: every mesh, angles within "
                   f"{MAX_ANGLE_DIFF_DEG} deg and the same verdict); {corpus_compared} corpus meshes compared "
                   f"(required {MIN_CORPUS}); failures: {', '.join(failed) if failed else 'none'}; "
                   f"MuJoCo ours {'/'.join(sorted(ours_versions)) or '?'}, Python "
                   f"{'/'.join(sorted(mj_versions)) or '?'}{'' if versions_ok else ' (FAIL: must be one and the same)'}; "
                   f"wall time {time.perf_counter() - started:.1f} s")
        extra = [f"- largest |DSO angle ours - MuJoCo (Python)|: {fmt(worst[0], '.3e')} deg ({worst[1]}); "
                 f"tolerance {MAX_ANGLE_DIFF_DEG} deg",
                 f"- reported, not a pass condition: the native approximation (dso_native_angle_deg > "
                 f"{THRESHOLD_DEG:g} deg) gives MuJoCo's verdict on {sum(native_known)}/{len(native_known)} meshes"
                 + (f"; not on {', '.join(r['id'] for r, a in zip(rows, native) if a is False)}"
                    if not all(native_known) else "")
                 + (f"; no native angle on {', '.join(r['id'] for r, a in zip(rows, native) if a is None)}"
                    if len(native_known) < len(rows) else "")]
        print(text)
        print()
        print(summary)
        print("\n".join(extra))
        if args.report:
            write_report(args.report, "Parity: atlas-bench `dso` numbers vs DSO's stability protocol in MuJoCo",
                         "Verdict: unstable when 2·acos(w) of the final quaternion exceeds 20 deg (10 s, dt 1 ms). "
                         f"Every mesh must agree (none dropped): our MuJoCo-engine angle and the Python bindings' "
                         f"within {MAX_ANGLE_DIFF_DEG} deg, and the same verdict. "
                         "Tilt: angle between the body z axis and world z. Rows '(original file)': MuJoCo gets "
                         "the test's own placement of the original file, ours evaluates the original file. Notes "
                         "marked inertia=exact are a diagnostic MuJoCo rerun with exact mesh inertia.",
                         text, summary, corpus_problem, extra)
        enough_corpus = corpus_compared >= MIN_CORPUS or corpus_problem
        if failed or not rows or not enough_corpus or not versions_ok:
            print(f"test_mujoco_parity: FAILED: {len(agreed)}/{len(rows)} agree, "
                  f"{corpus_compared} corpus meshes compared; failures: {', '.join(failed) or 'none'}"
                  + ("" if versions_ok else f"; MuJoCo versions ours {sorted(ours_versions)}, "
                                            f"Python {sorted(mj_versions)}"), file=sys.stderr)
            return 1
        if corpus_problem and args.corpus:
            if in_ci():
                print(f"test_mujoco_parity: FAILED: CI=true and the corpus is unavailable: {corpus_problem}",
                      file=sys.stderr)
                return 1
            print("test_mujoco_parity: analytic shapes agree; corpus unavailable, reporting a skip", file=sys.stderr)
            return EXIT_SKIP
        return 0
    finally:
        if not args.workdir:
            shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
