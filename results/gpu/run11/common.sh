# Sourced by run.sh and run_short.sh (device side of run 11): the time budget (BUDGET_S seconds from
# now; `left N` = min(N, seconds left)), step headers, device.txt, the binaries' environments
# (OLD = 006339b in .gpu/bin, NEW = .gpu/new), `pack` (logs into $OUT/logs.tgz), and the steps both
# scripts run: gtest, reproduce, lidar_bench.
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
# gtest NAME CAP_S: .gpu/new/NAME with RMPBENCH_REQUIRE_GPU=1 (a GPU test that would skip fails),
# at most CAP_S seconds, log $L/NAME.log; prints its rc and summary lines and returns the rc.
gtest() {
  timeout "$(left "$2")" $NEW RMPBENCH_REQUIRE_GPU=1 ".gpu/new/$1" --gtest_color=no >"$L/$1.log" 2>&1
  local rc=$?
  echo "$1 rc=$rc"
  grep -E "^\[ *(FAILED|PASSED|SKIPPED) |tests ran|^\[ info" "$L/$1.log" | head -30
  return $rc
}
# reproduce ENV BINARY SOURCE_DIR CAP_S: `rmpbench reproduce --device gpu` into /tmp/paper (SIGINT
# at the cap, so it stays resumable), packed into $OUT/paper.tgz for finish.sh.
reproduce() {
  mkdir -p /tmp/paper
  timeout -s INT "$4" $1 RMPBENCH_SOURCE_DIR="$3" "$2" reproduce -o /tmp/paper --device gpu \
    --threads 16 >/tmp/paper/reproduce_stdout.log 2>&1
  echo "reproduce rc=$?"
  grep -vE "ETA|^\[run\] [0-9]" /tmp/paper/reproduce_stdout.log | tail -n 20
  tar czf "$OUT/paper.tgz" -C /tmp paper
}
# lidar_bench: `rmpbench lidar --bench --device gpu` (the LiDAR GPU rate), at most 25 s, into
# $OUT/lidar_bench_gpu.json; log $L/lidar_bench.log.
lidar_bench() {
  timeout "$(left 25)" $NEW .gpu/new/rmpbench lidar --bench --device gpu --quick \
    --bench-json "$OUT/lidar_bench_gpu.json" >$L/lidar_bench.log 2>&1
  echo "lidar bench rc=$?"; tail -n 15 $L/lidar_bench.log
}
