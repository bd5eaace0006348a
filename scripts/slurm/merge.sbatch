#!/usr/bin/env bash
# The merge job, started by Slurm only after every shard task succeeded (submit.sh:
# --dependency=afterok:<array job>): OUT/shard-1 ... OUT/shard-N into OUT/merged; with
# ALLOW_OTHER_BUILD=1 (submit.sh --allow-other-build) shards of different builds are joined.
#SBATCH --job-name=rmpbench-merge
#SBATCH --ntasks=1
set -euo pipefail
: "${RMPBENCH:?}" "${OUT:?}" "${SHARDS:?}"
DIRS=()
for k in $(seq 1 "$SHARDS"); do DIRS+=("$OUT/shard-$k"); done
ALLOW=()
[ "${ALLOW_OTHER_BUILD:-0}" != 1 ] || ALLOW=(--allow-other-build)
exec "$RMPBENCH" merge "${DIRS[@]}" -o "$OUT/merged" --force "${ALLOW[@]}"
