// Ray policy vs an independent computation: exact analytic ray hits (World::raycast) and the
// docs/method.md §1 formulas re-derived here in double with Eigen, on a world of a few primitives
// at 0.05 m.
#include <gtest/gtest.h>
#include <xmmintrin.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "ray_simd.h"  // detail::setAvx512Schedule (lib/policy/src)
#include "rmpbench/core/error.h"
#include "rmpbench/map/voxel_map.h"
#include "rmpbench/policy/halton.h"
#include "rmpbench/policy/presets.h"
#include "rmpbench/policy/ray_policy.h"
#include "rmpbench/worlds/world.h"

using namespace rmpbench;

namespace {

World fewPrimitives() {
  World w;
  w.bounds = {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(8, 8, 8)};
  w.wall_thickness_m = 0.2;
  w.start_m = {1, 1, 1};
  w.goal_m = {7, 7, 7};
  w.geometry = CsgNode::combine(
      CsgOp::Union, {CsgNode::sphere({4, 4, 4}, 1.0), CsgNode::box({4, 6.3, 4}, {2, 1, 3}),
                     CsgNode::sphere({2.2, 4, 5}, 0.6)});
  return w;
}

struct Ref {
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Vector3d Af = Eigen::Vector3d::Zero();
  int hits = 0;
};

double softH(double z, double c) { return z + c * std::log(1 + std::exp(-2 * c * z)); }

// Independent double-precision ray policy with exact hit distances.
Ref referencePolicy(const World& w, const PolicyParams& p, int n, const Eigen::Vector3d& x,
                    const Eigen::Vector3d& v) {
  Ref r;
  for (int i = 0; i < n; ++i) {
    const double phi = std::acos(1 - 2 * radicalInverse(i, 2));
    const double theta = 2 * M_PI * radicalInverse(i, 3);
    const Eigen::Vector3d dir(std::sin(phi) * std::cos(theta), std::sin(phi) * std::sin(theta),
                              std::cos(phi));
    const auto hit = w.raycast(x, dir, p.radius_m);
    if (!hit) continue;
    const double d = *hit;
    ++r.hits;
    const Eigen::Vector3d grad = -dir;
    const Eigen::Vector3d f_rep = p.eta_rep * std::exp(-d / p.nu_rep_m) * grad;
    const double closing = std::max(0.0, -v.dot(grad));
    const Eigen::Vector3d f_damp =
        p.eta_damp / (d / p.nu_damp_m + p.eps_damp) * closing * closing * grad;
    const Eigen::Vector3d f = f_rep + f_damp;
    const Eigen::Vector3d g = p.metric == MetricKind::Full ? f : f_damp;
    const Eigen::Vector3d s = g / softH(g.norm(), p.c_obstacle);
    const double q = d / p.radius_m, wr = d >= p.radius_m ? 0 : q * q - 2 * q + 1;
    const Eigen::Matrix3d A = wr * s * s.transpose() / n;
    r.A += A;
    r.Af += A * f;
  }
  return r;
}

}  // namespace

TEST(RayPolicy, TracedHitsLieOnTheTrueSurface) {
  const World w = fewPrimitives();
  const double voxel_m = 0.05;
  MapOptions mo;
  mo.voxel_size_m = voxel_m;
  const VoxelMap map = buildMap(w, mo);
  const PolicyParams p = policyPreset("paper");
  RaycastParams rp;
  rp.max_length_m = p.radius_m;
  rp.surface_eps_m = 0.1f * voxel_m;
  rp.min_step_m = 0.1f * voxel_m;
  const RayPolicyCpu rays(4096, p, rp);
  std::vector<float> d;
  const Eigen::Vector3d x(2.6, 4.2, 3.6);
  rays.hitDistances(map.esdfView(), Vec3f{2.6f, 4.2f, 3.6f}, d);
  // (1) Every traced hit point lies within the voxelization error of the true surface: its
  //     signed distance is in [−2 voxels, one voxel diagonal]. (2) Every exact hit nearer than
  //     r − 2 voxels, on a ray entering the obstacle deeper than half a voxel, is found no later
  //     than 2 voxels after it (shallower, grazing rays may miss the voxelized surface).
  //     Acceptance ≥ 99.5 % of the rays concerned (nvblox's sphere-tracer test threshold).
  const double diag = std::sqrt(3.0) * voxel_m, tol = 2 * voxel_m;
  int traced_hits = 0, on_surface = 0, exact_hits = 0, found = 0;
  for (int i = 0; i < rays.numRays(); ++i) {
    const Vec3f df = rays.directions()[i];
    const Eigen::Vector3d dir(df.x, df.y, df.z);
    const auto exact = w.raycast(x, dir, p.radius_m);
    if (d[i] >= 0) {
      ++traced_hits;
      const double sd = w.signedDistance(x + d[i] * dir);
      on_surface += (sd >= -tol && sd <= diag) ? 1 : 0;
    }
    if (exact && *exact < p.radius_m - tol) {
      // How deep the ray enters the obstacle (1 mm sampling; signedDistance is exact here).
      double deepest = 0;
      for (double t = *exact; t < std::min<double>(p.radius_m, *exact + 0.5); t += 0.001)
        deepest = std::min(deepest, w.signedDistance(x + t * dir));
      if (deepest > -0.5 * voxel_m) continue;  // grazing: within half a voxel of the surface
      ++exact_hits;
      found += (d[i] >= 0 && d[i] <= *exact + tol) ? 1 : 0;
    }
  }
  EXPECT_GT(exact_hits, 500);
  EXPECT_GE(on_surface, 0.995 * traced_hits) << on_surface << " of " << traced_hits;
  EXPECT_GE(found, 0.995 * exact_hits) << found << " of " << exact_hits;
}

TEST(RayPolicy, SummedRmpMatchesIndependentExactComputation) {
  const World w = fewPrimitives();
  MapOptions mo;
  mo.voxel_size_m = 0.05;
  const VoxelMap map = buildMap(w, mo);
  ParamSchema schema;
  declarePolicyParams(schema);
  declareRaycastParams(schema);
  const nlohmann::json cfg = {{"preset", "paper"}};
  const ParamValues values = schema.parse(JsonIn(cfg, ""));
  const PolicyParams p = policyParamsFrom(values);
  const RayPolicyCpu rays(1024, p, raycastParamsFrom(values, p, 0.05));
  const Eigen::Vector3d xs[] = {{2.6, 4.2, 3.6}, {4.0, 5.2, 2.3}, {5.6, 3.0, 5.0}, {1.2, 2.0, 4.4}};
  const Eigen::Vector3d vs[] = {{0.5, 0, 0.1}, {0, 0.8, 0}, {-1, 0.2, 0}, {0.3, 0.3, 0.3}};
  for (int k = 0; k < 4; ++k) {
    const Vec3f xf{float(xs[k].x()), float(xs[k].y()), float(xs[k].z())};
    const Vec3f vf{float(vs[k].x()), float(vs[k].y()), float(vs[k].z())};
    const RayPolicyEval e = rays.evaluate(map.esdfView(), xf, vf);
    const Ref ref = referencePolicy(w, p, 1024, xs[k], vs[k]);
    ASSERT_GT(ref.hits, 0);
    Eigen::Matrix3d A;
    A << e.obstacles.A[0], e.obstacles.A[1], e.obstacles.A[2], e.obstacles.A[1], e.obstacles.A[3],
        e.obstacles.A[4], e.obstacles.A[2], e.obstacles.A[4], e.obstacles.A[5];
    const Eigen::Vector3d Af(e.obstacles.Af[0], e.obstacles.Af[1], e.obstacles.Af[2]);
    // Tolerance: sphere tracing on a 0.05 m ESDF is within ~1 voxel of the exact hit; the terms
    // vary like exp(−d/1.4) and w_r(d), ~4 %/voxel, so the sums agree within 10 % (relative,
    // Frobenius / Euclidean norm), and the hit counts within 2 %.
    EXPECT_LT((A - ref.A).norm(), 0.10 * ref.A.norm()) << "state " << k;
    EXPECT_LT((Af - ref.Af).norm(), 0.10 * ref.Af.norm()) << "state " << k;
    EXPECT_NEAR(e.rays_hit, ref.hits, 0.02 * 1024 + 2) << "state " << k;
  }
}

TEST(RayPolicy, FarFromObstaclesEveryRayMisses) {
  World w = fewPrimitives();
  MapOptions mo;
  mo.voxel_size_m = 0.1;
  const VoxelMap map = buildMap(w, mo);
  PolicyParams p = policyPreset("paper");
  p.radius_m = 0.5f;
  RaycastParams rp;
  rp.max_length_m = 0.5f;
  const RayPolicyCpu rays(256, p, rp);
  const RayPolicyEval e = rays.evaluate(map.esdfView(), Vec3f{6.5f, 2.0f, 2.0f}, Vec3f{1, 0, 0});
  EXPECT_EQ(e.rays_hit, 0);
  EXPECT_TRUE(isZeroMetric(e.obstacles, 0.0));
}

TEST(RayPolicy, RejectsZeroRays) {
  EXPECT_THROW(RayPolicyCpu(0, PolicyParams{}, RaycastParams{}), InputError);
}

TEST(RayPolicy, InterleavedEvaluationEqualsPerRaySphereTrace) {
  // evaluate() keeps up to 24 rays in flight and has its own e^x / ln(1 + x); it must equal
  // tracing each ray with sphereTrace() and summing in ray order within relative 1e-5.
  const World w = fewPrimitives();
  MapOptions mo;
  mo.voxel_size_m = 0.1;
  const VoxelMap map = buildMap(w, mo);
  for (int max_steps : {1, 3, 100}) {
    const PolicyParams p = policyPreset("paper");
    RaycastParams rp;
    rp.max_length_m = p.radius_m;
    rp.max_steps = max_steps;
    for (int n : {1, 7, 9, 1000}) {
      const RayPolicyCpu rays(n, p, rp);
      const Vec3f x{2.6f, 4.2f, 3.6f}, v{0.3f, -0.2f, 0.5f};
      const RayPolicyEval e = rays.evaluate(map.esdfView(), x, v);
      RmpSum ref;
      int hits = 0;
      for (int i = 0; i < n; ++i) {
        const float d = sphereTrace(map.esdfView(), rp, x, rays.directions()[i]);
        if (d < 0 || d >= p.radius_m) continue;
        ++hits;
        accumulateRay(p, rays.directions()[i], d, v, 1.f / n, &ref);
      }
      EXPECT_EQ(e.rays_hit, hits) << n << " rays, " << max_steps << " steps";
      for (int k = 0; k < 6; ++k)
        EXPECT_NEAR(e.obstacles.A[k], ref.A[k], 1e-5 * (1e-3 + std::fabs(ref.A[k])));
      for (int k = 0; k < 3; ++k)
        EXPECT_NEAR(e.obstacles.Af[k], ref.Af[k], 1e-5 * (1e-3 + std::fabs(ref.Af[k])));
    }
  }
}

TEST(RayPolicySimd, Avx2EqualsSse2Bitwise) {
  // The AVX2 and SSE2 builds of the ray kernels run one schedule with the same IEEE operations:
  // sums and hit counts must be identical bits, whatever the ray count, step budget or metric.
  if (!cpuHasAvx2()) GTEST_SKIP() << "this CPU has no AVX2: only the SSE2 build can run";
  const World w = fewPrimitives();
  for (double voxel_m : {0.05, 0.2}) {
    MapOptions mo;
    mo.voxel_size_m = voxel_m;
    const VoxelMap map = buildMap(w, mo);
    int compared = 0, simd_path = 0, flushed = 0;
    for (const char* preset : {"paper", "reference"}) {
      for (int max_steps : {2, 3, 100}) {
        for (int n : {1, 7, 9, 23, 24, 25, 257, 1000, 4096}) {
          PolicyParams p = policyPreset(preset);
          p.normalize_by_rays = n % 2 == 1;
          RaycastParams rp;
          rp.max_length_m = p.radius_m;
          rp.max_steps = max_steps;
          const RayPolicyCpu rays(n, p, rp);
          for (const Vec3f x : {Vec3f{2.6f, 4.2f, 3.6f}, Vec3f{4.f, 4.f, 2.7f},
                                Vec3f{3.f, 5.5f, 5.f}, Vec3f{0.3f, 0.3f, 7.7f}}) {
            const Vec3f v{0.3f, -0.2f, 0.5f};
            const RayPolicyEval a = rays.evaluate(map.esdfView(), x, v, CpuSimd::Sse2);
            const RayPolicyEval b = rays.evaluate(map.esdfView(), x, v, CpuSimd::Avx2);
            ASSERT_EQ(a.rays_hit, b.rays_hit) << n << " rays at " << voxel_m << " m";
            for (int k = 0; k < 6; ++k)
              ASSERT_EQ(std::memcmp(&a.obstacles.A[k], &b.obstacles.A[k], sizeof(double)), 0)
                  << "A[" << k << "] " << a.obstacles.A[k] << " vs " << b.obstacles.A[k];
            for (int k = 0; k < 3; ++k)
              ASSERT_EQ(std::memcmp(&a.obstacles.Af[k], &b.obstacles.Af[k], sizeof(double)), 0)
                  << "Af[" << k << "] " << a.obstacles.Af[k] << " vs " << b.obstacles.Af[k];
            ++compared;
            simd_path += a.rays_hit > 0 && a.rays_hit < n;  // not decided by the first step
            flushed += a.rays_hit > 228;                    // the hit buffer filled mid-trace
          }
        }
      }
    }
    EXPECT_GT(simd_path, compared / 3) << "the states must exercise the traced path";
    EXPECT_GT(flushed, 0) << "some evaluation must flush the hit buffer";
  }
}

TEST(RayPolicySimd, EvaluationIgnoresAndRestoresTheCallersFloatingPointMode) {
  // evaluate() rounds to nearest with denormals flushed whatever the caller set, and gives the
  // caller its mode back: the same bits under every mode, the mode unchanged afterwards.
  const World w = fewPrimitives();
  const VoxelMap map = buildMap(w, MapOptions{});
  const PolicyParams p = policyPreset("paper");
  RaycastParams rp;
  rp.max_length_m = p.radius_m;
  const RayPolicyCpu rays(1000, p, rp);
  const Vec3f x{2.6f, 4.2f, 3.6f}, v{0.3f, -0.2f, 0.5f};
  const FieldView esdf = map.esdfView();  // its scale factors computed in the default mode
  const unsigned saved = _mm_getcsr();
  const unsigned base = saved & ~0xE07Fu;  // nearest, no FTZ/DAZ, flags clear
  _mm_setcsr(base);
  const RayPolicyEval ref = rays.evaluate(esdf, x, v);
  ASSERT_GT(ref.rays_hit, 0);
  ASSERT_LT(ref.rays_hit, 1000);
  for (const unsigned mode : {base, base | 0x6000u /*toward zero*/, base | 0x2000u /*down*/,
                              base | 0x4000u /*up*/, base | 0x8040u /*FTZ, DAZ*/}) {
    for (CpuSimd simd : {CpuSimd::Sse2, CpuSimd::Auto}) {
      _mm_setcsr(mode);
      const RayPolicyEval e = rays.evaluate(esdf, x, v, simd);
      const unsigned after = _mm_getcsr();
      _mm_setcsr(saved);
      EXPECT_EQ(after & ~0x3Fu, mode) << std::hex << "mode 0x" << mode;
      EXPECT_EQ(e.rays_hit, ref.rays_hit);
      EXPECT_EQ(std::memcmp(&e.obstacles, &ref.obstacles, sizeof(RmpSum)), 0)
          << std::hex << "mode 0x" << mode;
    }
  }
  _mm_setcsr(saved);
}

TEST(RayPolicySimd, GridsAboveTwoToTheTwentyFourVoxelsStayExact) {
  // Above 2^24 voxels the SIMD tracer forms voxel indices in int32 lanes (float would round odd
  // indices): every hit must be the per-ray sphereTrace() hit (counts equal, sums within the
  // 1e-5 of InterleavedEvaluationEqualsPerRaySphereTrace), and SSE2 must equal AVX2 and AVX-512
  // bitwise.
  // 100 × 440 × 440 voxels at 0.1 m; the obstacles sit at i ≥ 87, where indices exceed 2^24.
  World w;
  w.bounds = {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(10, 44, 44)};
  w.wall_thickness_m = 0.2;
  w.geometry = CsgNode::combine(CsgOp::Union, {CsgNode::sphere({9.2, 41.0, 41.2}, 0.45),
                                               CsgNode::box({9.0, 40.1, 40.4}, {0.5, 0.7, 0.3}),
                                               CsgNode::sphere({9.4, 40.3, 41.7}, 0.25)});
  MapOptions mo;
  mo.voxel_size_m = 0.1;
  mo.build_tsdf = false;
  const VoxelMap map = buildMap(w, mo);
  const FieldView esdf = map.esdfView();
  ASSERT_GT(static_cast<long long>(esdf.nx) * esdf.ny * esdf.nz, 1LL << 24);
  const PolicyParams p = policyPreset("paper");
  RaycastParams rp;
  rp.max_length_m = p.radius_m;
  int traced = 0;
  for (int n : {7, 24, 1000}) {
    const RayPolicyCpu rays(n, p, rp);
    for (const Vec3f x :
         {Vec3f{9.2f, 40.6f, 40.7f}, Vec3f{8.7f, 41.0f, 41.9f}, Vec3f{9.5f, 40.0f, 41.1f}}) {
      const Vec3f v{0.3f, -0.2f, 0.5f};
      const RayPolicyEval e = rays.evaluate(esdf, x, v, CpuSimd::Sse2);
      RmpSum ref;
      int hits = 0;
      for (int i = 0; i < n; ++i) {
        const float d = sphereTrace(esdf, rp, x, rays.directions()[i]);
        if (d < 0 || d >= p.radius_m) continue;
        ++hits;
        accumulateRay(p, rays.directions()[i], d, v, 1.f / n, &ref);
      }
      EXPECT_EQ(e.rays_hit, hits) << n << " rays";
      for (int k = 0; k < 6; ++k)
        EXPECT_NEAR(e.obstacles.A[k], ref.A[k], 1e-5 * (1e-3 + std::fabs(ref.A[k])));
      for (int k = 0; k < 3; ++k)
        EXPECT_NEAR(e.obstacles.Af[k], ref.Af[k], 1e-5 * (1e-3 + std::fabs(ref.Af[k])));
      traced += hits > 0 && hits < n;
      if (cpuHasAvx512()) {  // the AVX-512 build's int32 indices, in both of its loops
        for (auto s : {detail::Avx512Schedule::Fused, detail::Avx512Schedule::Replay}) {
          detail::setAvx512Schedule(s);
          const RayPolicyEval c = rays.evaluate(esdf, x, v, CpuSimd::Avx512);
          detail::setAvx512Schedule(detail::Avx512Schedule::Auto);
          ASSERT_EQ(e.rays_hit, c.rays_hit);
          EXPECT_EQ(std::memcmp(&e.obstacles, &c.obstacles, sizeof(RmpSum)), 0);
        }
      }
      if (!cpuHasAvx2()) continue;
      const RayPolicyEval b = rays.evaluate(esdf, x, v, CpuSimd::Avx2);
      ASSERT_EQ(e.rays_hit, b.rays_hit);
      for (int k = 0; k < 6; ++k)
        EXPECT_EQ(std::memcmp(&e.obstacles.A[k], &b.obstacles.A[k], sizeof(double)), 0) << k;
      for (int k = 0; k < 3; ++k)
        EXPECT_EQ(std::memcmp(&e.obstacles.Af[k], &b.obstacles.Af[k], sizeof(double)), 0) << k;
    }
  }
  EXPECT_GT(traced, 4) << "the states must exercise the traced path";
}

TEST(RayPolicySimd, TrilinearLookupsEqualPerRaySphereTraceAndAcrossBuilds) {
  // Trilinear lookups run on the SIMD path with FieldView::trilinearG's float operations: the
  // hits must be sphereTrace()'s (counts equal, sums within 1e-5 as in
  // InterleavedEvaluationEqualsPerRaySphereTrace), SSE2 = AVX2 bitwise, and differ from the
  // nearest-voxel lookup (so the option is honoured). Without walls, rays near the min faces
  // sample the half voxel below the first centre (floor, not truncation, and the clamp).
  int traced = 0, differs = 0;
  for (double voxel_m : {0.05, 0.2, 0.13}) {
    World w = fewPrimitives();
    if (voxel_m == 0.2) {  // no walls, and a sphere near the y = z = 0 edge
      w.wall_thickness_m = 0.0;
      std::vector<CsgNode> kids = w.geometry.children;
      kids.push_back(CsgNode::sphere({1.0, 0.6, 0.6}, 0.4));
      w.geometry = CsgNode::combine(CsgOp::Union, std::move(kids));
    }
    MapOptions mo;
    mo.voxel_size_m = voxel_m;
    const VoxelMap map = buildMap(w, mo);
    for (int max_steps : {2, 3, 100}) {
      const PolicyParams p = policyPreset("paper");
      RaycastParams rp;
      rp.max_length_m = p.radius_m;
      rp.max_steps = max_steps;
      rp.trilinear = true;
      RaycastParams nearest = rp;
      nearest.trilinear = false;
      for (int n : {1, 7, 9, 25, 1000}) {
        const RayPolicyCpu rays(n, p, rp), rays_nearest(n, p, nearest);
        for (const Vec3f x : {Vec3f{2.6f, 4.2f, 3.6f}, Vec3f{4.f, 4.f, 2.7f}, Vec3f{3.f, 5.5f, 5.f},
                              Vec3f{0.3f, 0.3f, 7.7f}, Vec3f{1.0f, 0.05f, 0.05f}}) {
          const Vec3f v{0.3f, -0.2f, 0.5f};
          const RayPolicyEval e = rays.evaluate(map.esdfView(), x, v, CpuSimd::Sse2);
          RmpSum ref;
          int hits = 0;
          for (int i = 0; i < n; ++i) {
            const float d = sphereTrace(map.esdfView(), rp, x, rays.directions()[i]);
            if (d < 0 || d >= p.radius_m) continue;
            ++hits;
            accumulateRay(p, rays.directions()[i], d, v, 1.f / n, &ref);
          }
          ASSERT_EQ(e.rays_hit, hits) << n << " rays at " << voxel_m << " m";
          for (int k = 0; k < 6; ++k)
            EXPECT_NEAR(e.obstacles.A[k], ref.A[k], 1e-5 * (1e-3 + std::fabs(ref.A[k])));
          for (int k = 0; k < 3; ++k)
            EXPECT_NEAR(e.obstacles.Af[k], ref.Af[k], 1e-5 * (1e-3 + std::fabs(ref.Af[k])));
          traced += hits > 0 && hits < n;
          const RayPolicyEval near = rays_nearest.evaluate(map.esdfView(), x, v, CpuSimd::Sse2);
          differs += std::memcmp(&near.obstacles.A[0], &e.obstacles.A[0], sizeof(double)) != 0;
          if (!cpuHasAvx2()) continue;
          const RayPolicyEval b = rays.evaluate(map.esdfView(), x, v, CpuSimd::Avx2);
          ASSERT_EQ(e.rays_hit, b.rays_hit);
          for (int k = 0; k < 6; ++k)
            ASSERT_EQ(std::memcmp(&e.obstacles.A[k], &b.obstacles.A[k], sizeof(double)), 0) << k;
          for (int k = 0; k < 3; ++k)
            ASSERT_EQ(std::memcmp(&e.obstacles.Af[k], &b.obstacles.Af[k], sizeof(double)), 0) << k;
        }
      }
    }
  }
  EXPECT_GT(traced, 50) << "the states must exercise the traced path";
  EXPECT_GT(differs, 50) << "trilinear and nearest lookups must differ";
}
