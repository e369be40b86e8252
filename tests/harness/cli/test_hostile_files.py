"""Hostile and odd input files, generated here, through `atlas-bench evaluate`: each ends with the
expected exit status, a message naming the file and the expected cause, within 1 s and 100 MB (peak
resident memory of that process, from wait4), and never a crash, an abort or a hang. The JSON file
is always written and always valid UTF-8. Files that refer to others are also read by `place`,
which must fail the same way without writing its output.

Usage: test_hostile_files.py BIN [--table]   (--table: print each case's exit status, message, peak
memory and time as a Markdown table, and exit 0 whatever they are: the closing note's before/after)
"""
import json
import os
import signal
import struct
import subprocess
import sys
import tempfile
import threading
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from hostile_cases import ROUND_TWO, TETRA  # noqa: E402

SECONDS, MEGABYTES, HANG = 1.0, 100, 20


def ply_binary_list(count):
    """A binary PLY whose one face claims `count` indices."""
    head = ("ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
            "property float z\nelement face 1\nproperty list uint uint vertex_indices\nend_header\n").encode()
    return head + bytes(36) + struct.pack("<I", count) + bytes(12)


def first_round():
    """The first hardening round's files: (name, bytes or a kind, message part), all exit 1."""
    many = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf" + " 1" * 70000 + "\n"
    return [
        ("comment-header.off", b"OFF\n# c\n1000000000 1 0\n0 0 0\n", "declares 1000000000 vertices"),
        ("lead-comment.off", b"# a\nOFF\n1000000000 1 0\n", "declares 1000000000 vertices"),
        ("same-line.off", b"OFF 1000000000 1 0\n0 0 0\n", "declares 1000000000 vertices"),
        ("list.ply", ply_binary_list(0xFFFFFFF0), "declares a list of 4294967280 items"),
        ("count.ply", b"ply\nformat ascii 1.0\nelement vertex 4000000000\nproperty float x\nend_header\n0\n",
         "declares 4000000000 'vertex' elements"),
        ("long-face.obj", many.encode(), "more than 65536 corners"),
        ("huge-face.obj", ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf" + " 1" * 3000000 + "\n").encode(), "more than 65536 corners"),
        ("nan.obj", ("v 0 nan 0\n" + TETRA).encode(), "coordinate 2 ('nan') is not a finite number"),
        ("inf.obj", ("v inf 0 0\n" + TETRA).encode(), "coordinate 1 ('inf') is not a finite number"),
        ("1e400.obj", ("v 0 0 1e400\n" + TETRA).encode(), "('1e400') is not a finite number"),
        ("garbage.obj", ("v 0 0 0xyz\n" + TETRA).encode(), "'0xyz' is not a number"),
        ("exponent.obj", ("v 0 0 3.1+e2\n" + TETRA).encode(), "'3.1+e2' is not a number"),
        ("index.obj", b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1abc 2 3\n", "face corner '1abc' is not an index"),
        ("range.obj", b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n", "face refers to vertex 9 but 3 are defined"),
        ("utf16.obj", b"\xff\xfe" + "".join(c + "\0" for c in TETRA).encode("latin-1"), "UTF-16"),
        ("empty.obj", b"", "empty file"),
        ("cloud.ply", b"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                      b"end_header\n0 0 0\n1 0 0\n0 1 0\n", "point cloud: no faces"),
        ("flat.obj", b"v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\nf 2 4 3\n", "is flat"),
        ("a directory", "dir", "is a directory"),
        ("fifo.obj", "fifo", "not a regular file"),
        ("missing.obj", "missing", "no such file"),
        ("odd name \u00e9 ; $(x).obj", ("v 0 0 nan\n" + TETRA).encode(), "is not a finite number"),
    ]


def as_round_two(name, content, expected):
    """A first-round file as a round-two case."""
    def make(folder):
        path = os.path.join(folder, name)
        if content == "dir":
            os.mkdir(path)
        elif content == "fifo":
            os.mkfifo(path)
        elif content != "missing":
            with open(path, "wb") as f:
                f.write(content)
        return path
    return name, make, (1, expected)


def run_measured(args):
    """(exit status, stdout + stderr, seconds, peak resident MB) of one process; killed after HANG s."""
    out = tempfile.TemporaryFile()
    t0 = time.monotonic()
    proc = subprocess.Popen(args, stdout=out, stderr=subprocess.STDOUT)
    timer = threading.Timer(HANG, lambda: os.kill(proc.pid, signal.SIGKILL))
    timer.start()
    _, status, usage = os.wait4(proc.pid, 0)
    timer.cancel()
    proc.returncode = os.waitstatus_to_exitcode(status)
    seconds = time.monotonic() - t0
    out.seek(0)
    text = out.read().decode("utf-8", "replace")
    return proc.returncode, text, seconds, usage.ru_maxrss / 1024


def strict_json(path):
    """The document at `path` read as strict UTF-8 JSON, or the reason it is not."""
    try:
        with open(path, encoding="utf-8", errors="strict") as f:
            return json.load(f), ""
    except (OSError, ValueError) as e:
        return None, str(e)


def refers_to_others(name):
    return name.startswith(("gltf-", "obj-mtllib"))


def check(binary, name, make, expected, tmp, rows, failures):
    folder = os.path.join(tmp, "case-%d" % len(rows))
    os.makedirs(folder)
    path = make(folder)
    shown = os.fsdecode(path) if isinstance(path, bytes) else path
    json_out = os.path.join(folder, "out.json")
    status, text, seconds, mb = run_measured([binary, "evaluate", path, "--no-dso", "-q", "--json", json_out])
    rows.append((name, status, text.strip().splitlines()[-1][:160] if text.strip() else "", mb, seconds))
    want_status, want_text = expected
    fail = lambda what: failures.append(f"{name}: {what}")  # noqa: E731
    if status == -signal.SIGKILL and seconds >= HANG:
        return fail("hangs")
    if status < 0:
        return fail(f"crashed with signal {-status}")
    if status != want_status:
        fail(f"exit {status}, expected {want_status}: {text.strip()[-300:]}")
    if want_status != 0 and (want_text not in text or shown.encode("utf-8", "surrogateescape").decode("utf-8", "replace") not in text):
        fail(f"message lacks {want_text!r} or the path: {text.strip()[-300:]}")
    if seconds > SECONDS:
        fail(f"took {seconds:.2f} s")
    if mb > MEGABYTES:
        fail(f"peak resident memory {mb:.0f} MB")
    doc, why = strict_json(json_out)
    if doc is None:
        fail(f"no valid UTF-8 JSON written: {why}")
    elif want_status != 0 and not doc["meshes"][0]["error"]:
        fail("the record has no error")
    if refers_to_others(name):
        placed = os.path.join(folder, "placed.obj")
        pstatus, ptext, _, _ = run_measured([binary, "place", path, "--out", placed])
        if pstatus != want_status:
            fail(f"place: exit {pstatus}, expected {want_status}: {ptext.strip()[-200:]}")
        if want_status != 0 and os.path.exists(placed):
            fail("place wrote its output from a refused reference")


def main():
    binary = sys.argv[1]
    table = "--table" in sys.argv
    cases = [as_round_two(*c) for c in first_round()] + ROUND_TWO
    failures, rows = [], []
    with tempfile.TemporaryDirectory() as tmp:
        for name, make, expected in cases:
            check(binary, name, make, expected, tmp, rows, failures)
    if table:
        print("| case | exit | message (last line) | peak MB | s |\n|---|---:|---|---:|---:|")
        for name, status, text, mb, s in rows:
            print(f"| {name} | {status} | {text.replace('|', '/')} | {mb:.0f} | {s:.2f} |")
        return 0
    print(f"# Hostile files\n\n- files: {len(rows)}, failed checks: {len(failures)}, slowest "
          f"{max(r[4] for r in rows):.2f} s, largest peak resident memory {max(r[3] for r in rows):.0f} MB")
    for f in failures:
        print("FAIL " + f)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
