#!/usr/bin/env bash
# Short device call of run 11 (for when little device time is left): the LiDAR GPU tests and rate
# first (issue 11 needs only these), then test_cuda, then `rmpbench reproduce` for results/paper with
# whatever time is left (interrupted with SIGINT it stays resumable: paper.tgz holds it). Carry as
# run.sh.
set -u
DEFAULT_BUDGET_S=300
. "$(dirname "$0")/common.sh"
step "1 test_lidar_gpu, RMPBENCH_REQUIRE_GPU=1"
gtest test_lidar_gpu 50; RC_LIDAR=$?
step "2 LiDAR rate: rmpbench lidar --bench --device gpu"
lidar_bench
pack
step "3 test_cuda, RMPBENCH_REQUIRE_GPU=1"
gtest test_cuda 80; RC_CUDA=$?
gtest test_policy 15
pack
if [ "$RC_CUDA" = 0 ] && [ "$RC_LIDAR" = 0 ] && [ "$(left 300)" -gt 60 ]; then
  step "4 reproduce (new binary) -> results/paper, $(left 300) s"
  reproduce "$NEW" .gpu/new/rmpbench "$PWD" "$(( $(left 300) - 12 ))"
fi
pack; step done
