#!/usr/bin/env bash
# Creates, idempotently, the Python venv the atlas_bench package is tested in (tests/python, run by
# scripts/test_python.sh): PyTorch for the autograd losses and the training-loop test, numpy,
# pandas for Store.to_pandas, Pillow to read the command's PNGs, pytest, and the package's build
# requirements (scikit-build-core, nanobind), so that `pip install --no-build-isolation .` needs
# nothing more from the network.
# Prints the venv path as its last line.
#
# PyPI's torch wheel for Linux is the CUDA build and does not import without its CUDA library
# wheels: about 3.5 GB of downloads and a venv of 5.4 GB, although everything here runs on the CPU
# (measured: 317 s to install). The venv is kept in the cache and reused. Where PyTorch's own
# CPU-only index is reachable, TORCH_INDEX_URL=<that index> takes torch from it first.
#
#   ATLAS_BENCH_TORCH_VENV  venv location (default: $ATLAS_BENCH_CACHE/venv-torch)
#   ATLAS_BENCH_CACHE       cache root    (default: $HOME/.cache/atlas-bench)
#   PYTHON                  interpreter used to create the venv (default: python3; torch 2.15 needs >= 3.10)
#   TORCH_INDEX_URL         optional package index to take torch from
set -euo pipefail

cache="${ATLAS_BENCH_CACHE:-$HOME/.cache/atlas-bench}"
venv="${ATLAS_BENCH_TORCH_VENV:-$cache/venv-torch}"
python="${PYTHON:-python3}"

torch_version="2.15.0"
numpy_version="2.4.6"
requirements=("torch==${torch_version}" "numpy==${numpy_version}" "pandas==3.1.2" "pytest==9.2.0" "pillow==11.3.0"
              "scikit-build-core==1.2.1" "nanobind==3.1.0")

# Exits 0 when the venv imports the pinned torch and numpy and the rest.
venv_satisfied() {
  [ -x "$venv/bin/python" ] || return 1
  "$venv/bin/python" - "$torch_version" "$numpy_version" <<'EOF' >/dev/null 2>&1
import sys
import numpy, torch, pandas, pytest, scikit_build_core, nanobind, PIL
sys.exit(0 if (torch.__version__.split("+")[0], numpy.__version__) == tuple(sys.argv[1:3]) else 1)
EOF
}

# Prints the versions the venv ended up with, for the log.
report_versions() {
  "$venv/bin/python" - <<'EOF' >&2
import numpy, torch, pandas, nanobind
print(f"setup_python: torch {torch.__version__}, numpy {numpy.__version__}, pandas {pandas.__version__}, "
      f"nanobind {nanobind.__version__}")
EOF
}

# torch from TORCH_INDEX_URL first, when given.
pre_install() {
  if [ -n "${TORCH_INDEX_URL:-}" ]; then
    echo "setup_python: installing torch==${torch_version} from $TORCH_INDEX_URL" >&2
    "$venv/bin/python" -m pip install --quiet --disable-pip-version-check --index-url "$TORCH_INDEX_URL" \
      "torch==${torch_version}" >&2
  fi
}

source "$(dirname "${BASH_SOURCE[0]}")/venv_lib.sh"
ensure_venv setup_python
