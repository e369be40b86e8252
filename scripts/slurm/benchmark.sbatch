#!/usr/bin/env bash
# One shard of an `atlas-bench run` per array task; all tasks write into the same store.
#
#   SUITE=prompts/figurines.json STORE=/shared/stores/figurines \
#     sbatch --array=1-8 --cpus-per-task=2 scripts/slurm/benchmark.sbatch
#
# The array must be 1-N (contiguous, starting at 1, step 1; a `%M` throttle is fine): task K of N
# runs `--shard K/N`. Submitted without --array the job runs the whole suite in one task.
#
# Environment (exported to the job by sbatch's default --export=ALL):
#   SUITE        suite JSON (required; relative paths are taken from the submit directory)
#   STORE        store directory on a file system every node sees (required)
#   ATLAS_BENCH  the binary (default: build/atlas-bench under the submit directory)
#   RUN_ARGS     extra arguments for `atlas-bench run`, split on whitespace, e.g.
#                RUN_ARGS="--methods baseline,atlas3d --metrics static,trd"
#
# Exit status is the run's: 0 all items ok, 1 some items failed (their records, with the error,
# are in the store; the array is marked failed so it is noticed), 2 bad arguments.
#SBATCH --job-name=atlas-bench
#SBATCH --output=atlas-bench-%A_%a.out
#SBATCH --ntasks=1
set -euo pipefail

fail() { echo "benchmark.sbatch: error: $*" >&2; exit 2; }

[[ -n ${SUITE:-} ]] || fail "SUITE is not set (SUITE=suite.json STORE=dir sbatch --array=1-N scripts/slurm/benchmark.sbatch)"
[[ -n ${STORE:-} ]] || fail "STORE is not set (SUITE=suite.json STORE=dir sbatch --array=1-N scripts/slurm/benchmark.sbatch)"

submit_dir=${SLURM_SUBMIT_DIR:-$PWD}
ATLAS_BENCH=${ATLAS_BENCH:-$submit_dir/build/atlas-bench}
[[ -x $ATLAS_BENCH ]] || fail "ATLAS_BENCH=$ATLAS_BENCH is not an executable (build first, or set ATLAS_BENCH)"
[[ -r $SUITE ]] || fail "SUITE=$SUITE is not readable from $PWD"

shard=()
if [[ -n ${SLURM_ARRAY_TASK_ID:-} ]]; then
  count=${SLURM_ARRAY_TASK_COUNT:?SLURM_ARRAY_TASK_COUNT is not set (Slurm older than 22.05?)}
  min=${SLURM_ARRAY_TASK_MIN:-1}
  max=${SLURM_ARRAY_TASK_MAX:-$count}
  step=${SLURM_ARRAY_TASK_STEP:-1}
  if [[ $min != 1 || $max != "$count" || $step != 1 ]]; then
    fail "the array must be 1-N (got min $min, max $max, step $step, $count tasks); submit with --array=1-$count"
  fi
  shard=(--shard "$SLURM_ARRAY_TASK_ID/$count")
fi

# Extra arguments: whitespace-separated words, no glob expansion.
read -r -a extra <<<"${RUN_ARGS:-}"

cmd=("$ATLAS_BENCH" run "$SUITE" --out "$STORE" "${shard[@]}" -j "${SLURM_CPUS_PER_TASK:-1}" -q "${extra[@]}")
echo "benchmark.sbatch: job ${SLURM_JOB_ID:-?} task ${SLURM_ARRAY_TASK_ID:-(none)} on $(hostname -s) at $(date -u +%FT%TZ)"
echo "benchmark.sbatch: ${cmd[*]}"

status=0
start=$SECONDS
"${cmd[@]}" || status=$?
echo "benchmark.sbatch: exit status $status after $((SECONDS - start)) s"
case $status in
  0) ;;
  1) echo "benchmark.sbatch: some items failed; their records (with the error) are in $STORE" >&2 ;;
  2) echo "benchmark.sbatch: atlas-bench rejected the arguments" >&2 ;;
  *) echo "benchmark.sbatch: atlas-bench ended abnormally (status $status)" >&2 ;;
esac
exit "$status"
