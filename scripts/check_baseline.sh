#!/usr/bin/env bash
# The regression check (ctest baseline_regression): runs experiments/baseline.json on the CPU and
# compares it with the committed results/baseline/ (rmpbench compare: McNemar's exact test on
# success and the Wilcoxon signed-rank test on smoothness, both paired by world, Holm-corrected
# over the gated tests). Fails (exit 1) on a significant drop
# and prints the table either way. Planning time is reported but not gated: the committed times
# were measured on another machine under another load.
# Usage: scripts/check_baseline.sh [path/to/rmpbench]   (default build/apps/rmpbench)
set -euo pipefail
cd "$(dirname "$0")/.."
BIN=${1:-build/apps/rmpbench}
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
"$BIN" run experiments/baseline.json -o "$T/run" --device cpu \
  --threads "${RMPBENCH_BASELINE_THREADS:-2}" -q >/dev/null
rc=0
"$BIN" compare results/baseline "$T/run" --gate success,smoothness || rc=$?
# Informational: trials whose outcome or step count changed at all (statistics aside).
if [ "$rc" -ne 2 ] && [ -x /usr/bin/python3 ]; then
  /usr/bin/python3 scripts/compare_trials.py results/baseline/trials.jsonl.gz "$T/run/trials.jsonl" \
    | head -1 | sed 's/^/exact (outcome and steps per trial, not gated): /' || true
fi
if [ "$rc" -eq 2 ]; then
  echo "check_baseline: the experiment or the committed baseline changed; if on purpose," \
       "regenerate it: scripts/update_baseline.sh \"reason\"" >&2
fi
exit "$rc"
