#!/usr/bin/env python3
"""Issue 35 §1, with reference simulators: a body whose centre of mass is a few millimetres inside
its foot is statically standable, yet our penalty contact tips it; which model is wrong?

The shape: a 0.3 x 0.3 x 0.1 m foot, a 0.1 x 0.1 m column up to 0.6 m, and a 0.2 x 0.2 m arm at
the column's top (z 0.4 to 0.6) reaching out along +x. With an arm of 0.5 m the centre of mass is
2.6 cm outside the foot (make-it-stand's test shape, whose carving at the default 0.02 rad left the
COM 6.8 mm inside and still fell); with 0.425 m it is 6.0 mm inside, a solid "twin" of that
carving without a cavity.

Checked, for the twin, placed by `atlas-bench place`:
  * the static model: our mass, COM and margin against trimesh's exact mass properties (mass within
    1e-6 relative, COM within 1e-6 m) and the margin atan(6.0 mm / COM height);
  * the dynamic model under profile `exact`: NVIDIA Warp 1.0.2 given the same mesh, the same mass,
    COM and inertia (overwritten after finalize) and our run's step gives the same TRD within
    0.02, and both tip (TRD > 0.1): so it is the penalty contact itself, not our body model or the
    carved cavity;
  * MuJoCo (its soft-constraint contact, not a penalty spring per vertex), given the same mesh and
    the same mass properties (an explicit <inertial>), keeps it standing: tilt below 0.5 degrees
    over 2 s;
and make-it-stand's output for the 0.5 m arm now stands in our exact run (TRD < 0.02) and in MuJoCo.
Usage: test_margin_under_contact.py --atlas-bench BIN [--report F]
"""
import argparse
import json
import math
import os
import subprocess
import sys
import tempfile

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(ROOT, "scripts"))
sys.path.insert(0, os.path.join(ROOT, "tests", "support"))
from check_list import CheckList  # noqa: E402
from make_shapes import box_cells, obj_text, voxel_surface  # noqa: E402
import warp_atlas3d  # noqa: E402

CELL = 0.025  # m


def arm_obj(arm_cells, path):
    """Writes the foot, column and arm (arm_cells x 2.5 cm long) as one closed voxel surface;
    returns how far inside the foot's +x edge (x = 0.15 m) the centre of mass lies, m."""
    cells = sorted(set(box_cells(-6, 6, -6, 6, 0, 4) + box_cells(-2, 2, -2, 2, 4, 24) +
                       box_cells(2, 2 + arm_cells, -4, 4, 16, 24)))
    V, F = voxel_surface(cells, CELL, 1)
    with open(path, "w") as fh:
        fh.write(obj_text(V, F, "foot, column and a %.3f m arm" % (arm_cells * CELL)))
    return 0.15 - sum(c[0] + 0.5 for c in cells) / len(cells) * CELL


def exact_mass_properties(path):
    """Mass (density 1000), COM and the inertia about it, by trimesh's divergence-theorem integrals."""
    import trimesh
    m = trimesh.load(path, process=False, force="mesh")
    m.density = 1000.0
    return float(m.mass), np.asarray(m.center_mass, dtype=np.float64), np.asarray(m.moment_inertia, dtype=np.float64)


def warp_trd(path, mass, com, inertia, dt):
    """Warp 1.0.2 on the placed mesh with mass, COM and inertia overwritten; the TRD of 2 s."""
    V, F = warp_atlas3d.read_obj(path)
    model, _ = warp_atlas3d.build_model(V, F, com_override=False)
    model.body_com.assign(np.array([com], dtype=np.float32))
    model.body_mass.assign(np.array([mass], dtype=np.float32))
    model.body_inv_mass.assign(np.array([1.0 / mass], dtype=np.float32))
    model.body_inertia.assign(np.array([inertia], dtype=np.float32))
    model.body_inv_inertia.assign(np.array([np.linalg.inv(inertia)], dtype=np.float32))
    samples, _, seconds, _ = warp_atlas3d.simulate(model, dt, 2.0)
    ups = np.array([warp_atlas3d.up_of_quat(q[3:7]) for q in samples])
    return float(np.mean(np.linalg.norm(ups - np.array([0.0, 0.0, 1.0]), axis=1))), seconds


def mujoco_tilt(path, mass, com, inertia):
    """MuJoCo: a free body carrying the mesh (collided through its convex hull) with an explicit
    <inertial>, on a plane, 2 s at 1 ms; the largest tilt from z over the run, degrees."""
    import mujoco
    V, F = warp_atlas3d.read_obj(path)
    full = "%.9g %.9g %.9g %.9g %.9g %.9g" % (inertia[0, 0], inertia[1, 1], inertia[2, 2], inertia[0, 1],
                                              inertia[0, 2], inertia[1, 2])
    xml = """<mujoco><asset><mesh name="m" vertex="%s" face="%s"/></asset><worldbody>
<geom type="plane" size="0 0 1"/>
<body pos="0 0 0"><freejoint/><inertial pos="%.9g %.9g %.9g" mass="%.9g" fullinertia="%s"/>
<geom type="mesh" mesh="m" mass="0"/></body></worldbody></mujoco>""" % (
        " ".join("%.6f" % x for x in V.ravel()), " ".join(str(int(i)) for i in F.ravel()), com[0], com[1], com[2],
        mass, full)
    model = mujoco.MjModel.from_xml_string(xml)
    data = mujoco.MjData(model)
    worst = 0.0
    while data.time < 2.0:
        mujoco.mj_step(model, data)
        w = min(1.0, abs(float(data.qpos[3])) / float(np.linalg.norm(data.qpos[3:7])))
        worst = max(worst, math.degrees(2.0 * math.acos(w)))
    return worst


def ours(binary, mesh, tmp, name):
    """`atlas-bench evaluate MESH --profile exact --no-dso`: its record."""
    out = os.path.join(tmp, name + ".json")
    r = subprocess.run([binary, "evaluate", mesh, "--profile", "exact", "--no-dso", "-q", "--json", out],
                       capture_output=True, text=True)
    if r.returncode != 0:
        raise RuntimeError("evaluate %s: %s" % (mesh, r.stderr))
    return json.load(open(out))["meshes"][0]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--atlas-bench", required=True)
    ap.add_argument("--report", help="markdown file for the numbers")
    a = ap.parse_args()
    check = CheckList()
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        twin_file, twin = os.path.join(tmp, "twin_file.obj"), os.path.join(tmp, "twin.obj")
        inside = arm_obj(17, twin_file)
        r = subprocess.run([a.atlas_bench, "place", twin_file, "--profile", "exact", "--out", twin],
                           capture_output=True, text=True)
        check(r.returncode == 0, "place writes the twin upright", r.stderr)
        rec = ours(a.atlas_bench, twin, tmp, "twin")
        mass, com, inertia = exact_mass_properties(twin)
        check(abs(rec["mass"] / mass - 1) < 1e-6 and abs(rec["com_height"] - com[2]) < 1e-6,
              "static model: our mass and COM height are trimesh's (%.4f kg, %.5f m)" % (mass, com[2]),
              "ours %.6f kg, %.6f m" % (rec["mass"], rec["com_height"]))
        expected_margin = math.atan2(inside, com[2])
        check(rec["standable_static"] and abs(rec["stability_margin_rad"] - expected_margin) < 1e-4,
              "static model: standable, margin atan(%.2f mm / COM height) = %.4f rad" % (1e3 * inside, expected_margin),
              "ours %s" % rec["stability_margin_rad"])
        check(rec["trd"] > 0.1, "ours (exact): the twin tips (TRD %.3f at dt %.3g s)" % (rec["trd"], rec["dt"]))
        w_trd, w_seconds = warp_trd(twin, mass, com, inertia, rec["dt"])
        check(abs(w_trd - rec["trd"]) < 0.02 and w_trd > 0.1,
              "Warp 1.0.2, same mesh, mass properties and step: tips too, TRD %.3f (ours %.3f)" % (w_trd, rec["trd"]))
        mj = mujoco_tilt(twin, mass, com, inertia)
        check(mj < 0.5, "MuJoCo, same mesh and mass properties: stands, largest tilt %.3f deg" % mj)
        rows.append(("solid twin, COM 6.0 mm inside", rec["stability_margin_rad"], rec["trd"], w_trd, mj))

        arm_file = os.path.join(tmp, "arm.obj")
        arm_obj(20, arm_file)
        carved = os.path.join(tmp, "arm_carved.obj")
        r = subprocess.run([a.atlas_bench, "refine", arm_file, "--method", "make-it-stand", "--profile", "exact",
                            "--out", carved, "-q"], capture_output=True, text=True)
        log = json.load(open(os.path.join(tmp, "arm_carved.log.json"))) if r.returncode == 0 else {}
        check(r.returncode == 0 and log.get("stop_reason", "").startswith("stands"),
              "make-it-stand carves the 0.5 m arm and says it stands", r.stderr + str(log.get("stop_reason")))
        if r.returncode == 0:
            crec = ours(a.atlas_bench, carved, tmp, "carved")
            check(crec["standable_static"] and crec["trd"] < 0.02,
                  "the carved arm stands in our exact run (TRD %.4f)" % crec["trd"])
            cmass, ccom, cinertia = exact_mass_properties(carved)
            cmj = mujoco_tilt(carved, cmass, ccom, cinertia)
            check(cmj < 0.5, "and in MuJoCo (largest tilt %.3f deg)" % cmj)
            rows.append(("arm carved by make-it-stand (theta %.3f)" % log["changes"]["theta_used"],
                         crec["stability_margin_rad"], crec["trd"], None, cmj))
    if a.report:
        with open(a.report, "w") as fh:
            fh.write("| body | margin rad | TRD ours (exact) | TRD Warp | MuJoCo max tilt deg |\n|---|---:|---:|---:|---:|\n")
            for name, margin, t, w, m in rows:
                fh.write("| %s | %.4f | %.4f | %s | %.3f |\n" % (name, margin, t, "-" if w is None else "%.4f" % w, m))
    return check.status()


if __name__ == "__main__":
    sys.exit(main())
