// Ray-policy evaluation rate on one CPU core vs ray count, at 0.2 m and 0.05 m voxels, on the
// reference world of `rmpbench bench` (100 obstacles, seed 1), plus the CPU map builds: the
// CPU cases of bench/fixtures with Google Benchmark's own main and flags. The states are those
// of bench::sampleStates, the same as `rmpbench bench` and bench_gpu use. The cpu/isa cases
// compare the SSE2 and AVX2 builds (bitwise-identical results) on the same states.
// Run: ./bench_policy --benchmark_counters_tabular=true [--benchmark_filter=single_query]
#include <benchmark/benchmark.h>

#include "rmpbench/bench/fixtures.h"

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  rmpbench::bench::BenchConfig c;
  c.rays = {16, 64, 256, 1024, 4096, 16384, 65536};
  c.repetitions = 0;  // Google Benchmark's flags decide
  c.min_time_s = 0;
  rmpbench::bench::registerCpuBenchmarks(c, /*isa=*/true);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
