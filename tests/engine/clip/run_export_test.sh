#!/usr/bin/env bash
# Runs the export-path test with the venv scripts/setup_export.sh made (PyTorch, transformers);
# exits 77 (skipped) when that venv is not there: it is a 3.5 GB download, not part of setup.sh.
set -euo pipefail
venv="${ATLAS_BENCH_EXPORT_VENV:-${ATLAS_BENCH_CACHE:-$HOME/.cache/atlas-bench}/venv-export}"
if [ ! -x "$venv/bin/python" ]; then
  echo "skipped: no export venv at $venv (bash scripts/setup_export.sh makes it: PyTorch and transformers, about 3.5 GB)"
  exit 77
fi
exec "$venv/bin/python" "$(dirname "${BASH_SOURCE[0]}")/test_export_path.py" "$@"
