"""All four methods of the registry in one `atlas-bench run` of a small suite, judged under exact:
the run succeeds, each refined row's log says what its method changed, and the report's Table 1
and cost table list all four; make-it-stand under atlas3d is refused (exit 2) unless
--any-profile is given."""
import json
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from check_list import CheckList  # noqa: E402
sys.path.insert(0, os.path.join(HERE, "..", "harness", "run"))
from store_fixture import write_suite  # noqa: E402

METHODS = ["baseline", "atlas3d", "cut-plane", "make-it-stand"]


def run(*cmd):
    return subprocess.run(list(cmd), capture_output=True, text=True, timeout=900)


def main():
    binary = sys.argv[1]
    check = CheckList()

    with tempfile.TemporaryDirectory() as tmp:
        suite = write_suite(os.path.join(tmp, "suite"), metrics=["static", "trd", "perturbation"],
                            metric_params={"perturbation": {"trials": 8, "phi_max": [0, 0.02]}})
        cfg = os.path.join(tmp, "a.json")
        json.dump({"iterations": 150, "restarts": []}, open(cfg, "w"))
        store = os.path.join(tmp, "store")
        r = run(binary, "run", suite, "--out", store, "--methods", ",".join(METHODS), "-q")
        check(r.returncode == 2 and "make-it-stand" in r.stderr and "--profile exact" in r.stderr and "--any-profile" in r.stderr,
              "make-it-stand under atlas3d is refused, saying why and what to do", r.stderr)
        check(not os.path.exists(os.path.join(store, "items")), "and nothing was computed")
        r = run(binary, "run", suite, "--out", store, "--methods", ",".join(METHODS), "--profile", "exact",
                "--config", "atlas3d=" + cfg, "-q")
        check(r.returncode == 0, "all four methods run under exact", r.stderr[-2000:])
        logs = {}
        for m in METHODS[2:]:
            for f in os.listdir(os.path.join(store, "items", "given", m)):
                rec = json.load(open(os.path.join(store, "items", "given", m, f)))
                logs[(m, rec["id"])] = rec
        changed = [k for k, v in logs.items() if v.get("refine", {}).get("stop_reason", "").startswith("stands")]
        check(len(logs) == 6 and all(v.get("refine", {}).get("stop_reason") for v in logs.values()),
              "every cut-plane and make-it-stand row says why it stopped", {k: v.get("refine") for k, v in logs.items()})
        check(any(m == "cut-plane" for m, _ in changed), "cut-plane cut at least one mesh", changed)
        r = run(binary, "report", store, "--no-figures")
        md = open(os.path.join(store, "report", "tables.md")).read() if r.returncode == 0 else ""
        t1 = md.split("## Table 2")[0]
        check(all("given/" + m + " |" in t1 for m in METHODS), "Table 1 lists all four methods", md[:1500])
        cost = md.split("## Refinement cost")[1].split("##")[0] if "## Refinement cost" in md else ""
        check(all("given/" + m + " |" in cost for m in METHODS[1:]), "the cost table lists the three refinements", cost)
        r = run(binary, "run", suite, "--out", os.path.join(tmp, "forced"), "--methods", "make-it-stand", "--any-profile", "-q")
        check(r.returncode == 0, "--any-profile lets it run under atlas3d", r.stderr[-1000:])

    return check.status()


if __name__ == "__main__":
    sys.exit(main())
