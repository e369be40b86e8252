"""`atlas-bench judge` and `elo` end to end on a small store: reproducible bundles, an external
judge that answers well and one that misbehaves in each way (malformed output, a bad winner, a
missing verdict, a non-zero exit, a timeout: each recorded as an error, never a tie, and tried
again next run), a run killed with kill -9 and resumed, threads that change nothing, the automatic
proxies, ratings with anchors and judge filters, the report's Elo column, GPTEval3D's file
through export, import and elo, and judgments of a row whose pictures changed since (left out and
judged again)."""
import glob
import hashlib
import json
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "support"))
from check_list import CheckList  # noqa: E402
sys.path.insert(0, HERE)
from judging_fixture import make_store  # noqa: E402

JUDGE = "%s %s" % (sys.executable, os.path.join(HERE, "scripted_judge.py"))
CRITERIA = 6


def run(*cmd, timeout=600):
    return subprocess.run(list(cmd), capture_output=True, text=True, timeout=timeout)


def digest(folder):
    h = hashlib.sha256()
    for p in sorted(glob.glob(os.path.join(folder, "judging", "plan.json")) + glob.glob(os.path.join(folder, "judging", "bundles", "*"))):
        h.update(os.path.basename(p).encode())
        h.update(open(p, "rb").read())
    return h.hexdigest()


def records(store, judge=None):
    path = os.path.join(store, "judging", "judgments.jsonl")
    if not os.path.exists(path):
        return []
    out = []
    for line in open(path):
        if line.strip():
            try:
                j = json.loads(line)
            except ValueError:
                continue
            if judge is None or j["judge"] == judge:
                out.append(j)
    return out


def main():
    binary = sys.argv[1]
    check = CheckList()

    with tempfile.TemporaryDirectory() as tmp:
        S = make_store(binary, tmp)
        # Plans: reproducible, seeded sides, bad arguments refused.
        r = run(binary, "judge", "plan", S, "--pairs", "baseline:atlas3d", "--seed", "1")
        check(r.returncode == 0 and "4 bundles" in r.stdout, "plan makes one bundle per prompt", r.stdout + r.stderr)
        first = digest(S)
        plan = json.load(open(os.path.join(S, "judging", "plan.json")))
        bundles = [json.load(open(os.path.join(S, "judging", b))) for b in plan["bundles"]]
        check(all(os.path.isfile(os.path.join(S, "judging", b["image"])) for b in bundles) and
              all(len(b["criteria"]) == CRITERIA and b["views"] == [0, 30, 60, 90] for b in bundles),
              "each bundle has its PNG, GPTEval3D's six criteria and views 0, 30, 60, 90")
        check(any(b["prompt"].startswith("a <b>bold</b>") for b in bundles), "bundle JSON keeps the prompt text as it is")
        sides1 = [b["left"] for b in bundles]
        r = run(binary, "judge", "plan", S, "--pairs", "baseline:atlas3d", "--seed", "1", "-j", "1")
        check(digest(S) == first, "the same seed gives byte-identical plan and bundles (1 thread and 2)")
        sides = {}
        for seed in range(2, 8):
            run(binary, "judge", "plan", S, "--pairs", "baseline:atlas3d", "--seed", str(seed))
            p = json.load(open(os.path.join(S, "judging", "plan.json")))
            sides[seed] = [json.load(open(os.path.join(S, "judging", b)))["left"] for b in p["bundles"]]
        check(any(v != sides1 for v in sides.values()) and all(set(x) <= {"given/baseline", "given/atlas3d"} for x in sides.values()),
              "other seeds put other objects on the left", sides)
        r = run(binary, "judge", "plan", S, "--pairs", "baseline:magic3d")
        check(r.returncode == 2 and "magic3d" in r.stderr and "given/atlas3d" in r.stderr,
              "an unknown method exits 2 naming it and what the run has", r.stderr)
        r = run(binary, "judge", "plan", S, "--pairs", "baseline:atlas3d", "--views", "0,10,20,30")
        check(r.returncode == 2 and "cameras.json" in r.stderr and "azimuth 30" in r.stderr,
              "views the run did not render exit 2 naming the folder", r.stderr)
        r = run(binary, "judge", "plan", S, "--pairs", "baseline:atlas3d", "--criteria", "overall,beauty")
        check(r.returncode == 2 and "beauty" in r.stderr, "an unknown criterion exits 2 naming it", r.stderr)
        run(binary, "judge", "plan", S, "--pairs", "baseline:atlas3d", "--seed", "1")
        check(digest(S) == first, "planning seed 1 again restores the same files")

        # A judge that answers well, in parallel; a second run has nothing to do.
        r = run(binary, "judge", "run", S, "--judge-command", JUDGE + " good", "--name", "script", "-j", "2")
        got = records(S, "script")
        check(r.returncode == 0 and len(got) == 4 * CRITERIA, "a good judge gives one record per bundle and criterion",
              r.stdout + r.stderr + str(len(got)))
        right = all((g["winner"] == "tie") if (g["criterion"] == "overall" and g["prompt"] == "squat")
                    else (g[g["winner"]] == "given/atlas3d") for g in got)
        check(right, "records carry the judge's verdicts with the sides as shown", got[:3])
        check(all(set(g) == {"prompt", "left", "right", "criterion", "winner", "judge", "bundle", "time", "rows"} and g["time"].endswith("Z")
                  for g in got), "records have the documented keys and an ISO 8601 time")
        shown = {b["bundle"]: b["rows"] for b in bundles}
        check(all(g["rows"] == shown[g["bundle"]] and len(g["rows"]) == 33 for g in got),
              "each record names the rows its bundle showed (16 hex digits of each side's picture digest)", got[:1])
        r = run(binary, "judge", "run", S, "--judge-command", JUDGE + " good", "--name", "script")
        check(r.returncode == 0 and "4 judged before, 0 judged now" in r.stdout and len(records(S, "script")) == 4 * CRITERIA,
              "a second run judges nothing again", r.stdout)
        # Threads change nothing but the times.
        r = run(binary, "judge", "run", S, "--judge-command", JUDGE + " good", "--name", "script1", "-j", "1")
        strip = lambda js: sorted((j["prompt"], j["criterion"], j["winner"], j["left"], j["bundle"]) for j in js)
        check(strip(records(S, "script1")) == strip(records(S, "script")), "1 thread and 2 give the same judgments")

        # Misbehaving judges: errors, never ties; nothing recorded.
        for mode, words, extra in [("malformed", "not JSON", []), ("badbytes", "not JSON: '\\xFF\\xFE left \\xC3'", []),
                                   ("badwinner", "'both'", []), ("partial", "no verdict for overall", []),
                                   ("nonzero", "status 3", []), ("timeout", "timeout", ["--timeout", "1"])]:
            t0 = time.time()
            r = run(binary, "judge", "run", S, "--judge-command", JUDGE + " " + mode, "--name", mode, *extra)
            errs = [json.loads(x) for x in open(os.path.join(S, "judging", "judge_errors.jsonl")) if x.strip()]
            mine = [e for e in errs if e["judge"] == mode]
            check(r.returncode == 1 and not records(S, mode) and len(mine) == 4 and all(words in e["error"] for e in mine)
                  and "4 failed" in r.stdout, "a %s judge: exit 1, 4 errors saying '%s', no record" % (mode, words),
                  r.stdout + r.stderr + json.dumps(mine[:1]))
            if mode == "timeout":
                check(time.time() - t0 < 30, "timed-out judges are killed, not waited for", time.time() - t0)
        # A judge that fails once is tried again on the next run.
        state = os.path.join(tmp, "flaky")
        os.makedirs(state)
        r = run(binary, "judge", "run", S, "--judge-command", JUDGE + " flaky " + state, "--name", "flaky")
        check(r.returncode == 1 and len(records(S, "flaky")) == 3 * CRITERIA, "a failed bundle is skipped", r.stdout)
        r = run(binary, "judge", "run", S, "--judge-command", JUDGE + " flaky " + state, "--name", "flaky")
        check(r.returncode == 0 and "1 judged now" in r.stdout and len(records(S, "flaky")) == 4 * CRITERIA,
              "and judged on the next run", r.stdout)

        # kill -9 mid-run, a cut-off line, and the resume.
        p = subprocess.Popen([binary, "judge", "run", S, "--judge-command", JUDGE + " slow", "--name", "slow", "-j", "1"],
                             stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
        time.sleep(1.0)
        os.killpg(p.pid, signal.SIGKILL)
        p.wait()
        before = len(records(S, "slow"))
        with open(os.path.join(S, "judging", "judgments.jsonl"), "a") as fh:
            fh.write('{"prompt": "pillar", "left": "given/baseline", "right": "given/at')  # a writer cut off mid-line
        r = run(binary, "judge", "run", S, "--judge-command", JUDGE + " slow", "--name", "slow", "-j", "2")
        got = records(S, "slow")
        keys = [(g["bundle"], g["criterion"]) for g in got]
        check(0 < before < 4 * CRITERIA and r.returncode == 0 and len(got) == 4 * CRITERIA and len(set(keys)) == len(keys),
              "a run killed with kill -9 resumes: every bundle judged once (%d records before the kill)" % before,
              r.stdout + r.stderr + str(len(got)))
        r = run(binary, "elo", S, "--judge", "slow", "--bootstrap", "20")
        check(r.returncode == 0 and "skipped" in r.stderr and "not a JSON object" in r.stderr and "cut off by a crash" in r.stderr,
              "the cut-off line is reported and not read as a record", r.stderr)

        # Proxies.
        r = run(binary, "judge", "run", S, "--judge", "physics")
        phys = records(S, "proxy:physics")
        check(r.returncode == 0 and len(phys) == 4 and all(g["criterion"] == "3d-plausibility" for g in phys),
              "the physics proxy judges 3D plausibility only", r.stdout + r.stderr)
        recs = {}
        for f in glob.glob(os.path.join(S, "items", "given", "*", "*.json")):
            x = json.load(open(f))
            recs[(x["source"] + "/" + x["method"], x["id"])] = x["perturbation"]["success_rate"][x["perturbation"]["phi_max"].index(0.02)]
        ok = True
        for g in phys:
            a, b = recs[(g["left"], g["prompt"])], recs[(g["right"], g["prompt"])]
            ok = ok and g["winner"] == ("tie" if a == b else "left" if a > b else "right")
        check(ok, "the physics proxy prefers the higher success at phi_max = 0.02", phys)
        r = run(binary, "judge", "run", S, "--judge", "clip")
        check(r.returncode == 1 and "no CLIP score" in r.stderr and not records(S, "proxy:clip"),
              "the CLIP proxy without CLIP scores records errors, not ties", r.stderr[-500:])

        # Ratings.
        r = run(binary, "elo", S)
        check(r.returncode == 2 and "several judges" in r.stderr, "elo refuses to pool judges unless asked", r.stderr)
        out = os.path.join(tmp, "board.json")
        r = run(binary, "elo", S, "--judge", "script", "--json", out, "--seed", "3")
        board = json.load(open(out)) if os.path.exists(out) else {}
        crit = board.get("criteria", {})
        ov = crit.get("overall", {}).get("ratings", {})
        check(r.returncode == 0 and len(crit) == CRITERIA and set(ov) == {"given/baseline", "given/atlas3d"} and
              all(set(v) >= {"elo", "ci", "games"} for v in ov.values()), "elo --json writes the documented board", r.stdout + r.stderr)
        check(ov and ov["given/atlas3d"]["elo"] > ov["given/baseline"]["elo"] and
              ov["given/atlas3d"]["ci"][0] <= ov["given/atlas3d"]["elo"] <= ov["given/atlas3d"]["ci"][1],
              "the preferred method rates higher, inside its interval", ov)
        check(crit.get("3d-plausibility", {}).get("regularised") is True and
              all(abs(v["elo"]) < 1e5 for v in crit.get("3d-plausibility", {}).get("ratings", {}).values()),
              "a method that never wins gets a finite, noted rating", crit.get("3d-plausibility"))
        check(os.path.isfile(os.path.join(S, "judging", "elo.json")) and "| given/atlas3d |" in r.stdout,
              "elo writes the store's board and prints a table", r.stdout)
        r = run(binary, "elo", S, "--judge", "script", "--anchor", "given/baseline=1000", "--bootstrap", "50", "--json", out)
        b2 = json.load(open(out))
        check(r.returncode == 0 and b2["criteria"]["overall"]["ratings"]["given/baseline"]["elo"] == 1000,
              "an anchor holds its rating", r.stderr)
        r = run(binary, "elo", S, "--judge", "script", "--anchor", "baseline")
        check(r.returncode == 2 and "METHOD=ELO" in r.stderr, "a bad anchor exits 2", r.stderr)
        run(binary, "elo", S, "--judge", "script", "--seed", "3")
        r = run(binary, "report", S, "--no-figures")
        md = open(os.path.join(S, "report", "tables.md")).read()
        check(r.returncode == 0 and "Elo (overall; script)" in md, "the report's Table 1 shows the Elo column with its judge", md[:1200])
        run(binary, "elo", S, "--judge", "proxy:physics")
        run(binary, "report", S, "--no-figures")
        md = open(os.path.join(S, "report", "tables.md")).read()
        check("proxy:physics, an automatic proxy" in md, "a proxy's column says it is a proxy", md[:1200])

        # GPTEval3D's file: export, rate, import, export again.
        g1 = os.path.join(tmp, "gpteval3d.json")
        r = run(binary, "judge", "export", S, "--gpteval3d", g1, "--name", "script")
        doc = json.load(open(g1))
        check(r.returncode == 0 and len(doc) == CRITERIA and all(set(x) == {"m1", "m2", "result"} and x["result"] in (-1, 0, 1)
                                                              for v in doc.values() for x in v), "export writes GPTEval3D's form")
        # Read back as GPTEval3D's get_elo_scores reads comparisons.json: by criterion index, the
        # int key turned string by JSON (utils/t23d_tournament.py).
        check(sorted(doc) == [str(c) for c in range(CRITERIA)], "export keys the criteria by GPTEval3D's index", str(list(doc)))
        gpt_read = {cid: doc[cid] if cid in doc else doc[str(cid)] for cid in range(CRITERIA)}
        check(all(len(gpt_read[c]) == len(doc[str(c)]) for c in range(CRITERIA)), "GPTEval3D's lookup finds every criterion")
        names = ["[0] Text-Asset Alignment", "[1] 3D Plausibility", "[2] Text-Geometry Alignment", "[3] Texture Details",
                 "[4] Geometry Details", "[5] Overall"]  # its tournament config.json
        g_named = os.path.join(tmp, "gpteval3d-named.json")
        json.dump({names[c]: gpt_read[c] for c in range(CRITERIA)}, open(g_named, "w"))
        r = run(binary, "elo", "--judgments", g_named, "--bootstrap", "0", "--json", os.path.join(tmp, "named.json"))
        check(r.returncode == 0, "a file keyed by GPTEval3D's config names is read", r.stderr)
        named = json.load(open(os.path.join(tmp, "named.json")))
        r = run(binary, "elo", "--judgments", g1, "--bootstrap", "0", "--json", os.path.join(tmp, "g.json"))
        check(json.load(open(os.path.join(tmp, "g.json")))["criteria"] == named["criteria"],
              "index keys and config names give the same ratings")
        g = json.load(open(os.path.join(tmp, "g.json")))
        r2 = run(binary, "elo", S, "--judge", "script", "--bootstrap", "0", "--json", os.path.join(tmp, "s.json"))
        s = json.load(open(os.path.join(tmp, "s.json")))
        same = all(abs(g["criteria"][c]["ratings"][m]["elo"] - s["criteria"][c]["ratings"][m]["elo"]) < 1e-9
                   for c in s["criteria"] for m in s["criteria"][c]["ratings"])
        check(r.returncode == 0 and r2.returncode == 0 and same, "GPTEval3D's file rates like the store's judgments", r.stderr)
        T = os.path.join(tmp, "other")
        shutil.copytree(S, T, ignore=shutil.ignore_patterns("judging"))
        r = run(binary, "judge", "import", T, g1, "--gpteval3d")
        g2 = os.path.join(tmp, "again.json")
        run(binary, "judge", "export", T, "--gpteval3d", g2)
        check(r.returncode == 0 and open(g1).read() == open(g2).read(), "import then export gives the same GPTEval3D file", r.stdout + r.stderr)
        bad = os.path.join(tmp, "bad.jsonl")
        open(bad, "w").write('{"prompt": "x"}\n')
        r = run(binary, "judge", "import", T, bad)
        check(r.returncode == 2 and "bad.jsonl:1" in r.stderr, "a bad judgments file exits 2 naming its line", r.stderr)

        # A row whose result changed since it was judged (here: its renders replaced by another
        # prompt's): its old judgments are out of date. elo leaves them out, and judge run judges
        # that bundle again (and only it). Planning again with nothing changed keeps every rows.
        U = os.path.join(tmp, "recomputed")
        shutil.copytree(S, U)
        run(binary, "judge", "plan", U, "--pairs", "baseline:atlas3d", "--seed", "1")
        r = run(binary, "elo", U, "--judge", "script", "--bootstrap", "0")
        check(r.returncode == 0 and "left out" not in r.stderr, "a plan of the same results keeps every judgment current", r.stderr)
        items = sorted(glob.glob(os.path.join(U, "items", "given", "atlas3d", "*.json")))
        dirs = [os.path.join(U, json.load(open(i))["render_dir"]) for i in items[:2]]
        for png in glob.glob(os.path.join(dirs[1], "*.png")):
            shutil.copy(png, os.path.join(dirs[0], os.path.basename(png)))
        r = run(binary, "judge", "plan", U, "--pairs", "baseline:atlas3d", "--seed", "1")
        check(r.returncode == 0, "the store is planned again", r.stderr)
        r = run(binary, "elo", U, "--judge", "script", "--bootstrap", "0")
        check(r.returncode == 0 and "left out %d judgment(s)" % CRITERIA in r.stderr,
              "elo leaves out the judgments of the recomputed row and says so", r.stderr)
        r = run(binary, "judge", "run", U, "--judge-command", JUDGE + " good", "--name", "script")
        check(r.returncode == 0 and "3 judged before, 1 judged now" in r.stdout, "judge run judges the recomputed row's bundle again", r.stdout)
        r = run(binary, "elo", U, "--judge", "script", "--bootstrap", "0")
        check(r.returncode == 0 and "left out" not in r.stderr, "then every judgment is current", r.stderr)

    return check.status()


if __name__ == "__main__":
    sys.exit(main())
