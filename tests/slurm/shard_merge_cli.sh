#!/usr/bin/env bash
# The scale-out path without a scheduler, as a user types it: a sweep run whole and as 4 shards
# (rmpbench run --shard K/N), merged (rmpbench merge), compared (compare_runs.py: equal trials,
# equal summaries without build host/date/threads and *_s timings); merge refuses an input of
# another experiment (exit 2) and reports a missing shard (exit 1); plot_sweep.py draws a line
# plot and a heat map of the merged run.
set -euo pipefail
BIN="$1"; EXP="$2"; ROOT="$(cd "$(dirname "$0")/../.." && pwd)"
T="$(mktemp -d /tmp/rmpbench-shard.XXXXXX)"
trap 'rm -rf "$T"' EXIT
"$BIN" run "$EXP" -o "$T/whole" --threads 2 -q >/dev/null
for k in 1 2 3 4; do "$BIN" run "$EXP" --shard "$k/4" -o "$T/s$k" --threads 1 -q >/dev/null; done
"$BIN" merge "$T/s1" "$T/s2" "$T/s3" "$T/s4" -o "$T/merged" -q
/usr/bin/python3 "$ROOT/scripts/slurm/compare_runs.py" "$T/whole" "$T/merged"
set +e
"$BIN" merge "$T/s1" "$T/s2" "$T/s3" -o "$T/partial" -q 2>"$T/err"; rc=$?
set -e
[ $rc = 1 ] && grep -qE "[0-9]+ of [0-9]+ trials? missing" "$T/err" || { echo "missing shard: rc $rc"; cat "$T/err"; exit 1; }
/usr/bin/python3 - "$EXP" "$T/other.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1])); d["sim"]["max_steps"] = d["sim"].get("max_steps", 2000) - 1
json.dump(d, open(sys.argv[2], "w"))
PY
"$BIN" run "$T/other.json" --shard 4/4 -o "$T/other" --threads 1 -q >/dev/null
set +e
"$BIN" merge "$T/s1" "$T/s2" "$T/s3" "$T/other" -o "$T/bad" -q 2>"$T/err"; rc=$?
set -e
[ $rc = 2 ] && grep -q "holds experiment" "$T/err" || { echo "foreign shard: rc $rc"; cat "$T/err"; exit 1; }
[ ! -e "$T/bad/summary.json" ] || { echo "a refused merge left $T/bad/summary.json"; exit 1; }
/usr/bin/python3 "$ROOT/scripts/plot_sweep.py" "$T/merged" --x rmp-ray.eta_rep --out "$T/line.png" >/dev/null
/usr/bin/python3 "$ROOT/scripts/plot_sweep.py" "$T/merged" --x eta_rep --y map.voxel_size --out "$T/heat.png" >/dev/null
[ -s "$T/line.png" ] && [ -s "$T/heat.png" ]
echo "PASS: 4 shards merged equal the whole run; foreign and missing shards reported; plots drawn"
