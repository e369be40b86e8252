#!/usr/bin/env python3
"""Writes the parametric shapes of the tuning and validation suites (prompts/shapes/*.obj) and
their known answers (prompts/shapes/known.json), from fixed parameters: the same bytes every run.

Families (each a closed, outward-wound triangle surface, z up, metres):
  leaning-cylinder  an oblique circular cylinder: horizontal circles of radius r whose centres move
                    by tan(lean) per metre of height. COM (h tan(lean) / 2, 0, h / 2); it stands
                    iff h tan(lean) / 2 < r.
  bust              a surface of revolution (small base disk, neck, head) whose axis is sheared
                    towards +x, so the head hangs beyond the base.
  table             voxels: a top on four legs, one leg short by `short` m, a load on the top
                    over the short leg that brings the COM beyond the other legs: it tips onto it.
  egg               an egg on its blunt end (upright it stands on a small flat; suites lean it).
  tee               voxels: a post on a small foot under an asymmetric bar.
Voxel shapes have each voxel face split into k x k quads (k = 1: the coarsest mesh).

Usage: python3 scripts/make_shapes.py [--out prompts/shapes] [--check]
--check compares the files it would write with those in --out and exits 1 on a difference.
"""
import argparse
import json
import math
import os
import sys
import tempfile


def fmt(x):
    """A coordinate as the files hold it: 6 decimals, no negative zero."""
    s = "%.6f" % x
    return "0.000000" if s == "-0.000000" else s


def obj_text(vertices, faces, comment):
    lines = ["# " + comment]
    lines += ["v %s %s %s" % tuple(fmt(c) for c in v) for v in vertices]
    lines += ["f %d %d %d" % (a + 1, b + 1, c + 1) for a, b, c in faces]
    return "\n".join(lines) + "\n"


def sheared_revolution(profile, around, shear):
    """Rings of (z, radius) from `profile` (bottom to top), centre x = shear(z); capped at both ends."""
    V, F = [], []
    for z, r in profile:
        cx = shear(z)
        for i in range(around):
            t = 2 * math.pi * i / around
            V.append((cx + r * math.cos(t), r * math.sin(t), z))
    rings = len(profile)
    for k in range(rings - 1):
        for i in range(around):
            a, b = k * around + i, k * around + (i + 1) % around
            c, d = a + around, b + around
            F += [(a, b, d), (a, d, c)]
    bottom, top = len(V), len(V) + 1
    V.append((shear(profile[0][0]), 0.0, profile[0][0]))
    V.append((shear(profile[-1][0]), 0.0, profile[-1][0]))
    last = (rings - 1) * around
    for i in range(around):
        F.append((bottom, (i + 1) % around, i))
        F.append((top, last + i, last + (i + 1) % around))
    return V, F


def voxel_surface(cells, size, k, lift=None):
    """The boundary of a set of unit cells (i, j, l) scaled by `size`, each face split into k x k
    quads; `lift(x, y, z)` may move a vertex afterwards (a short leg)."""
    cells = set(cells)
    index, V, F = {}, [], []

    def vertex(p):  # p in units of 1/k cell
        if p not in index:
            index[p] = len(V)
            x, y, z = (c * size / k for c in p)
            V.append(lift(x, y, z) if lift else (x, y, z))
        return index[p]

    # For the face of cell c towards axis direction d: its two in-plane axes (u, w) with u x w = d.
    frames = {(0, 1): (1, 2), (0, -1): (2, 1), (1, 1): (2, 0), (1, -1): (0, 2), (2, 1): (0, 1), (2, -1): (1, 0)}
    for c in sorted(cells):
        for (axis, sign), (u, w) in frames.items():
            n = list(c)
            n[axis] += sign
            if tuple(n) in cells:
                continue
            base = [ci * k for ci in c]
            if sign > 0:
                base[axis] += k
            for a in range(k):
                for b in range(k):
                    def corner(da, db):
                        p = list(base)
                        p[u] += a + da
                        p[w] += b + db
                        return vertex(tuple(p))
                    p00, p10, p11, p01 = corner(0, 0), corner(1, 0), corner(1, 1), corner(0, 1)
                    F += [(p00, p10, p11), (p00, p11, p01)]
    return V, F


def box_cells(x0, x1, y0, y1, z0, z1):
    return [(i, j, l) for i in range(x0, x1) for j in range(y0, y1) for l in range(z0, z1)]


def leaning_cylinder(r, lean_deg, around, rings):
    t = math.tan(math.radians(lean_deg))
    profile = [(z / (rings - 1), r) for z in range(rings)]
    V, F = sheared_revolution(profile, around, lambda z: z * t)
    offset = 0.5 * t
    known = {"stands": offset < r, "com_x": offset, "footprint": "disk of radius %g about the origin" % r,
             "reason": "COM %.3f m from the base's centre against its radius %.3f m" % (offset, r)}
    return V, F, known


def bust(base_r, head_r, hang, around, rings):
    """Base disk radius base_r (height 0.08), a neck, a head of radius head_r centred at x = hang."""
    prof = [(0.0, base_r), (0.08, base_r), (0.12, 0.6 * base_r)]
    neck_top = 0.45
    prof.append((neck_top, 0.35 * head_r))
    c = neck_top + head_r * 0.9
    for k in range(1, rings):
        a = -0.45 * math.pi + 0.95 * math.pi * k / rings  # from below the chin to just under the crown
        prof.append((c + head_r * math.sin(a), max(head_r * math.cos(a), 0.02)))
    top = prof[-1][0]

    def shear(z):  # the axis moves towards +x above the base, smoothly, reaching `hang` at the head
        s = max(0.0, (z - 0.08) / (c - 0.08))
        return hang * min(s, 1.0) ** 2

    V, F = sheared_revolution(prof, around, shear)
    known = {"stands": False, "footprint": "disk of radius %g about the origin" % base_r,
             "reason": "head of radius %.2f m centred %.2f m beyond the axis of a base of radius %.2f m" % (head_r, hang, base_r),
             "height": top}
    return V, F, known


def egg(width, around, rings):
    """An egg 1 m tall, blunt end down, `width` m across; the poles are small flat fans. It stands
    on its blunt end only within the flat's radius: leaned (the suite's up "+z@x:DEG"), it rolls."""
    prof = []
    for k in range(1, rings):
        t = math.pi * k / rings
        prof.append((0.5 * (1 - math.cos(t)), 0.5 * width * math.sin(t) * (1 + 0.12 * math.cos(t))))
    z0 = prof[0][0]
    prof = [(z - z0, r) for z, r in prof]
    V, F = sheared_revolution(prof, around, lambda z: 0.0)
    known = {"stands": True, "footprint": "a flat of radius %.4f m at the blunt end" % prof[0][1],
             "reason": "upright it stands on the flat; leaned more than about %.1f degrees it rolls" %
                       math.degrees(math.atan(prof[0][1] / 0.45))}
    return V, F, known


def table(short, k):
    """Top 10 x 6 cells at height 7-8, legs 1 x 1 at the corners, cell 0.1 m; leg (0, 0) short, and
    a 4 x 3 x 4 block on the top over it that brings the COM beyond the other three legs' diagonal."""
    cells = box_cells(0, 10, 0, 6, 7, 8)
    for i, j in ((0, 0), (9, 0), (0, 5), (9, 5)):
        cells += box_cells(i, i + 1, j, j + 1, 0, 7)
    cells += box_cells(0, 4, 0, 3, 8, 12)

    def lift(x, y, z):
        return (x, y, z + short) if x <= 0.1 + 1e-9 and y <= 0.1 + 1e-9 and z < 1e-9 else (x, y, z)

    V, F = voxel_surface(cells, 0.1, k, lift)
    # The three long legs' support edge facing the short leg runs from (0.9, 0) to (0, 0.5):
    # 0.5 x + 0.9 y = 0.45. The COM (the short leg's missing sliver ignored) against it:
    cx = sum(c[0] + 0.5 for c in cells) / len(cells) * 0.1
    cy = sum(c[1] + 0.5 for c in cells) / len(cells) * 0.1
    norm = math.hypot(0.5, 0.9)
    inside = (0.5 * cx + 0.9 * cy - 0.45) / norm
    known = {"stands": inside > 0, "com_x": cx, "com_y": cy,
             "footprint": "four legs, leg (0, 0) %.3f m short" % short,
             "reason": "COM %.3f m beyond the three long legs' edge: it tips onto the short leg, %.3f rad" %
                       (-inside, math.atan(short / (0.45 / norm)))}
    return V, F, known


def tee(bar_left, bar_right, k):
    """A 2 x 2 foot (height 1), a 1 x 1 post to height 9, a bar along x from -bar_left to +bar_right."""
    cells = box_cells(0, 2, 0, 2, 0, 1) + box_cells(0, 1, 0, 1, 1, 9)
    cells += box_cells(-bar_left, 1 + bar_right, 0, 1, 9, 10)
    V, F = voxel_surface(cells, 0.1, k)
    n = len(set(cells))
    cx = sum(c[0] + 0.5 for c in set(cells)) / n * 0.1
    known = {"stands": 0.0 <= cx <= 0.2, "com_x": cx, "footprint": "square 0.2 m from x = 0 to 0.2",
             "reason": "COM at x = %.3f m against a foot from 0 to 0.2 m" % cx}
    return V, F, known


# The shapes, by part of the split. Tuning and validation draw different parameters of the same
# families, so the validation part is never seen while tuning.
SHAPES = {
    "tuning": [
        ("cyl-lean-a-coarse", lambda: leaning_cylinder(0.16, 22, 12, 4)),
        ("cyl-lean-a-fine", lambda: leaning_cylinder(0.16, 22, 48, 24)),
        ("bust-a", lambda: bust(0.10, 0.22, 0.16, 24, 12)),
        ("table-a", lambda: table(0.03, 1)),
        ("egg-a", lambda: egg(0.68, 64, 48)),
        ("tee-a", lambda: tee(1, 9, 1)),
        ("tee-a-fine", lambda: tee(1, 9, 3)),
    ],
    "validation": [
        ("cyl-lean-b-coarse", lambda: leaning_cylinder(0.12, 16, 10, 3)),
        ("cyl-lean-b-fine", lambda: leaning_cylinder(0.20, 26, 64, 32)),
        ("bust-b", lambda: bust(0.09, 0.20, 0.14, 32, 16)),
        ("bust-b-coarse", lambda: bust(0.12, 0.25, 0.19, 10, 6)),
        ("table-b", lambda: table(0.04, 2)),
        ("table-b-coarse", lambda: table(0.02, 1)),
        ("egg-b", lambda: egg(0.74, 64, 48)),
        ("tee-b", lambda: tee(0, 10, 2)),
        ("tee-b-coarse", lambda: tee(2, 12, 1)),
    ],
}


def build():
    files, known = {}, {}
    for part, shapes in SHAPES.items():
        for name, make in shapes:
            V, F, k = make()
            k.update({"part": part, "vertices": len(V), "faces": len(F)})
            files[name + ".obj"] = obj_text(V, F, "atlas-bench scripts/make_shapes.py: " + name)
            known[name] = k
    files["known.json"] = json.dumps(known, indent=1, sort_keys=True) + "\n"
    return files


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "prompts", "shapes"))
    ap.add_argument("--check", action="store_true", help="compare with the files in --out instead of writing")
    a = ap.parse_args()
    files = build()
    if a.check:
        bad = [n for n, text in files.items()
               if not os.path.exists(os.path.join(a.out, n)) or open(os.path.join(a.out, n)).read() != text]
        for n in bad:
            print("make_shapes: %s differs from what the script writes" % os.path.join(a.out, n), file=sys.stderr)
        return 1 if bad else 0
    os.makedirs(a.out, exist_ok=True)
    for name, text in files.items():  # whole files: a temporary name, then rename
        fd, tmp = tempfile.mkstemp(dir=a.out, prefix="." + name)
        with os.fdopen(fd, "w") as f:
            f.write(text)
        os.replace(tmp, os.path.join(a.out, name))
    print("make_shapes: %d files in %s" % (len(files), a.out))
    return 0


if __name__ == "__main__":
    sys.exit(main())
