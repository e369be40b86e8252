#!/usr/bin/env bash
# Nightly regression gate: the main job (scripts/run_benchmark.sh), then `atlas-bench compare`
# of its store against the committed baseline summary results/baselines/figurines.json under
# reports/gate.json. Exit status: 0 within the gate, 1 a regression (or failed rows), 2 not
# comparable.
#   bash scripts/nightly.sh                    # run and compare
#   bash scripts/nightly.sh --update-baseline  # run, then make this run the new baseline
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
baseline=results/baselines/figurines.json
store=${ATLAS_BENCH_STORE:-results/nightly-figurines}
update=0
if [ "${1:-}" = "--update-baseline" ]; then update=1; shift; fi
run_status=0
ATLAS_BENCH_STORE=$store bash scripts/run_benchmark.sh "$@" || run_status=$?
if [ "$run_status" -eq 2 ]; then exit 2; fi
if [ "$update" -eq 1 ]; then
  ./build/atlas-bench report "$store" --no-figures --summary-out "$baseline"
  echo "nightly: $baseline now holds this run; commit it"
  exit "$run_status"
fi
status=0
./build/atlas-bench compare "$baseline" "$store" --gate reports/gate.json || status=$?
if [ "$status" -eq 0 ] && [ "$run_status" -ne 0 ]; then status=$run_status; fi
exit "$status"
