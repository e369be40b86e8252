"""Draws the figures of an atlas-bench report from its summary.json.

    python3 reports/figures.py SUMMARY.json OUT_DIR

`atlas-bench report RUN` writes RUN/report/summary.json and runs this script with OUT_DIR =
RUN/report; index.html then embeds the SVGs. Each figure is written as OUT_DIR/NAME.svg and
OUT_DIR/NAME.pdf, sized for a paper column, without a title (the meaning is in the axis labels and
the legend):

  fig_success      success rate vs the perturbation bound phi_max (rad), one line per method label,
                   with a shaded 95 % interval where ci_low/ci_high are given (Atlas3D Fig. 9 / Tab. 2)
  fig_trd_scatter  TRD before (x) vs after (y) refinement, one marker per refined method, y = x dashed
  fig_trd_hist     histogram of TRD per method label, 20 shared bins over [0, 2]
  fig_dso_threshold  share of rows DSO's protocol calls unstable (rotation above the threshold) vs
                   the threshold, 1-90 degrees, one line per method label; DSO's 20 degrees dotted

Input (every list may be empty; its figure is then skipped and a line says so):

  {
    "run": {"suite": "...", "git_commit": "...", "version": "..."},            (optional)
    "success_curves": [{"label": str, "phi_max": [num], "success_rate": [num],
                        "ci_low": [num] (optional), "ci_high": [num] (optional), "n": int (optional)}],
    "trd_pairs":      [{"label": str, "before": [num], "after": [num], "ids": [str] (optional)}],
    "trd_values":     [{"label": str, "trd": [num]}],
    "dso":            {"threshold_deg": num, "groups": [{"label": str, "threshold_deg": [num],
                       "share_above": [num]}]}                                        (optional)
  }

Arrays that run in parallel (phi_max / success_rate / ci_low / ci_high, before / after / ids) must
have the same length. A null (or non-finite) number marks a failed item: that point is left out.

The outputs are byte-reproducible: fixed svg.hashsalt, no dates or tool versions in the metadata,
text kept as text in the SVG (svg.fonttype = none) so it stays small and searchable, TrueType fonts
embedded in the PDF. A figure that is skipped has its old files from an earlier run removed, so the
report never shows a stale figure.

Exit status: 0 when done (the files written are printed, one a line), 2 on bad usage or bad input
(the message names the file and the field), 1 when an output file cannot be written, 3 when
matplotlib cannot be imported. The validation
needs only the standard library; when matplotlib is missing from the interpreter that runs this
script (e.g. a pyenv python3 first on PATH) and Debian's /usr/bin/python3 is a different
interpreter, the script runs itself again under /usr/bin/python3 (Debian: python3-matplotlib).
"""
import json
import math
import os
import sys

FIGURES = ("fig_success", "fig_trd_scatter", "fig_trd_hist", "fig_dso_threshold")
FORMATS = ("svg", "pdf")
SYSTEM_PYTHON = "/usr/bin/python3"
REEXEC_GUARD = "ATLAS_BENCH_FIGURES_REEXEC"

TRD_MAX = 2.0          # TRD lies in [0, 2]
TRD_BINS = 20
SMALL = (3.5, 2.6)     # single column, inches
WIDE = (6.0, 3.2)      # when the legend needs room beside the axes
MAX_INSIDE_LEGEND = 3  # more series than this: wide figure, legend outside on the right


class InputError(Exception):
    pass


# ----------------------------------------------------------------------------------------------
# Validation (standard library only)

def _is_number(x):
    return isinstance(x, (int, float)) and not isinstance(x, bool)


def _numbers(entry, key, where, required=True):
    """The array entry[key] as a list of float-or-None (None for null or non-finite values)."""
    if key not in entry:
        if required:
            raise InputError(f"{where}: missing field \"{key}\"")
        return None
    arr = entry[key]
    if arr is None and not required:
        return None
    if not isinstance(arr, list):
        raise InputError(f"{where}.{key}: expected an array of numbers, got {type(arr).__name__}")
    out = []
    for i, x in enumerate(arr):
        if x is None:
            out.append(None)
        elif _is_number(x):
            out.append(float(x) if math.isfinite(x) else None)
        else:
            raise InputError(f"{where}.{key}[{i}]: expected a number or null, got {json.dumps(x)}")
    return out


def _label(entry, where):
    if "label" not in entry:
        raise InputError(f"{where}: missing field \"label\"")
    label = entry["label"]
    if not isinstance(label, str) or not label:
        raise InputError(f"{where}.label: expected a non-empty string, got {json.dumps(label)}")
    return label


def _same_length(where, ref_key, ref, others):
    for key, arr in others:
        if arr is not None and len(arr) != len(ref):
            raise InputError(f"{where}.{key}: length {len(arr)} differs from {ref_key} length {len(ref)}")


def _entries(summary, key):
    if key not in summary:
        raise InputError(f"missing field \"{key}\" (an array, possibly empty)")
    arr = summary[key]
    if not isinstance(arr, list):
        raise InputError(f"field \"{key}\": expected an array, got {type(arr).__name__}")
    for i, e in enumerate(arr):
        if not isinstance(e, dict):
            raise InputError(f"{key}[{i}]: expected an object, got {type(e).__name__}")
    return arr


def parse_summary(summary):
    """Checks the summary and returns (curves, pairs, values) with nulls dropped, as plain lists.

    The optional "dso" part is read by parse_dso."""
    if not isinstance(summary, dict):
        raise InputError(f"top level: expected an object, got {type(summary).__name__}")
    if "run" in summary and not isinstance(summary["run"], dict):
        raise InputError("field \"run\": expected an object")

    curves = []
    for i, e in enumerate(_entries(summary, "success_curves")):
        where = f"success_curves[{i}]"
        label = _label(e, where)
        phi = _numbers(e, "phi_max", where)
        rate = _numbers(e, "success_rate", where)
        lo = _numbers(e, "ci_low", where, required=False)
        hi = _numbers(e, "ci_high", where, required=False)
        _same_length(where, "phi_max", phi, [("success_rate", rate), ("ci_low", lo), ("ci_high", hi)])
        n = e.get("n")
        if n is not None and not (isinstance(n, int) and not isinstance(n, bool) and n >= 0):
            raise InputError(f"{where}.n: expected a non-negative integer, got {json.dumps(n)}")
        line = sorted((p, r) for p, r in zip(phi, rate) if p is not None and r is not None)
        band = []
        if lo is not None and hi is not None:
            band = sorted((p, l, h) for p, l, h in zip(phi, lo, hi)
                          if p is not None and l is not None and h is not None)
        curves.append({"label": label, "n": n, "line": line, "band": band})

    pairs = []
    for i, e in enumerate(_entries(summary, "trd_pairs")):
        where = f"trd_pairs[{i}]"
        label = _label(e, where)
        before = _numbers(e, "before", where)
        after = _numbers(e, "after", where)
        _same_length(where, "before", before, [("after", after)])
        ids = e.get("ids")
        if ids is not None:
            if not isinstance(ids, list):
                raise InputError(f"{where}.ids: expected an array of strings")
            _same_length(where, "before", before, [("ids", ids)])
        points = [(b, a) for b, a in zip(before, after) if b is not None and a is not None]
        pairs.append({"label": label, "points": points})

    values = []
    for i, e in enumerate(_entries(summary, "trd_values")):
        where = f"trd_values[{i}]"
        label = _label(e, where)
        trd = [x for x in _numbers(e, "trd", where) if x is not None]
        values.append({"label": label, "trd": trd})
    return curves, pairs, values


def parse_dso(summary):
    """The DSO curves of a checked summary: (threshold, [{"label", "line"}]); ([], 20) without them."""
    dso = summary.get("dso")
    if dso is None:
        return 20.0, []
    if not isinstance(dso, dict):
        raise InputError("field \"dso\": expected an object")
    threshold = dso.get("threshold_deg", 20.0)
    if not _is_number(threshold):
        raise InputError(f"dso.threshold_deg: expected a number, got {json.dumps(threshold)}")
    groups = []
    for i, e in enumerate(_entries(dso, "groups")):
        where = f"dso.groups[{i}]"
        label = _label(e, where)
        ts = _numbers(e, "threshold_deg", where)
        share = _numbers(e, "share_above", where)
        _same_length(where, "threshold_deg", ts, [("share_above", share)])
        groups.append({"label": label, "line": sorted((t, s) for t, s in zip(ts, share)
                                                      if t is not None and s is not None)})
    return float(threshold), groups


def load_summary(path):
    """The checked summary at `path`: (curves, pairs, values, dso), as parse_summary and parse_dso give them."""
    try:
        with open(path, encoding="utf-8") as f:
            summary = json.load(f)
    except OSError as err:
        raise InputError(f"cannot read: {err.strerror}")
    except (ValueError, UnicodeDecodeError) as err:
        raise InputError(f"not valid JSON: {err}")
    return (*parse_summary(summary), parse_dso(summary))


# ----------------------------------------------------------------------------------------------
# Drawing

def _import_matplotlib():
    try:
        import matplotlib
    except ImportError:
        here = os.path.realpath(sys.executable or "")
        if (os.environ.get(REEXEC_GUARD) != "1" and os.path.exists(SYSTEM_PYTHON)
                and os.path.realpath(SYSTEM_PYTHON) != here):
            os.environ[REEXEC_GUARD] = "1"
            sys.stdout.flush()
            os.execv(SYSTEM_PYTHON, [SYSTEM_PYTHON, os.path.abspath(__file__)] + sys.argv[1:])
        print(f"figures.py: matplotlib is not importable from {sys.executable}"
              f" (Debian: apt-get install python3-matplotlib)", file=sys.stderr)
        sys.exit(3)
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    matplotlib.rcParams.update({
        "svg.hashsalt": "atlas-bench",
        "svg.fonttype": "none",
        "pdf.fonttype": 42,
        "font.family": "DejaVu Sans",
        "font.size": 8,
        "axes.labelsize": 8,
        "xtick.labelsize": 8,
        "ytick.labelsize": 8,
        "legend.fontsize": 8,
        "legend.frameon": False,
        "axes.spines.top": False,
        "axes.spines.right": False,
        "axes.linewidth": 0.8,
        "axes.grid": True,
        "grid.color": "#d9d9d9",
        "grid.linewidth": 0.5,
        "lines.linewidth": 1.2,
        "lines.markersize": 4,
        "figure.dpi": 100,
        "savefig.dpi": 300,
        "path.simplify": False,
    })
    return matplotlib, plt


COLORS = ["#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#17becf",
          "#7f7f7f", "#bcbd22"]
MARKERS = ["o", "s", "^", "D", "v", "P", "X", "*", "<", ">"]
LINESTYLES = ["-", "--", "-.", ":"]


def _style(i):
    return COLORS[i % len(COLORS)], MARKERS[i % len(MARKERS)], LINESTYLES[(i // len(COLORS)) % len(LINESTYLES)]


def _new_figure(plt, n_series):
    wide = n_series > MAX_INSIDE_LEGEND
    fig = plt.figure(figsize=WIDE if wide else SMALL, layout="constrained")
    return fig, fig.add_subplot(), wide


def _legend(ax, wide, loc="best"):
    if wide:
        ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0)
    else:
        ax.legend(loc=loc)


def _with_n(label, n):
    return f"{label} (n={n})"


def draw_success(plt, curves):
    curves = [c for c in curves if c["line"]]
    fig, ax, wide = _new_figure(plt, len(curves) + any(c["band"] for c in curves))
    any_band = False
    xmax = 0.0
    for i, c in enumerate(curves):
        color, marker, ls = _style(i)
        xs = [p for p, _ in c["line"]]
        ys = [r for _, r in c["line"]]
        xmax = max(xmax, max(xs))
        label = c["label"] if c["n"] is None else _with_n(c["label"], c["n"])
        if c["band"]:
            any_band = True
            ax.fill_between([p for p, _, _ in c["band"]], [l for _, l, _ in c["band"]],
                            [h for _, _, h in c["band"]], color=color, alpha=0.18, linewidth=0)
        ax.plot(xs, ys, color=color, marker=marker, linestyle=ls, label=label)
    ax.set_xlim(0.0, xmax if xmax > 0 else 1.0)
    ax.set_ylim(0.0, 1.02)
    ax.set_xlabel("perturbation bound φ_max (rad)")
    ax.set_ylabel("success rate (fraction standing)")
    handles, labels = ax.get_legend_handles_labels()
    if any_band:
        from matplotlib.patches import Patch
        handles.append(Patch(facecolor="#7f7f7f", alpha=0.35, linewidth=0))
        labels.append("95% interval")
    if wide:
        ax.legend(handles, labels, loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0)
    else:
        ax.legend(handles, labels, loc="best")
    return fig


def draw_trd_scatter(plt, pairs):
    pairs = [p for p in pairs if p["points"]]
    fig, ax, wide = _new_figure(plt, len(pairs) + 1)
    top = 0.0
    for i, p in enumerate(pairs):
        color, marker, _ = _style(i)
        xs = [b for b, _ in p["points"]]
        ys = [a for _, a in p["points"]]
        top = max(top, max(xs), max(ys))
        ax.scatter(xs, ys, color=color, marker=marker, s=14, alpha=0.85, linewidths=0.4,
                   edgecolors="white", label=_with_n(p["label"], len(xs)), zorder=3)
    lim = max(0.5, top * 1.05)
    # The diagonal gets many vertices so that the legend's "best" placement, which looks at
    # vertices only, keeps off it.
    diag = [lim * k / 64 for k in range(65)]
    ax.plot(diag, diag, color="#555555", linestyle="--", linewidth=0.8, label="y = x (unchanged)", zorder=2)
    ax.set_xlim(0.0, lim)
    ax.set_ylim(0.0, lim)
    ax.set_aspect("equal", adjustable="box")
    ax.set_xlabel("TRD before refinement")
    ax.set_ylabel("TRD after refinement")
    _legend(ax, wide)
    return fig


def draw_trd_hist(plt, values):
    import numpy as np
    from matplotlib.ticker import MaxNLocator
    values = [v for v in values if v["trd"]]
    fig, ax, wide = _new_figure(plt, len(values))
    bins = np.linspace(0.0, TRD_MAX, TRD_BINS + 1)
    # Values outside [0, 2] (which TRD cannot take) are counted in the first or last bin.
    data = [np.clip(np.asarray(v["trd"], dtype=float), 0.0, TRD_MAX) for v in values]
    colors = [_style(i)[0] for i in range(len(values))]
    labels = [_with_n(v["label"], len(v["trd"])) for v in values]
    ax.hist(data, bins=bins, color=colors, label=labels, histtype="bar", rwidth=0.9)
    ax.set_xlim(0.0, TRD_MAX)
    ax.set_xticks(np.linspace(0.0, TRD_MAX, 5))
    ax.yaxis.set_major_locator(MaxNLocator(integer=True))
    ax.grid(axis="x", visible=False)
    ax.set_xlabel("TRD (time-averaged rotation deviation)")
    ax.set_ylabel("meshes")
    _legend(ax, wide)
    return fig


def draw_dso_threshold(plt, dso):
    threshold, groups = dso
    groups = [g for g in groups if g["line"]]
    fig, ax, wide = _new_figure(plt, len(groups) + 1)
    for i, g in enumerate(groups):
        color, _, ls = _style(i)
        ax.plot([t for t, _ in g["line"]], [100 * s for _, s in g["line"]], color=color, linestyle=ls,
                label=g["label"])
    ax.axvline(threshold, color="#555555", linestyle=":", linewidth=0.8, label=f"DSO's {threshold:g}°")
    ax.set_xlim(0.0, 90.0)
    ax.set_ylim(0.0, 102.0)
    ax.set_xlabel("threshold on the rotation at equilibrium (degrees)")
    ax.set_ylabel("unstable (% of rows)")
    _legend(ax, wide)
    return fig


def _save(fig, out_dir, name):
    written = []
    for fmt in FORMATS:
        path = os.path.join(out_dir, f"{name}.{fmt}")
        tmp = os.path.join(out_dir, f".{name}.{fmt}.tmp")
        if fmt == "svg":
            metadata = {"Date": None, "Creator": None}
        else:
            metadata = {"CreationDate": None, "ModDate": None, "Creator": None, "Producer": None}
        try:
            fig.savefig(tmp, format=fmt, metadata=metadata)
            os.replace(tmp, path)
        except BaseException:
            if os.path.exists(tmp):
                os.remove(tmp)
            raise
        written.append(path)
    return written


def _remove_stale(out_dir, name):
    removed = []
    for fmt in FORMATS:
        path = os.path.join(out_dir, f"{name}.{fmt}")
        if os.path.exists(path):
            os.remove(path)
            removed.append(path)
    return removed


def main(argv):
    if len(argv) != 3:
        print("usage: python3 reports/figures.py SUMMARY.json OUT_DIR", file=sys.stderr)
        return 2
    summary_path, out_dir = argv[1], argv[2]
    try:
        curves, pairs, values, dso = load_summary(summary_path)
    except InputError as err:
        print(f"figures.py: {summary_path}: {err}", file=sys.stderr)
        return 2

    try:
        os.makedirs(out_dir, exist_ok=True)
    except OSError as err:
        print(f"figures.py: cannot create output directory {out_dir}: {err.strerror}", file=sys.stderr)
        return 2
    plans = [
        ("fig_success", draw_success, curves, "success_curves", lambda c: c["line"]),
        ("fig_trd_scatter", draw_trd_scatter, pairs, "trd_pairs", lambda p: p["points"]),
        ("fig_trd_hist", draw_trd_hist, values, "trd_values", lambda v: v["trd"]),
    ]
    # The DSO figure's series is its one (threshold, groups) pair; it has data when any group has a line.
    dso_series = [{"label": "dso", "threshold": dso[0], "groups": dso[1]}]
    plans.append(("fig_dso_threshold", lambda p, s: draw_dso_threshold(p, (s[0]["threshold"], s[0]["groups"])),
                  dso_series, "dso", lambda d: any(g["line"] for g in d["groups"])))
    # matplotlib is imported (which may re-run this script under another interpreter) only when
    # there is something to draw, and before anything is printed or removed.
    plt = None
    if any(has_data(s) for _, _, series, _, has_data in plans for s in series):
        _, plt = _import_matplotlib()
    for name, draw, series, key, has_data in plans:
        for s in series:
            if not has_data(s):
                print(f"note: {key} \"{s['label']}\" has no non-null values; left out of {name}")
        if not any(has_data(s) for s in series):
            why = "is empty" if not series else "has no non-null values"
            print(f"skipped {name}: {key} {why}")
            for path in _remove_stale(out_dir, name):
                print(f"removed stale {path}")
            continue
        fig = draw(plt, series)
        try:
            written = _save(fig, out_dir, name)
        except OSError as err:
            print(f"figures.py: cannot write {name} in {out_dir}: {err.strerror or err}", file=sys.stderr)
            return 1
        finally:
            plt.close(fig)
        for path in written:
            print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
