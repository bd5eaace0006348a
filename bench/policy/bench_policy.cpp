// Ray-policy evaluation rate on one CPU core vs ray count, at 0.2 m and 0.05 m voxels, on the
// reference world of `rmpbench bench` (100 obstacles, seed 1), plus the CPU map builds: the
// CPU cases of bench/fixtures with Google Benchmark's own main and flags. The states are those
// of bench::sampleStates, the same as `rmpbench bench` and bench_gpu use. The cpu/isa cases
// compare the SSE2 and AVX2 builds (bitwise-identical results) on the same states.
// The cpu/pair cases (this file) time two evaluations per iteration on consecutive states k,
// k + 1 of the same sample: `singles` two evaluate() calls, `pair` one evaluatePair() (the same
// bits; on the AVX-512 fused loop the two interleaved), each with the AVX-512 loop chosen by ray
// length (`auto`) or forced to the fused loop (`fused`).
// Run: ./bench_policy --benchmark_counters_tabular=true [--benchmark_filter=single_query]
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdio>
#include <string>

#include "ray_simd.h"  // detail::setAvx512Schedule (lib/policy/src)
#include "rmpbench/bench/fixtures.h"
#include "rmpbench/policy/presets.h"
#include "rmpbench/policy/ray_policy.h"

namespace {

using namespace rmpbench;

void pairCase(benchmark::State& st, const bench::BenchConfig& c, double voxel_m, int rays,
              bool pair, detail::Avx512Schedule schedule) {
  const bench::BenchScene& s = bench::benchScene(c, voxel_m);
  const PolicyParams p = policyPreset(c.preset);
  const RayPolicyCpu policy(rays, p, defaultRaycastParams(p, voxel_m));
  const FieldView f = s.map.esdfView();
  const size_t n = std::min<size_t>(static_cast<size_t>(c.single_states), s.states.size()) / 2 * 2;
  const std::vector<Vec3f>& x = s.states.x_m;
  const std::vector<Vec3f>& v = s.states.v_mps;
  detail::setAvx512Schedule(schedule);
  size_t k = 0;
  long long hits = 0;
  for (auto _ : st) {
    if (pair) {
      const auto e = policy.evaluatePair(f, x[k], v[k], f, x[k + 1], v[k + 1]);
      hits += e[0].rays_hit + e[1].rays_hit;
      benchmark::DoNotOptimize(e[1].obstacles.A[0]);
    } else {
      const RayPolicyEval e0 = policy.evaluate(f, x[k], v[k]);
      const RayPolicyEval e1 = policy.evaluate(f, x[k + 1], v[k + 1]);
      hits += e0.rays_hit + e1.rays_hit;
      benchmark::DoNotOptimize(e1.obstacles.A[0]);
    }
    k = (k + 2) % n;
  }
  detail::setAvx512Schedule(detail::Avx512Schedule::Auto);
  const double it = static_cast<double>(st.iterations());
  st.counters["eval_Hz"] = benchmark::Counter(2 * it, benchmark::Counter::kIsRate);
  st.counters["hit_fraction"] = static_cast<double>(hits) / (2 * it * rays);
}

void registerPairCases(const bench::BenchConfig& c) {
  for (double v : c.voxel_sizes_m)
    for (int n : {64, 1024, 4096})
      for (auto schedule : {detail::Avx512Schedule::Auto, detail::Avx512Schedule::Fused})
        for (bool pair : {false, true}) {
          char voxel[32];
          std::snprintf(voxel, sizeof voxel, "%g", v);
          const std::string name = std::string("cpu/pair/") + (pair ? "pair" : "singles") +
                                   "/voxel_m:" + voxel + "/rays:" + std::to_string(n) + "/loop:" +
                                   (schedule == detail::Avx512Schedule::Auto ? "auto" : "fused");
          benchmark::RegisterBenchmark(name.c_str(), [c, v, n, pair,
                                                      schedule](benchmark::State& st) {
            pairCase(st, c, v, n, pair, schedule);
          })->Unit(benchmark::kMicrosecond);
        }
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  rmpbench::bench::BenchConfig c;
  c.rays = {16, 64, 256, 1024, 4096, 16384, 65536};
  c.repetitions = 0;  // Google Benchmark's flags decide
  c.min_time_s = 0;
  rmpbench::bench::registerCpuBenchmarks(c, /*isa=*/true);
  registerPairCases(c);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
