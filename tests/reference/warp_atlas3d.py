#!/usr/bin/env python3
"""Atlas3D's rigid-body stability run, reproduced in NVIDIA Warp 1.0.2 on the CPU.

This is the reference our `atlas3d` physics profile is checked against (docs/protocol.md §2 and §3).
It sets the scene up the way Atlas3D's `WarpSimulator` does: one body carrying the mesh as a
`wp.sim.Mesh` shape (density 1000, every other material argument left at the ModelBuilder
defaults), a z-up ground plane with the default material, `finalize()`, then the centre of mass
overwritten with the signed-volume centroid (the inertia tensor is kept as Warp computed it,
about the vertex mean), and the semi-implicit Euler integrator (angular damping 0.05) stepped
with `state.clear_forces(); wp.sim.collide(model, state); integrator.simulate(...)`.

What Warp 1.0.2 does with that scene (read from warp/sim, checked by `--self-check`):
  * `finalize()` appends the ground as a real GEO_PLANE shape (body -1, the last shape, ke/kd/kf/
    mu the defaults, thickness 1e-5) and pairs it with the mesh in `shape_ground_contact_pairs`;
    its contacts go through the ordinary rigid pipeline (`collide` -> `eval_rigid_contacts`).
  * every mesh vertex is a contact candidate each step (`rigid_contact_max` = vertex count,
    `rigid_mesh_contact_max` 0 = unlimited); a candidate is kept when it is within
    `rigid_contact_margin` (0.1 m) of the plane, and pushes only when p_z - 1e-5 < 0 (the plane's
    own thickness is not added because the plane has no body).

Input : --in meshes.json = {"meshes": [{"id": str, "obj": path}]}; each OBJ already in the world
        frame (z up, lowest vertex at z = 0).
Output: --out warp.json, one entry per mesh (see `evaluate_mesh`); "tilt_samples_deg"[k-1] is the
        body's tilt from world z in degrees at t_k = 0.02 k ("sample_dt"), k = 1..T/0.02.
TRD   : right-endpoint rule, samples t_k = 0.02 k for k = 1..T/0.02 (docs/protocol.md §3.1).
"""

import argparse
import contextlib
import json
import math
import os
import sys
import time

import numpy as np

SAMPLE_INTERVAL = 0.02  # TRD quadrature step, seconds (docs/protocol.md §3.1)
DENSITY = 1000.0  # kg/m^3, what Atlas3D's add_shape_mesh call gets from the defaults
GRAVITY = -9.81

_wp = None  # the warp module, imported and initialised on first use


def warp_module():
    """Imports and initialises Warp once (quietly, so stdout stays clean) and returns it."""
    global _wp
    if _wp is None:
        import warp as wp
        import warp.sim  # noqa: F401  (registers wp.sim)

        wp.config.quiet = True
        wp.init()
        _wp = wp
    return _wp


def log(msg):
    """Writes one progress line to stderr."""
    print(f"warp_atlas3d: {msg}", file=sys.stderr, flush=True)


def read_obj(path):
    """Reads `v` and `f` lines of an OBJ: returns V (#V x 3 float64) and F (#F x 3 int32, fan-triangulated)."""
    vertices = []
    faces = []
    with open(path, "r", encoding="utf-8", errors="replace") as fh:
        for lineno, line in enumerate(fh, 1):
            parts = line.split()
            if not parts:
                continue
            if parts[0] == "v":
                if len(parts) < 4:
                    raise ValueError(f"{path}:{lineno}: vertex with fewer than 3 coordinates")
                vertices.append([float(parts[1]), float(parts[2]), float(parts[3])])
            elif parts[0] == "f":
                idx = []
                for token in parts[1:]:
                    i = int(token.split("/")[0])
                    # negative indices count back from the last vertex read so far
                    idx.append(i - 1 if i > 0 else len(vertices) + i)
                if len(idx) < 3:
                    raise ValueError(f"{path}:{lineno}: face with fewer than 3 vertices")
                for k in range(1, len(idx) - 1):
                    faces.append([idx[0], idx[k], idx[k + 1]])
    V = np.asarray(vertices, dtype=np.float64).reshape(-1, 3)
    F = np.asarray(faces, dtype=np.int64).reshape(-1, 3)
    if len(V) == 0 or len(F) == 0:
        raise ValueError(f"{path}: no vertices or no faces")
    if F.min() < 0 or F.max() >= len(V):
        raise ValueError(f"{path}: face index out of range (1..{len(V)})")
    if not np.all(np.isfinite(V)):
        raise ValueError(f"{path}: non-finite vertex coordinate")
    return V, F.astype(np.int32)


def signed_volume_centroid(V, F):
    """Atlas3D's centre of mass: sum_f s_f (a+b+c)/4 / sum_f s_f with s_f = ((a x b) . c) / 6, in float64."""
    a, b, c = V[F[:, 0]], V[F[:, 1]], V[F[:, 2]]
    s = np.einsum("ij,ij->i", np.cross(a, b), c) / 6.0
    total = s.sum()
    if not np.isfinite(total) or abs(total) < 1e-300:
        raise ValueError("signed volume is zero: the centroid is undefined (open or flat mesh?)")
    return (s[:, None] * (a + b + c) / 4.0).sum(axis=0) / total


def up_of_quat(q):
    """Returns R(q) z-hat for a Warp quaternion (x, y, z, w), in float64, after normalising q."""
    x, y, z, w = (float(t) for t in q)
    n = math.sqrt(x * x + y * y + z * z + w * w)
    x, y, z, w = x / n, y / n, z / n, w / n
    return np.array([2.0 * (x * z + w * y), 2.0 * (y * z - w * x), 1.0 - 2.0 * (x * x + y * y)])


def rotate_by_quat(q, v):
    """Rotates vector v by the Warp quaternion (x, y, z, w), in float64."""
    x, y, z, w = (float(t) for t in q)
    n = math.sqrt(x * x + y * y + z * z + w * w)
    u = np.array([x, y, z]) / n
    w = w / n
    v = np.asarray(v, dtype=np.float64)
    return v + 2.0 * w * np.cross(u, v) + 2.0 * np.cross(u, np.cross(u, v))


def angle_deg(a, b):
    """Angle between two vectors in degrees (clamped acos of the normalised dot product)."""
    c = float(np.dot(a, b) / (np.linalg.norm(a) * np.linalg.norm(b)))
    return math.degrees(math.acos(max(-1.0, min(1.0, c))))


def build_model(V, F, com_override=True):
    """Builds and finalises Atlas3D's scene for one mesh; returns (model, com written to body_com)."""
    wp = warp_module()
    builder = wp.sim.ModelBuilder(up_vector=(0.0, 0.0, 1.0), gravity=GRAVITY)
    body = builder.add_body(origin=wp.transform_identity())
    mesh = wp.sim.Mesh(V.astype(np.float32), F.flatten())
    builder.add_shape_mesh(body=body, mesh=mesh, density=DENSITY)
    builder.set_ground_plane((0.0, 0.0, 1.0), 0.0)
    model = builder.finalize(device="cpu")
    model.ground = True
    com = np.array(model.body_com.numpy()[0], dtype=np.float64)
    if com_override:
        com = signed_volume_centroid(V, F)
        model.body_com.assign(np.array([com], dtype=np.float32))
    check_contact_setup(model, len(V))
    return model, com


def check_contact_setup(model, n_vertices):
    """Raises unless the ground is a plane shape paired with the mesh and every vertex can become a contact."""
    wp = warp_module()
    types = model.shape_geo.type.numpy()
    bodies = model.shape_body.numpy()
    if model.shape_count != 2 or types[1] != int(wp.sim.GEO_PLANE) or bodies[1] != -1:
        raise RuntimeError(f"unexpected shapes: types {types.tolist()}, bodies {bodies.tolist()}")
    if not model.ground or model.shape_ground_contact_pair_count != 1:
        raise RuntimeError("the mesh is not paired with the ground plane")
    if model.rigid_contact_max < n_vertices or model.rigid_mesh_contact_max != 0:
        raise RuntimeError(
            f"rigid_contact_max {model.rigid_contact_max} < {n_vertices} vertices "
            f"(rigid_mesh_contact_max {model.rigid_mesh_contact_max})"
        )


def simulate(model, dt, T, sample_interval=SAMPLE_INTERVAL):
    """Steps the model for T seconds; returns (body_q samples at t_k = interval*k, final body_q, seconds, contacts)."""
    wp = warp_module()
    integrator = wp.sim.SemiImplicitIntegrator()  # angular_damping 0.05, the default
    s0 = model.state()
    s1 = model.state()
    n_steps = int(round(T / dt))
    n_samples = int(round(T / sample_interval))
    per_sample = sample_interval / dt
    if abs(per_sample - round(per_sample)) > 1e-6 or round(per_sample) < 1 or n_samples < 1:
        raise ValueError(f"dt {dt} must divide the TRD sample interval {sample_interval} s, and T {T} must exceed it")
    sample_steps = {int(round(sample_interval * k / dt)): k for k in range(1, n_samples + 1)}
    samples = np.zeros((n_samples, 7), dtype=np.float64)
    max_contacts = 0
    start = time.perf_counter()
    for step in range(1, n_steps + 1):
        s0.clear_forces()
        wp.sim.collide(model, s0)
        integrator.simulate(model, s0, s1, dt)
        s0, s1 = s1, s0
        k = sample_steps.get(step)
        if k is not None:
            samples[k - 1] = s0.body_q.numpy()[0]
            max_contacts = max(max_contacts, int(model.rigid_contact_count.numpy()[0]))
    wp.synchronize_device("cpu")
    seconds = time.perf_counter() - start
    return samples, np.array(s0.body_q.numpy()[0], dtype=np.float64), seconds, max_contacts


_warmed_up = False


def warm_up():
    """Compiles/loads every Warp kernel the run uses by simulating a small box for a few steps."""
    global _warmed_up
    if _warmed_up:
        return
    V, F = box_mesh(0.2, 0.2, 0.2)
    model, _ = build_model(V, F)
    simulate(model, 1e-3, 0.02)
    _warmed_up = True


def box_mesh(wx, wy, h, z0=0.0):
    """An axis-aligned box (outward-wound triangles) with its base centred at (0, 0, z0)."""
    x, y = wx / 2.0, wy / 2.0
    V = np.array(
        [[-x, -y, 0], [x, -y, 0], [x, y, 0], [-x, y, 0], [-x, -y, h], [x, -y, h], [x, y, h], [-x, y, h]],
        dtype=np.float64,
    )
    V[:, 2] += z0
    F = np.array(
        [[0, 2, 1], [0, 3, 2], [4, 5, 6], [4, 6, 7], [0, 1, 5], [0, 5, 4],
         [1, 2, 6], [1, 6, 5], [2, 3, 7], [2, 7, 6], [3, 0, 4], [3, 4, 7]],
        dtype=np.int32,
    )
    return V, F


def evaluate_mesh(V, F, dt, T):
    """Runs Atlas3D's setup on one mesh; returns mass, com, inertia, trd, final pose and timing as a dict."""
    model, com = build_model(V, F)
    samples, final_q, seconds, max_contacts = simulate(model, dt, T)
    if not np.all(np.isfinite(samples)) or not np.all(np.isfinite(final_q)):
        raise FloatingPointError("the simulation produced NaN/inf")
    up0 = np.array([0.0, 0.0, 1.0])  # body_q starts at the identity, so R(0) z-hat = z-hat
    ups = np.array([up_of_quat(q[3:7]) for q in samples])
    trd = float(np.mean(np.linalg.norm(ups - up0, axis=1)))
    final_up = up_of_quat(final_q[3:7])
    final_com = final_q[0:3] + rotate_by_quat(final_q[3:7], com)
    # The tilt (angle of the body's up axis from world z) at every TRD sample t_k = 0.02 k: the
    # trajectory the parity test compares before a falling body's motion turns chaotic.
    tilts = [angle_deg(u, up0) for u in ups]
    mass = float(model.body_mass.numpy()[0])
    stability = contact_stability(V, com, mass, samples)
    return {
        "mass": mass,
        "com": [float(c) for c in np.array(model.body_com.numpy()[0], dtype=np.float64)],
        "inertia": np.array(model.body_inertia.numpy()[0], dtype=np.float64).tolist(),
        "trd": trd,
        "final_up": final_up.tolist(),
        "final_tilt_deg": angle_deg(final_up, up0),
        "sample_dt": SAMPLE_INTERVAL,
        "tilt_samples_deg": tilts,
        "final_com": final_com.tolist(),
        "seconds": seconds,
        "rigid_contact_max": int(model.rigid_contact_max),
        "max_contacts_within_margin": max_contacts,
        **stability,
    }


def contact_stability(V, com, mass, samples, thickness=1.0e-5):
    """Diagnoses a blow-up: most vertices touching at a TRD sample, and whether the COM climbed above its start."""
    touching = 0
    heights = []
    for q in samples:
        R = np.array([rotate_by_quat(q[3:7], e) for e in np.eye(3)]).T
        z = q[2] + V @ R[2]
        touching = max(touching, int(np.count_nonzero(z - thickness < 0.0)))
        heights.append(q[2] + float(R[2] @ com))
    size = float(np.linalg.norm(V.max(axis=0) - V.min(axis=0)))
    # a body released at rest cannot climb above its start by more than its contact-spring energy
    # allows; explicit contact damping (n kd dt / m_eff >= 2 when many vertices hit at once) can
    rise = max(heights) - float(com[2]) if heights else 0.0
    diverged = bool(rise > 0.1 * size + 1e-3)
    warning = None
    if diverged:
        warning = (f"diverged: the COM climbed {rise:.3g} m above its start (explicit contact damping "
                   f"gained energy; mass {mass:.3g} kg)")
    return {"max_touching_vertices": touching, "diverged": diverged, "warning": warning}


def evaluate_entries(entries, dt, T):
    """Evaluates every {"id", "obj"} entry, turning a failure into an entry with its error message."""
    warm_up()
    results = []
    for i, entry in enumerate(entries, 1):
        mesh_id = str(entry.get("id", entry.get("obj", f"mesh{i}")))
        out = {"id": mesh_id, "n_vertices": None, "mass": None, "com": None, "inertia": None,
               "trd": None, "final_up": None, "final_tilt_deg": None, "final_com": None,
               "seconds": None, "error": None}
        try:
            V, F = read_obj(entry["obj"])
            out["n_vertices"] = int(len(V))
            out.update(evaluate_mesh(V, F, dt, T))
            log(f"[{i}/{len(entries)}] {mesh_id}: {len(V)} vertices, mass {out['mass']:.6g}, "
                f"TRD {out['trd']:.6f}, tilt {out['final_tilt_deg']:.3f} deg, {out['seconds']:.2f} s"
                + (f"; WARNING {out['warning']}" if out.get("warning") else ""))
        except Exception as exc:  # one bad mesh must not stop the others
            out["error"] = f"{type(exc).__name__}: {exc}"
            log(f"[{i}/{len(entries)}] {mesh_id}: ERROR {out['error']}")
        results.append(out)
    return results


def self_check():
    """Drops a 0.4 x 0.4 x 0.8 box from 5 cm and checks it settles at the depth m g / (4 ke) below the plane."""
    V, F = box_mesh(0.4, 0.4, 0.8, z0=0.05)
    model, com = build_model(V, F)
    samples, final_q, _, max_contacts = simulate(model, 1e-3, 2.0)
    bottom = min(float((final_q[0:3] + rotate_by_quat(final_q[3:7], v))[2]) for v in V)
    mass = float(model.body_mass.numpy()[0])
    ke = 1.0e5
    expected = -(mass * -GRAVITY / (4 * ke)) + 1e-5  # four bottom vertices share the weight
    ok = abs(mass - 128.0) < 1e-3 and abs(bottom - expected) < 2e-4 and max_contacts >= 4
    log(f"self-check: mass {mass:.6f} kg (expect 128), settled bottom z {bottom:.6e} m "
        f"(expect {expected:.6e}), contacts within margin {max_contacts}, "
        f"rigid_contact_max {model.rigid_contact_max}: {'ok' if ok else 'FAILED'}")
    return ok


def main(argv=None):
    """Command line: --in meshes.json --out warp.json [--dt 1e-3] [--T 2.0] | --self-check."""
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--in", dest="inp", help="meshes.json: {\"meshes\": [{\"id\", \"obj\"}]}")
    ap.add_argument("--out", help="where to write warp.json")
    ap.add_argument("--dt", type=float, default=1e-3, help="time step, s (default 1e-3)")
    ap.add_argument("--T", type=float, default=2.0, help="simulated time, s (default 2.0)")
    ap.add_argument("--self-check", action="store_true", help="drop a box on the ground and check it rests")
    args = ap.parse_args(argv)
    if args.self_check:
        return 0 if self_check() else 1
    if not args.inp or not args.out:
        ap.error("--in and --out are required (or --self-check)")
    with open(args.inp, "r", encoding="utf-8") as fh:
        entries = json.load(fh)["meshes"]
    base = os.path.dirname(os.path.abspath(args.inp))
    for entry in entries:  # relative OBJ paths are relative to the manifest
        if "obj" in entry and not os.path.isabs(entry["obj"]):
            entry["obj"] = os.path.join(base, entry["obj"])
    results = evaluate_entries(entries, args.dt, args.T)
    wp = warp_module()
    doc = {"warp_version": wp.config.version, "device": "cpu", "dt": args.dt, "T": args.T,
           "trd_rule": f"right-endpoint, t_k = {SAMPLE_INTERVAL} k, k = 1..{int(round(args.T / SAMPLE_INTERVAL))}",
           "meshes": results}
    tmp = args.out + ".tmp"
    with open(tmp, "w", encoding="utf-8") as fh:
        json.dump(doc, fh, indent=2)
    os.replace(tmp, args.out)
    return 0


if __name__ == "__main__":
    with contextlib.redirect_stdout(sys.stderr):  # Warp prints its warnings to stdout
        status = main()
    sys.exit(status)
