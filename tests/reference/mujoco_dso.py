#!/usr/bin/env python3
"""DSO's stability protocol (RuiningLi/dso `evaluation/evaluate_stability.py`, docs/protocol.md §3.4) in MuJoCo.

Per mesh: weld duplicate vertices, centre on the vertex mean, scale so the largest absolute
coordinate is 0.5, move the lowest vertex to z = 0; one free body carrying the mesh as a mesh geom
(MuJoCo collides it through its convex hull) on a ground plane; step 10 s at dt = 1 ms; score =
2·acos(w) of the final quaternion in degrees (yaw included), "unstable" when > 20°. The folded
tilt (angle between the body z axis and world z) is reported next to it.

Settings taken from DSO's script:
  * normalisation order and constants above (its trimesh load + `merge_vertices` welds duplicate
    positions; we weld positions equal to 8 decimals and drop unreferenced vertices, as trimesh does);
  * the MJCF: the mesh written inline (`vertex`/`face` attributes, vertices printed "%.6f",
    scale "1 1 1"), `<body pos="0 0 0">` with `<joint type="free"/>` and a bare
    `<geom type="mesh"/>`, ground `<geom type="plane" pos="0 0 0" size="0 0 1"/>`;
  * `model.opt.timestep = 0.001`, the loop `while data.time < 10.0: mj_step` (10001 steps, as
    the summed time step lands just below 10.0), the score
    2·arccos(w) of the normalised `qpos[3:7]` and the 20° threshold.
MuJoCo defaults (DSO sets none of them and does not pin mujoco; values read from the model
compiled by mujoco 4.0.1): density 1000,
friction "1 0.005 0.0001", condim 3, solref "0.02 1", solimp "0.9 0.95 0.001 0.5 2", margin 0,
gravity (0, 0, -9.81), Euler integrator, Newton solver, pyramidal cone, mesh inertia "legacy"
(`--mesh-inertia` overrides it for diagnosis only), maxhullvert -1 (full hull).
Not reproduced: DSO's 5 s wall-clock SIGALRM timeout (a run slower than that scores None there);
each result records its wall time and `over_dso_timeout`.

Input : OBJ paths (id = file stem) and/or --in meshes.json = {"meshes": [{"id", "obj"}]}.
Output: --out FILE, {id: {angle_deg, tilt_deg, unstable, ...}} (an entry with "error" on failure);
        "com"/"mass" are MuJoCo's, in the normalised frame, "normalisation" maps the input into it.
"""

import argparse
import json
import math
import multiprocessing
import os
import sys
import time

import numpy as np

DURATION = 10.0  # s, DSO's `duration`
TIMESTEP = 1e-3  # s, DSO's `model.opt.timestep`
THRESHOLD_DEG = 20.0  # DSO's `--stable_threshold`
DSO_TIMEOUT_S = 5.0  # DSO's wall-clock limit per simulation (reported, not enforced)


def read_obj(path):
    """Reads the `v` and `f` lines of an OBJ; returns V (n x 3 float64) and F (m x 3 int, fan-triangulated)."""
    V, F = [], []
    with open(path, "r", encoding="utf-8", errors="replace") as fh:
        for line in fh:
            parts = line.split()
            if not parts:
                continue
            if parts[0] == "v":
                V.append([float(t) for t in parts[1:4]])
            elif parts[0] == "f":
                idx = [int(t.split("/")[0]) for t in parts[1:]]
                idx = [i - 1 if i > 0 else len(V) + i for i in idx]
                F.extend([idx[0], idx[k], idx[k + 1]] for k in range(1, len(idx) - 1))
    V = np.asarray(V, dtype=np.float64).reshape(-1, 3)
    F = np.asarray(F, dtype=np.int64).reshape(-1, 3)
    if len(V) == 0 or len(F) == 0:
        raise ValueError(f"{path}: no vertices or no faces")
    if F.min() < 0 or F.max() >= len(V):
        raise ValueError(f"{path}: face index out of range")
    return V, F


def weld(V, F):
    """Drops unreferenced vertices and merges vertices equal to 8 decimals (what trimesh's loading does)."""
    used = np.unique(F)
    keys = np.round(V[used], 8)
    _, first, inverse = np.unique(keys, axis=0, return_index=True, return_inverse=True)
    remap = np.empty(len(V), dtype=np.int64)
    remap[used] = inverse.reshape(-1)
    return V[used][first], remap[F]


def dso_normalise(V):
    """Centres V on its vertex mean, scales max |coord| to 0.5, lowest vertex to z = 0; returns (V, mean, scale, dz)."""
    mean = V.mean(axis=0)
    V = V - mean
    extent = np.abs(V).max()
    scale = 0.5 / extent if extent > 0 else 1.0
    V = V * scale
    dz = -V[:, 2].min()
    V[:, 2] += dz
    return V, mean, scale, dz


def model_xml(V, F, mesh_inertia=None):
    """MJCF text of DSO's scene: inline mesh asset, free body at the origin, ground plane."""
    verts = "  ".join("%.6f %.6f %.6f" % tuple(v) for v in V)
    faces = "  ".join("%d %d %d" % tuple(f) for f in F)
    inertia = f' inertia="{mesh_inertia}"' if mesh_inertia else ""
    return (
        '<mujoco model="dso_stability">\n'
        f'  <asset><mesh name="m" scale="1 1 1"{inertia} vertex="{verts}" face="{faces}"/></asset>\n'
        "  <worldbody>\n"
        '    <geom name="ground" type="plane" pos="0 0 0" size="0 0 1"/>\n'
        '    <body name="obj" pos="0 0 0"><joint type="free"/><geom type="mesh" mesh="m"/></body>\n'
        "  </worldbody>\n"
        "</mujoco>\n"
    )


def angles_of_quat(q):
    """Returns (2·acos(w) in degrees, tilt of the body z axis from world z in degrees) for q = (w, x, y, z)."""
    w, x, y, z = np.asarray(q, dtype=np.float64) / np.linalg.norm(q)
    angle = math.degrees(2.0 * math.acos(max(-1.0, min(1.0, w))))
    up_z = 1.0 - 2.0 * (x * x + y * y)  # z component of R(q) e_z
    tilt = math.degrees(math.acos(max(-1.0, min(1.0, up_z))))
    return angle, tilt


def run_mesh(path, mesh_inertia=None):
    """Runs the protocol on one OBJ; returns its result dict (raises on a broken mesh or a NaN state)."""
    import mujoco

    V, F = read_obj(path)
    n_file = len(V)
    V, F = weld(V, F)
    V, mean, scale, dz = dso_normalise(V)
    model = mujoco.MjModel.from_xml_string(model_xml(V, F, mesh_inertia))
    data = mujoco.MjData(model)
    model.opt.timestep = TIMESTEP
    start = time.perf_counter()
    steps = 0
    max_contacts = 0
    while data.time < DURATION:
        mujoco.mj_step(model, data)
        steps += 1
        max_contacts = max(max_contacts, int(data.ncon))
    seconds = time.perf_counter() - start
    q = np.array(data.qpos[3:7])
    if not np.all(np.isfinite(data.qpos)):
        raise FloatingPointError("MuJoCo state became non-finite")
    angle, tilt = angles_of_quat(q)
    warnings = {mujoco.mjtWarning(i).name: int(w.number) for i, w in enumerate(data.warning) if w.number}
    return {
        "angle_deg": angle,
        "tilt_deg": tilt,
        "unstable": bool(angle > THRESHOLD_DEG),
        "n_vertices_file": n_file,
        "n_vertices": int(len(V)),
        "hull_vertices": int(model.mesh_graph[model.mesh_graphadr[0]]) if model.mesh_graphadr[0] >= 0 else None,
        "normalisation": {"mean": [float(c) for c in mean], "scale": float(scale), "dz": float(dz)},
        "mass": float(model.body_mass[1]),
        "com": [float(c) for c in model.body_ipos[1]],
        "final_quat": [float(c) for c in q],
        "final_pos": [float(c) for c in data.qpos[0:3]],
        "steps": steps,
        "max_contacts": max_contacts,
        "seconds": seconds,
        "over_dso_timeout": bool(seconds > DSO_TIMEOUT_S),
        "mujoco_warnings": warnings,
        "mujoco_version": mujoco.__version__,
        "error": None,
    }


def _worker(job):
    """Pool worker: runs one (id, path, mesh_inertia) job and turns an exception into an error entry."""
    mesh_id, path, mesh_inertia = job
    try:
        return mesh_id, run_mesh(path, mesh_inertia)
    except Exception as exc:  # one bad mesh must not stop the others
        return mesh_id, {"angle_deg": None, "tilt_deg": None, "unstable": None,
                         "error": f"{type(exc).__name__}: {exc}"}


def main(argv=None):
    """Command line entry point; returns the exit status."""
    ap = argparse.ArgumentParser(description="DSO's stability protocol (10 s, dt 1 ms, > 20 deg unstable) in MuJoCo.")
    ap.add_argument("meshes", nargs="*", help="OBJ files, z up (id = file stem)")
    ap.add_argument("--in", dest="inp", help='meshes.json: {"meshes": [{"id", "obj"}]}')
    ap.add_argument("--out", required=True, help="JSON file to write: {id: {angle_deg, tilt_deg, unstable, ...}}")
    ap.add_argument("-j", "--jobs", type=int, default=os.cpu_count() or 1, help="parallel processes (default: cores)")
    ap.add_argument("--mesh-inertia", choices=["convex", "exact", "legacy", "shell"],
                    help="override MuJoCo's mesh inertia mode (DSO leaves the default, legacy); diagnosis only")
    args = ap.parse_args(argv)

    jobs = [(os.path.splitext(os.path.basename(p))[0], os.path.abspath(p), args.mesh_inertia) for p in args.meshes]
    if args.inp:
        with open(args.inp, "r", encoding="utf-8") as fh:
            entries = json.load(fh)["meshes"]
        base = os.path.dirname(os.path.abspath(args.inp))
        jobs += [(str(e["id"]), os.path.join(base, e["obj"]), args.mesh_inertia) for e in entries]
    if not jobs:
        ap.error("no meshes given")

    results = {}
    with multiprocessing.Pool(processes=max(1, min(args.jobs, len(jobs)))) as pool:
        for i, (mesh_id, res) in enumerate(pool.imap(_worker, jobs), 1):
            results[mesh_id] = res
            if res.get("error"):
                msg = f"ERROR {res['error']}"
            else:
                msg = (f"angle {res['angle_deg']:.2f} deg, tilt {res['tilt_deg']:.2f} deg, "
                       f"{'unstable' if res['unstable'] else 'stable'}, {res['seconds']:.2f} s")
            print(f"mujoco_dso: [{i}/{len(jobs)}] {mesh_id}: {msg}", file=sys.stderr, flush=True)
    tmp = args.out + ".tmp"
    with open(tmp, "w", encoding="utf-8") as fh:
        json.dump(results, fh, indent=2)
    os.replace(tmp, args.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
