# Sourced by run.sh and run_short.sh (device side of run 11): the time budget (BUDGET_S seconds from
# now; `left N` = min(N, seconds left)), step headers, device.txt, the binaries' environments
# (OLD = 006339b in .gpu/bin, NEW = .gpu/new), `pack` (logs into $OUT/logs.tgz), and the steps both
# scripts run: gtest, reproduce, lidar_bench, gpu_bench, gpu_run, memcheck.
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
# gpu_bench: `rmpbench bench --device gpu --quick` (single query per launch mode, batched per
# gpu_math) and the old per-ray kernel's batched exact row (RMPB_BATCH_KERNEL=per_ray), same card.
gpu_bench() {
  timeout "$(left 50)" $NEW .gpu/new/rmpbench bench --device gpu --quick --json "$OUT/bench_gpu.json" >$L/bench.log 2>&1
  echo "bench rc=$?"; grep -E "gpu/" $L/bench.log | head -40
  timeout "$(left 20)" $NEW RMPB_BATCH_KERNEL=per_ray .gpu/new/rmpbench bench --device gpu --quick \
    --filter 'gpu/batched/exact' --no-maps --json "$OUT/bench_gpu_per_ray.json" >$L/bench_per_ray.log 2>&1
  echo "bench per_ray rc=$?"; grep -E "gpu/batched" $L/bench_per_ray.log | head
}
# gpu_run NAME CAP_S CMD...: `CMD -o /tmp/NAME --device gpu --threads 16 --force -q` (an experiment
# run), at most CAP_S seconds, wall time printed; trials (gzipped) and summary into $OUT.
gpu_run() {
  local name=$1 cap=$2; shift 2
  local s e rc; s=$(date +%s.%N)
  timeout "$(left "$cap")" "$@" -o /tmp/$name --device gpu --threads 16 --force -q >$L/$name.log 2>&1
  rc=$?; e=$(date +%s.%N); echo "$name rc=$rc wall_s=$(awk "BEGIN{print $e - $s}")"
  grep -E "^timing|rror" $L/$name.log | head -5
  gzip -c /tmp/$name/trials.jsonl >"$OUT/${name}_trials.jsonl.gz" 2>/dev/null
  cp /tmp/$name/summary.json "$OUT/${name}_summary.json" 2>/dev/null
}
# memcheck NAME CAP_S MIN_S [gtest args]: compute-sanitizer memcheck of .gpu/new/NAME, at most
# CAP_S seconds and only if at least MIN_S are left; log $L/memcheck_NAME.log.
memcheck() {
  local name=$1 cap=$2 min=$3; shift 3
  [ "$(left "$cap")" -gt "$min" ] || { echo "memcheck $name: skipped (time)"; return; }
  timeout "$(left "$cap")" $NEW compute-sanitizer --tool memcheck --error-exitcode 9 ".gpu/new/$name" \
    --gtest_color=no "$@" >"$L/memcheck_$name.log" 2>&1
  echo "memcheck $name rc=$?"; tail -n 3 "$L/memcheck_$name.log"
}
