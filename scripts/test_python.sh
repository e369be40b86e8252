#!/usr/bin/env bash
# The atlas_bench package as a user gets it: `pip install .` from this checkout into the test venv
# (scripts/setup_python.sh: torch, numpy, pandas, pytest and the build requirements), then its
# tests (tests/python) with pytest, against the command line in build/ (scripts/build.sh first).
# Then `pip wheel`: the wheel goes into a new venv of its own (numpy its one dependency), where
# the README's Python snippet must print what the README says.
# The package's build shares the release build's compiled objects through ccache.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
venv="$(bash scripts/setup_python.sh | tail -n 1)"
"$venv/bin/python" -m pip install --quiet --disable-pip-version-check --no-build-isolation --no-deps .
ATLAS_BENCH_BIN="$PWD/build/atlas-bench" "$venv/bin/python" -m pytest -q tests/python "$@"

dist="$(mktemp -d)"
trap 'rm -rf "$dist"' EXIT
"$venv/bin/python" -m pip wheel --quiet --disable-pip-version-check --no-build-isolation --no-deps . -w "$dist"
"$venv/bin/python" -m venv "$dist/venv"
numpy="$("$venv/bin/python" -c 'import numpy; print(numpy.__version__)')"
"$dist/venv/bin/python" -m pip install --quiet --disable-pip-version-check "$dist"/atlas_bench-*.whl "numpy==$numpy"
# The README's snippet: its first python block, and the value its last line's comment gives.
snippet="$(sed -n '/^```python$/,/^```$/p' README.md | sed '1d;/^```$/,$d')"
expected="$(printf '%s\n' "$snippet" | tail -n 1 | sed -n 's/.*# \([^:]*\):.*/\1/p' | sed 's/\.\.\.//')"
printed="$("$dist/venv/bin/python" -c "$snippet")"
echo "test_python: the wheel ($(du -k "$dist"/atlas_bench-*.whl | cut -f1) KB) in a new venv prints: $printed"
case "$printed" in
  "${expected%% *}"*" ${expected##* }") ;;
  *) echo "test_python: the README's snippet printed '$printed', the README says '$expected'" >&2; exit 1 ;;
esac
