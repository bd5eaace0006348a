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
gpu_bench
pack
step "3 CHOMP on the GPU: experiments/chomp_gpu.json"
gpu_run chomp_gpu 40 $NEW .gpu/new/rmpbench run experiments/chomp_gpu.json
pack
step "4 paper protocol: new (batch 1024)"
gpu_run pp_new1024 45 $NEW .gpu/new/rmpbench run experiments/paper_protocol.json
step "4b GPU arithmetic modes: experiments/gpu_math.json (16 800 paired trials), compare_gpu_math.py here"
gpu_run gpu_math 45 $NEW .gpu/new/rmpbench run experiments/gpu_math.json
pack
step "4c paper protocol at --batch-trials 64 (after 4b: a short budget keeps the deviation run)"
gpu_run pp_new64 45 $NEW .gpu/new/rmpbench run experiments/paper_protocol.json --batch-trials 64
pack
step "5 memcheck of the batched and CHOMP kernels"
memcheck test_cuda 60 25 --gtest_filter='ChompGpu.*:GpuBatchExact.*:GpuBatchFast.*'
step "6 test_lidar_gpu and the LiDAR GPU rate"
gtest test_lidar_gpu 60; RC_LIDAR=$?
lidar_bench
pack
if [ "$RC_CUDA" = 0 ] && [ "$RC_LIDAR" = 0 ] && [ "$(left 300)" -gt 60 ]; then
  step "7 reproduce (new binary) -> results/paper, $(left 300) s"
  reproduce "$NEW" .gpu/new/rmpbench "$PWD" "$(( $(left 300) - 12 ))"
fi
pack; step done
