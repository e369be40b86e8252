#!/usr/bin/env python3
"""Holds the README and the docs to what the code does, on the points they have drifted on before.

Usage: test_readme_facts.py ATLAS_BENCH ROOT

The documents are README.md and every docs/*.md. Fails (exit 1, one line per finding, naming the
file) when
  * a document says a run is "reported as diverged" (the integration guard flags it
    integration_unstable);
  * a document gives a `ctest` command with options but without --test-dir or --preset (from the
    repository root such a command finds no tests);
  * a document calls the laplacian or chamfer weights the paper's without saying they stand in for
    SDS;
  * a document names an ATLAS_* variable that no code, script or CMake file has, or the variables'
    table (docs/setup.md) leaves out one that the code (getenv) or a script (${ATLAS_...}) reads;
  * a TRD threshold is stated that the code does not use: docs/commands.md gives standing as
    TRD <= 0.1 (reports, Warp parity), and refine's config defaults in docs/methods.md (the JSON
    block, check.trd_below 0.02 among them) differ from the config `atlas-bench refine` resolves
    and logs.
"""

import json
import os
import re
import subprocess
import sys
import tempfile

GETENV = re.compile(r'getenv\("(ATLAS_[A-Z0-9_]+)"\)')
SHELL_READ = re.compile(r"\$\{?(ATLAS_[A-Z0-9_]*[A-Z0-9])")
README_VAR = re.compile(r"\b(ATLAS_[A-Z0-9_]*[A-Z0-9])\b")
CODE = ["engine", "metrics", "methods", "harness", "reports"]  # the layers' folders
VARIABLES_DOC = "docs/setup.md"  # the table of environment variables
THRESHOLD_DOC = "docs/commands.md"  # evaluate's "Two TRD thresholds"
DEFAULTS_DOC = "docs/methods.md"  # atlas3d's "All keys with their defaults"


def files_under(root, folders, suffixes):
    """Paths of files with one of `suffixes` under root/folder for each folder."""
    out = []
    for folder in folders:
        for base, _, names in os.walk(os.path.join(root, folder)):
            out += [os.path.join(base, n) for n in names if n.endswith(suffixes)]
    return out


def read(path):
    with open(path, encoding="utf-8", errors="replace") as f:
        return f.read()


def documents(root):
    """{name: text} of README.md and every docs/*.md, names relative to root."""
    names = ["README.md"] + sorted(os.path.join("docs", n) for n in os.listdir(os.path.join(root, "docs"))
                                   if n.endswith(".md"))
    return {name: read(os.path.join(root, name)) for name in names}


def check_diverged(name, text):
    return [f"{name} says a run is 'reported as diverged'; the guard flags it integration_unstable"] \
        if re.search(r"reported\s+as\s+diverged", text) else []


def check_ctest(name, text):
    out = []
    for m in re.finditer(r"\bctest(\s+-[^`\n]*)", text):
        if "--test-dir" not in m.group(1) and "--preset" not in m.group(1):
            out.append(f"{name}: `ctest{m.group(1).rstrip()}` finds no tests from the root (add --test-dir build)")
    return out


def check_sds_weights(name, text):
    out = []
    text = re.sub(r"\s+", " ", text)
    for piece in re.split(r"(?<=[.;])\s", text):
        low = piece.lower()
        if re.search(r"laplacian|chamfer", low) and "paper's" in low and "weight" in low \
                and not re.search(r"stand-in|stands in|standing in|this project", low):
            out.append(f"{name} calls the laplacian/chamfer weights the paper's: {piece[:160]}")
    return out


def check_variables(root, docs):
    code = files_under(root, CODE, (".cpp", ".h"))
    scripts = files_under(root, ["scripts"], (".sh", ".sbatch")) + [os.path.join(root, "tests/reference/run_reference.sh")]
    read_by_code = {v for p in code for v in GETENV.findall(read(p))}
    read_by_scripts = {v for p in scripts for v in SHELL_READ.findall(read(p))}
    cmake = files_under(root, CODE + ["cmake"], ("CMakeLists.txt", ".cmake")) + \
        [os.path.join(root, n) for n in ("CMakeLists.txt", "CMakePresets.json")]
    anywhere = " ".join(read(p) for p in code + scripts + cmake
                        + files_under(root, ["tests"], (".py", ".sh", ".cpp", ".txt")))
    out = []
    if VARIABLES_DOC not in docs:
        out.append(f"{VARIABLES_DOC} is missing: it holds the table of environment variables")
    else:
        listed = set(README_VAR.findall(docs[VARIABLES_DOC]))
        out += [f"{VARIABLES_DOC} does not name {v}, which the code or a script reads"
                for v in sorted((read_by_code | read_by_scripts) - listed)]
    for name, text in docs.items():
        out += [f"{name} names {v}, which no code, script or CMake file has"
                for v in sorted(set(README_VAR.findall(text))) if v not in anywhere]
    return out


def check_thresholds(binary, root, docs):
    out = []
    if not re.search(r"TRD ≤ 0\.1|TRD <= 0\.1", docs.get(THRESHOLD_DOC, "")):
        out.append(f"{THRESHOLD_DOC} does not give the standing threshold TRD <= 0.1")
    for path, pattern in [("reports/store_rows.h", r"double threshold = 0\.1\b"),
                          ("tests/reference/test_warp_parity.py", r"STAND_TRD = 0\.1\b")]:
        if not re.search(pattern, read(os.path.join(root, path))):
            out.append(f"{path}: the standing threshold is no longer 0.1, as {THRESHOLD_DOC} says")
    block = re.search(r"All keys with their defaults:\s*```json\n(.*?)```", docs.get(DEFAULTS_DOC, ""), re.S)
    if not block:
        return out + [f"{DEFAULTS_DOC} has no JSON block of refine's defaults ('All keys with their defaults:')"]
    documented = json.loads(block.group(1))
    with tempfile.TemporaryDirectory() as tmp:
        mesh = os.path.join(tmp, "box.obj")  # stands as placed, so refine returns it before iteration 0
        with open(mesh, "w") as f:
            f.write("".join(f"v {x} {y} {z}\n" for z in (0, 0.8) for y in (-0.2, 0.2) for x in (-0.2, 0.2)))
            f.write("f 1 3 4 2\nf 5 6 8 7\nf 1 2 6 5\nf 2 4 8 6\nf 4 3 7 8\nf 3 1 5 7\n")
        r = subprocess.run([binary, "refine", mesh, "--method", "atlas3d", "--out", os.path.join(tmp, "out.obj"), "-q"],
                           capture_output=True, text=True, timeout=300)
        if r.returncode != 0:
            return out + [f"refine of a box failed (exit {r.returncode}): {r.stderr[-500:]}"]
        used = json.loads(read(os.path.join(tmp, "out.log.json")))["config"]
    if documented != used:
        out.append(f"{DEFAULTS_DOC}'s refine defaults differ from the config refine logs: {json.dumps(documented)} "
                   f"vs code {json.dumps(used)}")
    if used.get("check", {}).get("trd_below") != 0.02:
        out.append(f"the refine check's TRD threshold is no longer 0.02, as {DEFAULTS_DOC} says")
    return out


def main():
    binary, root = sys.argv[1], sys.argv[2]
    docs = documents(root)
    findings = []
    for name, text in docs.items():
        findings += check_diverged(name, text) + check_ctest(name, text) + check_sds_weights(name, text)
    findings += check_variables(root, docs) + check_thresholds(binary, root, docs)
    for f in findings:
        print("FAIL " + f)
    print(f"README and docs facts ({len(docs)} files): {len(findings)} findings")
    return 1 if findings else 0


if __name__ == "__main__":
    sys.exit(main())
