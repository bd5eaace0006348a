# Sourced by run.sh and run_short.sh (device side of run 11): the time budget (BUDGET_S seconds from
# now; `left N` = min(N, seconds left)), step headers, device.txt, the binaries' environments
# (OLD = 006339b in .gpu/bin, NEW = .gpu/new) and `pack` (logs into $OUT/logs.tgz).
: "${OUT:?}"
START=$(date +%s)
END=$((START + ${BUDGET_S:-${DEFAULT_BUDGET_S:-570}}))
left() { local l=$((END - $(date +%s))); [ "$l" -lt 1 ] && l=1; [ "$l" -lt "$1" ] && echo "$l" || echo "$1"; }
step() { echo "== $(date -u +%H:%M:%S) +$(( $(date +%s) - START ))s: $*"; }
{ nvidia-smi --query-gpu=name,driver_version,clocks.sm,clocks.max.sm,memory.total --format=csv
  nproc; grep -m1 "model name" /proc/cpuinfo; date -u +%FT%TZ
  echo "new binaries: $(cat .gpu/new/COMMIT)"; } >"$OUT/device.txt" 2>&1
cat "$OUT/device.txt"
OLD="env LD_LIBRARY_PATH=$PWD/.gpu/lib"
NEW="env LD_LIBRARY_PATH=$PWD/.gpu/newlib:$PWD/.gpu/lib"
L=/tmp/logs; mkdir -p $L
pack() { tar czf "$OUT/logs.tgz" -C /tmp logs 2>/dev/null; }
