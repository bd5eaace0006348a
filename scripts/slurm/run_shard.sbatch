#!/usr/bin/env bash
# One task of the shard array: shard K of N (K = SLURM_ARRAY_TASK_ID, N = SLURM_ARRAY_TASK_COUNT,
# array 1-N) of an experiment into OUT/shard-K. Submitted by submit.sh, which exports RMPBENCH
# (the binary), EXPERIMENT, OUT and ALLOW_OTHER_BUILD (1 with its --allow-other-build). A
# requeued or rerun task resumes its own shard directory; one that another build began (the
# binary was rebuilt before the requeue) is refused as `rmpbench run --resume` refuses it, with a
# line saying how to continue, unless ALLOW_OTHER_BUILD is 1 (then --allow-other-build).
#SBATCH --job-name=rmpbench-shard
#SBATCH --ntasks=1
set -euo pipefail
: "${RMPBENCH:?}" "${EXPERIMENT:?}" "${OUT:?}"
K=${SLURM_ARRAY_TASK_ID:?not an array task}
N=${SLURM_ARRAY_TASK_COUNT:?not an array task}
DIR="$OUT/shard-$K"
ARGS=(run "$EXPERIMENT" --shard "$K/$N" -o "$DIR" --threads "${SLURM_CPUS_PER_TASK:-1}" --quiet)
# A fresh shard, or a resume allowed across builds: rmpbench's own messages say it all.
[ -s "$DIR/trials.jsonl" ] || exec "$RMPBENCH" "${ARGS[@]}"
ARGS+=(--resume)
[ "${ALLOW_OTHER_BUILD:-0}" != 1 ] || exec "$RMPBENCH" "${ARGS[@]}" --allow-other-build
rc=0
"$RMPBENCH" "${ARGS[@]}" || rc=$?
# Refused (exit 2) by the check, where --allow-other-build would pass: the shard holds another
# build's trials (a failure after the check passed, of another cause, gets no such line). Paths
# are printed shell-quoted, so the command can be pasted as it stands.
if [ $rc = 2 ] && ! "$RMPBENCH" "${ARGS[@]}" --check >/dev/null 2>&1 &&
  "$RMPBENCH" "${ARGS[@]}" --allow-other-build --check >/dev/null 2>&1; then
  echo "run_shard.sbatch: shard $K/$N: $DIR holds trials of another build (refused above; the" \
    "binary was rebuilt since the shard began). To continue the shards with this build, submit" \
    "again with: scripts/slurm/submit.sh --allow-other-build $(printf '%q %q' "$EXPERIMENT" "$OUT") $N [sbatch options]" \
    "(summary.json then lists both builds); or remove $(printf '%q' "$DIR") to run the shard again from its start" >&2
fi
exit $rc
