"""Shared fixtures of the atlas_bench package's tests: the command line they are checked against
(ATLAS_BENCH_BIN, default build/atlas-bench), the corpus, and the shapes."""
import json
import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
BIN = os.environ.get("ATLAS_BENCH_BIN", str(ROOT / "build" / "atlas-bench"))
CACHE = pathlib.Path(os.environ.get("ATLAS_BENCH_CACHE", pathlib.Path.home() / ".cache" / "atlas-bench"))
CORPUS = CACHE / "cgal" / "data" / "meshes"
SHAPES = ROOT / "prompts" / "shapes"


def argument(a):
    """A command-line argument: bytes (a file name that is no text) as they are, anything else as str."""
    return a if isinstance(a, bytes) else str(a)


def cli(*args, check=True, timeout=600):
    """Runs the command line; returns the finished process (stdout and stderr as text)."""
    p = subprocess.run([BIN, *map(argument, args)], capture_output=True, text=True, timeout=timeout,
                       errors="replace")
    if check and p.returncode != 0:
        raise AssertionError(f"atlas-bench {' '.join(map(str, args))}: exit {p.returncode}\n{p.stderr}")
    return p


def cli_records(tmp_path, *args):
    """The records `atlas-bench evaluate ... --json` writes."""
    out = tmp_path / f"evaluate-{len(list(tmp_path.iterdir()))}.json"
    cli("evaluate", *args, "--json", out, "-q", check=False)
    return json.loads(out.read_text())


@pytest.fixture(scope="session")
def corpus():
    if not CORPUS.is_dir():
        pytest.fail(f"{CORPUS}: no corpus (run scripts/setup.sh)")
    return CORPUS
