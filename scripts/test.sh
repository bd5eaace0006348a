#!/usr/bin/env bash
# Set-up, build and the whole test suite: the Release build (CUDA compiled when nvcc is present;
# GPU tests skip without a GPU), then an ASan/UBSan build of the CPU code and its tests (the
# renderer, which is OpenGL/CGAL glue tested in the Release build, is left out there), then the
# readers under libFuzzer (scripts/fuzz.sh: FUZZ_SECONDS each, default 30; RMPBENCH_SKIP_FUZZ=1
# skips it).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
ctest --test-dir build --output-on-failure -j "$(nproc)" --timeout 900
if [ "${RMPBENCH_SKIP_SANITIZERS:-0}" != "1" ]; then
  # The CPU numerics and the trial engine under ASan/UBSan (OMPL glue, the renderer and the
  # CUDA host code are covered by the Release run above).
  dirs="worlds;map;policy;sim;experiment;chomp;collision;regress;esdf;report;lidar"
  TARGETS="test_worlds test_map test_policy test_sim test_experiment test_chomp test_collision test_regress test_esdf test_report test_lidar" \
  BUILD_DIR=build-asan bash scripts/build.sh -DCMAKE_BUILD_TYPE=RelWithDebInfo -DRMPBENCH_SANITIZE=ON \
    -DRMPBENCH_CUDA=OFF -DRMPBENCH_BENCHMARKS=OFF -DRMPBENCH_RENDER=OFF "-DRMPBENCH_TEST_DIRS=$dirs"
  ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
    ctest --test-dir build-asan --output-on-failure -j "$(nproc)" --timeout 1800
fi
if [ "${RMPBENCH_SKIP_FUZZ:-0}" != "1" ]; then
  bash scripts/fuzz.sh
fi
