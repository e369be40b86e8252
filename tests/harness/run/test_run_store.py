"""`atlas-bench run` end to end on a small suite: the store's layout and records, errors that name
the file while the run goes on, exit statuses, caching by key, --force, shards giving the same store
as one run, and a run killed with SIGKILL that the same command completes into the same store."""
import json
import os
import signal
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from store_fixture import write_suite  # noqa: E402

COMPARE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "compare_stores.py")
# A short refinement and a small sweep keep the test to seconds while every stage runs.
CONFIG = {"iterations": 40, "restarts": []}
LONG_CONFIG = {"iterations": 1000, "restarts": []}  # for the kill test: rows long enough to be caught mid-way
PARAMS = {"perturbation": {"trials": 6, "phi_max": [0, 0.02, 0.05]}}


def run(binary, *args, timeout=600):
    return subprocess.run([binary, *args], capture_output=True, text=True, timeout=timeout)


def items(store):
    """The store's finished records (not a write's temporary file, which lives until its fsync ends)."""
    out = []
    for root, _, files in os.walk(os.path.join(store, "items")):
        out += [os.path.relpath(os.path.join(root, f), store) for f in files if f.endswith(".json")]
    return sorted(out)


def same_store(a, b):
    r = subprocess.run([sys.executable, COMPARE, a, b], capture_output=True, text=True)
    return r.returncode == 0, r.stdout + r.stderr


def main():
    binary = sys.argv[1]
    failures, passed = [], []

    def check(cond, what, detail=""):
        print(("ok   " if cond else "FAIL ") + what + ("" if cond else "\n     " + detail[:2000]))
        (passed if cond else failures).append(what)

    with tempfile.TemporaryDirectory() as tmp:
        data = os.path.join(tmp, "suite")
        extra = [{"id": "missing", "prompt": "a mesh that is not there", "path": "nowhere.obj"},
                 {"id": "broken", "prompt": "a broken file", "path": "broken.off"},
                 {"id": "nomesh", "prompt": "an entry without a mesh"}]
        suite = write_suite(data, extra_entries=extra, methods=["baseline", "atlas3d"],
                            metrics=["static", "trd", "perturbation"], metric_params=PARAMS)
        with open(os.path.join(data, "broken.off"), "w") as fh:
            fh.write("OFF\n3 1 0\n0 0 0\n")
        config = os.path.join(tmp, "atlas3d.json")
        with open(config, "w") as fh:
            json.dump(CONFIG, fh)
        store = os.path.join(tmp, "A")
        args = ["run", suite, "--config", "atlas3d=" + config]

        r = run(binary, *args, "--out", store, "-j", "2")
        check(r.returncode == 1, "a run with bad items exits 1", r.stderr)
        check("12 rows: 6 computed, 0 cached, 6 failed" in r.stderr, "the summary counts every row", r.stderr)
        names = items(store)
        check(len(names) == 12, "one record per (prompt, source, method): 6 entries x 2 methods", str(names))
        check(os.path.isfile(os.path.join(store, "run.json")), "run.json written")
        doc = json.load(open(os.path.join(store, "run.json")))
        check(doc["suite"]["sha256"] and doc["git_commit"] and doc["version"], "run.json records suite hash, version, commit")
        check(doc["methods"]["atlas3d"]["iterations"] == 40 and "weights" in doc["methods"]["atlas3d"],
              "run.json records every config value of each method")
        check(doc["metric_parameters"]["perturbation"]["trials"] == 6 and "trd" in doc["metric_parameters"],
              "run.json records the metric parameters")
        rec = json.load(open(os.path.join(store, "items/given/baseline/pillar.json")))
        check(rec["error"] is None and rec["standable_static"] is True and rec["trd"] < 1e-3,
              "the upright pillar stands as given", json.dumps(rec)[:500])
        check(len(rec["perturbation"]["success_rate"]) == 3 and rec["key"], "record carries the sweep and its key")
        lean = json.load(open(os.path.join(store, "items/given/atlas3d/leaning.json")))
        check(lean["refine"]["iterations"] > 0 and lean["refine_cost"]["vertex_order_kept"] is True,
              "the refined row records its refinement and cost", json.dumps(lean)[:500])
        check(os.path.isfile(os.path.join(store, lean["refined_mesh"])) and
              os.path.isfile(os.path.join(store, lean["refine"]["log"])), "refined mesh and log are in the store")
        for bad, word in (("missing", "nowhere.obj"), ("broken", "broken.off"), ("nomesh", "no mesh")):
            rec = json.load(open(os.path.join(store, "items/given/atlas3d/%s.json" % bad)))
            check(rec["error"] and word in rec["error"] and "trd" in rec and rec["trd"] is None,
                  "the '%s' row is an error record naming the cause, with the record's keys" % bad, str(rec.get("error")))
        check(not [n for n in names if ".tmp." in n], "no temporary file left")

        r = run(binary, *args, "--out", store)
        check("0 computed, 6 cached, 6 failed" in r.stderr, "a second run recomputes only the failed rows", r.stderr)
        ok, diff = same_store(store, store)
        check(ok, "a store equals itself", diff)

        with open(config, "w") as fh:
            json.dump(dict(CONFIG, iterations=30), fh)
        before = json.load(open(os.path.join(store, "items/given/baseline/pillar.json")))
        r = run(binary, *args, "--out", store)
        check(r.returncode == 2 and "methods.atlas3d.iterations: the store's '40', this run's '30'" in r.stderr,
              "a changed atlas3d config is refused in a store of the old one, naming the key", r.stderr)
        after = json.load(open(os.path.join(store, "items/given/baseline/pillar.json")))
        check(before == after, "the refused run touched no record")
        with open(config, "w") as fh:
            json.dump(CONFIG, fh)
        r = run(binary, *args, "--out", store, "--force", "-q")
        check("6 computed, 0 cached, 6 failed" in r.stderr and r.stderr.count("\n") <= 3,
              "--force recomputes every row; -q prints only the summary", r.stderr)

        # Shards: three processes into one store give the store of one run.
        sharded = os.path.join(tmp, "S")
        procs = [subprocess.Popen([binary, *args, "--out", sharded, "--shard", "%d/3" % k, "-j", "1", "-q"],
                                  stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True) for k in (1, 2, 3)]
        codes = [p.wait(timeout=600) for p in procs]
        check(codes == [1, 1, 1] or sorted(codes) in ([0, 1, 1], [0, 0, 1]), "each shard exits 0 or 1", str(codes))
        ok, diff = same_store(store, sharded)
        check(ok, "three shards writing one store give the single run's store", diff)

        # A run killed with SIGKILL part-way, then the same command: the uninterrupted run's store.
        long_config = os.path.join(tmp, "long.json")
        with open(long_config, "w") as fh:
            json.dump(LONG_CONFIG, fh)
        long_args = ["run", suite, "--config", "atlas3d=" + long_config, "-j", "1"]
        whole = os.path.join(tmp, "W")
        r = run(binary, *long_args, "--out", whole, "-q")
        check(r.returncode == 1, "the uninterrupted long run exits 1 (its bad rows)", r.stderr)
        killed = os.path.join(tmp, "K")
        p = subprocess.Popen([binary, *long_args, "--out", killed, "-q"], stdout=subprocess.DEVNULL,
                             stderr=subprocess.DEVNULL)
        # Refinements run first, larger files first, on one thread: once the first record is written
        # (the squat cylinder, returned unchanged) the leaning pillar's 1000 iterations are under way.
        deadline = time.time() + 300
        while time.time() < deadline and p.poll() is None and len(items(killed)) < 1:
            time.sleep(0.005)
        was_running = p.poll() is None
        if was_running:
            os.kill(p.pid, signal.SIGKILL)
        p.wait()
        partial = len(items(killed))
        check(was_running and 0 < partial < 12, "the run was killed part-way (%d of 12 records)" % partial,
              "still running when killed: %s" % was_running)
        r = run(binary, *long_args, "--out", killed)
        check(r.returncode == 1 and " cached" in r.stderr and "0 cached" not in r.stderr,
              "the same command resumes from the records already written", r.stderr)
        ok, diff = same_store(whole, killed)
        check(ok, "the resumed store equals the uninterrupted run's (timing aside)", diff)

        # Bad arguments exit 2 with a message that names the cause.
        for bad_args, word in ((["--methods", "baseline,nosuch"], "nosuch"), (["--shard", "4/3"], "--shard"),
                               (["--metrics", "trd,speed"], "speed"), (["--config", "atlas3d"], "METHOD=FILE"),
                               (["--config", "atlas3d=" + os.path.join(tmp, "none.json")], "none.json")):
            r = run(binary, "run", suite, "--out", os.path.join(tmp, "bad"), *bad_args)
            check(r.returncode == 2 and word in r.stderr, "bad argument %s exits 2 naming it" % " ".join(bad_args), r.stderr)
        params = os.path.join(tmp, "params.json")
        with open(params, "w") as fh:
            json.dump({"perturbation": {"trails": 3}}, fh)
        r = run(binary, "run", suite, "--out", os.path.join(tmp, "bad"), "--metric-params", params)
        check(r.returncode == 2 and "trails" in r.stderr and "params.json" in r.stderr,
              "an unknown metric parameter exits 2 naming the file and key", r.stderr)
        r = run(binary, "run", os.path.join(tmp, "nosuite.json"))
        check(r.returncode == 2 and "nosuite.json" in r.stderr, "a missing suite exits 2 naming it", r.stderr)

    print("%d passed, %d failed" % (len(passed), len(failures)))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
