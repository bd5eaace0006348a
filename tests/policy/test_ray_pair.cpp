// RayPolicyCpu::evaluatePair: two independent evaluations in one call (on the AVX-512 fused loop
// interleaved round by round, elsewhere one after the other) must give each evaluation exactly
// the bits of its own evaluate() call, whatever the build, the AVX-512 loop, the ray count (the
// 8-, 16- and 24-lane schedules, counts off a multiple of 24, the hit buffer's flushes), the
// maps (equal or of different sizes), the states (equal, different, decided by the first step)
// and however long one evaluation runs after the other has finished.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "ray_simd.h"  // detail::setAvx512Schedule (lib/policy/src)
#include "rmpbench/map/voxel_map.h"
#include "rmpbench/policy/presets.h"
#include "rmpbench/policy/ray_policy.h"
#include "rmpbench/worlds/generator.h"
#include "rmpbench/worlds/rng.h"
#include "rmpbench/worlds/world.h"

using namespace rmpbench;

namespace {

bool sameBits(const RayPolicyEval& a, const RayPolicyEval& b) {
  return a.rays_hit == b.rays_hit && std::memcmp(&a.obstacles, &b.obstacles, sizeof(RmpSum)) == 0;
}

struct Scene {
  World world;
  VoxelMap map;
  std::vector<Vec3f> xs;
};

Scene scene(uint64_t seed, double voxel_m, int states, int obstacles = 100) {
  Scene s;
  GeneratorConfig g;
  g.obstacles = obstacles;
  g.seed = seed;
  s.world = generateWorld(g);
  MapOptions mo;
  mo.voxel_size_m = voxel_m;
  mo.build_tsdf = false;
  s.map = buildMap(s.world, mo);
  // Free states 0.1–2.4 m from the nearest surface (as the benchmark's sampler): traced, not
  // decided by the first step; the decided ones are added by the tests.
  Rng rng(seed + 100);
  const auto& b = s.world.bounds;
  while (static_cast<int>(s.xs.size()) < states) {
    const Eigen::Vector3d x(rng.uniform(b.min.x(), b.max.x()), rng.uniform(b.min.y(), b.max.y()),
                            rng.uniform(b.min.z(), b.max.z()));
    const double d = s.world.signedDistance(x);
    if (d > 0.1 && d < 2.4)
      s.xs.push_back(
          Vec3f{static_cast<float>(x.x()), static_cast<float>(x.y()), static_cast<float>(x.z())});
  }
  return s;
}

Vec3f velocity(size_t i) {
  return Vec3f{0.4f - 0.1f * static_cast<float>(i % 9), 0.3f, -0.25f + 0.05f * (i % 4)};
}

struct Query {
  const FieldView* esdf;
  Vec3f x, v;
};

/// Checks evaluatePair(a, b) against evaluate(a), evaluate(b) under every build and (with
/// AVX-512) every loop; counts the pair in *both_traced if both evaluations were traced (not
/// decided by the first step).
void expectPairEqualsSingles(const RayPolicyCpu& rays, const Query& a, const Query& b,
                             const std::string& what, int* both_traced) {
  const int n = rays.numRays();
  bool traced = false;
  std::vector<CpuSimd> builds = {CpuSimd::Auto, CpuSimd::Sse2};
  if (cpuHasAvx2()) builds.push_back(CpuSimd::Avx2);
  if (cpuHasAvx512()) builds.push_back(CpuSimd::Avx512);
  for (auto schedule : {detail::Avx512Schedule::Auto, detail::Avx512Schedule::Fused,
                        detail::Avx512Schedule::Replay})
    for (CpuSimd simd : builds) {
      detail::setAvx512Schedule(schedule);
      const RayPolicyEval ea = rays.evaluate(*a.esdf, a.x, a.v, simd);
      const RayPolicyEval eb = rays.evaluate(*b.esdf, b.x, b.v, simd);
      const auto p = rays.evaluatePair(*a.esdf, a.x, a.v, *b.esdf, b.x, b.v, simd);
      detail::setAvx512Schedule(detail::Avx512Schedule::Auto);
      const std::string where = what + ", " + std::to_string(rays.numRays()) + " rays, simd " +
                                std::to_string(static_cast<int>(simd)) + ", schedule " +
                                std::to_string(static_cast<int>(schedule));
      ASSERT_TRUE(sameBits(p[0], ea)) << "first evaluation differs: " << where << " (hits "
                                      << p[0].rays_hit << " vs " << ea.rays_hit << ")";
      ASSERT_TRUE(sameBits(p[1], eb)) << "second evaluation differs: " << where << " (hits "
                                      << p[1].rays_hit << " vs " << eb.rays_hit << ")";
      traced = ea.rays_hit > 0 && ea.rays_hit < n && eb.rays_hit > 0 && eb.rays_hit < n;
    }
  *both_traced += traced;
}

RayPolicyCpu makeRays(int n, double voxel_m) {
  PolicyParams p = policyPreset("paper");
  p.normalize_by_rays = n % 2 == 0;
  return RayPolicyCpu(n, p, defaultRaycastParams(p, voxel_m));
}

/// The mean traced length of the rays at x (misses count the whole ray): a proxy for how many
/// rounds an evaluation runs.
float meanLength(const RayPolicyCpu& rays, const FieldView& esdf, Vec3f x) {
  std::vector<float> d;
  rays.hitDistances(esdf, x, d);
  double sum = 0;
  for (float h : d) sum += h < 0.f ? rays.raycast().max_length_m : h;
  return static_cast<float>(sum / static_cast<double>(d.size()));
}

}  // namespace

TEST(RayPolicyPair, EqualsTwoEvaluationsBitwise) {
  // Map A: 0.2 m (52³, rays of 12 voxels: the fused loop under Auto); map B: 0.13 m, another
  // world, other dimensions and a partial last voxel.
  const Scene sa = scene(3, 0.2, 8), sb = scene(4, 0.13, 8);
  const FieldView fa = sa.map.esdfView(), fb = sb.map.esdfView();
  int both = 0, checks = 0;
  for (int n : {1, 7, 8, 9, 16, 17, 23, 24, 25, 100, 257, 1000, 4096}) {
    const RayPolicyCpu rays = makeRays(n, 0.2);
    for (size_t i = 0; i < sa.xs.size(); ++i) {
      const size_t j = (i + 1) % sa.xs.size();
      const Query a{&fa, sa.xs[i], velocity(i)}, a2{&fa, sa.xs[j], velocity(j)};
      const Query b{&fb, sb.xs[i], velocity(i + 3)};
      checks += 4;
      expectPairEqualsSingles(rays, a, a, "same map, same state " + std::to_string(i), &both);
      expectPairEqualsSingles(rays, a, a2, "same map, states " + std::to_string(i), &both);
      expectPairEqualsSingles(rays, a, b, "maps A, B, state " + std::to_string(i), &both);
      expectPairEqualsSingles(rays, b, a, "maps B, A, state " + std::to_string(i), &both);
    }
    // Decided by the first step (inside the wall at the map's min corner, off the map) next to
    // a traced state, both ways round.
    const Query wall{&fa, Vec3f{0.05f, 0.05f, 0.05f}, velocity(1)};
    const Query off{&fb, Vec3f{-3.f, 5.f, 5.f}, velocity(2)};
    const Query traced{&fa, sa.xs[0], velocity(0)};
    expectPairEqualsSingles(rays, wall, traced, "wall, traced", &both);
    expectPairEqualsSingles(rays, traced, off, "traced, off the map", &both);
  }
  // Free states: both evaluations traced in nearly every random pair (not for 1 or 7 rays that
  // may all hit or all miss).
  EXPECT_GT(both, checks * 2 / 3) << "the pairs must exercise the interleaved loop";
  std::printf("random state pairs %d, both evaluations traced in %d\n", checks, both);
}

TEST(RayPolicyPair, OneEvaluationEndingLongBeforeTheOther) {
  // The traced states with the shortest and the longest mean ray length paired, both orders: one
  // evaluation runs many rounds more than the other (which one is not visible from here: near
  // surfaces rays take small steps), and the interleaved loop must run it alone to its end (a
  // mutant that stops when either ends fails here). Also at 0.05 m (rays of 48 voxels: evaluate()
  // takes the trace + replay loop under Auto, evaluatePair the fused pair) on a small world.
  for (double voxel_m : {0.2, 0.05}) {
    const Scene s = voxel_m > 0.1 ? scene(5, voxel_m, 40) : scene(8, voxel_m, 20, 25);
    const FieldView f = s.map.esdfView();
    for (int n : {24, 1000, 4097}) {
      const RayPolicyCpu rays = makeRays(n, voxel_m);
      Vec3f shortest{}, longest{};
      float lo = 1e9f, hi = -1.f;
      for (const Vec3f& x : s.xs) {
        std::vector<float> d;
        rays.hitDistances(f, x, d);
        const int hits = static_cast<int>(std::count_if(
            d.begin(), d.end(), [&](float h) { return h >= 0.f && h < rays.policy().radius_m; }));
        if (hits == 0 || hits == n) continue;
        const float len = meanLength(rays, f, x);
        if (len < lo) lo = len, shortest = x;
        if (len > hi) hi = len, longest = x;
      }
      ASSERT_GT(hi, 1.5f * lo) << "the states must differ in length: " << lo << " vs " << hi;
      int both = 0;
      const Query a{&f, shortest, velocity(0)}, b{&f, longest, velocity(5)};
      expectPairEqualsSingles(rays, a, b, "short, long", &both);
      expectPairEqualsSingles(rays, b, a, "long, short", &both);
      EXPECT_GT(both, 0);
      std::printf("%g m, %d rays: mean ray length %.2f vs %.2f m\n", voxel_m, n, lo, hi);
    }
  }
}
