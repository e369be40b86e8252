"""`atlas-bench report` and `compare` end to end on a small run: the tables in three forms, the
figures, an HTML page that a real browser renders (tables in the DOM, images loaded), escaping of
prompt text; compare passing a run against itself, catching a refinement switched off
(iterations 0) as a regression, and refusing runs of another profile as not comparable."""
import csv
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

PARAMS = {"perturbation": {"trials": 8, "phi_max": [0, 0.01, 0.02, 0.04]}, "render": {"size": 64, "spp": 1, "views": 2}}
# One short attempt on the fixture's meshes as they are (the gate is under test here, not subdivision).
CONFIG = {"iterations": 300, "restarts": [], "subdivide_below": 0}


def run(*cmd, timeout=900):
    return subprocess.run(list(cmd), capture_output=True, text=True, timeout=timeout)


def main():
    binary = sys.argv[1]
    check = CheckList()

    with tempfile.TemporaryDirectory() as tmp:
        extra = [{"id": "odd", "prompt": "a <b>bold</b> & \"quoted\" prompt", "path": "pillar.obj"}]
        suite = write_suite(os.path.join(tmp, "suite"), extra_entries=extra, methods=["baseline", "atlas3d"],
                            metrics=["static", "trd", "perturbation", "render"], metric_params=PARAMS)
        cfg = os.path.join(tmp, "a.json")
        json.dump(CONFIG, open(cfg, "w"))
        off = os.path.join(tmp, "off.json")
        json.dump({"iterations": 0}, open(off, "w"))
        A, B, C = (os.path.join(tmp, x) for x in "ABC")
        r = run(binary, "run", suite, "--out", A, "--config", "atlas3d=" + cfg, "-q")
        check(r.returncode == 0, "the run succeeds", r.stderr)

        r = run(binary, "report", A)
        rep = os.path.join(A, "report")
        check(r.returncode == 0 and "index.html" in r.stderr, "report succeeds and says where index.html is", r.stderr)
        for f in ["tables.md", "tables.tex", "tables.csv", "summary.json", "index.html", "fig_success.svg",
                  "fig_success.pdf", "fig_trd_scatter.svg", "fig_trd_hist.pdf"]:
            check(os.path.isfile(os.path.join(rep, f)), "report wrote " + f)
        md = open(os.path.join(rep, "tables.md")).read()
        check("Table 1" in md and "given/baseline" in md and "given/atlas3d" in md and "[" in md,
              "Table 1 has both methods with intervals", md[:1500])
        check("Table 2" in md and "0.04" in md, "Table 2 has the sweep's phi_max columns")
        check("Refinement cost" in md and "Per prompt" in md and "->" in md, "cost and per-prompt tables")
        tex = open(os.path.join(rep, "tables.tex")).read()
        check("\\toprule" in tex and "\\midrule" in tex and "\\bottomrule" in tex and "\\%" in tex, "LaTeX uses booktabs and escapes")
        rows = list(csv.DictReader(open(os.path.join(rep, "tables.csv"))))
        t1 = {(x["group"], x["column"]): x for x in rows if x["table"] == "table1"}
        base_trd = t1[("given/baseline", "mean_trd")]
        check(float(base_trd["ci_low"]) <= float(base_trd["value"]) <= float(base_trd["ci_high"]),
              "CSV carries the mean inside its interval")
        records = [json.load(open(os.path.join(A, "items/given/baseline", f)))
                   for f in os.listdir(os.path.join(A, "items/given/baseline"))]
        mean_trd = sum(x["trd"] for x in records) / len(records)
        check(abs(float(base_trd["value"]) - mean_trd) < 1e-6, "Table 1's mean TRD is the mean of the records")
        # The refinement targets, counted again from the records: fallers by their baseline row.
        refined = {x["id"]: x for x in (json.load(open(os.path.join(A, "items/given/atlas3d", f)))
                                        for f in os.listdir(os.path.join(A, "items/given/atlas3d")))}
        fallers = [b for b in records if not b["error"] and (b["trd"] >= 0.02 or not b["standable_static"])]
        def meets(r):
            p = r["perturbation"]
            return (not r["error"] and r["trd"] < 0.02 and p["success_rate"][p["phi_max"].index(0.02)] >= 0.95
                    and r["refine_cost"]["chamfer_fraction_of_diagonal"] * 100 <= 1.0)
        met = sum(meets(refined[b["id"]]) for b in fallers)
        targets = {x["column"]: float(x["value"]) for x in rows if x["table"] == "targets" and x["group"] == "given/atlas3d"}
        check(len(fallers) > 0 and targets.get("fallers") == len(fallers) and targets.get("meet_all") == met,
              "the refinement targets count the fallers and those meeting all three (%d of %d)" % (met, len(fallers)), targets)
        check("Refinement targets" in md and "| given/atlas3d | %d | %d |" % (len(fallers), met) in md,
              "tables.md has the refinement targets table", md[md.find("Refinement targets"):][:600])
        html = open(os.path.join(rep, "index.html")).read()
        check("<b>bold</b>" not in html and "&lt;b&gt;bold&lt;/b&gt; &amp; &quot;quoted&quot;" in html,
              "prompt text is escaped in the page")
        r2 = run(binary, "report", A, "--out", os.path.join(tmp, "again"))
        same = all(open(os.path.join(rep, f), "rb").read() == open(os.path.join(tmp, "again", f), "rb").read()
                   for f in ["tables.md", "tables.tex", "tables.csv", "fig_success.svg"])
        check(r2.returncode == 0 and same, "the same store and seed give byte-identical tables and figures")
        # The gallery: each rendered row's two contact sheets and filmstrip, in the store.
        rendered = [x for x in records if x.get("render_dir")]
        check(len(rendered) == len(records) and all(os.path.isfile(os.path.join(A, x["render_sheets"]["rgb"]))
                                                    and os.path.isfile(os.path.join(A, x["render_fall"])) for x in rendered),
              "the render metric wrote every baseline row's sheets and filmstrip into the store", rendered[:1])
        check('id="gallery"' in html and html.count('class="card"') == len(records),
              "the page has a gallery card per prompt", html.count('class="card"'))
        shot = os.path.join(tmp, "shot.png")
        r = run(sys.executable, os.path.join(HERE, "check_html.py"), os.path.join(rep, "index.html"), shot,
                "--expect-table-rows", "3", "--expect-images", str(3 + 3 * len(records)))
        check(r.returncode == 0, "headless Chromium renders the tables and loads the figures and the gallery",
              r.stdout + r.stderr)

        # compare: the same run passes; a refinement switched off is a regression; another profile is refused.
        r = run(binary, "compare", A, A)
        check(r.returncode == 0 and "no regression" in r.stdout, "a run compared with itself passes", r.stdout + r.stderr)
        summary = os.path.join(tmp, "summary.json")
        r = run(binary, "report", A, "--no-figures", "--summary-out", summary)
        r = run(binary, "compare", summary, A)
        check(r.returncode == 0, "a store summary compares like its store", r.stdout + r.stderr)
        r = run(binary, "run", suite, "--out", B, "--config", "atlas3d=" + off, "-q")
        r = run(binary, "compare", A, B, "--gate", os.path.join(HERE, "..", "..", "reports", "gate.json"))
        check(r.returncode == 1 and "REGRESSION" in r.stdout and "given/atlas3d" in r.stdout,
              "atlas3d with iterations 0 is caught as a regression", r.stdout + r.stderr)
        r = run(binary, "run", suite, "--out", C, "--profile", "exact", "-q", "--methods", "baseline")
        r = run(binary, "compare", A, C)
        check(r.returncode == 2 and "not comparable" in r.stderr and "profile" in r.stderr,
              "a run with another profile is refused, naming what differs", r.stderr)
        r = run(binary, "compare", A, os.path.join(tmp, "nothing"))
        check(r.returncode == 2 and "nothing" in r.stderr, "a missing store exits 2 naming it", r.stderr)
        bad_gate = os.path.join(tmp, "gate.json")
        json.dump({"mean_trd_rise": 1}, open(bad_gate, "w"))
        r = run(binary, "compare", A, A, "--gate", bad_gate)
        check(r.returncode == 2 and "mean_trd_rise" in r.stderr, "an unknown gate key exits 2 naming it", r.stderr)

    return check.status()


if __name__ == "__main__":
    sys.exit(main())
