"""A results store that hostile input and two runs cannot corrupt (issue 31 §1, §6-§8):

- meshes with bytes that are not UTF-8 fail as their own rows while the others run, on every rerun,
  and every item is valid UTF-8 JSON;
- a run of another configuration is refused (exit 2, naming what differs) while the store holds
  items of the first, or while a run of the first is writing it; --force starts over; runs of one
  configuration (shards) share a store at once; a killed run's lock goes with it;
- report and compare refuse an item of another configuration, an item that is not JSON (NaN), and
  one out of its schema's range (TRD -5), naming the file and the field;
- a suite name that is a path, or empty, is refused; a placeholder id never overwrites a real one;
- `ulimit -f` ends in a message, not SIGXFSZ; --metric-params takes inline JSON; a prompt's
  newline stays inside its tables.md row.

Usage: test_store_guard.py BIN
"""
import json
import os
import resource
import shutil
import signal
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from store_fixture import write_suite  # noqa: E402

CONFIG = {"iterations": 40, "restarts": []}
LONG_CONFIG = {"iterations": 3000, "restarts": []}
PARAMS = {"perturbation": {"trials": 4, "phi_max": [0, 0.02]}}
METRICS = "static,trd,perturbation"
TETRA = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n"

failures = []


def check(ok, what, detail=""):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)
        if detail:
            print("     " + str(detail)[-1500:])


def run(binary, *args, timeout=600, **kw):
    r = subprocess.run([binary, *args], capture_output=True, timeout=timeout, **kw)
    r.text = (r.stdout + r.stderr).decode("utf-8", "replace")
    return r


def items(store):
    out = []
    for root, _, files in os.walk(os.fsencode(os.path.join(store, "items"))):
        out += [os.path.join(root, f) for f in files if f.endswith(b".json") and b".tmp." not in f]
    return sorted(out)


def strict_items(store):
    """Every item as strict UTF-8 JSON; the first that is not, as an exception's text."""
    docs = []
    for p in items(store):
        with open(p, "rb") as f:
            docs.append(json.loads(f.read().decode("utf-8", "strict")))
    return docs


def write_json(path, doc):
    with open(path, "w", encoding="utf-8") as f:
        json.dump(doc, f)
    return path


def bad_bytes(binary, tmp):
    folder = os.path.join(tmp, "utf8")
    extra = [{"id": "badbyte", "prompt": "a byte that is not UTF-8", "path": "badbyte.obj"},
             {"id": "randombytes", "prompt": "random bytes", "path": "randombytes.off"}]
    suite = write_suite(folder, name="utf8", extra_entries=extra, methods=["baseline"])
    with open(os.path.join(folder, "badbyte.obj"), "wb") as f:
        f.write(b"v 0 0 \xff\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    with open(os.path.join(folder, "randombytes.off"), "wb") as f:
        f.write(b"OFF\n# c\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n\xff\xfe\x80 0 1 2\n")
    store = os.path.join(tmp, "utf8-store")
    for attempt in ("first", "again"):
        r = run(binary, "run", suite, "--out", store, "--metrics", "static,trd", "-q")
        try:
            docs = strict_items(store)
        except (UnicodeDecodeError, ValueError) as e:
            docs, why = [], str(e)
        else:
            why = ""
        by_id = {d["id"]: d for d in docs}
        check(r.returncode == 1 and len(docs) == 5 and not why,
              f"non-UTF-8 bytes ({attempt} run): exit 1, all 5 rows recorded as valid UTF-8 JSON", r.text + why)
        bad = by_id.get("badbyte", {}).get("error") or ""
        check("badbyte.obj" in bad and "is not a number" in bad and by_id.get("pillar", {}).get("error") is None,
              f"non-UTF-8 bytes ({attempt} run): the bad row names its file, the others stand", bad)
        rnd = by_id.get("randombytes", {}).get("error") or ""
        check("randombytes.off" in rnd, f"random bytes in an OFF ({attempt} run): its row fails, naming the file", rnd)


def configurations(binary, tmp):
    folder = os.path.join(tmp, "conf")
    suite = write_suite(folder, name="conf", methods=["baseline", "atlas3d"])
    cfg = write_json(os.path.join(tmp, "cfg.json"), CONFIG)
    long_cfg = write_json(os.path.join(tmp, "long.json"), LONG_CONFIG)
    store = os.path.join(tmp, "conf-store")
    base = ["run", suite, "--out", store, "--metrics", METRICS, "-q"]
    params_file = write_json(os.path.join(tmp, "params.json"), PARAMS)
    r = run(binary, *base, "--config", "atlas3d=" + cfg, "--metric-params", params_file)
    check(r.returncode == 0 and len(items(store)) == 6, "a first run fills the store", r.text)
    inline = os.path.join(tmp, "inline")
    r = run(binary, "run", suite, "--out", inline, "--metrics", "static", "-q", "--methods", "baseline", "--metric-params",
            json.dumps({"static": {"support_tolerance_fraction_of_height": 0.01}}))
    doc = json.load(open(os.path.join(inline, "run.json"))) if r.returncode == 0 else {}
    check(r.returncode == 0 and doc["metric_parameters"]["static"]["support_tolerance_fraction_of_height"] == 0.01,
          "--metric-params takes inline JSON too, and it reaches run.json", r.text)
    other = write_json(os.path.join(tmp, "other.json"), {"perturbation": dict(PARAMS["perturbation"], trials=7)})
    r = run(binary, *base, "--config", "atlas3d=" + cfg, "--metric-params", other)
    check(r.returncode == 2 and "metric_parameters.perturbation.trials: the store's '4', this run's '7'" in r.text,
          "a run of other metric parameters is refused with exit 2, naming the parameter", r.text)
    r = run(binary, "report", store, "--no-figures")
    check(r.returncode == 0, "the refused run left the store as it was (report reads it)", r.text)

    # Two runs of one configuration at once (the shards of an array job) share the store.
    fresh = os.path.join(tmp, "shards")
    procs = [subprocess.Popen([binary, "run", suite, "--out", fresh, "--metrics", METRICS, "-q", "--config", "atlas3d=" + cfg,
                               "--metric-params", params_file, "--shard", s], stdout=subprocess.PIPE,
                              stderr=subprocess.STDOUT) for s in ("1/2", "2/2")]
    outs = [p.communicate(timeout=600)[0].decode() for p in procs]
    check(all(p.returncode == 0 for p in procs) and len(items(fresh)) == 6, "two shards of one run fill one store at once",
          outs)

    # While a long run writes the store, a run of another configuration is refused even with --force.
    busy = os.path.join(tmp, "busy")
    long_run = subprocess.Popen([binary, "run", suite, "--out", busy, "--metrics", METRICS, "-q", "--methods", "atlas3d",
                                 "--config", "atlas3d=" + long_cfg, "--metric-params", params_file, "-j", "1"],
                                stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
    deadline = time.time() + 60
    while not os.path.exists(os.path.join(busy, "run.json")) and time.time() < deadline:
        time.sleep(0.05)
    r = run(binary, "run", suite, "--out", busy, "--metrics", METRICS, "-q", "--methods", "atlas3d", "--config",
            "atlas3d=" + cfg, "--metric-params", params_file, "--force")
    still = long_run.poll() is None
    check(r.returncode == 2 and "another run of a different configuration is writing this store now" in r.text and still,
          "a run of another configuration is refused while one writes the store, --force or not", r.text)
    long_run.send_signal(signal.SIGKILL)
    long_run.wait()
    r = run(binary, "run", suite, "--out", busy, "--metrics", METRICS, "-q", "--methods", "atlas3d", "--config",
            "atlas3d=" + cfg, "--metric-params", params_file)
    check(r.returncode in (0, 2) and "is writing this store now" not in r.text,
          "a killed run's lock goes with it", r.text)
    r = run(binary, "run", suite, "--out", busy, "--metrics", METRICS, "-q", "--methods", "atlas3d", "--config",
            "atlas3d=" + cfg, "--metric-params", params_file, "--force")
    check(r.returncode == 0 and len(items(busy)) == 3, "--force removes the other configuration's items and runs", r.text)
    r = run(binary, "report", busy, "--no-figures")
    check(r.returncode == 0, "the store --force rebuilt reports", r.text)
    return store


def refused_items(binary, store, tmp):
    """report and compare on a store with one bad item: exit 2, naming the file and the field."""
    victim = os.path.join(store, "items", "given", "baseline", "pillar.json")
    with open(victim) as f:
        original = f.read()
    doc = json.loads(original)
    cases = [
        ("an item with a NaN literal", original.replace('"trd": ', '"trd": NaN, "was": ', 1), "not valid JSON"),
        ("an item with TRD -5", json.dumps(dict(doc, trd=-5)), "trd ('-5')"),
        ("an item with a success rate of 1.5",
         json.dumps(dict(doc, perturbation=dict(doc["perturbation"], success_rate=[1.5, 1.0]))), "perturbation.success_rate[0]"),
        ("an item of other metric parameters",
         json.dumps(dict(doc, config_sha256=dict(doc["config_sha256"], metric_parameters="0" * 64))),
         "config_sha256.metric_parameters"),
        ("an item with a string TRD", json.dumps(dict(doc, trd="0.01")), "trd"),
    ]
    for what, text, field in cases:
        with open(victim, "w") as f:
            f.write(text)
        for command in (["report", store, "--no-figures"], ["compare", store, store]):
            r = run(binary, *command)
            check(r.returncode == 2 and victim in r.text and field in r.text,
                  f"{command[0]} refuses {what} with exit 2, naming the file and {field!r}", r.text)
    with open(victim, "w") as f:
        f.write(original)
    r = run(binary, "compare", store, store)
    check(r.returncode == 0, "the restored store compares clean", r.text)


def suite_names(binary, tmp):
    folder = os.path.join(tmp, "names")
    cwd = os.path.join(tmp, "work", "deep")  # results/../../x from here is work/x, still inside tmp
    os.makedirs(cwd)
    for name, shown in (("../../x", "'\"../../x\"'"), ("", "'\"\"'")):
        suite = write_suite(folder, name="n")
        with open(suite) as f:
            doc = json.load(f)
        doc["name"] = name
        write_json(suite, doc)
        r = run(binary, "run", suite, "--metrics", "static", "-q", cwd=cwd)
        check(r.returncode == 2 and '"name"' in r.text and shown in r.text and not os.path.exists(os.path.join(tmp, "work", "x"))
              and not os.path.exists(os.path.join(cwd, "results")),
              f"a suite named {name!r} is refused with exit 2", r.text)


def placeholder_ids(binary, tmp):
    folder = os.path.join(tmp, "ids")
    extra = [{"id": "entry-0", "prompt": "a real entry called entry-0", "path": "pillar.obj"}]
    suite = write_suite(folder, name="ids", extra_entries=extra, methods=["baseline"])
    with open(suite) as f:
        doc = json.load(f)
    doc["meshes"][0]["id"] = "not a valid id"  # the first entry: its placeholder would be entry-0
    write_json(suite, doc)
    store = os.path.join(tmp, "ids-store")
    r = run(binary, "run", suite, "--out", store, "--metrics", "static", "-q")
    names = sorted(os.path.basename(p).decode() for p in items(store))
    real = json.load(open(os.path.join(store, "items", "given", "baseline", "entry-0.json")))
    check(r.returncode == 1 and "entry-0-2.json" in names and real["error"] is None and real["prompt"].startswith("a real"),
          "an unusable entry's placeholder id never overwrites a real entry-0", (names, r.text))


def file_size_limit(binary, tmp):
    folder = os.path.join(tmp, "fsize")
    suite = write_suite(folder, name="fsize", methods=["baseline"])
    store = os.path.join(tmp, "fsize-store")

    def limit():
        resource.setrlimit(resource.RLIMIT_FSIZE, (2048, 2048))

    r = run(binary, "run", suite, "--out", store, "--metrics", "static,trd", preexec_fn=limit)
    check(r.returncode == 1 and "File too large" in r.text and "fsize-store" in r.text,
          "past ulimit -f, run exits 1 with the write's error, not SIGXFSZ", (r.returncode, r.text))


def newline_prompt(binary, tmp):
    folder = os.path.join(tmp, "newline")
    suite = write_suite(folder, name="newline", methods=["baseline"])
    with open(suite) as f:
        doc = json.load(f)
    doc["meshes"][0]["prompt"] = "two lines\nof prompt | with a bar"
    write_json(suite, doc)
    store = os.path.join(tmp, "newline-store")
    r = run(binary, "run", suite, "--out", store, "--metrics", "static,trd", "-q")
    r2 = run(binary, "report", store, "--no-figures")
    text = open(os.path.join(store, "report", "tables.md"), encoding="utf-8").read() if r2.returncode == 0 else ""
    row = [line for line in text.splitlines() if "two lines" in line]
    check(r.returncode == 0 and len(row) == 1 and "two lines<br>of prompt \\| with a bar" in row[0] and
          not any(line.startswith("of prompt") for line in text.splitlines()),
          "a newline in a prompt stays inside its tables.md row", r.text + r2.text + "\n".join(row))


def main():
    binary = os.path.abspath(sys.argv[1])
    with tempfile.TemporaryDirectory() as tmp:
        # Each part on its own: one that raises is a failure, and the others still run.
        def part(f, *args):
            try:
                return f(binary, *args)
            except Exception as e:  # noqa: BLE001
                check(False, f"{f.__name__} ran to its end", repr(e))
        part(bad_bytes, tmp)
        store = part(configurations, tmp)
        if store:
            part(refused_items, store, tmp)
        part(suite_names, tmp)
        part(placeholder_ids, tmp)
        part(file_size_limit, tmp)
        part(newline_prompt, tmp)
    print(f"\n{len(failures)} failed" if failures else "\nall passed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
