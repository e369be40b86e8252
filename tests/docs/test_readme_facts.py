#!/usr/bin/env python3
"""Holds the README to what the code does, on the points it has drifted on before.

Usage: test_readme_facts.py ATLAS_BENCH ROOT

Fails (exit 1, one line per finding) when README.md
  * says a run is "reported as diverged" (the integration guard flags it integration_unstable);
  * gives a `ctest` command with options but without --test-dir or --preset (from the repository
    root such a command finds no tests);
  * calls the laplacian or chamfer weights the paper's without saying they stand in for SDS;
  * names an ATLAS_* variable that no code, script or CMake file has, or leaves out one that the
    code (getenv) or a script (${ATLAS_...}) reads;
  * states a TRD threshold the code does not use: standing is TRD <= 0.1 (reports, Warp parity),
    and its refine config defaults (the JSON block, check.trd_below 0.02 among them) differ from
    the config `atlas-bench refine` resolves and logs.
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


def check_diverged(readme):
    return ["README says a run is 'reported as diverged'; the guard flags it integration_unstable"] \
        if re.search(r"reported\s+as\s+diverged", readme) else []


def check_ctest(readme):
    out = []
    for m in re.finditer(r"\bctest(\s+-[^`\n]*)", readme):
        if "--test-dir" not in m.group(1) and "--preset" not in m.group(1):
            out.append(f"README: `ctest{m.group(1).rstrip()}` finds no tests from the root (add --test-dir build)")
    return out


def check_sds_weights(readme):
    out = []
    text = re.sub(r"\s+", " ", readme)
    for piece in re.split(r"(?<=[.;])\s", text):
        low = piece.lower()
        if re.search(r"laplacian|chamfer", low) and "paper's" in low and "weight" in low \
                and not re.search(r"stand-in|stands in|standing in|this project", low):
            out.append(f"README calls the laplacian/chamfer weights the paper's: {piece[:160]}")
    return out


def check_variables(root, readme):
    code = files_under(root, ["harness", "metrics", "methods", "reports"], (".cpp", ".h"))
    scripts = files_under(root, ["scripts"], (".sh", ".sbatch")) + [os.path.join(root, "tests/reference/run_reference.sh")]
    read_by_code = {v for p in code for v in GETENV.findall(read(p))}
    read_by_scripts = {v for p in scripts for v in SHELL_READ.findall(read(p))}
    anywhere = " ".join(read(p) for p in code + scripts + files_under(root, ["tests"], (".py", ".sh", ".cpp", ".txt"))
                        + [os.path.join(root, "CMakeLists.txt")])
    named = set(README_VAR.findall(readme))
    out = [f"README does not name {v}, which the code or a script reads" for v in sorted((read_by_code | read_by_scripts) - named)]
    out += [f"README names {v}, which no code, script or CMake file has" for v in sorted(named) if v not in anywhere]
    return out


def check_thresholds(binary, root, readme):
    out = []
    if not re.search(r"TRD ≤ 0\.1|TRD <= 0\.1", readme):
        out.append("README does not give the standing threshold TRD <= 0.1")
    for path, pattern in [("reports/store_rows.h", r"double threshold = 0\.1\b"),
                          ("tests/reference/test_warp_parity.py", r"STAND_TRD = 0\.1\b")]:
        if not re.search(pattern, read(os.path.join(root, path))):
            out.append(f"{path}: the standing threshold is no longer 0.1, as the README says")
    block = re.search(r"All keys with their defaults:\s*```json\n(.*?)```", readme, re.S)
    if not block:
        return out + ["README has no JSON block of refine's defaults ('All keys with their defaults:')"]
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
        out.append(f"README's refine defaults differ from the config refine logs: README {json.dumps(documented)} "
                   f"vs code {json.dumps(used)}")
    if used.get("check", {}).get("trd_below") != 0.02:
        out.append("the refine check's TRD threshold is no longer 0.02, as the README says")
    return out


def main():
    binary, root = sys.argv[1], sys.argv[2]
    readme = read(os.path.join(root, "README.md"))
    findings = (check_diverged(readme) + check_ctest(readme) + check_sds_weights(readme) +
                check_variables(root, readme) + check_thresholds(binary, root, readme))
    for f in findings:
        print("FAIL " + f)
    print(f"README facts: {len(findings)} findings")
    return 1 if findings else 0


if __name__ == "__main__":
    sys.exit(main())
