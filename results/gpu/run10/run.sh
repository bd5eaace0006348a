#!/usr/bin/env bash
# Device call of run 10 (2026-12-17, afternoon): everything in one call, most important first,
# each step capped so the call ends inside the device's per-call limit. What each step checks:
# results/gpu/run10/README.md. Carry: .gpu/bin .gpu/lib (binaries of 006339b, verified in run 9),
# .gpu/src006 (experiments/ and scripts/ of 006339b, for that binary), .gpu/new .gpu/newlib
# (binaries of the merged branches: fast batched kernel, CHOMP on the GPU, LiDAR batches, bench).
set -u
: "${OUT:?}"
START=$(date +%s)
END=$((START + ${BUDGET_S:-575}))
left() { local l=$((END - $(date +%s))); [ "$l" -lt "$1" ] && echo "$l" || echo "$1"; }
step() { echo "== $(date -u +%H:%M:%S) +$(( $(date +%s) - START ))s: $*"; }
nvidia-smi --query-gpu=name,driver_version,clocks.sm,clocks.max.sm,memory.total --format=csv \
  >"$OUT/device.txt" 2>&1
date -u +%FT%TZ >>"$OUT/device.txt"
cat "$OUT/device.txt"
OLD="env LD_LIBRARY_PATH=$PWD/.gpu/lib"
NEW="env LD_LIBRARY_PATH=$PWD/.gpu/newlib:$PWD/.gpu/lib"

step "1 reproduce (old verified binary) -> results/paper"
mkdir -p /tmp/paper
timeout -s INT "$(left 330)" $OLD RMPBENCH_SOURCE_DIR="$PWD/.gpu/src006" .gpu/bin/rmpbench \
  reproduce -o /tmp/paper --device gpu --threads 16 >/tmp/paper/reproduce_stdout.log 2>&1
echo "reproduce rc=$?"
tail -n 12 /tmp/paper/reproduce_stdout.log
tar czf "$OUT/paper.tgz" -C /tmp paper

step "2 test_cuda (new) with RMPBENCH_REQUIRE_GPU=1"
timeout "$(left 75)" $NEW RMPBENCH_REQUIRE_GPU=1 .gpu/new/test_cuda --gtest_color=no \
  >/tmp/logs_test_cuda.log 2>&1
echo "test_cuda rc=$?"
grep -E "^\[ *(FAILED|PASSED|SKIPPED) |tests ran|^\[ info" /tmp/logs_test_cuda.log | head -40

step "3 test_lidar_gpu (new) with RMPBENCH_REQUIRE_GPU=1"
timeout "$(left 50)" $NEW RMPBENCH_REQUIRE_GPU=1 .gpu/new/test_lidar_gpu --gtest_color=no \
  >/tmp/logs_test_lidar_gpu.log 2>&1
echo "test_lidar_gpu rc=$?"
grep -E "^\[ *(FAILED|PASSED|SKIPPED) |tests ran|^\[ info" /tmp/logs_test_lidar_gpu.log | head -30

step "4 bench (new): single query per launch mode, batched per arithmetic mode"
timeout "$(left 45)" $NEW .gpu/new/rmpbench bench --device gpu --quick --json "$OUT/bench_gpu.json" \
  >/tmp/logs_bench.log 2>&1
echo "bench rc=$?"
grep -E "gpu/(single|batched)" /tmp/logs_bench.log | head -40
timeout "$(left 15)" $NEW RMPB_BATCH_KERNEL=per_ray .gpu/new/rmpbench bench --device gpu --quick \
  --filter 'gpu/batched/exact' --no-maps --json "$OUT/bench_gpu_per_ray.json" >/tmp/logs_bench_per_ray.log 2>&1
echo "bench per_ray rc=$?"
grep -E "gpu/batched" /tmp/logs_bench_per_ray.log | head

step "5 LiDAR rate (new rmpbench lidar --bench)"
timeout "$(left 25)" $NEW .gpu/new/rmpbench lidar --bench --device gpu --quick \
  --bench-json "$OUT/lidar_bench_gpu.json" >/tmp/logs_lidar_bench.log 2>&1
echo "lidar bench rc=$?"
tail -n 15 /tmp/logs_lidar_bench.log

step "6 CHOMP on the GPU: experiments/chomp_gpu.json --device gpu"
timeout "$(left 30)" $NEW .gpu/new/rmpbench run experiments/chomp_gpu.json -o /tmp/cg_gpu \
  --device gpu --threads 16 --force >/tmp/logs_cg_gpu.log 2>&1
echo "chomp_gpu rc=$?"
tail -n 14 /tmp/logs_cg_gpu.log
gzip -c /tmp/cg_gpu/trials.jsonl >"$OUT/chomp_gpu_trials.jsonl.gz" 2>/dev/null
cp /tmp/cg_gpu/summary.json "$OUT/chomp_gpu_summary.json" 2>/dev/null

step "7 paper protocol (new binary, GPU) with the timing breakdown"
timeout "$(left 40)" $NEW .gpu/new/rmpbench run experiments/paper_protocol.json -o /tmp/pp \
  --device gpu --threads 16 --force >/tmp/logs_pp.log 2>&1
echo "paper_protocol rc=$?"
tail -n 6 /tmp/logs_pp.log
gzip -c /tmp/pp/trials.jsonl >"$OUT/paper_protocol_trials.jsonl.gz" 2>/dev/null
cp /tmp/pp/summary.json "$OUT/paper_protocol_summary.json" 2>/dev/null

step "8 memcheck of the new GPU tests (as time allows)"
if [ "$(left 60)" -gt 20 ]; then
  timeout "$(left 60)" $NEW compute-sanitizer --tool memcheck --error-exitcode 9 .gpu/new/test_cuda \
    --gtest_color=no --gtest_filter='ChompGpu.*:GpuBatchExact.*:GpuBatchFast.*' >/tmp/logs_memcheck.log 2>&1
  echo "memcheck rc=$?"
  tail -n 3 /tmp/logs_memcheck.log
fi
tar czf "$OUT/logs.tgz" -C /tmp $(cd /tmp && ls logs_*.log)
step "done"
