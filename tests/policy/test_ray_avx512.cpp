// The AVX-512 build of the CPU ray policy (lib/policy/src/ray_simd_avx512.cpp) runs the SSE2/AVX2
// schedule in zmm lanes (fused) or traces rays apart from it and replays it from the step counts
// (replay): with either loop, its sums and hit counts must be the SSE2 build's bits exactly, on
// every kind of state, ray count (the 8-, 16- and 24-lane schedules, the 1024-ray trace windows,
// the hit buffer's flushes), step budget, voxel size and index form. Skipped on a CPU without
// AVX-512.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "ray_simd.h"  // detail::setAvx512Schedule (lib/policy/src)
#include "rmpbench/core/error.h"
#include "rmpbench/map/voxel_map.h"
#include "rmpbench/policy/presets.h"
#include "rmpbench/policy/ray_policy.h"
#include "rmpbench/worlds/generator.h"
#include "rmpbench/worlds/rng.h"
#include "rmpbench/worlds/world.h"

using namespace rmpbench;

namespace {

/// Number of differing words (0: the same bits), with the first difference in *why.
int differences(const RayPolicyEval& a, const RayPolicyEval& b, std::string* why) {
  int d = a.rays_hit != b.rays_hit ? 1 : 0;
  if (d) *why = "rays_hit " + std::to_string(a.rays_hit) + " vs " + std::to_string(b.rays_hit);
  for (int k = 0; k < 6; ++k) {
    if (std::memcmp(&a.obstacles.A[k], &b.obstacles.A[k], sizeof(double)) == 0) continue;
    if (d++ == 0) *why = "A[" + std::to_string(k) + "]";
  }
  for (int k = 0; k < 3; ++k) {
    if (std::memcmp(&a.obstacles.Af[k], &b.obstacles.Af[k], sizeof(double)) == 0) continue;
    if (d++ == 0) *why = "Af[" + std::to_string(k) + "]";
  }
  return d;
}

struct Counts {
  int compared = 0, traced = 0, flushed = 0;
};

/// Compares Avx512 with Sse2 (and Avx2) for every state on `map`.
void compareBuilds(const VoxelMap& map, const std::vector<Vec3f>& xs, const std::vector<int>& ns,
                   const std::vector<int>& budgets, Counts* c) {
  const FieldView esdf = map.esdfView();
  for (auto schedule : {detail::Avx512Schedule::Fused, detail::Avx512Schedule::Replay})
    for (const char* preset : {"paper", "reference"}) {
      detail::setAvx512Schedule(schedule);
      for (int max_steps : budgets) {
        for (int n : ns) {
          PolicyParams p = policyPreset(preset);
          p.normalize_by_rays = n % 2 == 0;
          RaycastParams rp;
          rp.max_length_m = p.radius_m;
          rp.max_steps = max_steps;
          rp.surface_eps_m = 0.1f * esdf.voxel_size_m;
          rp.min_step_m = 0.1f * esdf.voxel_size_m;
          const RayPolicyCpu rays(n, p, rp);
          for (size_t i = 0; i < xs.size(); ++i) {
            const Vec3f v{0.4f - 0.1f * static_cast<float>(i % 9), 0.3f, -0.25f};
            const RayPolicyEval a = rays.evaluate(esdf, xs[i], v, CpuSimd::Sse2);
            const RayPolicyEval b = rays.evaluate(esdf, xs[i], v, CpuSimd::Avx512);
            std::string why;
            ASSERT_EQ(differences(a, b, &why), 0)
                << why << ": " << (schedule == detail::Avx512Schedule::Fused ? "fused" : "replay")
                << ", " << n << " rays, " << max_steps << " steps, " << preset << ", state " << i
                << " (" << xs[i].x << ", " << xs[i].y << ", " << xs[i].z << ") at "
                << esdf.voxel_size_m << " m";
            if (cpuHasAvx2()) {
              const RayPolicyEval e = rays.evaluate(esdf, xs[i], v, CpuSimd::Avx2);
              ASSERT_EQ(differences(a, e, &why), 0) << why << " (AVX2)";
            }
            ++c->compared;
            c->traced += a.rays_hit > 0 && a.rays_hit < n;
            c->flushed += a.rays_hit > 228;
          }
        }
      }
    }
  detail::setAvx512Schedule(detail::Avx512Schedule::Auto);
}

std::vector<Vec3f> randomStates(const World& w, int count, uint64_t seed) {
  Rng rng(seed);
  std::vector<Vec3f> xs;
  for (int i = 0; i < count; ++i)
    xs.push_back(Vec3f{static_cast<float>(rng.uniform(w.bounds.min.x(), w.bounds.max.x())),
                       static_cast<float>(rng.uniform(w.bounds.min.y(), w.bounds.max.y())),
                       static_cast<float>(rng.uniform(w.bounds.min.z(), w.bounds.max.z()))});
  return xs;
}

}  // namespace

TEST(RayPolicyAvx512, EqualsSse2BitwiseOnGeneratedWorlds) {
  if (!cpuHasAvx512()) GTEST_SKIP() << "this CPU has no AVX-512";
  Counts c;
  for (double voxel_m : {0.2, 0.13}) {  // 0.13 does not divide the world: a partial last voxel
    GeneratorConfig g;
    g.obstacles = 100;
    g.seed = 3;
    const World w = generateWorld(g);
    MapOptions mo;
    mo.voxel_size_m = voxel_m;
    const VoxelMap map = buildMap(w, mo);
    // Random states (free, on and inside obstacles, in the walls), voxel corners, a state on
    // the grid's min corner and one just inside its max corner (rays leave the map at once).
    std::vector<Vec3f> xs = randomStates(w, 40, 11);
    const float v = static_cast<float>(voxel_m);
    xs.push_back(Vec3f{3 * v, 7 * v, 11 * v});
    xs.push_back(Vec3f{0.f, 0.f, 0.f});
    xs.push_back(Vec3f{10.39f, 10.39f, 10.39f});
    xs.push_back(Vec3f{5.2f, 5.2f, 0.21f});
    compareBuilds(map, xs, {1, 7, 8, 9, 16, 17, 24, 25, 255, 256, 257, 300, 1024, 4096},
                  {2, 3, 6, 100}, &c);
  }
  // About a quarter of the random states are inside obstacles or walls (decided by the first
  // step); the rest are traced.
  EXPECT_GT(c.traced, c.compared / 5) << "the states must exercise the traced path";
  EXPECT_GT(c.flushed, c.compared / 20) << "the hit buffer must flush mid-trace";
  std::printf("compared %d, traced %d, flushed %d\n", c.compared, c.traced, c.flushed);
}

TEST(RayPolicyAvx512, EqualsSse2BitwiseWithManyRaysAndFineVoxels) {
  // 0.05 m: long rays (tens of steps), so lanes finish far apart and the replay's rounds spread;
  // 20 000 rays: 79 trace windows and many flushes.
  if (!cpuHasAvx512()) GTEST_SKIP() << "this CPU has no AVX-512";
  GeneratorConfig g;
  g.obstacles = 25;
  g.seed = 8;
  const World w = generateWorld(g);
  MapOptions mo;
  mo.voxel_size_m = 0.05;
  mo.build_tsdf = false;
  const VoxelMap map = buildMap(w, mo);
  Counts c;
  compareBuilds(map, randomStates(w, 6, 5), {20000, 4097}, {100, 1000}, &c);
  EXPECT_GT(c.traced, c.compared / 2);
}

TEST(RayPolicyAvx512, IsAResourceErrorWithoutAvx512) {
  if (cpuHasAvx512()) GTEST_SKIP() << "this CPU has AVX-512";
  const RayPolicyCpu rays(64, policyPreset("paper"), RaycastParams{});
  VoxelMap map = buildMap(generateWorld(GeneratorConfig{}), MapOptions{});
  EXPECT_THROW(rays.evaluate(map.esdfView(), Vec3f{5, 5, 5}, Vec3f{0, 0, 0}, CpuSimd::Avx512),
               ResourceError);
}
