"""A small judged-ready store for the judging tests: three cylinders plus a prompt with markup,
baseline and a short atlas3d refinement, with the perturbation sweep and the render metric's four
views (azimuths 0, 90, 180, 270: GPTEval3D's views 0, 30, 60, 90 of 120)."""
import json
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "harness", "run"))
from store_fixture import write_suite  # noqa: E402

PARAMS = {"perturbation": {"trials": 8, "phi_max": [0, 0.02]}, "render": {"size": 64, "spp": 1, "views": 4}}


def make_store(binary, tmp, name="store"):
    """Runs the small suite into tmp/name and returns the store's path (raises on failure)."""
    extra = [{"id": "odd", "prompt": "a <b>bold</b> & \"quoted\" pillar", "path": "pillar.obj"}]
    suite = write_suite(os.path.join(tmp, "suite"), extra_entries=extra, methods=["baseline", "atlas3d"],
                        metrics=["static", "trd", "perturbation", "render"], metric_params=PARAMS)
    cfg = os.path.join(tmp, "atlas3d.json")
    with open(cfg, "w") as fh:
        json.dump({"iterations": 150, "restarts": []}, fh)
    store = os.path.join(tmp, name)
    r = subprocess.run([binary, "run", suite, "--out", store, "--config", "atlas3d=" + cfg, "-q"],
                       capture_output=True, text=True, timeout=900)
    if r.returncode != 0:
        raise RuntimeError("the fixture run failed: " + r.stderr[-2000:])
    return store
