#!/usr/bin/env bash
# The main job on a fresh machine: install packages, build, run the small default experiment
# (experiments/quick.json; CPU unless a GPU is present) and plot it into results/quick/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
OUT=${OUT:-results/quick}
./build/apps/rmpbench run experiments/quick.json -o "$OUT" --device auto --force
if /usr/bin/python3 -c "import matplotlib" 2>/dev/null; then
  /usr/bin/python3 scripts/plot_results.py "$OUT" || echo "plotting failed (results are in $OUT)"
fi
