// Ray-policy evaluation rate on one CPU core vs ray count, at 0.2 m and 0.05 m voxels, on a
// 100-obstacle reference world. States: fixed pseudo-random free positions whose ESDF is below
// the policy radius (so no evaluation is skipped by the "no ray can hit" shortcut), random
// velocities. BM_RayPolicy uses the best SIMD build for this CPU (AVX2 if present);
// BM_RayPolicyIsa compares the SSE2 and AVX2 builds (bitwise-identical results) on the same states.
// Run: ./bench_policy --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>

#include <map>
#include <memory>

#include "rmpbench/map/voxel_map.h"
#include "rmpbench/policy/presets.h"
#include "rmpbench/policy/ray_policy.h"
#include "rmpbench/worlds/generator.h"
#include "rmpbench/worlds/rng.h"

using namespace rmpbench;

namespace {

struct Scene {
  World world;
  VoxelMap map;
  std::vector<Vec3f> x, v;
};

const Scene& scene(double voxel_m) {
  static std::map<double, std::unique_ptr<Scene>> cache;
  auto& s = cache[voxel_m];
  if (!s) {
    s = std::make_unique<Scene>();
    GeneratorConfig g;
    g.obstacles = 100;
    g.seed = 1;
    s->world = generateWorld(g);
    MapOptions mo;
    mo.voxel_size_m = voxel_m;
    s->map = buildMap(s->world, mo);
    Rng rng(42);
    const FieldView f = s->map.esdfView();
    while (s->x.size() < 256) {
      const Vec3f p{float(rng.uniform(0.5, 9.9)), float(rng.uniform(0.5, 9.9)),
                    float(rng.uniform(0.5, 9.9))};
      const float d = f.nearest(p.x, p.y, p.z);
      if (d <= 0.1f || d >= 2.4f) continue;
      s->x.push_back(p);
      s->v.push_back(
          Vec3f{float(rng.uniform(-1, 1)), float(rng.uniform(-1, 1)), float(rng.uniform(-1, 1))});
    }
  }
  return *s;
}

void runRayPolicy(benchmark::State& state, int rays, double voxel_m, CpuSimd simd) {
  if (simd == CpuSimd::Avx2 && !cpuHasAvx2()) {
    state.SkipWithError("this CPU has no AVX2");
    return;
  }
  const Scene& s = scene(voxel_m);
  const PolicyParams p = policyPreset("paper");
  const RayPolicyCpu policy(rays, p, defaultRaycastParams(p, voxel_m));
  const FieldView f = s.map.esdfView();
  size_t k = 0;
  int hits = 0;
  for (auto _ : state) {
    const RayPolicyEval e = policy.evaluate(f, s.x[k], s.v[k], simd);
    hits += e.rays_hit;
    benchmark::DoNotOptimize(e.obstacles.A[0]);
    k = (k + 1) % s.x.size();
  }
  state.counters["eval_Hz"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["ray_policies_per_s"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * rays, benchmark::Counter::kIsRate);
  state.counters["hit_fraction"] =
      static_cast<double>(hits) / (static_cast<double>(state.iterations()) * rays);
}

void BM_RayPolicy(benchmark::State& state) {
  runRayPolicy(state, static_cast<int>(state.range(0)), state.range(1) / 100.0, CpuSimd::Auto);
}

void BM_RayPolicyIsa(benchmark::State& state) {
  runRayPolicy(state, static_cast<int>(state.range(0)), 0.2,
               state.range(1) == 2 ? CpuSimd::Avx2 : CpuSimd::Sse2);
  state.SetLabel(state.range(1) == 2 ? "avx2" : "sse2");
}

}  // namespace

BENCHMARK(BM_RayPolicyIsa)
    ->ArgsProduct({{64, 1024, 65536}, {1, 2}})
    ->ArgNames({"rays", "isa"})
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_RayPolicy)
    ->ArgsProduct({{16, 64, 256, 1024, 4096, 16384, 65536}, {20, 5}})
    ->ArgNames({"rays", "voxel_cm"})
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_MAIN();
