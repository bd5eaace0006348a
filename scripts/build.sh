#!/usr/bin/env bash
# Configures and builds rmpbench into build/ (Release, warnings as errors). CUDA is built when
# nvcc is found (RMPBENCH_CUDA=AUTO); pass CMake options through, e.g. -DRMPBENCH_CUDA=OFF.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${BUILD_DIR:-build}
JOBS=${JOBS:-$(nproc)}
# ccache (installed by setup.sh) makes rebuilds of other clones and worktrees cheap.
LAUNCHER=()
if command -v ccache >/dev/null 2>&1 && [ "${RMPBENCH_CCACHE:-1}" = "1" ]; then
  export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$(pwd)}"
  LAUNCHER=(-DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache
            -DCMAKE_CUDA_COMPILER_LAUNCHER=ccache)
fi
cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=Release -DRMPBENCH_WERROR=ON "${LAUNCHER[@]}" "$@" >"$BUILD_DIR.configure.log" 2>&1 \
  || { cat "$BUILD_DIR.configure.log"; exit 1; }
# TARGETS (space-separated) limits what is built; default: everything.
cmake --build "$BUILD_DIR" -j "$JOBS" ${TARGETS:+--target $TARGETS}
