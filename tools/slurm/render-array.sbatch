#!/usr/bin/env bash
# One shard of a berrysynth render per task of a Slurm job array (README, "Running on a Slurm
# cluster"). tools/slurm/submit submits it together with the merge job that joins the shards.
#   sbatch --array=0-(N-1) render-array.sbatch SPEC SHARDS_DIR [render options, e.g. -n 10000]
# Task K of N renders `render SPEC --shard K/N` into SHARDS_DIR/K. A requeued or resubmitted task
# resumes its shard (--resume) instead of starting over, and a finished shard ends at once. The berrysynth binary is $BERRYSYNTH,
# else `berrysynth` on PATH. Threads follow the allocation (-c); do not pass --threads.
#SBATCH --job-name=berrysynth-render
#SBATCH --cpus-per-task=2
#SBATCH --requeue
set -euo pipefail

if [ $# -lt 2 ] || [ -z "${SLURM_ARRAY_TASK_ID:-}" ]; then
    echo "usage: sbatch --array=0-(N-1) $0 SPEC SHARDS_DIR [render options]" >&2
    exit 1
fi
spec=$1
shards=$2
shift 2
k=$SLURM_ARRAY_TASK_ID
n=$SLURM_ARRAY_TASK_COUNT
if [ "$SLURM_ARRAY_TASK_MIN" -ne 0 ] || [ "$SLURM_ARRAY_TASK_MAX" -ne $((n - 1)) ]; then
    echo "render-array.sbatch: submit the whole array, --array=0-(N-1) (finished shards end at once)" >&2
    exit 1
fi
out="$shards/$k"
resume=()
[ -f "$out/.berrysynth/run.json" ] && resume=(--resume)
exec "${BERRYSYNTH:-berrysynth}" render "$spec" -o "$out" --shard "$k/$n" \
    --threads "${SLURM_CPUS_PER_TASK:-1}" "${resume[@]}" "$@"
