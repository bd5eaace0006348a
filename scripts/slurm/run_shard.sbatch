#!/usr/bin/env bash
# One task of the shard array: shard K of N (K = SLURM_ARRAY_TASK_ID, N = SLURM_ARRAY_TASK_COUNT,
# array 1-N) of an experiment into OUT/shard-K. Submitted by submit.sh, which exports RMPBENCH
# (the binary), EXPERIMENT and OUT. A requeued or rerun task resumes its own shard directory.
#SBATCH --job-name=rmpbench-shard
#SBATCH --ntasks=1
set -euo pipefail
: "${RMPBENCH:?}" "${EXPERIMENT:?}" "${OUT:?}"
K=${SLURM_ARRAY_TASK_ID:?not an array task}
N=${SLURM_ARRAY_TASK_COUNT:?not an array task}
DIR="$OUT/shard-$K"
RESUME=()
[ -s "$DIR/trials.jsonl" ] && RESUME=(--resume)
exec "$RMPBENCH" run "$EXPERIMENT" --shard "$K/$N" -o "$DIR" --threads "${SLURM_CPUS_PER_TASK:-1}" \
  --quiet "${RESUME[@]}"
