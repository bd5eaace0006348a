#!/usr/bin/env bash
# GPU verification and benchmarks in one device call.
#
#   scripts/gpu_run.sh prepare   # here (no GPU needed): build test_cuda + rmpb_bench_cuda (= rmpbench bench) into .gpu/,
#                                # copy the binaries and the non-glibc shared libraries that ldd
#                                # resolves under /usr/lib (or /lib) into .gpu/bin and .gpu/lib
#   scripts/gpu_run.sh device    # on the device machine (the `run` tool, carry [".gpu/bin",
#                                # ".gpu/lib"]): nvidia-smi -L, the GPU tests, compute-sanitizer
#                                # memcheck on the test binary, the benchmarks (`rmpbench bench
#                                # --device auto`: CPU and GPU cases), then the experiments of
#                                # GPU_EXPERIMENTS (the paper protocol among them) through
#                                # `rmpbench run`; logs and JSON under $OUT
#
# BUILD_DIR overrides the build folder (default .gpu/build). QUICK=1 runs the quick benchmark;
# BENCH_ARGS adds options to it (e.g. "--filter ^gpu/ --voxel-size 0.2").
# RESUME_CHECK=EXP.json interrupts a GPU run of EXP (SIGINT after RESUME_AFTER_S s) and resumes it.
set -euo pipefail
cd "$(dirname "$0")/.."
mode="${1:-}"
case "$mode" in
  prepare)
    build="${BUILD_DIR:-.gpu/build}"
    # The renderer is left out: OSMesa drags in libLLVM (~100 MB), over the carry limit.
    cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DRMPBENCH_CUDA=ON \
      -DCMAKE_CUDA_ARCHITECTURES="90-real;90-virtual" -DRMPBENCH_BENCHMARKS=OFF \
      -DRMPBENCH_RENDER=OFF "-DRMPBENCH_TEST_DIRS=cuda;bench" >/dev/null
    ninja -C "$build" test_cuda test_bench rmpb_bench_cuda rmpbench
    rm -rf .gpu/bin .gpu/lib
    mkdir -p .gpu/bin .gpu/lib
    cp "$build/tests/cuda/test_cuda" "$build/tests/bench/test_bench" "$build/tests/cuda/rmpb_bench_cuda" \
      "$build/apps/rmpbench" .gpu/bin/
    for exe in .gpu/bin/*; do
      ldd "$exe" | awk '$3 ~ /^\/(usr\/)?lib/ {print $3}' | while read -r lib; do
        case "$(basename "$lib")" in
          libc.so*|libm.so*|libpthread.so*|libdl.so*|librt.so*|ld-linux*|libgcc_s.so*) ;;
          *) cp -L -n "$lib" .gpu/lib/ ;;
        esac
      done
    done
    strip .gpu/bin/* 2>/dev/null || true
    du -sh .gpu/bin .gpu/lib
    ;;
  device)
    : "${OUT:?OUT must be set (device machine)}"
    export LD_LIBRARY_PATH="$PWD/.gpu/lib:${LD_LIBRARY_PATH:-}"
    nvidia-smi -L | tee "$OUT/device.txt"
    nvidia-smi --query-gpu=name,driver_version,clocks.sm,clocks.max.sm,temperature.gpu,power.draw \
      --format=csv >>"$OUT/device.txt" 2>&1 || true
    rc=0
    # RMPBENCH_REQUIRE_GPU=1: a GPU test that finds no GPU fails instead of skipping.
    timeout "${TEST_TIMEOUT:-240}" env RMPBENCH_REQUIRE_GPU=1 .gpu/bin/test_cuda --gtest_color=no 2>&1 | tee "$OUT/test_cuda.log" | grep -E "^\[ *(OK|FAILED|SKIPPED|PASSED|info) |tests ran|FAILED" || rc=1
    timeout "${MEMCHECK_TIMEOUT:-150}" compute-sanitizer --tool memcheck --leak-check full --error-exitcode 9 \
      .gpu/bin/test_cuda --gtest_color=no --gtest_filter='-*Of120*' >"$OUT/memcheck.log" 2>&1 \
      && echo "memcheck: clean" || { echo "memcheck: FAILED (rc $?)"; rc=1; }
    tail -n 4 "$OUT/memcheck.log"
    # `rmpbench bench` option parsing and JSON shape, the GPU cases included (short runs).
    timeout "${TEST_TIMEOUT:-240}" env RMPBENCH_REQUIRE_GPU=1 RMPBENCH_BENCH_BIN="$PWD/.gpu/bin/rmpbench" \
      .gpu/bin/test_bench --gtest_color=no 2>&1 | tee "$OUT/test_bench.log" | grep -E "^\[ *(OK|FAILED|SKIPPED|PASSED) |FAILED" || rc=1
    q=""
    [ "${QUICK:-0}" = 1 ] && q="--quick"
    # Both devices on the same states (bench/fixtures); the paper protocol is an experiment
    # (experiments/paper_protocol.json, first in GPU_EXPERIMENTS below), not a bench option.
    # shellcheck disable=SC2086
    timeout "${BENCH_TIMEOUT:-420}" .gpu/bin/rmpb_bench_cuda --device auto $q ${BENCH_ARGS:-} \
      --json "$OUT/bench_gpu.json" 2>&1 | tee "$OUT/bench_gpu.log" || rc=1
    # Whole experiments through the CLI: rmp-ray trials as GPU batches, other planners on CPU
    # threads; every path re-checked on the host. Results: summary + trials of each.
    if [ "${EXPERIMENTS:-1}" = 1 ]; then
      for exp in ${GPU_EXPERIMENTS:-experiments/paper_protocol.json experiments/rmp_vs_esdf.json}; do
        name=$(basename "$exp" .json)
        /usr/bin/time -v .gpu/bin/rmpbench run "$exp" -o "/tmp/gpu_$name" --device gpu --force \
          --threads "$(nproc)" 2>"/tmp/gpu_$name.err" | tail -n 60 || rc=1
        grep -E "Elapsed|Maximum resident" "/tmp/gpu_$name.err" || tail -n 3 "/tmp/gpu_$name.err"
        cp "/tmp/gpu_$name/summary.json" "$OUT/${name}_gpu_summary.json"
        gzip -c "/tmp/gpu_$name/trials.jsonl" >"$OUT/${name}_gpu_trials.jsonl.gz"
      done
    fi
    # Interrupt + resume on the GPU path: SIGINT after RESUME_AFTER_S seconds (expect exit 130
    # and "continue with --resume"), then --resume; the lead compares the resumed trials with
    # the uninterrupted run (scripts/compare_trials.py).
    if [ -n "${RESUME_CHECK:-}" ]; then
      name=$(basename "$RESUME_CHECK" .json)
      timeout -s INT "${RESUME_AFTER_S:-3}" .gpu/bin/rmpbench run "$RESUME_CHECK" -o "/tmp/resume_$name" \
        --device gpu --force --threads "$(nproc)" >"$OUT/resume_first.log" 2>&1 || r1=$?
      echo "interrupted run: exit ${r1:-0} ($(wc -l <"/tmp/resume_$name/trials.jsonl") trial lines)"
      tail -n 2 "$OUT/resume_first.log"
      .gpu/bin/rmpbench run "$RESUME_CHECK" -o "/tmp/resume_$name" --device gpu --resume \
        --threads "$(nproc)" >"$OUT/resume_second.log" 2>&1 || { r2=$?; rc=1; }
      echo "resumed run: exit ${r2:-0} ($(wc -l <"/tmp/resume_$name/trials.jsonl") trial lines)"
      gzip -c "/tmp/resume_$name/trials.jsonl" >"$OUT/${name}_resumed_trials.jsonl.gz"
      cp "/tmp/resume_$name/summary.json" "$OUT/${name}_resumed_summary.json"
    fi
    exit $rc
    ;;
  *)
    echo "usage: $0 prepare|device" >&2
    exit 2
    ;;
esac
