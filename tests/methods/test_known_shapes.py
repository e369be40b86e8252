#!/usr/bin/env python3
"""The parametric shapes of the tuning and validation suites: the files are what
scripts/make_shapes.py writes, each is a closed surface, and `evaluate` gives each its known
answer (prompts/shapes/known.json): standable or not as placed, and a table on a short leg tips by
the angle its geometry gives."""
import json
import math
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from check_list import CheckList  # noqa: E402
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
SHAPES = os.path.join(ROOT, "prompts", "shapes")


def main():
    binary = sys.argv[1]
    check = CheckList()

    r = subprocess.run([sys.executable, os.path.join(ROOT, "scripts", "make_shapes.py"), "--check", "--out", SHAPES],
                       capture_output=True, text=True)
    check(r.returncode == 0, "prompts/shapes holds exactly what scripts/make_shapes.py writes", r.stderr)
    known = json.load(open(os.path.join(SHAPES, "known.json")))
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "shapes.json")
        files = [os.path.join(SHAPES, name + ".obj") for name in sorted(known)]
        r = subprocess.run([binary, "evaluate", *files, "--no-dso", "-q", "--json", out], capture_output=True, text=True)
        check(r.returncode == 0, "evaluate reads every shape", r.stderr)
        records = {m["id"]: m for m in json.load(open(out))["meshes"]}
    for name, k in sorted(known.items()):
        m = records.get(name)
        if m is None:
            check(False, name + " was evaluated")
            continue
        check(m["validation"]["closed"] and m["validation"]["inconsistent_edges"] == 0 and m["validation"]["components"] == 1,
              name + " is one closed, consistently wound surface", m["validation"])
        check(m["standable_static"] == k["stands"], "%s: standable as placed is %s (%s)" % (name, k["stands"], k["reason"]),
              "margin %.4f rad" % m["stability_margin_rad"])
        check((m["trd"] >= 0.02) != k["stands"], "%s: TRD %.3f says it %s" % (name, m["trd"], "stands" if k["stands"] else "falls"))
        if name.startswith("table"):
            expected = float(k["reason"].split(", ")[-1].split()[0])  # "... tips onto the short leg, 0.069 rad"
            tilt = math.radians(m["final_tilt_deg"])
            check(abs(tilt - expected) < 0.15 * expected,
                  "%s tips onto its short leg by %.3f rad, within 15 %% of atan(short / arm) = %.3f" % (name, tilt, expected))
    return check.status()


if __name__ == "__main__":
    sys.exit(main())
