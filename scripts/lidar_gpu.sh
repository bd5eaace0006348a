#!/usr/bin/env bash
# LiDAR GPU verification and benchmark in one device call (docs/method.md §7.4, §7.6).
#
#   scripts/lidar_gpu.sh prepare   # here (no GPU needed): build test_lidar_gpu, bench_lidar and
#                                  # rmpbench with CUDA into .gpu/lidar-build, copy them and the
#                                  # non-glibc shared libraries they resolve into .gpu/lidar/bin and
#                                  # .gpu/lidar/lib
#   scripts/lidar_gpu.sh device    # on the device machine (carry [".gpu/lidar"]): nvidia-smi -L, the
#                                  # GPU tests (RMPBENCH_REQUIRE_GPU=1), compute-sanitizer memcheck
#                                  # of the cheaper ones, then the LiDAR benchmarks (GPU and the CPU
#                                  # rows on the device host); logs and JSON under $OUT
#   scripts/lidar_gpu.sh runs      # on the device machine (same carry): experiments/lidar.json,
#                                  # lidar_moving.json and lidar_batch.json as GPU trial batches and
#                                  # on CPU threads, compared trial by trial (compare_trials.py);
#                                  # runs and logs under $OUT
set -euo pipefail
cd "$(dirname "$0")/.."
case "${1:-}" in
  prepare)
    build="${BUILD_DIR:-.gpu/lidar-build}"
    launcher=()  # ccache (setup.sh installs it) makes a rebuild after a merge cheap
    if command -v ccache >/dev/null 2>&1; then
      export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$(pwd)}"
      launcher=(-DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache
                -DCMAKE_CUDA_COMPILER_LAUNCHER=ccache)
    fi
    cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DRMPBENCH_CUDA=ON "${launcher[@]}" \
      -DCMAKE_CUDA_ARCHITECTURES="90-real;90-virtual" -DRMPBENCH_BENCHMARKS=ON \
      -DRMPBENCH_RENDER=OFF "-DRMPBENCH_TEST_DIRS=lidar" >/dev/null
    ninja -C "$build" -j "${JOBS:-2}" test_lidar_gpu bench_lidar rmpbench
    rm -rf .gpu/lidar
    mkdir -p .gpu/lidar/bin .gpu/lidar/lib
    cp "$build/tests/lidar/test_lidar_gpu" "$build/bench/lidar/bench_lidar" "$build/apps/rmpbench" \
      .gpu/lidar/bin/
    for exe in .gpu/lidar/bin/*; do
      ldd "$exe" | awk '$3 ~ /^\/(usr\/)?lib/ {print $3}' | while read -r lib; do
        case "$(basename "$lib")" in
          libc.so*|libm.so*|libpthread.so*|libdl.so*|librt.so*|ld-linux*|libgcc_s.so*) ;;
          *) cp -L -n "$lib" .gpu/lidar/lib/ ;;
        esac
      done
    done
    strip .gpu/lidar/bin/* 2>/dev/null || true
    du -sh .gpu/lidar/bin .gpu/lidar/lib
    ;;
  device|runs)
    : "${OUT:?OUT must be set (device machine)}"
    export LD_LIBRARY_PATH="$PWD/.gpu/lidar/lib:${LD_LIBRARY_PATH:-}"
    nvidia-smi -L | tee "$OUT/device.txt"
    rc=0
    if [ "$1" = device ]; then
    timeout 240 env RMPBENCH_REQUIRE_GPU=1 .gpu/lidar/bin/test_lidar_gpu --gtest_color=no 2>&1 \
      | tee "$OUT/test_lidar_gpu.log" | grep -E "^\[ *(OK|FAILED|SKIPPED|PASSED) |tests ran" || rc=1
    grep -q "FAILED" "$OUT/test_lidar_gpu.log" && rc=1
    # memcheck: the scan tests and the small closed-loop batches (the OS-1 64 batches of the
    # trial tests run thousands of launches: too slow under the sanitizer).
    small='GpuLidar.*:GpuLidarTrials.Multirotor*:GpuLidarTrials.Latency*:GpuLidarTrials.SameBatch*'
    timeout 300 compute-sanitizer --tool memcheck --error-exitcode 9 .gpu/lidar/bin/test_lidar_gpu \
      --gtest_color=no --gtest_filter="$small" \
      >"$OUT/memcheck_lidar.log" 2>&1 && echo "memcheck: clean" \
      || { echo "memcheck: FAILED"; rc=1; }
    timeout 300 .gpu/lidar/bin/bench_lidar --benchmark_min_time=0.5 \
      --benchmark_filter='Gpu|Cpu(Simd)?/32768|Cpu(Simd)?/262144' \
      --benchmark_out="$OUT/bench_lidar_gpu.json" --benchmark_out_format=json 2>&1 \
      | tee "$OUT/bench_lidar_gpu.log" || rc=1
    exit $rc
    fi
    # Closed-loop LiDAR trials: each experiment as GPU batches and on CPU threads, compared (outcome
    # and steps per trial; docs/method.md 7.4 states the agreement to expect).
    py=/usr/bin/python3
    [ -x "$py" ] || py=python3
    for exp in lidar lidar_moving lidar_batch; do
      timeout 240 .gpu/lidar/bin/rmpbench run "experiments/$exp.json" -o "$OUT/run_${exp}_gpu" \
        --device gpu --force 2>&1 | tail -n 4 | tee "$OUT/run_${exp}_gpu.log" || rc=1
      timeout 240 .gpu/lidar/bin/rmpbench run "experiments/$exp.json" -o "$OUT/run_${exp}_cpu" \
        --device cpu --force 2>&1 | tail -n 4 | tee "$OUT/run_${exp}_cpu.log" || rc=1
      "$py" scripts/compare_trials.py "$OUT/run_${exp}_cpu/trials.jsonl" \
        "$OUT/run_${exp}_gpu/trials.jsonl" 2>&1 | tee "$OUT/compare_${exp}.txt" || true
    done
    exit $rc
    ;;
  *)
    echo "usage: $0 prepare|device|runs" >&2
    exit 2
    ;;
esac
