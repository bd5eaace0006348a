#!/usr/bin/env bash
# Short device call of run 11 (for when little device time is left): the LiDAR GPU tests and rate
# first (issue 11 needs only these), then test_cuda, then `rmpbench reproduce` for results/paper with
# whatever time is left (interrupted with SIGINT it stays resumable: paper.tgz holds it). Carry as
# run.sh.
set -u
DEFAULT_BUDGET_S=300
. "$(dirname "$0")/common.sh"
step "1 test_lidar_gpu, RMPBENCH_REQUIRE_GPU=1"
timeout "$(left 50)" $NEW RMPBENCH_REQUIRE_GPU=1 .gpu/new/test_lidar_gpu --gtest_color=no >$L/test_lidar_gpu.log 2>&1
RC_LIDAR=$?; echo "test_lidar_gpu rc=$RC_LIDAR"
grep -E "^\[ *(OK|FAILED|PASSED|SKIPPED) |tests ran|^\[ info" $L/test_lidar_gpu.log | head -24
step "2 LiDAR rate: rmpbench lidar --bench --device gpu"
timeout "$(left 25)" $NEW .gpu/new/rmpbench lidar --bench --device gpu --quick \
  --bench-json "$OUT/lidar_bench_gpu.json" >$L/lidar_bench.log 2>&1
echo "lidar bench rc=$?"; tail -n 15 $L/lidar_bench.log
pack
step "3 test_cuda, RMPBENCH_REQUIRE_GPU=1"
timeout "$(left 80)" $NEW RMPBENCH_REQUIRE_GPU=1 .gpu/new/test_cuda --gtest_color=no >$L/test_cuda.log 2>&1
RC_CUDA=$?; echo "test_cuda rc=$RC_CUDA"
grep -E "^\[ *(FAILED|PASSED|SKIPPED) |tests ran|^\[ info" $L/test_cuda.log | head -30
timeout "$(left 15)" .gpu/new/test_policy --gtest_color=no >$L/test_policy.log 2>&1
echo "test_policy rc=$?"; grep -E "^\[ *(FAILED|PASSED|SKIPPED) " $L/test_policy.log | head -5
pack
if [ "$RC_CUDA" = 0 ] && [ "$RC_LIDAR" = 0 ] && [ "$(left 300)" -gt 60 ]; then
  step "4 reproduce (new binary) -> results/paper, $(left 300) s"
  mkdir -p /tmp/paper
  timeout -s INT "$(( $(left 300) - 12 ))" $NEW RMPBENCH_SOURCE_DIR="$PWD" .gpu/new/rmpbench reproduce -o /tmp/paper \
    --device gpu --threads 16 >/tmp/paper/reproduce_stdout.log 2>&1
  echo "reproduce rc=$?"; grep -vE "ETA|^\[run\] [0-9]" /tmp/paper/reproduce_stdout.log | tail -n 20
  tar czf "$OUT/paper.tgz" -C /tmp paper
fi
pack; step done
