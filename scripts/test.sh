#!/usr/bin/env bash
# Set up, build, and run every test (unit, physical ground truth, and the reference-simulator
# parity tests) through ctest; then the Python package (scripts/test_python.sh: `pip install .` into
# the torch venv and its pytest suite against the command line); then the sanitizer job (scripts/sanitize.sh: the mesh readers and
# the simulator step under ASan and UBSan, and the readers' fuzz targets).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
bash scripts/setup.sh
bash scripts/build.sh
ctest --preset release -j2 "$@"
bash scripts/test_python.sh
bash scripts/sanitize.sh
