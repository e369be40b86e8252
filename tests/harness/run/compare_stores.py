#!/usr/bin/env python3
"""Compare two `atlas-bench run` stores: compare_stores.py A B.

The stores are equal when they hold the same relative file paths and every file matches: JSON files
(*.json) after parsing, with timing fields left out (any key named "seconds", "total_seconds",
"timings" or "wall_seconds", or ending in "_seconds", at any depth), every other file byte for byte.
Files whose name contains ".tmp." are the leftovers of an interrupted atomic write; a finished store
must have none, so they are reported as a difference (and not compared otherwise).

Exit status: 0 identical, 1 different, 2 usage error (wrong arguments, not a directory).
"""
import json
import math
import os
import sys

TIMING_KEYS = {"seconds", "total_seconds", "timings", "wall_seconds"}
SHOW = 8  # how many examples to print per kind of difference


def is_timing(key):
    return key in TIMING_KEYS or key.endswith("_seconds")


def list_files(root):
    """Relative paths (with '/') of every file under root, and those that are temporary."""
    files, temps = set(), set()
    for dirpath, dirnames, filenames in os.walk(root):
        dirnames.sort()
        for name in filenames:
            rel = os.path.relpath(os.path.join(dirpath, name), root).replace(os.sep, "/")
            (temps if ".tmp." in name else files).add(rel)
    return files, temps


def strip_timing(value):
    if isinstance(value, dict):
        return {k: strip_timing(v) for k, v in value.items() if not is_timing(k)}
    if isinstance(value, list):
        return [strip_timing(v) for v in value]
    return value


def same_scalar(a, b):
    if type(a) is not type(b):
        return False
    if isinstance(a, float) and math.isnan(a) and math.isnan(b):
        return True
    return a == b


def json_diffs(a, b, where, out, limit):
    """Appends to out up to limit descriptions of where a and b differ (JSON-pointer-like paths)."""
    if len(out) >= limit:
        return
    here = where or "/"
    if isinstance(a, dict) and isinstance(b, dict):
        for key in sorted(set(a) | set(b)):
            if len(out) >= limit:
                return
            path = f"{where}/{key}"
            if key not in b:
                out.append(f"{path}: only in A")
            elif key not in a:
                out.append(f"{path}: only in B")
            else:
                json_diffs(a[key], b[key], path, out, limit)
    elif isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            out.append(f"{here}: list length {len(a)} vs {len(b)}")
        for i, (x, y) in enumerate(zip(a, b)):
            if len(out) >= limit:
                return
            json_diffs(x, y, f"{where}/{i}", out, limit)
    elif not same_scalar(a, b):
        out.append(f"{here}: {short(a)} vs {short(b)}")


def short(value):
    text = json.dumps(value, sort_keys=True)
    return text if len(text) <= 60 else text[:57] + "..."


def load_json(path):
    with open(path, "rb") as fh:
        return json.loads(fh.read().decode("utf-8"))


def compare_file(a_root, b_root, rel):
    """None when equal, otherwise a list of lines describing the difference."""
    pa, pb = os.path.join(a_root, rel), os.path.join(b_root, rel)
    if rel.endswith(".json"):
        try:
            ja, jb = load_json(pa), load_json(pb)
        except (ValueError, UnicodeDecodeError) as err:
            with open(pa, "rb") as fa, open(pb, "rb") as fb:
                if fa.read() == fb.read():
                    return None
            return [f"not comparable as JSON ({err}) and the bytes differ"]
        diffs = []
        json_diffs(strip_timing(ja), strip_timing(jb), "", diffs, 5)
        return diffs or None
    with open(pa, "rb") as fa, open(pb, "rb") as fb:
        da, db = fa.read(), fb.read()
    if da == db:
        return None
    n = min(len(da), len(db))
    first = next((i for i in range(n) if da[i] != db[i]), n)
    return [f"bytes differ: sizes {len(da)} vs {len(db)}, first difference at byte {first}"]


def main(argv):
    if len(argv) != 3 or argv[1] in ("-h", "--help"):
        print("usage: compare_stores.py STORE_A STORE_B", file=sys.stderr)
        return 2
    a_root, b_root = argv[1], argv[2]
    for root in (a_root, b_root):
        if not os.path.isdir(root):
            print(f"compare_stores: {root} is not a directory", file=sys.stderr)
            return 2

    a_files, a_temps = list_files(a_root)
    b_files, b_temps = list_files(b_root)
    problems = 0

    def report(title, items):
        nonlocal problems
        items = sorted(items)
        if not items:
            return
        problems += len(items)
        print(f"{title}: {len(items)}")
        for item in items[:SHOW]:
            print(f"  {item}")
        if len(items) > SHOW:
            print(f"  ... and {len(items) - SHOW} more")

    report(f"temporary files left in A ({a_root})", a_temps)
    report(f"temporary files left in B ({b_root})", b_temps)
    report(f"only in A ({a_root})", a_files - b_files)
    report(f"only in B ({b_root})", b_files - a_files)

    differing = []
    for rel in sorted(a_files & b_files):
        diff = compare_file(a_root, b_root, rel)
        if diff:
            differing.append((rel, diff))
    if differing:
        problems += len(differing)
        print(f"files that differ: {len(differing)}")
        for rel, diff in differing[:SHOW]:
            print(f"  {rel}")
            for line in diff:
                print(f"      {line}")
        if len(differing) > SHOW:
            print(f"  ... and {len(differing) - SHOW} more")

    common = len(a_files & b_files)
    if problems:
        print(f"compare_stores: stores differ ({common} common files, {len(differing)} differ)")
        return 1
    print(f"compare_stores: identical ({common} files, timing fields ignored)")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
