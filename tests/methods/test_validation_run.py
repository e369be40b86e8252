#!/usr/bin/env python3
"""A small part of the validation suite (prompts/validation.json, never tuned on) through `run`
and `report`, at the refinement's defaults: the coarse parametric fallers. The report's refinement
targets table must count them, the ones that met the targets when the defaults were chosen must
still meet them, and every one that misses must say why in its refine log."""
import csv
import json
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from check_list import CheckList  # noqa: E402
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
# The coarse shapes of the validation part, and those of them that met all three targets with the
# defaults when they were chosen (docs/tuning-log.md).
SMALL = ["table-b-coarse", "tee-b-coarse", "cyl-lean-b-coarse", "bust-b-coarse"]
MET = {"table-b-coarse", "tee-b-coarse"}


def main():
    binary = sys.argv[1]
    check = CheckList()

    suite = json.load(open(os.path.join(ROOT, "prompts", "validation.json")))
    entries = [dict(e, path=os.path.join(ROOT, "prompts", e["path"])) for e in suite["meshes"] if e["id"] in SMALL]
    check(sorted(e["id"] for e in entries) == sorted(SMALL), "the small entries are in the validation suite")
    for e in entries:
        e.pop("paths_relative_to", None)  # absolute now
    with tempfile.TemporaryDirectory() as tmp:
        doc = dict(suite, meshes=entries, methods=["baseline", "atlas3d"], paths_relative_to="suite")
        path = os.path.join(tmp, "validation-small.json")
        json.dump(doc, open(path, "w"))
        store = os.path.join(tmp, "run")
        r = subprocess.run([binary, "run", path, "--out", store, "-q"], capture_output=True, text=True, timeout=1200)
        check(r.returncode == 0, "the run succeeds", r.stderr[-2000:])
        r = subprocess.run([binary, "report", store, "--no-figures"], capture_output=True, text=True, timeout=600)
        check(r.returncode == 0, "the report succeeds", r.stderr[-2000:])
        rows = list(csv.DictReader(open(os.path.join(store, "report", "tables.csv"))))
        targets = {x["column"]: float(x["value"]) for x in rows if x["table"] == "targets" and x["group"] == "given/atlas3d"}
        check(targets.get("fallers") == len(SMALL), "every small shape is a faller (%s)" % targets.get("fallers"), targets)
        met = set()
        for e in SMALL:
            rec = json.load(open(os.path.join(store, "items", "given", "atlas3d", e + ".json")))
            if rec["error"]:
                check(False, e + " refined without an error", rec["error"])
                continue
            p = rec["perturbation"]
            ok = (rec["trd"] < 0.02 and p["success_rate"][p["phi_max"].index(0.02)] >= 0.95
                  and rec["refine_cost"]["chamfer_fraction_of_diagonal"] <= 0.01)
            if ok:
                met.add(e)
            else:
                log = json.load(open(os.path.join(store, rec["refine"]["log"])))
                check(bool(log["stop_reason"]) and all(a["stop_reason"] for a in log["attempts"]),
                      "%s misses a target and its log says why: %s" % (e, log["stop_reason"][:160]))
        check(MET <= met, "the shapes that met the targets still do (%s of %s)" % (sorted(met), sorted(MET)))
        check(targets.get("meet_all") == len(met), "the report counts %d meeting all three" % len(met), targets)
        # Per kind: the report's rows "(kind K)" count the suite's kinds.
        kinds = {e["id"]: e["kind"] for e in entries}
        for kind in sorted(set(kinds.values())):
            group = "given/atlas3d (kind %s)" % kind
            per = {x["column"]: float(x["value"]) for x in rows if x["table"] == "targets" and x["group"] == group}
            ids = [i for i in SMALL if kinds[i] == kind]
            check(per.get("fallers") == len(ids) and per.get("meet_all") == len(met & set(ids)),
                  "the report counts kind %s apart: %d fallers, %d meeting all three" % (kind, len(ids), len(met & set(ids))), per)
        print("validation (small): %d of %d fallers meet all three targets: %s" % (len(met), len(SMALL), ", ".join(sorted(met))))
    return check.status()


if __name__ == "__main__":
    sys.exit(main())
