#!/usr/bin/env bash
# Device call for issue 13 (2026-12-17, late; issues 10 and 11 had ended blocked, 13 is the open
# one): the GPU tests, then issue 13's measurements first (single query per launch mode, batched per
# arithmetic mode, the per-ray A/B, CHOMP on the GPU, the paper protocol's wall time, the fast modes' deviation), memcheck of
# the kernels they use, then the LiDAR GPU tests and rate, then `rmpbench reproduce --device gpu`
# with whatever is left. Same binaries, carry and helpers as run.sh (common.sh); finish.sh as there.
set -u
DEFAULT_BUDGET_S=560
. "$(dirname "$0")/common.sh"

step "1 test_cuda (new), RMPBENCH_REQUIRE_GPU=1"
gtest test_cuda 90; RC_CUDA=$?
gtest test_policy 20
pack
step "2 bench (new): single query per launch mode, batched per arithmetic mode; per-ray kernel A/B"
timeout "$(left 50)" $NEW .gpu/new/rmpbench bench --device gpu --quick --json "$OUT/bench_gpu.json" >$L/bench.log 2>&1
echo "bench rc=$?"; grep -E "gpu/" $L/bench.log | head -40
timeout "$(left 20)" $NEW RMPB_BATCH_KERNEL=per_ray .gpu/new/rmpbench bench --device gpu --quick \
  --filter 'gpu/batched/exact' --no-maps --json "$OUT/bench_gpu_per_ray.json" >$L/bench_per_ray.log 2>&1
echo "bench per_ray rc=$?"; grep -E "gpu/batched" $L/bench_per_ray.log | head
pack
step "3 CHOMP on the GPU: experiments/chomp_gpu.json"
timeout "$(left 40)" $NEW .gpu/new/rmpbench run experiments/chomp_gpu.json -o /tmp/cg_gpu --device gpu \
  --threads 16 --force >$L/cg_gpu.log 2>&1
echo "chomp_gpu rc=$?"; grep -v ETA $L/cg_gpu.log | tail -n 16
gzip -c /tmp/cg_gpu/trials.jsonl >"$OUT/chomp_gpu_trials.jsonl.gz" 2>/dev/null
cp /tmp/cg_gpu/summary.json "$OUT/chomp_gpu_summary.json" 2>/dev/null
pack
step "4 paper protocol: new (batch 1024), new --batch-trials 64"
for v in new1024 new64; do
  extra=""; [ $v = new64 ] && extra="--batch-trials 64"
  s=$(date +%s.%N)
  timeout "$(left 45)" $NEW .gpu/new/rmpbench run experiments/paper_protocol.json $extra -o /tmp/pp_$v \
    --device gpu --threads 16 --force -q >$L/pp_$v.log 2>&1
  rc=$?; e=$(date +%s.%N); echo "pp_$v rc=$rc wall_s=$(awk "BEGIN{print $e - $s}")"; grep -E "^timing" $L/pp_$v.log
  gzip -c /tmp/pp_$v/trials.jsonl >"$OUT/pp_${v}_trials.jsonl.gz" 2>/dev/null
  cp /tmp/pp_$v/summary.json "$OUT/pp_${v}_summary.json" 2>/dev/null
done
pack
step "4b GPU arithmetic modes: experiments/gpu_math.json (16 800 paired trials), compare_gpu_math.py here"
timeout "$(left 45)" $NEW .gpu/new/rmpbench run experiments/gpu_math.json -o /tmp/gm --device gpu \
  --threads 16 --force -q >$L/gpu_math.log 2>&1
echo "gpu_math rc=$?"; grep -E "^timing|rror" $L/gpu_math.log | head -5
gzip -c /tmp/gm/trials.jsonl >"$OUT/gpu_math_trials.jsonl.gz" 2>/dev/null
cp /tmp/gm/summary.json "$OUT/gpu_math_summary.json" 2>/dev/null
pack
step "5 memcheck of the batched and CHOMP kernels"
if [ "$(left 60)" -gt 25 ]; then
  timeout "$(left 60)" $NEW compute-sanitizer --tool memcheck --error-exitcode 9 .gpu/new/test_cuda \
    --gtest_color=no --gtest_filter='ChompGpu.*:GpuBatchExact.*:GpuBatchFast.*' >$L/memcheck.log 2>&1
  echo "memcheck rc=$?"; tail -n 3 $L/memcheck.log
fi
step "6 test_lidar_gpu and the LiDAR GPU rate"
gtest test_lidar_gpu 60; RC_LIDAR=$?
lidar_bench
pack
if [ "$RC_CUDA" = 0 ] && [ "$RC_LIDAR" = 0 ] && [ "$(left 300)" -gt 60 ]; then
  step "7 reproduce (new binary) -> results/paper, $(left 300) s"
  reproduce "$NEW" .gpu/new/rmpbench "$PWD" "$(( $(left 300) - 12 ))"
fi
pack; step done
