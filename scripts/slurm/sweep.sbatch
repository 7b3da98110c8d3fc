#!/usr/bin/env bash
# Run a mambosim sweep as a Slurm job array, one shard per array task, then merge the shards in a
# dependent job. Submit from a login node (this file then submits itself twice):
#
#   scripts/slurm/sweep.sbatch SWEEP.yaml OUT_DIR [SHARDS]      # SHARDS default 8
#
# Array task i (0-based) runs shard K = i+1 of N = SLURM_ARRAY_TASK_COUNT:
#   mambosim sweep SWEEP.yaml --shard K/N --out OUT_DIR/shard-K --resume --jobs $SLURM_CPUS_PER_TASK
# (run ids with id % N == K-1; --resume makes a requeued or re-submitted task continue where it
# stopped). The merge job starts when every task has ended (afterany: a task exits 1 when some of
# its runs did not complete, which is a result, not a failure) and writes OUT_DIR/merged/summary.csv,
# byte-identical to an unsharded run's. If a task died, merge lists the missing run ids and exits 1:
# re-run this script with the same arguments and only the missing runs are flown.
#
# Environment: MAMBOSIM the binary (default: build/release/apps/mambosim/mambosim of this checkout);
# SBATCH_ARGS extra options for both sbatch calls (e.g. "--partition=short --account=me").
# OUT_DIR must be on a file system every node sees. Resources per task are set below.
#SBATCH --job-name=mambosim-sweep
#SBATCH --cpus-per-task=4
#SBATCH --mem-per-cpu=500M
#SBATCH --time=02:00:00
#SBATCH --requeue
#SBATCH --output=%x-%A_%a.log
set -euo pipefail

if [[ -n "${SLURM_ARRAY_TASK_ID:-}" ]]; then
  # ---- one array task: one shard ----
  k=$((SLURM_ARRAY_TASK_ID + 1))
  n=${SLURM_ARRAY_TASK_COUNT:?Slurm did not set SLURM_ARRAY_TASK_COUNT}
  echo "mambosim sweep: shard ${k}/${n} on $(hostname), ${SLURM_CPUS_PER_TASK:-all} cores"
  exec "${MAMBOSIM:?}" sweep "${SWEEP_FILE:?}" --shard "${k}/${n}" --out "${SWEEP_OUT:?}/shard-${k}" \
    --resume --jobs "${SLURM_CPUS_PER_TASK:-0}"
fi

if [[ "${MAMBOSIM_SWEEP_STEP:-}" == merge ]]; then
  # ---- the dependent merge job ----
  exec "${MAMBOSIM:?}" merge "${SWEEP_OUT:?}"/shard-* --out "${SWEEP_OUT}/merged"
fi

# ---- submission, on the login node ----
if [[ $# -lt 2 || $# -gt 3 ]]; then
  sed -n '2,20p' "$0" | sed 's/^# \{0,1\}//'
  exit 2
fi
repo=$(cd "$(dirname "$0")/../.." && pwd)
sweep=$(realpath "$1")
out=$(realpath -m "$2")
shards=${3:-8}
bin=$(realpath "${MAMBOSIM:-$repo/build/release/apps/mambosim/mambosim}")
[[ -x "$bin" ]] || { echo "no mambosim binary at $bin (build it, or set MAMBOSIM)" >&2; exit 2; }
[[ "$shards" =~ ^[1-9][0-9]*$ ]] || { echo "SHARDS must be a positive integer, got '$shards'" >&2; exit 2; }
# Catch a bad sweep file here rather than in every array task.
"$bin" sweep "$sweep" --dry-run >/dev/null
mkdir -p "$out"
export MAMBOSIM="$bin" SWEEP_FILE="$sweep" SWEEP_OUT="$out"
# shellcheck disable=SC2086  # SBATCH_ARGS is a list of options
array_job=$(sbatch --parsable ${SBATCH_ARGS:-} --export=ALL --array="0-$((shards - 1))" "$0")
array_job=${array_job%%;*}
# shellcheck disable=SC2086
merge_job=$(sbatch --parsable ${SBATCH_ARGS:-} --export=ALL,MAMBOSIM_SWEEP_STEP=merge \
  --dependency="afterany:${array_job}" --job-name=mambosim-merge --cpus-per-task=1 --time=00:30:00 \
  --output="%x-%j.log" "$0")
echo "submitted array job ${array_job} (${shards} shards) and merge job ${merge_job}"
echo "results: ${out}/merged/summary.csv"
