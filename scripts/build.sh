#!/usr/bin/env bash
# Configures and builds atlas-bench (Release, Ninja) into build/.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
cmake --preset release >/dev/null
cmake --build --preset release -- -j"$(nproc)"
