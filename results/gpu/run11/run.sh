#!/usr/bin/env bash
# Device call of run 11 (2026-12-17, evening). Most important first, each step capped so the call
# ends inside the per-call limit. The new binaries (.gpu/new, built from the commit in
# .gpu/new/COMMIT) are checked first; `rmpbench reproduce` for results/paper runs with them when
# their GPU tests pass, else with the binary of 006339b verified in run 9 (.gpu/bin + .gpu/src006).
# Carry: .gpu/lib .gpu/new .gpu/newlib (.gpu/new also holds test_policy); with .gpu/bin and
# .gpu/src006 too the old-binary fallback and the old protocol timing run (the tree + carry must stay
# under 64 MiB: 2026-12-17 night they did not fit and were left out). Preparation: ../run10/README.md; helpers (left, step, gtest, reproduce): common.sh.
set -u
DEFAULT_BUDGET_S=570
. "$(dirname "$0")/common.sh"

step "1 test_cuda (new), RMPBENCH_REQUIRE_GPU=1"
gtest test_cuda 90; RC_CUDA=$?
step "2 test_lidar_gpu (new), RMPBENCH_REQUIRE_GPU=1"
gtest test_lidar_gpu 60; RC_LIDAR=$?
step "2b test_policy (new): the CPU ray policy's AVX-512 / AVX2 / SSE2 builds bitwise on this host's CPU"
grep -o -m1 -w avx512f /proc/cpuinfo
gtest test_policy 20
step "2c LiDAR rate: rmpbench lidar --bench --device gpu"
lidar_bench
pack

step "3 reproduce -> results/paper"
if [ "$RC_CUDA" = 0 ] && [ "$RC_LIDAR" = 0 ]; then
  echo "reproduce with the new binary $(cat .gpu/new/COMMIT)"
  reproduce "$NEW" .gpu/new/rmpbench "$PWD" "$(left 240)"
else
  echo "reproduce with the old binary of 006339b (new GPU tests failed)"
  reproduce "$OLD" .gpu/bin/rmpbench "$PWD/.gpu/src006" "$(left 240)"
fi

step "4 bench (new): single query, batched per arithmetic mode; old per-ray kernel"
gpu_bench
pack

step "5 CHOMP on the GPU: experiments/chomp_gpu.json"
gpu_run chomp_gpu 40 $NEW .gpu/new/rmpbench run experiments/chomp_gpu.json

step "6 paper protocol: new (batch 1024), new --batch-trials 64, old 006339b"
gpu_run pp_new1024 45 $NEW .gpu/new/rmpbench run experiments/paper_protocol.json
gpu_run pp_new64 45 $NEW .gpu/new/rmpbench run experiments/paper_protocol.json --batch-trials 64
gpu_run pp_old 45 $OLD .gpu/bin/rmpbench run .gpu/src006/experiments/paper_protocol.json
pack

step "7 memcheck (as time allows)"
memcheck test_cuda 60 25 --gtest_filter='ChompGpu.*:GpuBatchExact.*:GpuBatchFast.*'
memcheck test_lidar_gpu 40 20
pack
step "done"
