"""Hostile and odd input files, generated here, through `atlas-bench evaluate`: each ends with exit
status 1, a message naming the file and the expected cause, within 1 s and 100 MB (peak resident
memory of the process, from getrusage of the children), and never a crash or a hang.

Usage: test_hostile_files.py BIN
"""
import os
import resource
import struct
import subprocess
import sys
import tempfile
import time

TETRA = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n"


def ply_binary_list(count):
    """A binary PLY whose one face claims `count` indices."""
    head = ("ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
            "property float z\nelement face 1\nproperty list uint uint vertex_indices\nend_header\n").encode()
    return head + bytes(36) + struct.pack("<I", count) + bytes(12)


def cases(tmp):
    """(name, bytes or a callable that makes the path, expected message part)."""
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


def main():
    binary = sys.argv[1]
    failures, worst_rss, worst_time = [], 0, 0.0
    with tempfile.TemporaryDirectory() as tmp:
        rows = []
        for name, content, expected in cases(tmp):
            path = os.path.join(tmp, name)
            if content == "dir":
                os.mkdir(path)
            elif content == "fifo":
                os.mkfifo(path)
            elif content != "missing":
                with open(path, "wb") as f:
                    f.write(content)
            t0 = time.monotonic()
            proc = subprocess.Popen([binary, "evaluate", path, "--no-dso", "-q", "--json", os.path.join(tmp, "out.json")],
                                    stdout=subprocess.PIPE, stderr=subprocess.PIPE)
            try:
                out, err = proc.communicate(timeout=20)
            except subprocess.TimeoutExpired:
                proc.kill()
                failures.append(f"{name}: hangs")
                continue
            seconds = time.monotonic() - t0
            rss_mb = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024  # the largest child so far
            if rss_mb > 100 and rss_mb > worst_rss:
                failures.append(f"{name}: peak resident memory {rss_mb:.0f} MB")
            worst_rss = max(worst_rss, rss_mb)
            text = (out + err).decode("utf-8", "replace")
            rows.append((name, proc.returncode, seconds, text))
            if proc.returncode < 0:
                failures.append(f"{name}: crashed with signal {-proc.returncode}")
            elif proc.returncode != 1:
                failures.append(f"{name}: exit {proc.returncode}, expected 1")
            if expected not in text or path not in text:
                failures.append(f"{name}: message lacks {expected!r} or the path: {text.strip()[-300:]}")
            worst_time = max(worst_time, seconds)
            if seconds > 1.0:
                failures.append(f"{name}: took {seconds:.2f} s")
        print(f"# Hostile files\n\n- files: {len(rows)}, clear errors: {len(rows) - len(failures)}, "
              f"slowest {worst_time:.2f} s, largest peak resident memory {worst_rss:.0f} MB, crashes "
              f"{sum(1 for f in failures if 'crashed' in f)}, hangs {sum(1 for f in failures if 'hangs' in f)}")
    for f in failures:
        print("FAIL " + f)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
