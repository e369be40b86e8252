"""Small suites for the run tests: procedural meshes written as OBJ, and a suite file naming them."""
import json
import math
import os


def write_obj(path, V, F):
    with open(path, "w", encoding="utf-8") as fh:
        for p in V:
            fh.write("v %.9g %.9g %.9g\n" % tuple(p))
        for f in F:
            fh.write("f %d %d %d\n" % (f[0] + 1, f[1] + 1, f[2] + 1))


def cylinder(radius, height, segments, shear=0.0):
    """A closed cylinder on z = 0, outward winding; `shear` moves the top by shear * height in x."""
    V, F = [], []
    for ring in range(2):
        z = ring * height
        for k in range(segments):
            a = 2 * math.pi * k / segments
            V.append((radius * math.cos(a) + shear * z, radius * math.sin(a), z))
    V.append((0.0, 0.0, 0.0))
    V.append((shear * height, 0.0, height))
    bottom, top = 2 * segments, 2 * segments + 1
    for k in range(segments):
        a, b = k, (k + 1) % segments
        F.append((a, b, b + segments))
        F.append((a, b + segments, a + segments))
        F.append((bottom, b, a))
        F.append((top, a + segments, b + segments))
    return V, F


def write_suite(folder, name="small", extra_entries=(), methods=None, metrics=None, metric_params=None):
    """Writes three meshes and a suite naming them (plus `extra_entries`); returns the suite path."""
    os.makedirs(folder, exist_ok=True)
    shapes = {
        "pillar": cylinder(0.2, 0.8, 24),
        "leaning": cylinder(0.12, 0.9, 24, shear=0.25),
        "squat": cylinder(0.4, 0.3, 32),
    }
    entries = []
    for mesh_id, (V, F) in shapes.items():
        write_obj(os.path.join(folder, mesh_id + ".obj"), V, F)
        entries.append({"id": mesh_id, "prompt": "a %s" % mesh_id, "path": mesh_id + ".obj", "up": "+z"})
    entries.extend(extra_entries)
    suite = {"name": name, "meshes": entries}
    if methods is not None:
        suite["methods"] = methods
    if metrics is not None:
        suite["metrics"] = metrics
    if metric_params is not None:
        suite["metric_params"] = metric_params
    path = os.path.join(folder, name + ".json")
    with open(path, "w", encoding="utf-8") as fh:
        json.dump(suite, fh, indent=2)
    return path
