#!/usr/bin/env bash
# Runs a reference-simulator script with the venv that scripts/setup_reference.sh made.
set -euo pipefail
venv="${ATLAS_BENCH_VENV:-${ATLAS_BENCH_CACHE:-$HOME/.cache/atlas-bench}/venv-ref}"
if [ ! -x "$venv/bin/python" ]; then
  echo "run_reference: no reference venv at $venv; run scripts/setup.sh first" >&2
  exit 1
fi
script="$1"
shift
exec "$venv/bin/python" "$(dirname "${BASH_SOURCE[0]}")/$script" "$@"
