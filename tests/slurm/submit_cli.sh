#!/usr/bin/env bash
# scripts/slurm/submit.sh against a fake sbatch (and scancel) first on PATH, no Slurm needed: a
# refused submission exits 3 with one line of its own and leaves none of the folders it made
# (once OUT/logs stayed behind), while an OUT or OUT/logs that was there before stays; a merge
# job that cannot be submitted cancels the queued shard array; a submission that goes through
# prints "ARRAY_JOB_ID MERGE_JOB_ID". Shards another build began (a requeue after a rebuild) are
# refused by the check and by their task (run_shard.sbatch, run here as Slurm would) with a line
# naming submit.sh --allow-other-build, which the check and the tasks pass on to rmpbench run.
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
echo "ALLOW_OTHER_BUILD=\${ALLOW_OTHER_BUILD:-unset}" >>"$T/env"
case " \${FAIL_AT:-} " in *" \$k "*) echo "sbatch: error: Unable to contact slurm controller" >&2; exit 1;; esac
echo "10\$k;cluster"
SH
cat >"$T/bin/scancel" <<SH
#!/usr/bin/env bash
echo "\$*" >>"$T/cancelled"
SH
chmod +x "$T/bin/sbatch" "$T/bin/scancel"
# submit OUT [FAIL_AT]: runs submit.sh with the fakes; stdout to $T/out, stderr to $T/err; rc.
# submit OUT [FAIL_AT [OPTION]]: OPTION (e.g. --allow-other-build) goes before the experiment.
submit() {
  rm -f "$T/calls" "$T/cancelled" "$T/env"
  set +e
  FAIL_AT="${2:-}" PATH="$T/bin:$PATH" RMPBENCH="$BIN" bash "$SUBMIT" ${3:+"$3"} "$EXP" "$1" 2 >"$T/out" 2>"$T/err"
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
grep -qx "ALLOW_OTHER_BUILD=0" "$T/env" || fail "own shards: the jobs got $(cat "$T/env")"
# A shard another build began (the binary rebuilt before a requeue): its task refuses it (exit 2)
# with a line that says to submit again with --allow-other-build (once only rmpbench's own, which
# names a flag submit.sh could not pass on), and so does the check before any sbatch.
"$BIN" run "$EXP" --shard 1/2 -o "$T/o9/shard-1" --limit-trials 2 --quiet >/dev/null 2>&1 || fail "shard run"
/usr/bin/python3 - "$T/o9/shard-1" <<'PY'
import json, os, sys
for name in ("summary.json", "experiment.json"):
    path = os.path.join(sys.argv[1], name)
    doc = json.load(open(path))
    if name == "summary.json":
        doc["build"]["version"] = "0.0.9+deadbeef0000"
    else:
        doc["build_version"] = "0.0.9+deadbeef0000"
    json.dump(doc, open(path, "w"), indent=2)
PY
cp -r "$T/o9" "$T/o9.before"
task() {  # run_shard.sbatch as Slurm runs task 1 of 2 of the array, with $1 as ALLOW_OTHER_BUILD
  set +e
  SLURM_ARRAY_TASK_ID=1 SLURM_ARRAY_TASK_COUNT=2 RMPBENCH="$BIN" EXPERIMENT="$EXP" OUT="$T/o9" \
    ALLOW_OTHER_BUILD="$1" bash "$ROOT/scripts/slurm/run_shard.sbatch" >"$T/out" 2>"$T/err"
  local rc=$?
  set -e
  return $rc
}
rc=0; task 0 || rc=$?
[ $rc = 2 ] || fail "another build's shard: the task exited $rc, expected 2"
grep -q "run by build \"0.0.9+deadbeef0000\"" "$T/err" || fail "another build's shard: no refusal"
last_line | grep -q "^run_shard.sbatch: shard 1/2: $T/o9/shard-1 holds trials of another build.*submit again with: scripts/slurm/submit.sh --allow-other-build $EXP $T/o9 2" ||
  fail "another build's shard: the task's last line does not say how to continue"
diff -r "$T/o9" "$T/o9.before" >/dev/null || fail "another build's shard: the refused task changed it"
rc=0; submit "$T/o9" || rc=$?
[ $rc = 2 ] && [ ! -e "$T/calls" ] || fail "another build's shards: submission exit $rc, expected 2 before any sbatch"
last_line | grep -q "submit.sh: the shards in $T/o9 hold trials of another build (refused above): submit with --allow-other-build" ||
  fail "another build's shards: the check's last line does not name --allow-other-build"
# With --allow-other-build: submitted, the jobs get it, and the task continues the shard.
submit "$T/o9" "" --allow-other-build || fail "--allow-other-build: exit $?"
[ "$(cat "$T/out")" = "101 102" ] && grep -qx "ALLOW_OTHER_BUILD=1" "$T/env" ||
  fail "--allow-other-build: printed '$(cat "$T/out")', the jobs got $(cat "$T/env" 2>/dev/null)"
task 1 || fail "--allow-other-build: the task exited $?: $(cat "$T/err")"
/usr/bin/python3 -c 'import json, sys; s = json.load(open(sys.argv[1])); sys.exit(not (s["complete"] and s["builds"][0] == "0.0.9+deadbeef0000"))' \
  "$T/o9/shard-1/summary.json" || fail "--allow-other-build: the shard is not complete with both builds"
# The merge job: shard 2 begun by this build alone, shard 1 continued across the rebuild. Without
# the option it refuses them (exit 2), with it (the jobs' ALLOW_OTHER_BUILD=1) it joins them.
SLURM_ARRAY_TASK_ID=2 SLURM_ARRAY_TASK_COUNT=2 RMPBENCH="$BIN" EXPERIMENT="$EXP" OUT="$T/o9" \
  ALLOW_OTHER_BUILD=1 bash "$ROOT/scripts/slurm/run_shard.sbatch" >"$T/out" 2>"$T/err" || fail "shard 2: $(cat "$T/err")"
merge_job() {
  set +e
  RMPBENCH="$BIN" OUT="$T/o9" SHARDS=2 ALLOW_OTHER_BUILD="$1" bash "$ROOT/scripts/slurm/merge.sbatch" >"$T/out" 2>"$T/err"
  local rc=$?
  set -e
  return $rc
}
rc=0; merge_job 0 || rc=$?
[ $rc = 2 ] && grep -q "shards of different builds do not merge; --allow-other-build joins them" "$T/err" ||
  fail "merge job of two builds' shards: exit $rc, expected 2 naming --allow-other-build: $(cat "$T/err")"
merge_job 1 || fail "merge job with ALLOW_OTHER_BUILD=1: exit $?: $(cat "$T/err")"
/usr/bin/python3 -c 'import json, sys; s = json.load(open(sys.argv[1])); sys.exit(not (s["complete"] and len(s["builds"]) == 2 and s["builds"][0] == "0.0.9+deadbeef0000"))' \
  "$T/o9/merged/summary.json" || fail "merge job with ALLOW_OTHER_BUILD=1: not complete with both builds"
# Paths with a space: the task's hint quotes them, so its command can be pasted as printed.
mkdir -p "$T/sp ace"
cp -r "$T/o9.before" "$T/sp ace/o"
set +e
SLURM_ARRAY_TASK_ID=1 SLURM_ARRAY_TASK_COUNT=2 RMPBENCH="$BIN" EXPERIMENT="$EXP" OUT="$T/sp ace/o" \
  bash "$ROOT/scripts/slurm/run_shard.sbatch" >"$T/out" 2>"$T/err"; rc=$?
set -e
[ $rc = 2 ] && last_line | grep -qF "submit.sh --allow-other-build $(printf '%q %q' "$EXP" "$T/sp ace/o") 2 [sbatch options]" ||
  fail "hint with a space in OUT: rc $rc, $(last_line)"
# --help: the header's usage, exit 0 (it said "unknown option '--help'", exit 2).
bash "$SUBMIT" --help >"$T/out" 2>"$T/err" || fail "--help: exit $?"
grep -q "^  scripts/slurm/submit.sh \[--allow-other-build\] EXPERIMENT.json OUT N" "$T/out" && grep -q "^RMPBENCH names the binary" "$T/out" ||
  fail "--help: no usage printed: $(head -3 "$T/out")"
# The option after N would reach sbatch: refused by name.
set +e
PATH="$T/bin:$PATH" RMPBENCH="$BIN" bash "$SUBMIT" "$EXP" "$T/o10" 2 --allow-other-build >"$T/out" 2>"$T/err"; rc=$?
set -e
[ $rc = 2 ] && last_line | grep -q "allow-other-build goes before EXPERIMENT.json" || fail "option after N: rc $rc"
echo "PASS: refused submissions exit 3 leaving nothing they made; the merge's refusal cancels the array; another experiment's shards are refused before any sbatch; another build's shards are refused naming submit.sh --allow-other-build, which the tasks and the merge job pass on"
