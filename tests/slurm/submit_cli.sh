#!/usr/bin/env bash
# scripts/slurm/submit.sh against a fake sbatch (and scancel) first on PATH, no Slurm needed: a
# refused submission exits 3 with one line of its own and leaves none of the folders it made
# (once OUT/logs stayed behind), while an OUT or OUT/logs that was there before stays; a merge
# job that cannot be submitted cancels the queued shard array; a submission that goes through
# prints "ARRAY_JOB_ID MERGE_JOB_ID".
set -euo pipefail
BIN="$(realpath "$1")"; EXP="$(realpath "$2")"; ROOT="$(cd "$(dirname "$0")/../.." && pwd)"
SUBMIT="$ROOT/scripts/slurm/submit.sh"
T="$(mktemp -d /tmp/rmpbench-submit.XXXXXX)"
trap 'rm -rf "$T"' EXIT
fail() { echo "FAIL: submit.sh: $*" >&2; [ -f "$T/err" ] && cat "$T/err" >&2; exit 1; }
mkdir "$T/bin"
# The fake sbatch: call K (counted in $T/calls) fails where K is in FAIL_AT, else prints
# "10K;cluster" as sbatch --parsable does.
cat >"$T/bin/sbatch" <<SH
#!/usr/bin/env bash
k=\$(( \$(cat "$T/calls" 2>/dev/null || echo 0) + 1 )); echo \$k >"$T/calls"
case " \${FAIL_AT:-} " in *" \$k "*) echo "sbatch: error: Unable to contact slurm controller" >&2; exit 1;; esac
echo "10\$k;cluster"
SH
cat >"$T/bin/scancel" <<SH
#!/usr/bin/env bash
echo "\$*" >>"$T/cancelled"
SH
chmod +x "$T/bin/sbatch" "$T/bin/scancel"
# submit OUT [FAIL_AT]: runs submit.sh with the fakes; stdout to $T/out, stderr to $T/err; rc.
submit() {
  rm -f "$T/calls" "$T/cancelled"
  set +e
  FAIL_AT="${2:-}" PATH="$T/bin:$PATH" RMPBENCH="$BIN" bash "$SUBMIT" "$EXP" "$1" 2 >"$T/out" 2>"$T/err"
  local rc=$?
  set -e
  return $rc
}
last_line() { tail -n 1 "$T/err"; }

# The array's sbatch fails: exit 3, our one line last, nothing made is left.
rc=0; submit "$T/o1" 1 || rc=$?
[ $rc = 3 ] || fail "array refused: exit $rc, expected 3"
last_line | grep -q "^.*submit.sh: sbatch failed (its message above)" || fail "array refused: message"
[ ! -e "$T/o1" ] || fail "array refused: left $(find "$T/o1")"
# OUT there before (with a file): it stays, the OUT/logs made here goes.
mkdir -p "$T/o2" && echo keep >"$T/o2/notes.txt"
rc=0; submit "$T/o2" 1 || rc=$?
[ $rc = 3 ] && [ -f "$T/o2/notes.txt" ] && [ ! -e "$T/o2/logs" ] || fail "OUT there before: rc $rc, $(ls -A "$T/o2")"
# OUT/logs there before: it stays.
mkdir -p "$T/o3/logs"
rc=0; submit "$T/o3" 1 || rc=$?
[ $rc = 3 ] && [ -d "$T/o3/logs" ] || fail "OUT/logs there before: rc $rc"
# The merge job's sbatch fails: the array (job 101) is cancelled, nothing made is left.
rc=0; submit "$T/o4" 2 || rc=$?
[ $rc = 3 ] || fail "merge refused: exit $rc, expected 3"
[ "$(cat "$T/cancelled" 2>/dev/null)" = 101 ] || fail "merge refused: array 101 not cancelled"
last_line | grep -q "sbatch of the merge job failed (its message above); shard array 101 cancelled" ||
  fail "merge refused: message"
[ ! -e "$T/o4" ] || fail "merge refused: left $(find "$T/o4")"
# No sbatch at all: exit 3 before anything is made (a PATH of the few tools submit.sh needs).
mkdir "$T/nobin"
for t in dirname realpath mkdir rmdir; do ln -s "$(command -v $t)" "$T/nobin/$t"; done
set +e
PATH="$T/nobin" RMPBENCH="$BIN" /bin/bash "$SUBMIT" "$EXP" "$T/o5" 2 >"$T/out" 2>"$T/err"; rc=$?
set -e
[ $rc = 3 ] && last_line | grep -q "sbatch not found" && [ ! -e "$T/o5" ] ||
  fail "no sbatch: rc $rc, $(find "$T/o5" 2>/dev/null)"
# Submitted: the two job ids, OUT/logs made for the jobs' logs.
submit "$T/o6" || fail "submission: exit $?"
[ "$(cat "$T/out")" = "101 102" ] || fail "submission printed '$(cat "$T/out")'"
[ -d "$T/o6/logs" ] || fail "submission: no OUT/logs"
# OUT holding another experiment's shards: refused now (exit 2, the task's own refusal), before
# any sbatch, not in every task (once each task's log said "holds a different experiment").
sed '0,/"name": *"[^"]*"/s//"name": "another"/' "$EXP" >"$T/other.json"
"$BIN" run "$T/other.json" --shard 1/2 -o "$T/o7/shard-1" --quiet >/dev/null 2>&1 || fail "other shard run"
rc=0; submit "$T/o7" || rc=$?
[ $rc = 2 ] || fail "another experiment's shards: exit $rc, expected 2"
grep -q "shard-1 holds a different experiment" "$T/err" || fail "another experiment's shards: message"
[ ! -e "$T/calls" ] || fail "another experiment's shards: sbatch was called"
# The same experiment's shard folder (a resubmission after a preemption) is accepted.
"$BIN" run "$EXP" --shard 1/2 -o "$T/o8/shard-1" --quiet >/dev/null 2>&1 || fail "own shard run"
submit "$T/o8" || fail "own shards: exit $?"
echo "PASS: refused submissions exit 3 leaving nothing they made; the merge's refusal cancels the array; another experiment's shards are refused before any sbatch"
