// The GPU cases of bench/fixtures with Google Benchmark's own main and flags: single query per
// launch mode (host wall clock), batched launches and map builds (CUDA events), on the states
// of bench::sampleStates (the CPU cases' states). Without a usable GPU it says why and exits 0.
// Run: ./bench_gpu --benchmark_counters_tabular=true [--benchmark_filter=batched]
#include <benchmark/benchmark.h>

#include <cstdio>
#include <string>

#include "rmpbench/bench/fixtures.h"

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  rmpbench::bench::BenchConfig c;
  c.repetitions = 0;  // Google Benchmark's flags decide
  c.min_time_s = 0;
  std::string why;
  if (!rmpbench::bench::registerGpuBenchmarks(c, nullptr, &why)) {
    std::printf("bench_gpu: skipped: %s\n", why.c_str());
    return 0;
  }
  benchmark::RunSpecifiedBenchmarks();
  rmpbench::bench::releaseGpuResources();
  benchmark::Shutdown();
  return 0;
}
