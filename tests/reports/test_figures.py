"""Checks reports/figures.py end to end on a made-up summary.json of three methods: every figure is
written as SVG and PDF, the SVGs are XML whose text (kept as text, svg.fonttype = none) holds the axis
labels and the legend labels at 8 pt or more, the PDFs are real PDFs, two runs give byte-identical
files, bad input exits 2 naming the file and the field, and empty lists skip their figures.

    python3 tests/reports/test_figures.py

Needs only the standard library; figures.py itself needs matplotlib (Debian python3-matplotlib).
Without any matplotlib the drawing checks are skipped and the exit status is 77 when nothing failed.
Ends with 'N passed, M failed[, K skipped]'; the exit status is 1 when a check failed."""
import json
import math
import os
import random
import re
import subprocess
import sys
import xml.etree.ElementTree as ET

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from test_runner import Skip, run_tests  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
SCRIPT = os.path.join(ROOT, "reports", "figures.py")
SVG_NS = "{http://www.w3.org/2000/svg}"
NAMES = ("fig_success", "fig_trd_scatter", "fig_trd_hist")

X_SUCCESS = "perturbation bound φ_max (rad)"
Y_SUCCESS = "success rate (fraction standing)"
X_SCATTER = "TRD before refinement"
Y_SCATTER = "TRD after refinement"
X_HIST = "TRD (time-averaged rotation deviation)"
Y_HIST = "meshes"


def plausible_summary(seed=3):
    """Three methods over 24 meshes, with a few failed (null) items."""
    rnd = random.Random(seed)
    ids = [f"mesh{i:02d}" for i in range(24)]
    phi = [round(0.005 * i, 3) for i in range(13)]

    def curve(label, scale, with_ci=True):
        rate = [math.exp(-(p / scale) ** 2) for p in phi]
        c = {"label": label, "phi_max": phi[:], "success_rate": rate, "n": len(ids)}
        if with_ci:
            half = [1.96 * math.sqrt(max(r * (1 - r), 0.01) / len(ids)) for r in rate]
            c["ci_low"] = [max(0.0, r - h) for r, h in zip(rate, half)]
            c["ci_high"] = [min(1.0, r + h) for r, h in zip(rate, half)]
        return c

    baseline = [rnd.uniform(0.02, 1.7) for _ in ids]
    atlas = [b * rnd.uniform(0.0, 0.08) for b in baseline]
    stand = [b * rnd.uniform(0.0, 0.5) for b in baseline]
    stand_with_failures = stand[:]
    stand_with_failures[5] = None
    stand_with_failures[11] = None
    # Lists are copied wherever they are reused, so that a test may change one place only.
    curves = [curve("given/baseline", 0.015), curve("given/atlas3d", 0.04), curve("given/stand-only", 0.025, False)]
    curves[2]["success_rate"][4] = None  # a failed evaluation at one phi_max
    return {
        "run": {"suite": "figurines", "git_commit": "0123456789abcdef", "version": "0.1.0"},
        "success_curves": curves,
        "trd_pairs": [
            {"label": "given/atlas3d", "before": baseline[:], "after": atlas[:], "ids": ids[:]},
            {"label": "given/stand-only", "before": baseline[:], "after": stand_with_failures[:], "ids": ids[:]},
        ],
        "trd_values": [
            {"label": "given/baseline", "trd": baseline[:]},
            {"label": "given/atlas3d", "trd": atlas[:]},
            {"label": "given/stand-only", "trd": stand_with_failures[:]},
        ],
    }


# What each SVG must say (axis labels, then legend labels). The stand-only TRD list has two nulls.
EXPECTED_TEXT = {
    "fig_success": [X_SUCCESS, Y_SUCCESS, "given/baseline (n=24)", "given/atlas3d (n=24)",
                    "given/stand-only (n=24)", "95% interval"],
    "fig_trd_scatter": [X_SCATTER, Y_SCATTER, "given/atlas3d (n=24)", "given/stand-only (n=22)",
                        "y = x (unchanged)"],
    "fig_trd_hist": [X_HIST, Y_HIST, "given/baseline (n=24)", "given/atlas3d (n=24)", "given/stand-only (n=22)"],
}


def have_matplotlib():
    for exe in (sys.executable, "/usr/bin/python3"):
        if exe and os.path.exists(exe):
            r = subprocess.run([exe, "-c", "import matplotlib"], capture_output=True)
            if r.returncode == 0:
                return True
    return False


MATPLOTLIB = have_matplotlib()


def needs_matplotlib():
    if not MATPLOTLIB:
        raise Skip("matplotlib is not installed (Debian: python3-matplotlib)")


def run(summary_path, out_dir, env=None, cwd=None):
    full_env = dict(os.environ)
    full_env.update(env or {})
    return subprocess.run([sys.executable, SCRIPT, summary_path, out_dir], capture_output=True, text=True,
                          env=full_env, cwd=cwd, timeout=300)


def write_json(path, obj):
    with open(path, "w", encoding="utf-8") as f:
        json.dump(obj, f, indent=1, ensure_ascii=False)
    return path


def svg_texts(path):
    root = ET.parse(path).getroot()
    return ["".join(t.itertext()) for t in root.iter(SVG_NS + "text")], root


def expect(cond, msg):
    if not cond:
        raise AssertionError(msg)


class Fixture:
    """One full run shared by the checks that only read its outputs."""

    def __init__(self, tmp):
        self.tmp = tmp
        self.summary = write_json(os.path.join(tmp, "summary.json"), plausible_summary())
        self.out = os.path.join(tmp, "report")
        self.result = None

    def ensure(self):
        needs_matplotlib()
        if self.result is None:
            self.result = run(self.summary, self.out)
        r = self.result
        expect(r.returncode == 0, f"exit {r.returncode}\nstdout:\n{r.stdout}\nstderr:\n{r.stderr}")
        return r


def test_writes_every_file(fx):
    r = fx.ensure()
    for name in NAMES:
        for ext in ("svg", "pdf"):
            path = os.path.join(fx.out, f"{name}.{ext}")
            expect(os.path.isfile(path), f"missing {path}")
            expect(f"wrote {path}" in r.stdout.splitlines(), f"'wrote {path}' not printed:\n{r.stdout}")
    leftovers = [f for f in os.listdir(fx.out) if f.endswith(".tmp")]
    expect(not leftovers, f"temporary files left: {leftovers}")


def test_svg_text_and_legends(fx):
    fx.ensure()
    for name, wanted in EXPECTED_TEXT.items():
        path = os.path.join(fx.out, f"{name}.svg")
        texts, root = svg_texts(path)
        expect(root.tag == SVG_NS + "svg", f"{path}: root element is {root.tag}")
        for w in wanted:
            expect(w in texts, f"{path}: no text element {w!r}; texts: {texts}")


def test_svg_fonts_and_size(fx):
    fx.ensure()
    for name in NAMES:
        path = os.path.join(fx.out, f"{name}.svg")
        with open(path, encoding="utf-8") as f:
            svg = f.read()
        sizes = [float(s) for s in re.findall(r"font:\s*(?:[a-z]+\s+)*([0-9.]+)px", svg)]
        expect(sizes, f"{path}: no font sizes found (was text drawn as paths?)")
        expect(min(sizes) >= 8.0, f"{path}: a font is {min(sizes)} pt (< 8)")
        root = ET.fromstring(svg)
        w, h = (float(root.get(k).rstrip("pt")) / 72.0 for k in ("width", "height"))
        expect((round(w, 2), round(h, 2)) in ((3.5, 2.6), (6.0, 3.2)), f"{path}: size {w:.2f} x {h:.2f} in")
        expect("<dc:date>" not in svg, f"{path}: carries a date")
        expect("Matplotlib v" not in svg, f"{path}: carries the matplotlib version")


def test_pdfs(fx):
    fx.ensure()
    for name in NAMES:
        path = os.path.join(fx.out, f"{name}.pdf")
        with open(path, "rb") as f:
            data = f.read()
        expect(data.startswith(b"%PDF"), f"{path}: does not start with %PDF")
        expect(len(data) > 1024, f"{path}: only {len(data)} bytes")
        expect(b"%%EOF" in data[-64:], f"{path}: no %%EOF trailer")
        expect(b"/CreationDate" not in data, f"{path}: carries a creation date")


def test_byte_identical_reruns(fx):
    fx.ensure()
    again = os.path.join(fx.tmp, "again")
    # Another process, another hash seed, another working directory, a different SOURCE_DATE_EPOCH.
    r = run(fx.summary, again, env={"PYTHONHASHSEED": "12345", "SOURCE_DATE_EPOCH": "86400"}, cwd=fx.tmp)
    expect(r.returncode == 0, f"second run exit {r.returncode}: {r.stderr}")
    for name in NAMES:
        for ext in ("svg", "pdf"):
            with open(os.path.join(fx.out, f"{name}.{ext}"), "rb") as f:
                a = f.read()
            with open(os.path.join(again, f"{name}.{ext}"), "rb") as f:
                b = f.read()
            expect(a == b, f"{name}.{ext} differs between two runs")


def test_missing_trd_values_exits_2(fx):
    s = plausible_summary()
    del s["trd_values"]
    path = write_json(os.path.join(fx.tmp, "no_trd_values.json"), s)
    out = os.path.join(fx.tmp, "no_trd_values")
    r = run(path, out)
    expect(r.returncode == 2, f"exit {r.returncode}, expected 2; stderr: {r.stderr}")
    expect("trd_values" in r.stderr and path in r.stderr, f"message does not name the file and field: {r.stderr!r}")
    expect(not os.path.exists(out) or not os.listdir(out), "files were written despite bad input")


def test_bad_nested_fields_exit_2(fx):
    cases = []
    s = plausible_summary()
    del s["success_curves"][1]["success_rate"]
    cases.append(("no_rate", s, ["success_curves[1]", "success_rate"]))
    s = plausible_summary()
    s["trd_pairs"][0]["after"] = s["trd_pairs"][0]["after"][:-1]
    cases.append(("short_after", s, ["trd_pairs[0].after", "length"]))
    s = plausible_summary()
    s["trd_values"][2]["trd"][0] = "0.3"
    cases.append(("string_value", s, ["trd_values[2].trd[0]"]))
    s = plausible_summary()
    del s["trd_pairs"][1]["label"]
    cases.append(("no_label", s, ["trd_pairs[1]", "label"]))
    s = plausible_summary()
    s["success_curves"] = {"label": "x"}
    cases.append(("not_a_list", s, ["success_curves", "array"]))
    s = plausible_summary()
    s["success_curves"][0]["ci_high"] = s["success_curves"][0]["ci_high"][:3]
    cases.append(("short_ci", s, ["success_curves[0].ci_high"]))
    for tag, summary, words in cases:
        path = write_json(os.path.join(fx.tmp, f"bad_{tag}.json"), summary)
        r = run(path, os.path.join(fx.tmp, f"bad_{tag}"))
        expect(r.returncode == 2, f"{tag}: exit {r.returncode}, expected 2; stderr: {r.stderr}")
        for w in words + [path]:
            expect(w in r.stderr, f"{tag}: {w!r} not in message {r.stderr!r}")


def test_unreadable_input_exits_2(fx):
    bad = os.path.join(fx.tmp, "broken.json")
    with open(bad, "w") as f:
        f.write('{"success_curves": [')
    r = run(bad, os.path.join(fx.tmp, "broken"))
    expect(r.returncode == 2 and bad in r.stderr and "JSON" in r.stderr, f"broken JSON: {r.returncode} {r.stderr!r}")
    missing = os.path.join(fx.tmp, "does_not_exist.json")
    r = run(missing, os.path.join(fx.tmp, "missing"))
    expect(r.returncode == 2 and missing in r.stderr, f"missing file: {r.returncode} {r.stderr!r}")
    r = subprocess.run([sys.executable, SCRIPT, missing], capture_output=True, text=True)
    expect(r.returncode == 2 and "usage" in r.stderr, f"one argument: {r.returncode} {r.stderr!r}")
    top = write_json(os.path.join(fx.tmp, "list.json"), [1, 2])
    r = run(top, os.path.join(fx.tmp, "list"))
    expect(r.returncode == 2 and "object" in r.stderr, f"top-level array: {r.returncode} {r.stderr!r}")


def test_all_empty_skips_everything(fx):
    s = {"run": {"suite": "figurines", "git_commit": "x", "version": "0.1.0"},
         "success_curves": [], "trd_pairs": [], "trd_values": []}
    path = write_json(os.path.join(fx.tmp, "empty.json"), s)
    out = os.path.join(fx.tmp, "empty")
    r = run(path, out)
    expect(r.returncode == 0, f"exit {r.returncode}: {r.stderr}")
    for name in NAMES:
        expect(f"skipped {name}" in r.stdout, f"no 'skipped {name}' line in {r.stdout!r}")
    expect(os.listdir(out) == [], f"files written: {os.listdir(out)}")


def test_baseline_only_run(fx):
    """No perturbation metric and no refinement: only the histogram; stale figures are removed."""
    needs_matplotlib()
    s = plausible_summary()
    s["success_curves"] = []
    s["trd_pairs"] = []
    s["trd_values"] = s["trd_values"][:1]
    path = write_json(os.path.join(fx.tmp, "baseline_only.json"), s)
    out = os.path.join(fx.tmp, "baseline_only")
    os.makedirs(out)
    stale = os.path.join(out, "fig_success.svg")
    with open(stale, "w") as f:
        f.write("<svg/>")
    r = run(path, out)
    expect(r.returncode == 0, f"exit {r.returncode}: {r.stderr}")
    expect("skipped fig_success" in r.stdout and "skipped fig_trd_scatter" in r.stdout, r.stdout)
    expect(not os.path.exists(stale), "a stale fig_success.svg from an earlier run was kept")
    expect(sorted(os.listdir(out)) == ["fig_trd_hist.pdf", "fig_trd_hist.svg"], f"files: {sorted(os.listdir(out))}")
    texts, _ = svg_texts(os.path.join(out, "fig_trd_hist.svg"))
    expect("given/baseline (n=24)" in texts and X_HIST in texts, f"hist texts: {texts}")


def test_nulls_are_ignored(fx):
    needs_matplotlib()
    s = plausible_summary()
    # A curve of nothing but failures, a pair list with every 'after' failed, nulls everywhere else.
    s["success_curves"].append({"label": "given/broken", "phi_max": [0.0, 0.01], "success_rate": [None, None], "n": 0})
    s["success_curves"][0]["phi_max"][3] = None
    s["success_curves"][0]["ci_low"][6] = None
    s["trd_pairs"].append({"label": "given/crashed", "before": [0.4, None], "after": [None, None], "ids": ["a", "b"]})
    s["trd_values"].append({"label": "given/crashed", "trd": [None, None, None]})
    s["trd_values"][0]["trd"][0] = None
    path = write_json(os.path.join(fx.tmp, "nulls.json"), s)
    out = os.path.join(fx.tmp, "nulls")
    r = run(path, out)
    expect(r.returncode == 0, f"exit {r.returncode}: {r.stderr}")
    for name in NAMES:
        expect(os.path.isfile(os.path.join(out, f"{name}.svg")), f"{name}.svg missing")
    expect('note: success_curves "given/broken"' in r.stdout, r.stdout)
    texts, _ = svg_texts(os.path.join(out, "fig_trd_hist.svg"))
    expect("given/baseline (n=23)" in texts, f"null not dropped from the histogram count: {texts}")
    expect(not any("given/crashed" in t for t in texts), "an all-null series got a legend entry")

    # Every series all-null: the figure is skipped, not drawn empty.
    s = plausible_summary()
    s["trd_pairs"] = [{"label": "given/crashed", "before": [None], "after": [None]}]
    path = write_json(os.path.join(fx.tmp, "all_null_pairs.json"), s)
    out = os.path.join(fx.tmp, "all_null_pairs")
    r = run(path, out)
    expect(r.returncode == 0 and "skipped fig_trd_scatter: trd_pairs has no non-null values" in r.stdout,
           f"exit {r.returncode}: {r.stdout} {r.stderr}")
    expect(not os.path.exists(os.path.join(out, "fig_trd_scatter.svg")), "scatter drawn from all-null pairs")


def test_many_methods_use_wide_figure(fx):
    needs_matplotlib()
    s = plausible_summary()
    for i in range(3):
        c = dict(s["success_curves"][0])
        c["label"] = f"prompt/method-{i}"
        s["success_curves"].append(c)
        s["trd_values"].append({"label": f"prompt/method-{i}", "trd": [0.1 * i, 0.2, 1.99, 2.0, 0.0]})
    path = write_json(os.path.join(fx.tmp, "many.json"), s)
    out = os.path.join(fx.tmp, "many")
    r = run(path, out)
    expect(r.returncode == 0, f"exit {r.returncode}: {r.stderr}")
    for name in ("fig_success", "fig_trd_hist"):
        texts, root = svg_texts(os.path.join(out, f"{name}.svg"))
        expect(root.get("width") == "432pt", f"{name}: width {root.get('width')}, expected the 6 in figure")
        expect("prompt/method-2 (n=24)" in texts or "prompt/method-2 (n=5)" in texts, f"{name}: {texts}")


TESTS = [
    test_writes_every_file,
    test_svg_text_and_legends,
    test_svg_fonts_and_size,
    test_pdfs,
    test_byte_identical_reruns,
    test_missing_trd_values_exits_2,
    test_bad_nested_fields_exit_2,
    test_unreadable_input_exits_2,
    test_all_empty_skips_everything,
    test_baseline_only_run,
    test_nulls_are_ignored,
    test_many_methods_use_wide_figure,
]


def main():
    return run_tests(TESTS, Fixture, "atlas-figures-", "outputs")


if __name__ == "__main__":
    sys.exit(main())
