#!/usr/bin/env bash
# Regenerates the committed regression baseline results/baseline/ from experiments/baseline.json
# (CPU, 2 threads), shows how it differs from the old one, and appends the reason to
# results/baseline/CHANGELOG.md. Commit the result together with the change that caused it.
# Usage: scripts/update_baseline.sh "one-line reason"   (BIN=path/to/rmpbench to override)
set -euo pipefail
cd "$(dirname "$0")/.."
if [ $# -ne 1 ] || [ -z "$1" ]; then
  echo "usage: scripts/update_baseline.sh \"one-line reason\"" >&2
  exit 2
fi
BIN=${BIN:-build/apps/rmpbench}
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
"$BIN" run experiments/baseline.json -o "$T/run" --device cpu --threads 2 -q
if [ -f results/baseline/summary.json ]; then
  echo "== old baseline vs new (informational) =="
  "$BIN" compare results/baseline "$T/run" --allow-different || true
fi
mkdir -p results/baseline
cp "$T/run/summary.json" "$T/run/experiment.json" results/baseline/
gzip -9n <"$T/run/trials.jsonl" >results/baseline/trials.jsonl.gz
rm -f results/baseline/trials.jsonl
[ -f results/baseline/CHANGELOG.md ] || printf '# Baseline changelog\n\nOne line per deliberate update of results/baseline/ (date, commit it was built from, reason).\n\n' >results/baseline/CHANGELOG.md
echo "- $(date -u +%F) $(git rev-parse --short=12 HEAD): $1" >>results/baseline/CHANGELOG.md
echo "update_baseline: wrote results/baseline/ ($(wc -l <"$T/run/trials.jsonl") trials); commit it with the change"
