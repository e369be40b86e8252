#!/usr/bin/env bash
# The atlas_bench package as a user gets it: `pip install .` from this checkout into the test venv
# (scripts/setup_python.sh: torch, numpy, pandas, pytest and the build requirements), then its
# tests (tests/python) with pytest, against the command line in build/ (scripts/build.sh first).
# The package's build shares the release build's compiled objects through ccache.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
venv="$(bash scripts/setup_python.sh | tail -n 1)"
"$venv/bin/python" -m pip install --quiet --disable-pip-version-check --no-build-isolation --no-deps .
ATLAS_BENCH_BIN="$PWD/build/atlas-bench" "$venv/bin/python" -m pytest -q tests/python "$@"
