"""End-to-end checks of `atlas-bench evaluate`, `place` and `refine`: exit statuses, the JSON record keys,
errors that name the file while the other meshes go on, and atomic output; every command that reads a
mesh refuses a bad value with exit 2, naming the option, before it reads the mesh."""
import json
import os
import subprocess
import sys
import tempfile

KEYS = ["mesh", "profile", "mass", "com", "standable_static", "stability_margin_rad", "trd", "final_tilt_deg",
        "dso_angle_deg", "dso_unstable", "validation", "error"]


def box_obj(path, w, h):
    """Writes a w x w x h box as OBJ (outward winding)."""
    v = [(x, y, z) for z in (0, h) for y in (-w / 2, w / 2) for x in (-w / 2, w / 2)]
    f = [(1, 3, 4, 2), (5, 6, 8, 7), (1, 2, 6, 5), (2, 4, 8, 6), (4, 3, 7, 8), (3, 1, 5, 7)]
    with open(path, "w") as fh:
        for p in v:
            fh.write("v %g %g %g\n" % p)
        for q in f:
            fh.write("f %d %d %d %d\n" % q)


def run(binary, *args, cwd=None):
    return subprocess.run([binary, *args], capture_output=True, text=True, timeout=300, cwd=cwd)


# One bad value per validated option, given with a mesh (or a suite's mesh) that does not exist: a
# command that read the mesh first would exit 1 naming the missing file instead of 2 naming the option.
BAD_VALUES = [  # (command, the option the error must name, arguments)
    ("evaluate", "--up", ["--up", "sideways"]), ("evaluate", "--dt", ["--dt", "0.0007"]),
    ("evaluate", "--dt", ["--dt", "soon"]), ("evaluate", "--T", ["--T", "0.03"]),
    ("evaluate", "--phi-max", ["--phi-max", "-0.1"]), ("evaluate", "--ke", ["--ke", "nan"]),
    ("evaluate", "--seed", ["--seed", "-1"]), ("evaluate", "--profile", ["--profile", "nonsense"]),
    ("evaluate", "--contacts", ["--contacts", "some"]), ("evaluate", "--platform", ["--platform", "moon"]),
    ("evaluate", "--metrics", ["--metrics", "bogus"]), ("evaluate", "--dso-engine", ["--dso-engine", "x"]),
    ("evaluate", "--success-rule", ["--success-rule", "x"]), ("evaluate", "--support-tol", ["--support-tol", "-1"]),
    ("evaluate", "--mu", ["--mu", "inf"]),
    ("place", "--up", ["--up", "sideways", "--out", "p.obj"]), ("place", "--profile", ["--profile", "x", "--out", "p.obj"]),
    ("place", "--out", ["--out", "p.ply"]), ("place", "--frame", ["--frame", "x", "--out", "p.obj"]),
    ("place", "--extent", ["--extent", "-1", "--out", "p.obj"]),
    ("replay", "--up", ["--phi-x", "0", "--phi-y", "0", "--up", "sideways"]),
    ("replay", "--platform", ["--phi-x", "0", "--phi-y", "0", "--platform", "moon"]),
    ("replay", "--success-rule", ["--phi-x", "0", "--phi-y", "0", "--success-rule", "x"]),
    ("replay", "--T", ["--phi-x", "0", "--phi-y", "0", "--T", "0.03"]),
    ("replay", "--phi-x", ["--phi-x", "nan", "--phi-y", "0"]),
    ("replay", "--profile", ["--phi-x", "0", "--phi-y", "0", "--profile", "x"]),
    ("refine", "--up", ["--out", "r.obj", "--up", "sideways"]), ("refine", "--profile", ["--out", "r.obj", "--profile", "x"]),
    ("refine", "--method", ["--out", "r.obj", "--method", "x"]), ("refine", "r.stl", ["--out", "r.stl"]),
    ("refine", "/no/such/config.json", ["--out", "r.obj", "--config", "/no/such/config.json"]),
    ("render", "--up", ["--out", "rd", "--up", "sideways"]), ("render", "--platform", ["--out", "rd", "--platform", "moon"]),
    ("render", "--profile", ["--out", "rd", "--profile", "x"]), ("render", "--passes", ["--out", "rd", "--passes", "rgb,foo"]),
    ("render", "--background", ["--out", "rd", "--background", "red"]),
    ("render", "--elevation", ["--out", "rd", "--elevation", "nan"]),
]
# The same for `run`, on a suite whose one mesh does not exist.
BAD_RUN_VALUES = [["--profile", "x"], ["--platform", "moon"], ["--contacts", "x"], ["--shard", "3/2"],
                  ["--dso-engine", "x"], ["--success-rule", "x"], ["--methods", "x"], ["--metrics", "x"],
                  ["--config", "x"], ["--clip-model", "/no/such/model.onnx"], ["-j", "-3"]]


def main():
    binary = sys.argv[1]
    failures = []
    passed = []

    def check(cond, what):
        print(("ok   " if cond else "FAIL ") + what)
        (passed if cond else failures).append(what)

    with tempfile.TemporaryDirectory() as tmp:
        good = os.path.join(tmp, "box.obj")
        box_obj(good, 0.4, 0.8)
        bad = os.path.join(tmp, "broken.off")
        with open(bad, "w") as fh:
            fh.write("OFF\n3 1 0\n0 0 0\n")
        out = os.path.join(tmp, "out", "eval.json")

        r = run(binary, "evaluate", good, "--json", out)
        check(r.returncode == 0, "evaluate on a good mesh exits 0")
        doc = json.load(open(out))
        rec = doc["meshes"][0]
        check(all(k in rec for k in KEYS), "record has every required key")
        check(rec["error"] is None and rec["standable_static"] is True, "upright box is standable")
        check(abs(rec["stability_margin_rad"] - 0.4636476) < 1e-6, "margin of 0.4 x 0.8 box is atan(0.5)")
        check(rec["trd"] < 1e-4 and rec["dso_unstable"] is False, "upright box stays")
        check(doc["parameters"]["profile"] == "atlas3d" and "version" in doc and "trd_rule" in doc["parameters"],
              "header records profile, version and the TRD rule")
        check(not [n for n in os.listdir(os.path.dirname(out)) if ".tmp." in n], "no temporary file left behind")

        for args, what in [(("-j", "-1"), "-j -1"), (("--extent", "-1"), "--extent -1"), (("--T", "0"), "--T 0"),
                           (("--trials", "0", "--metrics", "perturbation"), "--trials 0"), (("--density", "-5"), "--density -5")]:
            r = run(binary, "evaluate", good, "--json", out, *args)
            check(r.returncode == 2 and args[0] in r.stderr, f"evaluate refuses {what} with exit 2, naming the option")
        r = run(binary, "run", "prompts/figurines.json", "-j", "-3")
        check(r.returncode == 2, "run refuses -j -3 with exit 2")

        missing = os.path.join(tmp, "no-such-mesh.obj")
        for cmd, option, args in BAD_VALUES:
            r = run(binary, cmd, missing, *args, cwd=tmp)
            check(r.returncode == 2 and option in r.stderr and "no such file" not in r.stderr,
                  f"{cmd} {' '.join(args)}: exit 2 naming {option}, before reading the mesh")
        suite = os.path.join(tmp, "missing-suite.json")
        with open(suite, "w") as fh:
            json.dump({"meshes": [{"id": "missing", "prompt": "a missing mesh", "path": "no-such-mesh.obj"}]}, fh)
        for args in BAD_RUN_VALUES:
            r = run(binary, "run", suite, "--out", os.path.join(tmp, "store"), "-q", *args)
            check(r.returncode == 2 and not os.path.exists(os.path.join(tmp, "store", "items")),
                  f"run {' '.join(args)}: exit 2 before any row")
        r = run(binary, "run", suite, "--out", os.path.join(tmp, "store"), "-q", "--dt", "0.0015")
        check(r.returncode == 2 and "--dt 0.0015" in r.stderr and "trd.dt" in r.stderr,
              f"run --dt 0.0015 (no whole number of steps per sample): exit 2 naming --dt ({r.stderr.strip()[-120:]})")
        r = run(binary, "clip-score", "--prompt", "x", "--clip-model", "/no/such/model.onnx", missing)
        check(r.returncode == 2 and "--clip-model" in r.stderr or "no ONNX Runtime" in r.stderr,
              "clip-score refuses a missing --clip-model with exit 2")
        r = run(binary, "clip-tokenize", "--clip-vocab", "/no/such/vocab.txt.gz", "hello")
        check(r.returncode == 2 and "--clip-vocab" in r.stderr, "clip-tokenize refuses a missing --clip-vocab with exit 2")
        for cmd in (["report", tmp], ["elo", tmp], ["judge", "plan", tmp, "--pairs", "a:b"]):
            r = run(binary, *cmd, "--seed", "-1")
            check(r.returncode == 2 and "--seed" in r.stderr, f"{' '.join(cmd[:2])} refuses --seed -1 with exit 2")

        # The default result file is relative to the current directory: results/evaluate-meshes.json
        # for named files, results/evaluate-<manifest name>.json for a manifest.
        here = os.path.join(tmp, "cwd")
        os.makedirs(here)
        r = run(binary, "evaluate", good, "--no-dso", "-q", cwd=here)
        check(r.returncode == 0 and os.path.exists(os.path.join(here, "results", "evaluate-meshes.json")),
              "evaluate of named files writes results/evaluate-meshes.json under the current directory")
        manifest = os.path.join(tmp, "my-suite.json")
        with open(manifest, "w") as fh:
            json.dump({"paths_relative_to": "suite", "meshes": [{"id": "box", "prompt": "a box", "path": "box.obj"}]}, fh)
        r = run(binary, "evaluate", "--manifest", manifest, "--no-dso", "-q", cwd=here)
        recs = json.load(open(os.path.join(here, "results", "evaluate-my-suite.json")))["meshes"] \
            if os.path.exists(os.path.join(here, "results", "evaluate-my-suite.json")) else []
        check(r.returncode == 0 and [x.get("prompt") for x in recs] == ["a box"],
              "evaluate --manifest writes results/evaluate-<manifest name>.json there, with the entry's prompt")

        r = run(binary, "evaluate", good, bad, "--json", out, "--no-dso")
        check(r.returncode == 1, "one bad mesh among good ones exits 1")
        recs = json.load(open(out))["meshes"]
        check(recs[0]["error"] is None and recs[0]["trd"] is not None, "the good mesh is still evaluated")
        check(recs[1]["error"] is not None and bad in recs[1]["error"], "the bad mesh's error names its file")

        check(run(binary, "evaluate", good, "--profile", "nonsense").returncode == 2, "unknown profile exits 2")
        check(run(binary, "evaluate", "--bogus-flag").returncode == 2, "unknown flag exits 2")
        check(run(binary, "evaluate").returncode == 2, "no meshes exits 2")
        check(run(binary, "evaluate", "--manifest", bad).returncode == 2, "unreadable manifest exits 2")
        check(run(binary, "--help").returncode == 0 and "evaluate" in run(binary, "--help").stdout, "--help works")

        # A thin box (margin atan(0.1) = 0.0997 rad): tilting it barely moves its top, so under the
        # 3 % top-height rule it succeeds exactly when it rights itself.
        thin = os.path.join(tmp, "thin.obj")
        box_obj(thin, 0.1, 1.0)
        r = run(binary, "evaluate", thin, "--json", out, "--no-dso", "--metrics", "perturbation", "--trials", "10",
                "--phi-max", "0,0.05,0.8")
        pert = json.load(open(out))["meshes"][0].get("perturbation") or {}
        check(r.returncode == 0 and pert.get("phi_max") == [0, 0.05, 0.8] and pert.get("trials") == 10,
              "--metrics perturbation adds the sweep")
        rates = pert.get("success_rate", [0, 0, 1])
        check(rates[0] == 1 and rates[1] == 1 and rates[2] < 1, "box sweep: stands inside its margin, falls past it")
        r = run(binary, "replay", thin, "--phi-x", "0.05", "--phi-y", "0.02")
        check(r.returncode == 0 and "SUCCESS" in r.stdout, "replay of a small tilt succeeds")
        r = run(binary, "replay", thin, "--phi-x", "0.15", "--phi-y", "0")
        check(r.returncode == 0 and "FAILURE" in r.stdout, "replay past the margin fails")

        # Platforms: a 0.4 x 0.8 box stays on the 10 degree incline at mu 0.5 and slides at mu 0.1;
        # on a large sphere it stays, and the record says the sphere used every vertex.
        r = run(binary, "evaluate", good, "--json", out, "--no-dso", "--platform", "incline:10")
        rec = json.load(open(out))["meshes"][0]
        check(r.returncode == 0 and rec["platform"] == "incline:10" and rec["trd"] < 0.01 and rec["contacts"] == "hull",
              "box stays on incline:10")
        check(json.load(open(out))["parameters"]["platform"] == "incline:10", "header records the platform")
        r = run(binary, "evaluate", good, "--json", out, "--no-dso", "--platform", "incline:10", "--mu", "0.1")
        rec = json.load(open(out))["meshes"][0]
        com0, com1 = rec["com"], rec["final_com"]
        check(r.returncode == 0 and abs(com1[0] - com0[0]) > 0.5, "box slides down incline:10 at mu 0.1")
        r = run(binary, "evaluate", good, "--json", out, "--no-dso", "--platform", "sphere:5")
        rec = json.load(open(out))["meshes"][0]
        check(r.returncode == 0 and rec["contacts"] == "all" and rec.get("contacts_note") and rec["trd"] < 0.05,
              "box on a large sphere stays, all-vertex contacts noted")
        check(run(binary, "evaluate", good, "--platform", "sphere:-1").returncode == 2, "bad platform exits 2")
        check(run(binary, "evaluate", good, "--platform", "sphere:1", "--contacts", "hull").returncode == 2,
              "hull contacts on a sphere are refused")
        r = run(binary, "replay", thin, "--phi-x", "0.02", "--phi-y", "0", "--platform", "incline:10")
        check(r.returncode == 0 and "platform incline:10" in r.stdout, "replay on an incline")

        placed = os.path.join(tmp, "placed.obj")
        r = run(binary, "place", good, "--up=+y", "--out", placed)
        check(r.returncode == 0 and os.path.exists(placed), "place writes an OBJ")
        zs = [float(l.split()[3]) for l in open(placed) if l.startswith("v ")]
        check(abs(min(zs)) < 1e-12 and abs(max(zs) - 0.4) < 1e-6, "place with +y up stands the box on its side")

        # refine: the mesh and the JSON log written, every log key, errors exit 2 naming the file.
        cfg = os.path.join(tmp, "refine.json")
        with open(cfg, "w") as fh:
            json.dump({"iterations": 20, "stop": {"skip_if_standing": False}}, fh)
        refined, log = os.path.join(tmp, "refined.ply"), os.path.join(tmp, "refine-log.json")
        r = run(binary, "refine", good, "--method", "atlas3d", "--out", refined, "--config", cfg, "--log", log)
        check(r.returncode == 0 and os.path.exists(refined) and os.path.exists(log), "refine writes the mesh and the log")
        check("iter" in r.stderr and "T 0.5 s" in r.stderr, "refine prints progress on stderr")
        doc = json.load(open(log)) if os.path.exists(log) else {}
        keys = ["tool", "version", "git_commit", "method", "config", "iterations", "timings", "seconds", "stop_reason",
                "metrics"]
        check(all(k in doc for k in keys), "refine log has every key")
        its = doc.get("iterations", [])
        check(len(its) == 20 and all(t in its[0]["terms"] for t in ["stable", "normal", "b_lap", "stand", "chamfer"])
              and "weighted" in its[0]["terms"]["stand"], "refine log records each term per iteration, raw and weighted")
        check(doc.get("config", {}).get("weights", {}).get("stable") == 1e5 and doc["config"]["iterations"] == 20,
              "refine log records every config value used")
        base = os.path.join(tmp, "base.obj")
        r = run(binary, "refine", good, "--method", "baseline", "--out", base, "-q")
        check(r.returncode == 0 and sum(1 for l in open(base) if l.startswith("v ")) == 8, "baseline refine keeps the mesh")
        check(os.path.exists(os.path.join(tmp, "base.log.json")), "refine's default log sits beside OUT")
        r = run(binary, "refine", good, "--method", "nonsense", "--out", base)
        check(r.returncode == 2 and "atlas3d" in r.stderr, "unknown method exits 2 listing the methods")
        badcfg = os.path.join(tmp, "bad-config.json")
        with open(badcfg, "w") as fh:
            json.dump({"weights": {"stabel": 1}}, fh)
        r = run(binary, "refine", good, "--out", base, "--config", badcfg)
        check(r.returncode == 2 and badcfg in r.stderr and "weights.stabel" in r.stderr, "bad config exits 2 naming the file and key")
        check(run(binary, "refine", good, "--out", os.path.join(tmp, "x.stl")).returncode == 2, "unwritable format exits 2")

    print(f"{len(passed)} passed, {len(failures)} failed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
