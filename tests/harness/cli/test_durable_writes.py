"""Durable writes, seen from the system calls: every file `atlas-bench` writes (a JSON result of
`evaluate`, a refined mesh and its log from `refine`) is written under a temporary name, flushed
(fsync of the file) before it is renamed into place, and its directory is flushed after the rename,
so that a power cut can leave neither a renamed empty file nor a lost rename. Traced with strace.

Usage: test_durable_writes.py BIN
"""
import os
import re
import shutil
import subprocess
import sys
import tempfile

TETRA = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n"
CALL = re.compile(r"^(\d+) +(\w+)\((.*)\) += (-?\d+)")


def trace(binary, args, log):
    """Runs BIN ARGS under strace (every thread); returns the exit status and the end of stderr.
    In the sanitizer build LeakSanitizer is turned off for it: it cannot run under ptrace."""
    cmd = ["strace", "-f", "-qq", "-e", "trace=openat,fsync,fdatasync,close,rename,renameat,renameat2",
           "-o", log, binary, *args]
    options = [o for o in os.environ.get("ASAN_OPTIONS", "").split(":") if o] + ["detect_leaks=0"]
    env = dict(os.environ, ASAN_OPTIONS=":".join(options))
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=300, env=env)
    return r.returncode, r.stderr.strip()[-400:]


def calls(log):
    """(pid, call, arguments, result) of each completed call in the log, in order."""
    out = []
    with open(log) as fh:
        for line in fh:
            m = CALL.match(line)
            if m:
                out.append((m.group(1), m.group(2), m.group(3), int(m.group(4))))
    return out


def quoted(args):
    """The quoted strings among a call's arguments."""
    return re.findall(r'"((?:[^"\\]|\\.)*)"', args)


def durable(log, target):
    """Problems with how `target` was written: renamed from a temporary that was flushed while
    open, and its directory opened and flushed after the rename."""
    seq = calls(log)
    renames = [i for i, c in enumerate(seq) if c[1].startswith("rename") and c[3] == 0 and
               quoted(c[2])[-1:] == [target]]
    if not renames:
        return [f"{target}: no rename into place"]
    problems = []
    i = renames[-1]
    pid, tmp = seq[i][0], quoted(seq[i][2])[0]
    # The temporary's descriptor: opened for writing, flushed before it was closed, before the rename.
    opened = [j for j in range(i) if seq[j][0] == pid and seq[j][1] == "openat" and quoted(seq[j][2])[:1] == [tmp]]
    if not opened:
        return [f"{target}: the temporary {tmp} was not opened by the renaming thread"]
    fd, flushed = str(seq[opened[-1]][3]), False
    for j in range(opened[-1] + 1, i):
        p, name, args, result = seq[j]
        if p != pid or args.split(",")[0].strip() != fd:
            continue
        if name in ("fsync", "fdatasync") and result == 0:
            flushed = True
        if name == "close":
            break
    if not flushed:
        problems.append(f"{target}: the temporary was renamed without an fsync of its contents")
    # After the rename: the directory opened and flushed.
    directory = os.path.dirname(target) or "."
    dir_fds = [str(c[3]) for c in seq[i + 1:] if c[0] == pid and c[1] == "openat" and
               quoted(c[2])[:1] == [directory] and "O_DIRECTORY" in c[2]]
    if not any(c[0] == pid and c[1] in ("fsync", "fdatasync") and c[2].strip() in dir_fds and c[3] == 0
               for c in seq[i + 1:]):
        problems.append(f"{target}: its directory {directory} was not flushed after the rename")
    return problems


def main():
    binary = sys.argv[1]
    if shutil.which("strace") is None:
        print("strace is not installed (scripts/setup.sh installs it)")
        return 1
    failures = []
    with tempfile.TemporaryDirectory() as tmp:
        mesh = os.path.join(tmp, "tetra.obj")
        with open(mesh, "w") as fh:
            fh.write(TETRA)
        log = os.path.join(tmp, "strace.log")
        cases = [
            (["evaluate", mesh, "--no-dso", "-q", "--json", os.path.join(tmp, "out", "eval.json")],
             [os.path.join(tmp, "out", "eval.json")]),
            (["refine", mesh, "--method", "baseline", "-q", "--out", os.path.join(tmp, "ref", "tetra.obj")],
             [os.path.join(tmp, "ref", "tetra.obj"), os.path.join(tmp, "ref", "tetra.log.json")]),
        ]
        for args, targets in cases:
            status, err = trace(binary, args, log)
            if status != 0:
                failures.append(f"{args[0]} exited {status} under strace: {err}")
                continue
            for target in targets:
                problems = durable(log, target)
                failures += problems
                print(("FAIL " if problems else "ok   ") + f"{args[0]}: {os.path.relpath(target, tmp)} "
                      "flushed, renamed into place, directory flushed")
    for f in failures:
        print("FAIL " + f)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
