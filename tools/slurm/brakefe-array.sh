#!/usr/bin/env bash
# One SLURM array task of a sharded brakefe batch: task i of an array of N runs
#   brakefe batch INPUTS… --out OUT --shard i/N
# (every case of the batch runs in exactly one task; a task run again skips the cases it
# already finished). Submit with tools/slurm/submit.sh, which also queues the merge, or:
#   sbatch --array=0-$((N-1)) tools/slurm/brakefe-array.sh OUT INPUTS…
#   sbatch --dependency=afterok:<array job id> --wrap "brakefe merge OUT"
# To rerun some tasks only (e.g. --array=2 of 4), give the shard count as BRAKEFE_SHARDS=4
# (SLURM_ARRAY_TASK_COUNT is then the size of the partial array).
# The brakefe binary: $BRAKEFE (default: brakefe on PATH). Extra batch options (e.g.
# --jobs 4, --force): $BRAKEFE_BATCH_ARGS.
#SBATCH --job-name=brakefe-shard
#SBATCH --array=0-3
#SBATCH --cpus-per-task=1
set -euo pipefail
if [ $# -lt 2 ]; then
  echo "usage: sbatch --array=0-<N-1> $0 OUT INPUTS…" >&2
  exit 2
fi
out=$1
shift
: "${SLURM_ARRAY_TASK_ID:?not an array task: submit with sbatch --array=0-<N-1>}"
: "${SLURM_ARRAY_TASK_COUNT:?not an array task: submit with sbatch --array=0-<N-1>}"
# shellcheck disable=SC2086 # BRAKEFE_BATCH_ARGS is a list of options
exec "${BRAKEFE:-brakefe}" batch "$@" --out "$out" \
  --shard "$SLURM_ARRAY_TASK_ID/${BRAKEFE_SHARDS:-$SLURM_ARRAY_TASK_COUNT}" ${BRAKEFE_BATCH_ARGS:-}
