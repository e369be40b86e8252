"""`atlas-bench tally` end to end: the paper's user-study and robot-arm trials give its overall rates
(7 % and 92.25 %, 6.25 % and 90.625 %), Markdown then LaTeX on stdout and in the --out files, a bad
file exits 2 naming the file and line; and a suite's "tally" is copied by `run` into the store and
shown by `report` (tables.md, tables.tex, tables.csv, index.html), from the store alone."""
import json
import os
import shutil
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from check_list import CheckList  # noqa: E402
sys.path.insert(0, os.path.join(HERE, "..", "harness", "run"))
from store_fixture import cylinder, write_obj  # noqa: E402

USER_STUDY = os.path.join(HERE, "paper_user_study.csv")
ROBOT_ARM = os.path.join(HERE, "paper_robot_arm.csv")
FIGURES = ["Broccoli", "Egg", "Horse", "Kangaroo", "Konan", "Mannequin", "Snowboarding", "Ultraman"]


def run(*cmd, timeout=300):
    return subprocess.run(list(cmd), capture_output=True, text=True, timeout=timeout)


def overall_row(markdown):
    rows = [line for line in markdown.splitlines() if line.startswith("| **Overall** |")]
    return rows[0] if len(rows) == 1 else ""


def main():
    binary = sys.argv[1]
    check = CheckList()

    with tempfile.TemporaryDirectory() as tmp:
        md_file, tex_file = os.path.join(tmp, "out", "t.md"), os.path.join(tmp, "out", "t.tex")
        r = run(binary, "tally", USER_STUDY, "--out-md", md_file, "--out-tex", tex_file)
        check(r.returncode == 0, "tally of the user study exits 0", r.stderr)
        out = r.stdout
        md_end = out.find("% atlas-bench tally")
        md, tex = out[:md_end], out[md_end:]
        check(0 < md_end and md.startswith("## Real-world trials: paper_user_study.csv") and "\\begin{table}" in tex,
              "stdout shows the Markdown, then the LaTeX", out[:400])
        overall = overall_row(md)
        check("| 7.0 [" in overall and "(28/400)" in overall and "| 92.25 [" in overall and "(369/400)" in overall,
              "user study overall: baseline 7 %, atlas3d 92.25 %", overall)
        rows = [line.split("|")[1].strip() for line in md.splitlines() if line.startswith("| ")][1:-1]
        check(rows == FIGURES, "one row per figure, in the file's order", rows)
        check("| Mannequin | 4.0 [1.1, 13.5] (2/50) | 100.0 [92.9, 100.0] (50/50) |" in md,
              "a figure's cells: percent, Wilson interval, counts", md)
        check("\\toprule" in tex and "\\midrule\nOverall & 7.0 [" in tex and "92.25 [" in tex and "\\bottomrule" in tex,
              "the LaTeX table is booktabs with Overall below a rule", tex)
        check(os.path.isfile(md_file) and open(md_file).read() == md.rstrip("\n") + "\n"
              and os.path.isfile(tex_file) and open(tex_file).read() == tex,
              "--out-md and --out-tex hold what was printed")

        r = run(binary, "tally", ROBOT_ARM)
        overall = overall_row(r.stdout)
        check(r.returncode == 0 and "| 6.25 [" in overall and "(2/32)" in overall and "| 90.625 [" in overall
              and "(29/32)" in overall, "robot arm overall: baseline 6.25 %, atlas3d 90.625 %", r.stdout + r.stderr)

        bad = os.path.join(tmp, "bad_trials.csv")
        with open(bad, "w") as fh:
            fh.write("figure,method,trial,success\nEgg,baseline,1,1\n# a note\nEgg,baseline,2,perhaps\n")
        r = run(binary, "tally", bad)
        check(r.returncode == 2 and "bad_trials.csv: line 4" in r.stderr and "perhaps" in r.stderr and not r.stdout,
              "a bad success value exits 2 naming the file, line and value", r.stderr)
        with open(bad, "w") as fh:
            fh.write("figure,method,outcome\nEgg,baseline,1\n")
        r = run(binary, "tally", bad)
        check(r.returncode == 2 and "bad_trials.csv: line 1" in r.stderr and "'trial'" in r.stderr,
              "a missing column exits 2 naming the file and the column", r.stderr)
        r = run(binary, "tally", os.path.join(tmp, "absent.csv"))
        check(r.returncode == 2 and "absent.csv" in r.stderr, "a missing file exits 2 naming it", r.stderr)
        r = run(binary, "tally")
        check(r.returncode == 2, "no file is a bad argument (exit 2)", r.stderr)

        # A suite naming a tally: run copies it into the store, report shows it from the store alone.
        folder = os.path.join(tmp, "suite")
        os.makedirs(folder)
        write_obj(os.path.join(folder, "pillar.obj"), *cylinder(0.2, 0.8, 12))
        shutil.copy(ROBOT_ARM, os.path.join(folder, "robot_arm.csv"))
        suite = {"name": "tiny", "methods": ["baseline"], "metrics": ["static"], "tally": "robot_arm.csv",
                 "meshes": [{"id": "pillar", "prompt": "a pillar", "path": "pillar.obj"}]}
        suite_path = os.path.join(folder, "tiny.json")
        json.dump(suite, open(suite_path, "w"))
        store = os.path.join(tmp, "store")
        r = run(binary, "run", suite_path, "--out", store, "-q")
        check(r.returncode == 0, "a run of a suite with a tally succeeds", r.stderr)
        stored = os.path.join(store, "tally.csv")
        check(os.path.isfile(stored) and open(stored, "rb").read() == open(ROBOT_ARM, "rb").read(),
              "run copies the suite's tally into the store as tally.csv")
        run_doc = json.load(open(os.path.join(store, "run.json")))
        check((run_doc.get("tally") or {}).get("file") == "tally.csv"
              and run_doc["tally"]["source"] == os.path.join(folder, "robot_arm.csv"),
              "run.json records the tally's name and source", run_doc.get("tally"))
        os.remove(os.path.join(folder, "robot_arm.csv"))  # the report must read the store's copy
        r = run(binary, "report", store, "--no-figures")
        check(r.returncode == 0, "report of that store succeeds", r.stderr)
        rep = os.path.join(store, "report")
        md = open(os.path.join(rep, "tables.md")).read()
        check("## Real-world trials" in md and "| 90.625 [" in md and "(29/32)" in md and "| Ultraman |" in md,
              "tables.md has the real-world trials with the overall rates", md[-2500:])
        tex = open(os.path.join(rep, "tables.tex")).read()
        check("Real-world trials" in tex and "90.625 [" in tex and "(2/32)" in tex, "tables.tex has them", tex[-1500:])
        html = open(os.path.join(rep, "index.html")).read()
        check("Real-world trials" in html and "<td>Overall</td>" in html and "90.625 [" in html,
              "index.html has them", html[-2000:])
        csv_text = open(os.path.join(rep, "tables.csv")).read()
        check("real_world,atlas3d,Overall,success_rate,0.906250," in csv_text and ",32\n" in csv_text,
              "tables.csv has them as fractions with n", csv_text[-800:])

        # The suite without its tally: the store's old copy goes, and so does the section.
        del suite["tally"]
        json.dump(suite, open(suite_path, "w"))
        r = run(binary, "run", suite_path, "--out", store, "-q", "--force")  # another suite file: the old store goes
        run_doc = json.load(open(os.path.join(store, "run.json")))
        check(r.returncode == 0 and not os.path.exists(stored) and run_doc.get("tally") is None,
              "a run of the suite without a tally removes the store's old tally.csv", r.stderr)
        r = run(binary, "report", store, "--no-figures")
        check(r.returncode == 0 and "Real-world trials" not in open(os.path.join(rep, "tables.md")).read(),
              "and the report no longer shows real-world trials", r.stderr)

        # A suite whose tally is bad is refused before anything is written.
        with open(os.path.join(folder, "broken.csv"), "w") as fh:
            fh.write("figure,method,trial,success\nEgg,atlas3d,1,2\n")
        suite["tally"] = "broken.csv"
        json.dump(suite, open(suite_path, "w"))
        fresh = os.path.join(tmp, "fresh")
        r = run(binary, "run", suite_path, "--out", fresh, "-q")
        check(r.returncode == 2 and "broken.csv: line 2" in r.stderr and not os.path.exists(fresh),
              "a bad tally fails the run with exit 2, naming file and line, writing nothing", r.stderr)

    return check.status()


if __name__ == "__main__":
    sys.exit(main())
