#!/usr/bin/env bash
# Here (no GPU needed): build the binaries that run_issue13.sh / run.sh / run_short.sh run on the
# device, from the current tree, into .gpu/new (with COMMIT), and the non-glibc shared libraries
# they resolve under /usr/lib or /lib into .gpu/lib (.gpu/newlib stays empty). Needs
# scripts/setup.sh's packages and nvcc. About 15 min on 2 idle cores with an empty ccache.
# Then one device call: carry [".gpu/lib", ".gpu/new", ".gpu/newlib"] (≈ 40 MB + the tree).
set -euo pipefail
cd "$(dirname "$0")/../../.."
B=${BUILD_DIR:-.gpu/build2}
# The renderer is left out: OSMesa drags in libLLVM (~100 MB), over the carry limit.
cmake -S . -B "$B" -G Ninja -DCMAKE_BUILD_TYPE=Release -DRMPBENCH_CUDA=ON \
  -DCMAKE_CUDA_ARCHITECTURES="90-real;90-virtual" -DRMPBENCH_BENCHMARKS=OFF -DRMPBENCH_RENDER=OFF \
  "-DRMPBENCH_TEST_DIRS=cuda;lidar;bench;policy" -DCMAKE_CXX_COMPILER_LAUNCHER=ccache \
  -DCMAKE_CUDA_COMPILER_LAUNCHER=ccache >/dev/null
ninja -C "$B" -j "${JOBS:-2}" test_cuda test_policy test_lidar_gpu rmpbench
rm -rf .gpu/new .gpu/lib .gpu/newlib && mkdir -p .gpu/new .gpu/lib .gpu/newlib
cp "$B/tests/cuda/test_cuda" "$B/tests/policy/test_policy" "$B/tests/lidar/test_lidar_gpu" \
  "$B/apps/rmpbench" .gpu/new/
strip .gpu/new/*
commit=$(git rev-parse --short HEAD)
[ -z "$(git status --porcelain --untracked-files=no)" ] || commit="$commit-dirty"
echo "$commit" >.gpu/new/COMMIT
for exe in .gpu/new/test_cuda .gpu/new/test_policy .gpu/new/test_lidar_gpu .gpu/new/rmpbench; do
  ldd "$exe" | awk '$3 ~ /^\/(usr\/)?lib/ {print $3}'
done | sort -u | while read -r lib; do
  case "$(basename "$lib")" in
    libc.so*|libm.so*|libpthread.so*|libdl.so*|librt.so*|ld-linux*|libgcc_s.so*) ;;
    *) cp -L "$lib" .gpu/lib/ ;;
  esac
done
env LD_LIBRARY_PATH="$PWD/.gpu/lib" .gpu/new/rmpbench --version
du -sh .gpu/new .gpu/lib
