#!/usr/bin/env bash
# Submits an experiment to Slurm as a job array of N shards (one `rmpbench run --shard K/N` per
# task) and a merge job that depends on the whole array (afterok), so OUT/merged is the run an
# unsharded `rmpbench run` would have written (docs/formats.md "Merged runs").
#
#   scripts/slurm/submit.sh [--allow-other-build] EXPERIMENT.json OUT N [extra sbatch options,
#                           e.g. -p batch -c 4]
#
# RMPBENCH names the binary (default: build/apps/rmpbench of this checkout). OUT must be on a
# file system every node sees. Prints "ARRAY_JOB_ID MERGE_JOB_ID". A refused submission exits 3
# with one line (after sbatch's own) and leaves no folder it made; if only the merge job is
# refused, the shard array is cancelled (tests/slurm/submit_cli.sh).
# --allow-other-build (before the experiment): shard folders in OUT that another build began (a
# resubmission after a rebuild) are continued with this build, as `rmpbench run --resume
# --allow-other-build` continues them (the check below, every task and the merge job pass it on,
# the merge as `rmpbench merge --allow-other-build`); without it
# they are refused, here and in their tasks, with a line that names this option. -h, --help: this.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
ALLOW_OTHER_BUILD=0
while [ $# -gt 0 ] && [[ "$1" == -* ]]; do
  case "$1" in
    -h|--help)  # the header above, without its '# ' marks
      sed -n '2,/^set -euo/p' "$0" | sed '$d' | sed 's/^# \{0,1\}//'; exit 0 ;;
    --allow-other-build) ALLOW_OTHER_BUILD=1; shift ;;
    *) echo "$0: unknown option '$1' (submit.sh takes --allow-other-build before EXPERIMENT.json;" \
         "sbatch options go after N; --help)" >&2; exit 2 ;;
  esac
done
[ $# -ge 3 ] || { echo "usage: $0 [--allow-other-build] EXPERIMENT.json OUT N [sbatch options]" >&2; exit 2; }
EXPERIMENT="$(realpath "$1")"; OUT="$(realpath -m "$2")"; N="$3"; shift 3
for a in "$@"; do  # sbatch would refuse it with a message of its own, after the check
  [ "$a" != --allow-other-build ] ||
    { echo "$0: --allow-other-build goes before EXPERIMENT.json (after N come sbatch options)" >&2; exit 2; }
done
[[ "$N" =~ ^[1-9][0-9]*$ ]] || { echo "$0: N must be a positive integer, got '$N'" >&2; exit 2; }
[ -f "$EXPERIMENT" ] || { echo "$0: $EXPERIMENT: no such file" >&2; exit 2; }
RMPBENCH="$(realpath "${RMPBENCH:-$here/../../build/apps/rmpbench}")"
[ -x "$RMPBENCH" ] || { echo "$0: $RMPBENCH: not an executable (set RMPBENCH)" >&2; exit 2; }
# Fails now (exit 2) rather than in N tasks if the experiment does not parse, or if OUT holds
# shards the tasks would refuse to resume (another experiment, build or shard count): the first
# shard folder with trials is checked as its task will resume it (run_shard.sbatch).
check=(--shard "1/$N" -o "$OUT/.check")
for ((k = 1; k <= N; k++)); do
  if [ -s "$OUT/shard-$k/trials.jsonl" ]; then
    check=(--shard "$k/$N" -o "$OUT/shard-$k" --resume)
    [ "$ALLOW_OTHER_BUILD" = 0 ] || check+=(--allow-other-build)
    break
  fi
done
rc=0
"$RMPBENCH" run "$EXPERIMENT" "${check[@]}" --check --quiet >/dev/null || rc=$?
if [ $rc != 0 ]; then
  # Refused where --allow-other-build would pass: the shards hold another build's trials.
  if [ $rc = 2 ] && [ "$ALLOW_OTHER_BUILD" = 0 ] && [[ " ${check[*]} " == *" --resume "* ]] &&
    "$RMPBENCH" run "$EXPERIMENT" "${check[@]}" --allow-other-build --check --quiet >/dev/null 2>&1; then
    echo "$0: the shards in $OUT hold trials of another build (refused above): submit with" \
      "--allow-other-build to continue them with this build (summary.json then lists both" \
      "builds), or remove their folders to start over" >&2
  fi
  exit $rc
fi
command -v sbatch >/dev/null || { echo "$0: sbatch not found: run this where Slurm is installed" >&2; exit 3; }
# The folders made here, so a refused submission leaves none of them behind (an OUT or OUT/logs
# that was already there stays, and rmdir keeps any folder something has written into).
made=()
for d in "$OUT" "$OUT/logs"; do [ -d "$d" ] || made+=("$d"); done
mkdir -p "$OUT/logs"
unmake() { for ((i = ${#made[@]} - 1; i >= 0; i--)); do rmdir "${made[i]}" 2>/dev/null || true; done; }
export RMPBENCH EXPERIMENT OUT SHARDS="$N" ALLOW_OTHER_BUILD
array=$(sbatch --parsable --export=ALL --array="1-$N" --output="$OUT/logs/shard-%a.log" \
  --chdir="$OUT" "$@" "$here/run_shard.sbatch") ||
  { unmake; echo "$0: sbatch failed (its message above): no Slurm controller reachable from here?" >&2; exit 3; }
array=${array%%;*}
merge=$(sbatch --parsable --export=ALL --dependency="afterok:$array" --kill-on-invalid-dep=yes \
  --output="$OUT/logs/merge.log" --chdir="$OUT" "$@" "$here/merge.sbatch") || {
  # The array is queued and would run without its merge: cancelled, then nothing is left here.
  if scancel "$array" 2>/dev/null; then
    unmake
    echo "$0: sbatch of the merge job failed (its message above); shard array $array cancelled" >&2
  else
    echo "$0: sbatch of the merge job failed (its message above); cancel shard array $array" \
      "(scancel $array)" >&2
  fi
  exit 3
}
merge=${merge%%;*}
echo "$array $merge"
