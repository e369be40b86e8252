#!/usr/bin/env bash
# Set up, build, and run every test (unit, physical ground truth, and the reference-simulator
# parity tests) through ctest.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
bash scripts/setup.sh
bash scripts/build.sh
ctest --preset release -j2 "$@"
