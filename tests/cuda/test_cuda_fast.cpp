// The batched ray policy's arithmetic modes (docs/method.md, "GPU arithmetic modes"). Every test
// skips without a GPU (RMPBENCH_REQUIRE_GPU=1: fails instead). Tolerances (and why):
// - exact refill kernel vs the CPU: as test_cuda.cpp (hit distances bitwise for >= 99.9 % of
//   rays, rays hit within max(1, N/1000), (ΣA, ΣAf) relative error <= 1e-4), also for the
//   out-of-steps rule (max_steps 1 and 3) and states the first step decides (off the map, inside
//   an obstacle, clearance past the radius).
// - fast (float field) vs exact: FMA moves a grid point by <= 1 ulp, which changes the voxel only
//   at a voxel face, so >= 99 % of hit distances are bitwise the exact ones.
// - fast and fast_half vs exact, per ray: the same verdict (hit within the radius or not) for
//   >= 99 % of rays; >= 90 % at the same sample (|Δd| <= 1e-3·d + 1e-5 m: a half-rounded
//   clearance shortens each step by <= 2^-11 relative, so the samples drift by ~1e-3 m over 2.4 m)
//   and >= 99 % within 1.5 voxels (a sample that drifts across a voxel face into or out of the
//   occupied voxel moves the hit by about one step near the surface, about a voxel); rays hit
//   within 1 % of N + 1 per state; (ΣA, ΣAf) relative error: median <= 5e-3 and 95th percentile
//   <= 3e-2 over the states (__expf/__fdividef are within 2 ulp; the rest is the rays that moved).
// - trials, fast and fast_half vs exact on the GPU (120 trials): the same outcome in >= 108 and
//   success counts within 6 (5 % of the trials; the binomial standard error of one success rate
//   at p ≈ 0.7 over 120 trials is 4 %, and paired trials on the same worlds differ less).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "../require_gpu.h"
#include "rmpbench/cuda/gpu.h"
#include "rmpbench/cuda/gpu_map.h"
#include "rmpbench/cuda/gpu_ray_policy.h"
#include "rmpbench/cuda/gpu_trials.h"
#include "rmpbench/map/voxel_map.h"
#include "rmpbench/policy/presets.h"
#include "rmpbench/policy/ray_policy.h"
#include "rmpbench/worlds/generator.h"
#include "rmpbench/worlds/world.h"
#include "trial_batch_120.h"

using namespace rmpbench;

namespace {

World fastWorld(int obstacles, uint64_t seed) {
  GeneratorConfig c;
  c.obstacles = obstacles;
  c.seed = seed;
  return generateWorld(c);
}

/// Free states with clearance below the radius (most rays hit), random velocities; with
/// `special`, also states the first step decides: off the map, inside an obstacle, far.
void statesFor(const World& w, const VoxelMap& map, float radius, int n, uint64_t seed,
               bool special, std::vector<Vec3f>& xs, std::vector<Vec3f>& vs) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0), uv(-1.5, 1.5);
  const Aabb in = w.interior();
  const FieldView f = map.esdfView();
  xs.clear();
  vs.clear();
  int inside = 0, far = 0;
  auto vel = [&] {
    return Vec3f{static_cast<float>(uv(rng)), static_cast<float>(uv(rng)),
                 static_cast<float>(uv(rng))};
  };
  if (special) {
    xs.push_back(Vec3f{-50.f, 0.f, 0.f});  // off the map: every ray hits at 0
    vs.push_back(vel());
  }
  while (static_cast<int>(xs.size()) < n) {
    const Eigen::Vector3d p =
        in.min + (in.max - in.min).cwiseProduct(Eigen::Vector3d(u(rng), u(rng), u(rng)));
    const Vec3f x{static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())};
    const float d = f.nearest(x.x, x.y, x.z);
    const bool want_special = special && ((d <= 0.f && inside < 4) || (d >= radius && far < 4));
    if (!want_special && (d <= 0.f || d >= radius)) continue;
    inside += d <= 0.f;
    far += d >= radius;
    xs.push_back(x);
    vs.push_back(vel());
  }
}

double relErr(const RmpSum& g, const RmpSum& c, bool force) {
  double num = 0, den = 0;
  for (int k = 0; k < (force ? 3 : 6); ++k) {
    const double a = force ? g.Af[k] : g.A[k], b = force ? c.Af[k] : c.A[k];
    num += (a - b) * (a - b);
    den += b * b;
  }
  return std::sqrt(num) / std::max(std::sqrt(den), 1e-12);
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[static_cast<size_t>(q * (v.size() - 1))];
}

}  // namespace

TEST(GpuBatchExact, RefillKernelMatchesCpuAcrossRaycastSettings) {
  REQUIRE_GPU();
  GpuStream stream;
  const PolicyParams p = policyPreset("paper");
  const World w = fastWorld(100, 21);
  for (double voxel : {0.2, 0.1}) {
    MapOptions mo;
    mo.voxel_size_m = voxel;
    const VoxelMap map = buildMap(w, mo);
    GpuMap gm(stream);
    gm.upload(map);
    std::vector<Vec3f> xs, vs;
    statesFor(w, map, p.radius_m, 120, 21, true, xs, vs);
    for (int max_steps : {100, 3, 1}) {
      RaycastParams rp = defaultRaycastParams(p, voxel);
      rp.max_steps = max_steps;
      for (int n : {16, 1024, 4099}) {
        SCOPED_TRACE("voxel " + std::to_string(voxel) + " max_steps " + std::to_string(max_steps) +
                     " rays " + std::to_string(n));
        RayPolicyCpu cpu(n, p, rp);
        GpuRayPolicy gpu(gm.deviceEsdfView(), n, p, rp, stream, 128);
        ASSERT_EQ(gpu.math(), GpuMath::Exact);  // the default
        std::vector<RayPolicyEval> batch;
        gpu.evaluateBatch(xs, vs, batch);
        size_t rays = 0, mismatched = 0;
        std::vector<float> hc, hg;
        for (size_t s = 0; s < xs.size(); ++s) {
          if (s % 10 == 0) {
            cpu.hitDistances(map.esdfView(), xs[s], hc);
            gpu.hitDistances(xs[s], hg);
            for (int i = 0; i < n; ++i) mismatched += hc[i] != hg[i];
            rays += n;
          }
          const RayPolicyEval ec = cpu.evaluate(map.esdfView(), xs[s], vs[s]);
          EXPECT_NEAR(batch[s].rays_hit, ec.rays_hit, std::max(1, n / 1000)) << "state " << s;
          EXPECT_LE(relErr(batch[s].obstacles, ec.obstacles, false), 1e-4) << "state " << s;
          EXPECT_LE(relErr(batch[s].obstacles, ec.obstacles, true), 1e-4) << "state " << s;
        }
        EXPECT_LE(static_cast<double>(mismatched), 1e-3 * rays) << mismatched << " of " << rays;
      }
    }
  }
}

TEST(GpuBatchFast, DeviationFromExactWithinStatedBounds) {
  REQUIRE_GPU();
  GpuStream stream;
  const PolicyParams p = policyPreset("paper");
  const World w = fastWorld(100, 22);
  for (double voxel : {0.2, 0.05}) {
    MapOptions mo;
    mo.voxel_size_m = voxel;
    const VoxelMap map = buildMap(w, mo);
    GpuMap gm(stream);
    gm.upload(map);
    const RaycastParams rp = defaultRaycastParams(p, voxel);
    std::vector<Vec3f> xs, vs;
    statesFor(w, map, p.radius_m, 256, 22, false, xs, vs);
    const int n = 1024;
    GpuRayPolicy exact(gm.deviceEsdfView(), n, p, rp, stream, 256);
    std::vector<RayPolicyEval> be;
    exact.evaluateBatch(xs, vs, be);
    for (GpuMath m : {GpuMath::Fast, GpuMath::FastHalf}) {
      SCOPED_TRACE(std::string("voxel ") + std::to_string(voxel) + " " + gpuMathName(m));
      GpuRayPolicy fast(gm.deviceEsdfView(), n, p, rp, stream, 256);
      fast.setMath(m);
      ASSERT_EQ(fast.math(), m);
      std::vector<RayPolicyEval> bf;
      fast.evaluateBatch(xs, vs, bf);
      std::vector<double> err_a, err_f;
      int worst_hits = 0;
      for (size_t s = 0; s < xs.size(); ++s) {
        const int dh = std::abs(bf[s].rays_hit - be[s].rays_hit);
        worst_hits = std::max(worst_hits, dh);
        EXPECT_LE(dh, n / 100 + 1) << "state " << s;
        err_a.push_back(relErr(bf[s].obstacles, be[s].obstacles, false));
        err_f.push_back(relErr(bf[s].obstacles, be[s].obstacles, true));
      }
      size_t rays = 0, bitwise = 0, same_verdict = 0, same_sample = 0, within = 0;
      std::vector<float> he, hf;
      const float r = p.radius_m;
      for (size_t s = 0; s < xs.size(); s += 8) {
        exact.hitDistances(xs[s], he);
        fast.hitDistances(xs[s], hf);
        for (int i = 0; i < n; ++i) {
          bitwise += he[i] == hf[i];
          const bool he_hit = he[i] >= 0 && he[i] < r, hf_hit = hf[i] >= 0 && hf[i] < r;
          same_verdict += he_hit == hf_hit;
          const double dd = std::abs(static_cast<double>(he[i]) - hf[i]);
          const bool both_miss = !he_hit && !hf_hit;
          same_sample += both_miss || (he_hit == hf_hit && dd <= 1e-3 * he[i] + 1e-5);
          within += both_miss || (he_hit == hf_hit && dd <= 1.5 * voxel);
        }
        rays += n;
      }
      const double med_a = quantile(err_a, 0.5), p95_a = quantile(err_a, 0.95);
      const double med_f = quantile(err_f, 0.5), p95_f = quantile(err_f, 0.95);
      std::printf(
          "[ info ] %s voxel %.2f: of %zu rays bitwise %.4f, same verdict %.4f, same sample "
          "%.4f, within 1.5 voxels %.4f; rays hit worst diff %d of %d; rel err A median %.2e "
          "p95 %.2e max %.2e, Af median %.2e p95 %.2e max %.2e\n",
          gpuMathName(m), voxel, rays, static_cast<double>(bitwise) / rays,
          static_cast<double>(same_verdict) / rays, static_cast<double>(same_sample) / rays,
          static_cast<double>(within) / rays, worst_hits, n, med_a, p95_a, quantile(err_a, 1.0),
          med_f, p95_f, quantile(err_f, 1.0));
      if (m == GpuMath::Fast) {
        EXPECT_GE(static_cast<double>(bitwise), 0.99 * rays);
      }
      EXPECT_GE(static_cast<double>(same_verdict), 0.99 * rays);
      EXPECT_GE(static_cast<double>(same_sample), 0.90 * rays);
      EXPECT_GE(static_cast<double>(within), 0.99 * rays);
      EXPECT_LE(med_a, 5e-3);
      EXPECT_LE(med_f, 5e-3);
      EXPECT_LE(p95_a, 3e-2);
      EXPECT_LE(p95_f, 3e-2);
    }
  }
}

TEST(GpuBatchFast, SetMathBackToExactGivesExactBits) {
  REQUIRE_GPU();
  GpuStream stream;
  const PolicyParams p = policyPreset("paper");
  const World w = fastWorld(100, 23);
  const VoxelMap map = buildMap(w, MapOptions{});
  GpuMap gm(stream);
  gm.upload(map);
  const RaycastParams rp = defaultRaycastParams(p, 0.2);
  std::vector<Vec3f> xs, vs;
  statesFor(w, map, p.radius_m, 64, 23, true, xs, vs);
  GpuRayPolicy a(gm.deviceEsdfView(), 1024, p, rp, stream, 64);
  GpuRayPolicy b(gm.deviceEsdfView(), 1024, p, rp, stream, 64);
  std::vector<RayPolicyEval> ra, rb, rb2;
  a.evaluateBatch(xs, vs, ra);
  b.setMath(GpuMath::FastHalf);
  b.evaluateBatch(xs, vs, rb);
  b.setMath(GpuMath::Exact);
  b.evaluateBatch(xs, vs, rb2);
  for (size_t s = 0; s < xs.size(); ++s) {
    for (int k = 0; k < 6; ++k) {
      ASSERT_EQ(ra[s].obstacles.A[k], rb2[s].obstacles.A[k]);
    }
    for (int k = 0; k < 3; ++k) {
      ASSERT_EQ(ra[s].obstacles.Af[k], rb2[s].obstacles.Af[k]);
    }
    ASSERT_EQ(ra[s].rays_hit, rb2[s].rays_hit);
  }
  // Determinism: the same batch twice gives the same bits in a fast mode too.
  b.setMath(GpuMath::FastHalf);
  std::vector<RayPolicyEval> rb3;
  b.evaluateBatch(xs, vs, rb3);
  for (size_t s = 0; s < xs.size(); ++s) {
    for (int k = 0; k < 6; ++k) {
      ASSERT_EQ(rb[s].obstacles.A[k], rb3[s].obstacles.A[k]);
    }
  }
}

TEST(GpuTrialsFast, OutcomesOf120WithinNoiseOfExact) {
  REQUIRE_GPU();
  const PolicyParams p = policyPreset("paper");
  SimSettings sim;
  const auto batch = rmpbench::test::trialBatch120(p);
  const std::vector<GpuTrialWorld>& gw = batch->gpu_worlds;
  const std::vector<GpuTrialSpec>& specs = batch->specs;
  const std::vector<PlanResult> ex = runTrialsGpuMulti(gw, specs, sim);
  int ex_ok = 0;
  for (const PlanResult& r : ex) {
    ex_ok += r.outcome == Outcome::Success;
    EXPECT_EQ(r.stats.count("gpu_math"), 0u);
  }
  for (GpuMath m : {GpuMath::Fast, GpuMath::FastHalf}) {
    std::vector<GpuTrialSpec> fs = specs;
    for (GpuTrialSpec& s : fs) s.math = m;
    const std::vector<PlanResult> fr = runTrialsGpuMulti(gw, fs, sim);
    int ok = 0, same = 0, same_steps = 0;
    for (size_t t = 0; t < fr.size(); ++t) {
      ok += fr[t].outcome == Outcome::Success;
      same += fr[t].outcome == ex[t].outcome;
      same_steps += fr[t].outcome == ex[t].outcome && fr[t].steps == ex[t].steps;
      EXPECT_EQ(fr[t].stats.at("gpu_math").get<std::string>(), gpuMathName(m));
    }
    std::printf(
        "[ info ] trials %s: success exact %d/120, %s %d/120; same outcome %d, same "
        "outcome and steps %d\n",
        gpuMathName(m), ex_ok, gpuMathName(m), ok, same, same_steps);
    EXPECT_GE(same, 108) << gpuMathName(m);
    EXPECT_LE(std::abs(ok - ex_ok), 6) << gpuMathName(m);
  }
}
