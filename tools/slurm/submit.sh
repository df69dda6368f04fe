#!/usr/bin/env bash
# Submit a brakefe batch as a SLURM job array of N shards and a merge job that runs
# when every shard succeeded:
#   tools/slurm/submit.sh N OUT INPUTS…
# writes OUT/<case>/, OUT/summary.shard-i-of-N.csv, then OUT/summary.csv (the table of
# the unsharded batch); job logs go to OUT/slurm-<job>_<task>.out. Prints the two job
# ids. With BRAKEFE_SLURM_WAIT=1 it waits for the merge job and exits with its status.
# $BRAKEFE (default: brakefe on PATH) and $BRAKEFE_BATCH_ARGS reach the tasks.
set -euo pipefail
if [ $# -lt 3 ]; then
  echo "usage: $0 N OUT INPUTS…" >&2
  exit 2
fi
n=$1 out=$2
shift 2
if ! [[ "$n" =~ ^[0-9]+$ ]] || [ "$n" -lt 1 ] || [ "$n" -gt 10000 ]; then
  echo "$0: N = '$n': expected a shard count in [1, 10000]" >&2
  exit 2
fi
here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$out"
export BRAKEFE="${BRAKEFE:-brakefe}" BRAKEFE_BATCH_ARGS="${BRAKEFE_BATCH_ARGS:-}"
array=$(sbatch --parsable --array="0-$((n - 1))" --output="$out/slurm-%A_%a.out" \
  --export=ALL "$here/brakefe-array.sh" "$out" "$@")
array=${array%%;*}
wait=()
[ "${BRAKEFE_SLURM_WAIT:-0}" = 1 ] && wait=(--wait)
merge=$(sbatch --parsable "${wait[@]}" --dependency="afterok:$array" --kill-on-invalid-dep=yes \
  --job-name=brakefe-merge --output="$out/slurm-%j-merge.out" --export=ALL \
  --wrap "$(printf '%q ' "$BRAKEFE" merge "$out")")
echo "array job $array (shards 0-$((n - 1))), merge job ${merge%%;*}"
