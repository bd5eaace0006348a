#!/usr/bin/env bash
# The device call of run 10 (device time was short after failed starts): `rmpbench reproduce` with the
# old verified binary of 006339b and its own experiments/ (.gpu/src006), then the new binaries' LiDAR
# GPU tests and rate and test_cuda, each capped so the call fits.
set -u
: "${OUT:?}"
START=$(date +%s); END=$((START + ${BUDGET_S:-230}))
left() { local l=$((END - $(date +%s))); [ "$l" -lt 1 ] && l=1; [ "$l" -lt "$1" ] && echo "$l" || echo "$1"; }
step() { echo "== +$(( $(date +%s) - START ))s: $*"; }
nvidia-smi --query-gpu=name,driver_version,clocks.sm,clocks.max.sm,memory.total --format=csv >"$OUT/device.txt" 2>&1
date -u +%FT%TZ >>"$OUT/device.txt"; cat "$OUT/device.txt"
OLD="env LD_LIBRARY_PATH=$PWD/.gpu/lib"; NEW="env LD_LIBRARY_PATH=$PWD/.gpu/newlib:$PWD/.gpu/lib"
step "1 reproduce, whole protocol of 006339b"
mkdir -p /tmp/paper
timeout -s INT "$(left 125)" $OLD RMPBENCH_SOURCE_DIR="$PWD/.gpu/src006" .gpu/bin/rmpbench reproduce -o /tmp/paper \
  --device gpu --threads 16 >/tmp/paper/reproduce_gpu_stdout.log 2>&1
echo "reproduce rc=$?"; grep -E "^\[reproduce|error|warning" /tmp/paper/reproduce_gpu_stdout.log | tail -n 8
tar czf "$OUT/paper.tgz" -C /tmp paper
step "2 test_lidar_gpu (new)"
timeout "$(left 50)" $NEW RMPBENCH_REQUIRE_GPU=1 .gpu/new/test_lidar_gpu --gtest_color=no >"$OUT/test_lidar_gpu.log" 2>&1
echo "test_lidar_gpu rc=$?"; grep -E "^\[ *(FAILED|PASSED|SKIPPED) |tests ran|^\[ info" "$OUT/test_lidar_gpu.log" | head -24
step "3 LiDAR rate (new)"
timeout "$(left 20)" $NEW .gpu/new/rmpbench lidar --bench --device gpu --quick --bench-json "$OUT/lidar_bench_gpu.json" >"$OUT/lidar_bench.log" 2>&1
echo "lidar bench rc=$?"; tail -n 12 "$OUT/lidar_bench.log"
step "4 test_cuda (new)"
timeout "$(left 70)" $NEW RMPBENCH_REQUIRE_GPU=1 .gpu/new/test_cuda --gtest_color=no >"$OUT/test_cuda.log" 2>&1
echo "test_cuda rc=$?"; grep -E "^\[ *(FAILED|PASSED|SKIPPED) |tests ran|^\[ info" "$OUT/test_cuda.log" | head -30
step done
