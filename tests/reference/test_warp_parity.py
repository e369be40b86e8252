#!/usr/bin/env python3
"""Parity test: our `atlas3d` profile against Atlas3D's setup run in NVIDIA Warp 1.0.2 (CPU).

For analytic shapes (an upright box, a box tilted past its toppling angle, a cone on its apex,
a squat cylinder, an open-topped box off the file's origin) and the first corpus meshes of the
manifest, it runs
    atlas-bench place MESH --up AXIS --frame atlas3d --out placed/<id>.obj
    atlas-bench evaluate placed/<id>.obj --up +z --profile atlas3d --no-dso --json ours/<id>.json
    atlas-bench replay placed/<id>.obj --phi-x 0 --phi-y 0        (our tilt every 0.1 s)
then `warp_atlas3d.py` on all placed OBJs. Besides, for the corpus meshes named by --original
(default: cow, an OFF file with +y up, closed, with an unreferenced vertex; pig_lowpoly, -y up,
an open surface, so the file's origin decides its centroid) the reference does NOT take our
`place` output: this file reads the ORIGINAL file, turns its up axis to +z, scales it to a 1 m
largest side and places it itself (`place_reference`, plain Python written from the rules of
docs/protocol.md, not from our code),
Warp runs that, and ours evaluates the original file (`evaluate FILE --up AXIS --extent 1`), so a
loading, orientation or --extent bug cannot hide by affecting both sides.

It prints a markdown table and fails unless, on every mesh,
  * Warp is version 1.0.2 (recorded in the report);
  * neither side diverged, except a run our own integration guard flags (error kind
    integration_unstable) that Warp's state also diverged on;
  * both sides give the same verdict ("stands": TRD <= 0.1, else "falls");
  * the tilts at t = 0.1, 0.2 and 0.3 s agree within TILT_ABS_TOL_DEG + TILT_REL_TOL * tilt
    (falling meshes too: their trajectories are compared up to where chaos takes over);
  * for the meshes that stand, the TRDs agree within TRD_ABS_TOL (TRD < TRD_STILL) or
    TRD_REL_TOL * TRD, and the final up axes within MAX_UP_DEG;
  * for an original-file case, our `place` output and this file's placement hold the same vertices
    within PLACEMENT_TOL_M.
The report gives the largest differences observed against each tolerance.

Run it with the reference venv's python (scripts/setup_reference.sh prints its path):
    <venv>/bin/python tests/reference/test_warp_parity.py --atlas-bench build/atlas-bench \
        --corpus prompts/figurines.json [--report parity.md]
The corpus manifest lists {"id", "prompt", "path", "up"} entries, "path" relative to the corpus
folder "${ATLAS_BENCH_CACHE:-$HOME/.cache/atlas-bench}/cgal". If the manifest or the corpus is
missing, the analytic shapes still run; the test then exits 77 (ctest: SKIP_RETURN_CODE 77)
unless they already failed, or unless CI=true, where a missing corpus is a failure.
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
WARP_VERSION = "1.0.2"  # the Warp Atlas3D's authors ran; any other version fails the test
EXIT_SKIP = 77
# Tolerances. Warp integrates in float32, ours in double; everything else (scene, contact law,
# integrator, step) is the same, so the sides differ by float32 rounding carried through 2000 steps.
# Each bound below is the largest difference observed on this test's 19 meshes (the analytic shapes,
# the first 12 corpus meshes and the original-file cases; warp_parity.md lists them) times a safety
# factor of at least 3, kept as abs + rel parts where the observed differences grow with the value.
#   TRD of a standing mesh, in two regimes (max of the two sides' TRD below/above TRD_STILL):
#   * a body that barely leans (TRD < 1e-3, a mean lean under 0.06 deg: box-upright, cylinder-squat,
#     camel, open-box-off-origin, all <= 7e-4) has a TRD the size of its lean, which Warp's float32
#     contacts set at an absolute level: cylinder-squat leans 8.7e-6 rad in Warp, 0 in ours (dTRD
#     8.6e-6), camel 2.75e-6, the others <= 6e-8. Bound 3e-5: 3.5x on cylinder-squat.
#   * a body that rocks into a lean (TRD 4.8e-3 .. 0.091: triceratops, cow, homer, bull, armadillo,
#     pig_lowpoly) differs relatively: <= 1.25e-4 of its TRD (bull, 1.14e-5 at 0.091; homer 7.8e-5,
#     armadillo 5.4e-5, the others <= 2.4e-5). Bound 4e-4 TRD: 3.2x on bull, 5x on homer.
#   One abs + rel bound (3e-5 + 3e-4 TRD, 3.5x on every row) would let a 1 % change of ke through:
#   it moves these TRDs by ~1e-5 (2.2e-3 of homer's, triceratops', armadillo's TRD), the size of
#   cylinder-squat's float32 offset. The old bound, 0.01, let camel (TRD 8.5e-5) be 100x off.
TRD_STILL = 1e-3
TRD_ABS_TOL = 3e-5
TRD_REL_TOL = 4e-4
#   Final up axis of a standing mesh: observed <= 0.0022 deg (camel, whose 0.005 deg lean makes the
#   lean's direction the noisiest), <= 0.0005 deg on the others: 0.01 deg (was 1 deg).
MAX_UP_DEG = 0.01
#   Tilt at t = 0.1, 0.2, 0.3 s (falling meshes too, before their motion turns chaotic; a falling
#   mesh's final state is compared through its verdict only; ours is printed to 1e-4 deg): observed
#   <= 8e-4 deg on samples below 1 deg (homer at 0.1 s), growing with the tilt: 1.4e-3 at 2.3 deg
#   (elephant 0.1 s), 4.8e-3 at 14.5 deg (diplodocus 0.3 s). 3e-3 deg + 1e-3 tilt leaves >= 3.6x
#   on every sample (largest ratio 0.27: diplodocus 0.3 s, elephant 0.1 s).
TILT_TIMES = (0.1, 0.2, 0.3)
TILT_ABS_TOL_DEG = 3e-3
TILT_REL_TOL = 1e-3
#   Placement of an original file (ours reads OFF through Assimp in float32): observed <= 2.6e-8 m on
#   a mesh scaled to 1 m; float32 rounding of coordinates below 1 m is <= 6e-8 m: 2e-7 m.
PLACEMENT_TOL_M = 2e-7
DEFAULT_ORIGINAL = ("cow", "pig_lowpoly")  # +y up, closed, 1 unreferenced vertex; -y up, open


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

def in_ci():
    """True under CI=true, where a missing corpus is a failure rather than a skip."""
    return os.environ.get("CI", "").strip().lower() == "true"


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


def entry_path(entry):
    """The absolute path of a manifest entry's mesh."""
    return entry["path"] if os.path.isabs(entry["path"]) else os.path.join(corpus_dir(), entry["path"])


def corpus_cases(manifest_path, limit, original_ids=()):
    """Returns (cases, problem): the first `limit` corpus entries as cases, then one "original" case per id of
    `original_ids`, or no cases and the reason they are unavailable."""
    if not os.path.isfile(manifest_path):
        return [], f"corpus manifest {manifest_path} does not exist"
    with open(manifest_path, "r", encoding="utf-8") as fh:
        doc = json.load(fh)
    all_entries = manifest_entries(doc)
    entries = all_entries[:limit]
    extent = doc.get("normalize_extent") if isinstance(doc, dict) else None
    place_args = [f"--extent={extent}"] if extent else []
    cases, missing = [], []
    for entry in entries:
        path = entry_path(entry)
        if not os.path.isfile(path):
            missing.append(path)
        cases.append({"id": str(entry["id"]), "source": path, "up": entry.get("up", "+z"), "kind": "corpus",
                      "place_args": place_args})
    by_id = {str(e["id"]): e for e in all_entries}
    for mesh_id in original_ids:
        if mesh_id not in by_id:
            return [], f"--original {mesh_id}: no such id in {manifest_path}"
        entry = by_id[mesh_id]
        path = entry_path(entry)
        if not os.path.isfile(path):
            missing.append(path)
        cases.append({"id": f"{mesh_id} (original file)", "source": path, "up": entry.get("up", "+z"),
                      "kind": "original", "extent": float(extent) if extent else 0.0})
    if missing:
        return [], f"{len(missing)} corpus meshes missing (first: {missing[0]}); run scripts/setup.sh"
    return cases, None


# ---------------------------------------------------------------- the original file, placed here

def read_off(path):
    """Reads an OFF file (CGAL writes '#' comments anywhere): returns (V, F), F fan-triangulated, 0-based.

    Only the vertices some face uses are kept, and vertices at the same position are merged (first
    occurrence kept), since a mesh loader that builds its vertices from the faces' corners has no
    others; the mean of the vertices, which the placement uses, is taken over these."""
    lines = []
    with open(path, "r", encoding="utf-8", errors="replace") as fh:
        for raw in fh:
            words = raw.split("#", 1)[0].split()
            if words:
                lines.append(words)
    if not lines or not lines[0][0].endswith("OFF"):
        raise ValueError(f"{path}: not an OFF file")
    header = lines[0][1:]
    nxt = 1
    if not header:
        header, nxt = lines[1], 2
    nv, nf = int(header[0]), int(header[1])
    V = [[float(w) for w in lines[nxt + i][:3]] for i in range(nv)]
    F = []
    for words in lines[nxt + nv:nxt + nv + nf]:
        k = int(words[0])
        idx = [int(w) for w in words[1:1 + k]]
        F.extend([idx[0], idx[j], idx[j + 1]] for j in range(1, k - 1))
    if len(F) == 0:
        raise ValueError(f"{path}: no faces")
    slot, first, remap = {}, [], {}
    for f in F:
        for i in f:
            if i not in remap:
                key = tuple(V[i])
                if key not in slot:
                    slot[key] = len(first)
                    first.append(list(V[i]))
                remap[i] = slot[key]
    return first, [[remap[i] for i in f] for f in F]


def rotation_to_z(up):
    """The rotation taking the axis `up` ("+x", "-y", ...) to +z: the smallest one, about up x z
    (Rodrigues' formula, exact for the coordinate axes); a half turn about x for -z."""
    sign = -1.0 if up.startswith("-") else 1.0
    axis = up.lstrip("+-").lower()
    if axis not in ("x", "y", "z"):
        raise ValueError(f"up axis '{up}' is not one of +x, -x, +y, -y, +z, -z")
    u = [sign if axis == name else 0.0 for name in ("x", "y", "z")]
    c = u[2]  # u . z
    k = [u[1], -u[0], 0.0]  # u x z
    s = math.hypot(k[0], k[1])
    if s == 0.0:
        return [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]] if c > 0 else \
            [[1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, -1.0]]
    k = [x / s for x in k]
    K = [[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]]
    K2 = [[sum(K[i][m] * K[m][j] for m in range(3)) for j in range(3)] for i in range(3)]
    return [[(1.0 if i == j else 0.0) + s * K[i][j] + (1.0 - c) * K2[i][j] for j in range(3)] for i in range(3)]


def is_closed(F):
    """True when every undirected edge is shared by at least two faces (no boundary loop)."""
    count = {}
    for a, b, c in F:
        for e in ((a, b), (b, c), (c, a)):
            key = (min(e), max(e))
            count[key] = count.get(key, 0) + 1
    return all(n >= 2 for n in count.values())


def place_reference(path, up, extent):
    """The original file as the atlas3d frame has it (docs/protocol.md §1.3 and §2.3), from the rules alone: `up` turned to +z,
    scaled so the largest bounding-box side is `extent` m (0: kept), then moved so the lowest vertex is on
    z = 0 and the point Atlas3D's centroid is taken about is over the origin: the vertex mean for a closed
    surface (where that point does not matter), the file's origin for an open one. Returns (V, F)."""
    V, F = read_off(path)
    V = apply(rotation_to_z(up), V)
    if extent > 0:
        side = max(max(v[i] for v in V) - min(v[i] for v in V) for i in range(3))
        if not side > 0:
            raise ValueError(f"{path}: zero size")
        V = [[x * (extent / side) for x in v] for v in V]
    cx, cy = (sum(v[0] for v in V) / len(V), sum(v[1] for v in V) / len(V)) if is_closed(F) else (0.0, 0.0)
    z0 = min(v[2] for v in V)
    return [[v[0] - cx, v[1] - cy, v[2] - z0] for v in V], F


def read_obj_vertices(path):
    """The `v` lines of an OBJ file."""
    with open(path, "r", encoding="utf-8") as fh:
        return [[float(w) for w in line.split()[1:4]] for line in fh if line.startswith("v ")]


def vertex_set_distance(A, B):
    """Largest coordinate difference between two vertex lists compared as sorted sets (inf if their sizes differ)."""
    if len(A) != len(B):
        return math.inf
    return max((abs(x - y) for a, b in zip(sorted(A), sorted(B)) for x, y in zip(a, b)), default=0.0)


# ---------------------------------------------------------------- running both sides

def file_stem(mesh_id):
    """A file-name-safe version of a mesh id."""
    return re.sub(r"[^A-Za-z0-9._-]+", "_", mesh_id) or "mesh"


def run(cmd, timeout, capture=False):
    """Runs cmd; returns None on success, else an error message with the tail of its output.
    With capture, returns (error or None, stdout)."""
    try:
        proc = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        err, out = f"timed out after {timeout} s: {' '.join(cmd)}", ""
    except OSError as exc:
        err, out = f"cannot run {cmd[0]}: {exc}", ""
    else:
        out, err = proc.stdout, None
        if proc.returncode != 0:
            tail = (proc.stderr or proc.stdout or "").strip().splitlines()[-3:]
            err = f"exit {proc.returncode}" + (f": {' / '.join(tail)}" if tail else "")
    return (err, out) if capture else err


def replay_tilts(binary, mesh, args, timeout):
    """Our tilt (deg) every 0.1 s of the unperturbed drop, from `atlas-bench replay --phi-x 0 --phi-y 0`:
    returns ({t: tilt}, error or None)."""
    err, out = run([binary, "replay", mesh, "--phi-x=0", "--phi-y=0", "--profile=atlas3d"] + list(args), timeout,
                   capture=True)
    if err:
        return {}, f"replay: {err}"
    tilts = {}
    for line in out.splitlines():
        words = line.split()
        if len(words) == 3 and re.fullmatch(r"\d+\.\d+", words[0]):
            tilts[round(float(words[0]), 6)] = float(words[2])
    return tilts, None


def run_ours(binary, case, work, timeout, place_args=(), evaluate_args=(), tilts=False):
    """Places and evaluates one case with atlas-bench; sets case["placed"] (what the reference gets) and returns
    our result entry (with "replay_tilts" when `tilts`, and "placement_diff_m" for an original-file case)."""
    stem = file_stem(case["id"])
    placed = os.path.join(work, "placed", stem + ".obj")
    ours_json = os.path.join(work, "ours", stem + ".json")
    # The atlas3d frame: the centroid's point at the origin, as Warp (Atlas3D's code) takes it.
    if case["kind"] == "original":
        place_args = list(place_args) + [f"--extent={case['extent']!r}"]
    err = run([binary, "place", case["source"], f"--up={case['up']}", "--frame=atlas3d", "--out", placed]
              + list(place_args), timeout)
    if err:
        return {"error": f"place: {err}"}
    extra = {}
    if case["kind"] == "original":
        # The reference gets this file's own placement of the original; ours reads the original itself.
        try:
            V, F = place_reference(case["source"], case["up"], case["extent"])
        except (OSError, ValueError, IndexError) as exc:
            return {"error": f"reference placement: {exc}"}
        reference = os.path.join(work, "placed", stem + ".reference.obj")
        write_obj(reference, V, F)
        extra["placement_diff_m"] = vertex_set_distance(V, read_obj_vertices(placed))
        case["placed"] = reference
        mesh, mesh_args = case["source"], [f"--up={case['up']}", f"--extent={case['extent']!r}"]
    else:
        case["placed"] = placed
        mesh, mesh_args = placed, ["--up=+z"]
    # The authors' step as Warp runs it: no stable-step fallback (a body Warp diverges on stays flagged).
    err = run([binary, "evaluate", mesh, "--profile", "atlas3d", "--no-dt-fallback", "--json", ours_json] + mesh_args
              + list(evaluate_args), timeout)
    # Exit 1 is "evaluated, and the record says what failed" (e.g. integration_unstable): read it.
    if err and not (err.startswith("exit 1") and os.path.exists(ours_json)):
        return {"error": f"evaluate: {err}", **extra}
    try:
        with open(ours_json, "r", encoding="utf-8") as fh:
            doc = json.load(fh)
        record = doc["meshes"][0]
        record.setdefault("mujoco_version", doc.get("mujoco_version"))
    except (OSError, ValueError, KeyError, IndexError) as exc:
        return {"error": f"evaluate wrote no readable result: {exc}", **extra}
    record.update(extra)
    if tilts and record.get("error_kind") != "integration_unstable":
        record["replay_tilts"], record["replay_error"] = replay_tilts(binary, mesh, mesh_args, timeout)
    return record


def run_warp(cases, work, python, dt, T, timeout):
    """Runs warp_atlas3d.py on every placed mesh; returns ({id: warp entry}, Warp's version or None)."""
    placed = [c for c in cases if c.get("placed")]
    if not placed:
        return {}, None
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
        return {c["id"]: {"error": failure} for c in placed}, None
    with open(out, "r", encoding="utf-8") as fh:
        doc = json.load(fh)
    return {m["id"]: m for m in doc["meshes"]}, doc.get("warp_version")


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


def trd_tolerance(trd_ours, trd_warp):
    """Allowed |TRD ours - TRD warp| on a standing mesh, float32 (Warp) against double (ours): absolute
    for a body that barely leans (TRD < TRD_STILL), relative for one that rocks."""
    trd = max(abs(trd_ours), abs(trd_warp))
    return TRD_ABS_TOL if trd < TRD_STILL else TRD_REL_TOL * trd


def trd_rule():
    """The TRD tolerance in words, for notes and the report."""
    return f"{TRD_ABS_TOL:g} below TRD {TRD_STILL:g}, else {TRD_REL_TOL:g} TRD"


def tilt_tolerance(tilt_ours, tilt_warp):
    """Allowed |tilt ours - tilt warp| (deg) at one of TILT_TIMES."""
    return TILT_ABS_TOL_DEG + TILT_REL_TOL * max(abs(tilt_ours), abs(tilt_warp))


def warp_tilt_at(warp, t):
    """Warp's tilt (deg) at the sample time t, or None."""
    samples, step = warp.get("tilt_samples_deg"), warp.get("sample_dt")
    if not samples or not step:
        return None
    k = int(round(t / step))
    return float(samples[k - 1]) if 1 <= k <= len(samples) and abs(k * step - t) < 1e-9 else None


def compare(case, ours, warp):
    """Applies the parity criteria to one mesh; returns (ok, note, measured) with measured the differences
    (keys trd_diff, trd_tol, up_diff, tilt_diff {t: deg}, placement) that went into the verdict."""
    ok, problems, notes, measured = True, [], [], {}
    placement = (ours or {}).get("placement_diff_m")
    if case["kind"] == "original":
        measured["placement"] = placement
        if placement is None or not placement <= PLACEMENT_TOL_M:
            problems.append(f"our placement and the reference's differ by {fmt(placement, '.3g')} m "
                            f"> {PLACEMENT_TOL_M:g} m (or in vertex count)")
        else:
            notes.append(f"placement {placement:.1e} m")
    ours_unstable = bool(ours) and ours.get("error_kind") == "integration_unstable"
    warp_diverged = bool(warp) and bool(warp.get("diverged"))
    if ours_unstable and warp_diverged:
        return (not problems), "; ".join(problems or ["both unstable: ours flags integration_unstable, "
                                                      "Warp's state diverged"]), measured
    if warp_diverged:
        problems.append(f"warp diverged ({warp.get('warning') or 'COM climbed'}) but ours did not")
    if ours_unstable:
        problems.append(f"ours flags integration_unstable ({ours.get('error')}) but Warp did not diverge")
    vo, vw = verdict(ours), verdict(warp)
    if not (ours_unstable or warp_diverged) and (vo == "error" or vw == "error"):
        # Both reject it: our evaluate refused the placed file and so did Warp (which therefore ran);
        # a mesh our `place` already failed on never reaches Warp and is a failure.
        if vo == vw == "error" and case["kind"] == "corpus" and warp is not None and case.get("placed"):
            return True, "both reject the mesh", measured
        problems += [f"{side}: {failure_reason(e)}" for side, e, v in
                     (("ours", ours, vo), ("warp", warp, vw)) if v == "error"]
    if ours_unstable or warp_diverged or vo == "error" or vw == "error":
        return False, "; ".join(problems), measured
    if vo != vw:
        problems.append(f"verdicts differ ({vo} vs {vw})")
    # The trajectory before chaos takes over: both sides' tilts at TILT_TIMES.
    tilt_diff = {}
    for t in TILT_TIMES:
        to, tw = (ours.get("replay_tilts") or {}).get(round(t, 6)), warp_tilt_at(warp, t)
        if to is None or tw is None:
            problems.append(f"no tilt at t = {t} s ({ours.get('replay_error') or 'ours' if to is None else 'warp'})")
            continue
        tilt_diff[t] = abs(to - tw)
        tol = tilt_tolerance(to, tw)
        if tilt_diff[t] > tol:
            problems.append(f"tilt at t = {t} s {to:.4f} vs {tw:.4f} deg, {tilt_diff[t]:.4f} > {tol:.4f}")
        measured.setdefault("tilt_ratio", {})[t] = tilt_diff[t] / tol
    measured["tilt_diff"] = tilt_diff
    if tilt_diff:
        notes.append("dtilt(0.1/0.2/0.3 s) " + "/".join(f"{tilt_diff.get(t, math.nan):.1e}" for t in TILT_TIMES))
    if vo == vw == "stands":
        up_diff = angle_deg(ours["final_up"], warp["final_up"])
        trd_o, trd_w = float(ours["trd"]), float(warp["trd"])
        trd_diff, tol = abs(trd_o - trd_w), trd_tolerance(trd_o, trd_w)
        measured.update(trd_diff=trd_diff, trd_tol=tol, trd_ratio=trd_diff / tol, up_diff=up_diff)
        if up_diff > MAX_UP_DEG:
            problems.append(f"final up axes {up_diff:.4f} deg apart > {MAX_UP_DEG}")
        if trd_diff > tol:
            problems.append(f"dTRD {trd_diff:.3e} > {tol:.3e} ({trd_rule()})")
        notes.insert(0, f"up {up_diff:.4f} deg, dTRD {trd_diff:.2e} (tol {tol:.1e})")
    return (not problems), "; ".join(problems or notes), measured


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
    lines = ["| id | #verts | mass ours / warp (kg) | TRD ours / warp | tilt at 0.1 / 0.2 / 0.3 s ours ; warp (deg) "
             "| final tilt ours / warp (deg) | verdict ours / warp | parity |",
             "|---|---:|---|---|---|---|---|---|"]
    for r in rows:
        o, w = r["ours"] or {}, r["warp"] or {}
        n = w.get("n_vertices") or o.get("n_vertices")
        tilts_o = "/".join(fmt((o.get("replay_tilts") or {}).get(round(t, 6)), ".4f") for t in TILT_TIMES)
        tilts_w = "/".join(fmt(warp_tilt_at(w, t), ".4f") for t in TILT_TIMES)
        lines.append(
            f"| {r['id']} | {n if n is not None else '-'} "
            f"| {fmt(o.get('mass'), '.6g')} / {fmt(w.get('mass'), '.6g')} "
            f"| {fmt(o.get('trd'), '.6f')} / {fmt(w.get('trd'), '.6f')} "
            f"| {tilts_o} ; {tilts_w} "
            f"| {fmt(o.get('final_tilt_deg'), '.3f')} / {fmt(w.get('final_tilt_deg'), '.3f')} "
            f"| {verdict(r['ours'])} / {verdict(r['warp'])} "
            f"| {'ok' if r['ok'] else 'FAIL'}{': ' + r['note'].replace('|', '/') if r['note'] else ''} |")
    return "\n".join(lines)


def largest(rows, key, sub=None):
    """(value, id) of the largest measured[key] (or measured[key][sub]) over rows, or (None, None)."""
    best = (None, None)
    for r in rows:
        v = r["measured"].get(key)
        if isinstance(v, dict):
            v = v.get(sub)
        if v is not None and (best[0] is None or v > best[0]):
            best = (v, r["id"])
    return best


def observed_lines(rows):
    """The largest differences observed, each against its tolerance, as report lines."""
    lines = []
    d, at = largest(rows, "trd_diff")
    if d is not None:
        ratio, rat = largest(rows, "trd_ratio")
        lines.append(f"- standing meshes, |TRD ours - TRD warp|: max {d:.3e} ({at}); largest diff/tolerance ratio "
                     f"{ratio:.3f} ({rat}; tolerance {trd_rule()})")
    d, at = largest(rows, "up_diff")
    if d is not None:
        lines.append(f"- standing meshes, final up axes: max {d:.4f} deg apart ({at}); tolerance {MAX_UP_DEG} deg")
    for t in TILT_TIMES:
        d, at = largest(rows, "tilt_diff", t)
        q, qat = largest(rows, "tilt_ratio", t)
        if d is not None:
            lines.append(f"- |tilt ours - tilt warp| at t = {t} s: max {d:.4f} deg ({at}); largest diff/tolerance "
                         f"ratio {q:.3f} ({qat}; tolerance {TILT_ABS_TOL_DEG:g} deg + {TILT_REL_TOL:g} tilt)")
    d, at = largest(rows, "placement")
    if d is not None:
        lines.append(f"- original file: our placement vs the reference's, max vertex difference {d:.2e} m ({at}); "
                     f"tolerance {PLACEMENT_TOL_M:g} m")
    return lines


def collect_cases(tag, work, corpus, limit, original_ids=()):
    """Makes the work folders; returns the analytic and corpus cases and why the corpus was skipped (or None)."""
    for sub in ("shapes", "placed", "ours"):
        os.makedirs(os.path.join(work, sub), exist_ok=True)
    cases = analytic_cases(os.path.join(work, "shapes"))
    corpus_list, problem = ([], "no --corpus given") if not corpus else corpus_cases(corpus, limit, original_ids)
    if problem:
        print(f"{tag}: corpus {'MISSING (a failure under CI=true)' if in_ci() else 'skipped'}: {problem}",
              file=sys.stderr)
    return cases + corpus_list, problem


def run_ours_all(tag, binary, cases, work, timeout, corpus_place_args=(), evaluate_args=(), tilts=False):
    """Runs `atlas-bench place` and `evaluate` on every case with progress on stderr; returns {id: record}."""
    ours = {}
    for i, case in enumerate(cases, 1):
        print(f"{tag}: [{i}/{len(cases)}] atlas-bench place + evaluate {case['id']}", file=sys.stderr, flush=True)
        place_args = case.get("place_args", []) + (list(corpus_place_args) if case["kind"] == "corpus" else [])
        ours[case["id"]] = run_ours(binary, case, work, timeout, place_args, evaluate_args, tilts)
    return ours


def write_report(path, title, preamble, text, summary, corpus_problem, extra_lines=()):
    """Writes the markdown report: title, what the verdict means, the table, the summary line, extra lines."""
    with open(path, "w", encoding="utf-8") as fh:
        fh.write(f"# {title}\n\n{preamble}\n\n")
        fh.write(text + "\n\n" + summary + "\n")
        if extra_lines:
            fh.write("\n" + "\n".join(extra_lines) + "\n")
        if corpus_problem:
            fh.write(f"\nCorpus {'MISSING (CI=true: a failure)' if in_ci() else 'skipped'}: {corpus_problem}\n")


def main(argv=None):
    """Command line entry point; returns the exit status."""
    ap = argparse.ArgumentParser(description="Parity of atlas-bench's atlas3d profile with Warp 1.0.2.")
    ap.add_argument("--atlas-bench", required=True, help="path to the atlas-bench binary")
    ap.add_argument("--corpus", help="corpus manifest (e.g. prompts/figurines.json)")
    ap.add_argument("--limit", type=int, default=12, help="corpus entries to take (default 12)")
    ap.add_argument("--original", action="append", default=None,
                    help="corpus id whose ORIGINAL file the reference loads and places itself (repeatable; "
                         "default: cow)")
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
    original_ids = args.original if args.original is not None else list(DEFAULT_ORIGINAL)

    binary = os.path.abspath(args.atlas_bench)
    if not os.access(binary, os.X_OK):
        print(f"test_warp_parity: {binary} is not an executable", file=sys.stderr)
        return 2
    work = os.path.abspath(args.workdir) if args.workdir else tempfile.mkdtemp(prefix="warp-parity-")
    try:
        cases, corpus_problem = collect_cases("test_warp_parity", work, args.corpus, args.limit, original_ids)
        ours = run_ours_all("test_warp_parity", binary, cases, work, args.timeout, args.corpus_place_arg,
                            evaluate_args=["--no-dso"], tilts=True)
        warp, version = run_warp(cases, work, args.python, args.dt, args.T, args.timeout * max(1, len(cases)))

        rows = []
        for case in cases:
            o, w = ours.get(case["id"]), warp.get(case["id"])
            ok, note, measured = compare(case, o, w)
            rows.append({"id": case["id"], "ours": o, "warp": w, "ok": ok, "note": note, "measured": measured})
        text = table(rows)
        failed = [r["id"] for r in rows if not r["ok"]]
        version_ok = version == WARP_VERSION
        summary = (f"{len(rows) - len(failed)} passed, {len(failed)} failed; Warp version {version or 'unknown'} "
                   f"({'as required' if version_ok else f'FAIL: required {WARP_VERSION}'})")
        observed = ["Largest differences observed:"] + observed_lines(rows)
        print(text)
        print()
        print(summary)
        print("\n".join(observed))
        if args.report:
            write_report(args.report, f"Parity: atlas-bench `atlas3d` profile vs Warp {WARP_VERSION} (CPU)",
                         f"Verdict: stands when TRD <= {STAND_TRD}. Every mesh: same verdict, no divergence on "
                         f"one side only (both diverging passes only when ours flags integration_unstable), "
                         f"tilts at t = {', '.join(str(t) for t in TILT_TIMES)} s within {TILT_ABS_TOL_DEG:g} deg + "
                         f"{TILT_REL_TOL:g} tilt. "
                         f"Standing meshes: TRD within {trd_rule()}, final up axes "
                         f"within {MAX_UP_DEG} deg. Rows '(original file)': Warp runs this test's own "
                         f"placement of the original file, ours evaluates the original file; the placements "
                         f"must hold the same vertices within {PLACEMENT_TOL_M:g} m.",
                         text, summary, corpus_problem, observed)
        if failed or not version_ok:
            print(f"test_warp_parity: FAILED: {', '.join(failed) or 'no row'}"
                  + ("" if version_ok else f"; Warp version {version}, required {WARP_VERSION}"), file=sys.stderr)
            return 1
        if corpus_problem and args.corpus:
            if in_ci():
                print(f"test_warp_parity: FAILED: CI=true and the corpus is unavailable: {corpus_problem}",
                      file=sys.stderr)
                return 1
            print("test_warp_parity: analytic shapes agree; corpus unavailable, reporting a skip",
                  file=sys.stderr)
            return EXIT_SKIP
        return 0
    finally:
        if not args.workdir:
            shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
