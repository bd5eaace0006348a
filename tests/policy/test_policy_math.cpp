// Policy math against hand-derived numbers (computed independently in double with the
// docs/method.md §1 formulas; float tolerances as stated per assertion).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>

#include "rmpbench/policy/halton.h"
#include "rmpbench/policy/rmp_math.h"

using namespace rmpbench;

TEST(Halton, RadicalInverseValues) {
  EXPECT_DOUBLE_EQ(radicalInverse(0, 2), 0.0);
  EXPECT_DOUBLE_EQ(radicalInverse(1, 2), 0.5);
  EXPECT_DOUBLE_EQ(radicalInverse(2, 2), 0.25);
  EXPECT_DOUBLE_EQ(radicalInverse(3, 2), 0.75);
  EXPECT_DOUBLE_EQ(radicalInverse(6, 2), 0.375);  // 110b → .011b
  EXPECT_NEAR(radicalInverse(1, 3), 1.0 / 3, 1e-15);
  EXPECT_NEAR(radicalInverse(5, 3), 2.0 / 3 + 1.0 / 9, 1e-15);  // 12₃ → .21₃
}

TEST(Halton, DirectionsMatchHandDerived) {
  const Vec3f d0 = haltonDirection(0);  // φ = acos(1) = 0 → +z
  EXPECT_FLOAT_EQ(d0.x, 0.f);
  EXPECT_FLOAT_EQ(d0.y, 0.f);
  EXPECT_FLOAT_EQ(d0.z, 1.f);
  const Vec3f d1 = haltonDirection(1);  // φ = π/2, θ = 2π/3
  EXPECT_NEAR(d1.x, -0.5, 1e-6);
  EXPECT_NEAR(d1.y, std::sqrt(3.0) / 2, 1e-6);
  EXPECT_NEAR(d1.z, 0.0, 1e-6);
  const Vec3f d2 = haltonDirection(2);  // φ = π/3, θ = 4π/3
  EXPECT_NEAR(d2.x, -std::sqrt(3.0) / 4, 1e-6);
  EXPECT_NEAR(d2.y, -0.75, 1e-6);
  EXPECT_NEAR(d2.z, 0.5, 1e-6);
}

TEST(Halton, UnitLengthAndRoughlyUniform) {
  // Mean direction of a uniform sphere sampling tends to 0; 4096 Halton rays: |mean| < 0.01.
  double sx = 0, sy = 0, sz = 0;
  const int n = 4096;
  for (int i = 0; i < n; ++i) {
    const Vec3f d = haltonDirection(i);
    EXPECT_NEAR(norm(d), 1.f, 1e-6f);
    sx += d.x, sy += d.y, sz += d.z;
  }
  EXPECT_LT(std::sqrt(sx * sx + sy * sy + sz * sz) / n, 0.01);
}

TEST(SoftNorm, HandDerived) {
  EXPECT_NEAR(softNormH(5.f, 0.2f), 5.025385602208594, 1e-6);
  EXPECT_NEAR(softNormH(0.f, 0.2f), 0.13862943611198905, 1e-7);  // c·log 2
  const Vec3f s = softNormalize(make3(3, 4, 0), 0.2f);
  EXPECT_NEAR(s.x, 0.5969691158985965, 1e-6);
  EXPECT_NEAR(s.y, 0.7959588211981286, 1e-6);
  EXPECT_EQ(s.z, 0.f);
  const Vec3f z = softNormalize(make3(0, 0, 0), 0.2f);  // s(0) = 0, not NaN
  EXPECT_EQ(z.x, 0.f);
  EXPECT_EQ(z.y, 0.f);
  EXPECT_EQ(z.z, 0.f);
}

TEST(WeightWr, SplineEndpointsAndValue) {
  EXPECT_FLOAT_EQ(weightWr(0.f, 2.4f), 1.f);
  EXPECT_FLOAT_EQ(weightWr(2.4f, 2.4f), 0.f);
  EXPECT_FLOAT_EQ(weightWr(3.f, 2.4f), 0.f);
  EXPECT_NEAR(weightWr(1.f, 2.4f), 0.3402777777777778, 1e-6);
  // derivative 2d/r² − 2/r vanishes at d = r: w(r − h) ≈ h²/r².
  EXPECT_NEAR(weightWr(2.3f, 2.4f), 0.01 / 5.76, 1e-5);
}

TEST(Attractor, HandDerived) {
  PolicyParams p;  // α 10, β 15, c 0.2
  const Vec3f f = attractorForce(p, make3(0, 0, 0), make3(3, 4, 0), make3(0.1f, 0, 0));
  EXPECT_NEAR(f.x, 4.469691158985964, 1e-5);
  EXPECT_NEAR(f.y, 7.959588211981286, 1e-5);
  EXPECT_NEAR(f.z, 0.0, 1e-7);
}

TEST(ObstacleRmp, PaperParametersHandDerived) {
  PolicyParams p;  // paper: η_rep 88, ν_rep 1.4, η_damp 140, ν_damp 1.2, ε 0.1, r 2.4
  Vec3f f;
  Sym3f A;
  // d = 1, ∇d = +x, approaching at 2 m/s: f_rep = 88·e^{−1/1.4}, f_damp = 140/(1/1.2+0.1)·2².
  obstacleRmp(p, make3(1, 0, 0), 1.f, make3(-2, 0, 0), &f, &A);
  EXPECT_NEAR(f.x, 43.079666041011876 + 600.0, 1e-3);
  EXPECT_EQ(f.y, 0.f);
  EXPECT_NEAR(A.xx, 0.3402777777777778, 1e-6);  // s(f) ≈ x̂ for |f| ≫ c
  EXPECT_EQ(A.yy, 0.f);
  EXPECT_EQ(A.xy, 0.f);
  // Moving away: no damping.
  obstacleRmp(p, make3(1, 0, 0), 1.f, make3(2, 0, 0), &f, &A);
  EXPECT_NEAR(f.x, 43.079666041011876, 1e-4);
  // Beyond the radius: zero metric.
  obstacleRmp(p, make3(1, 0, 0), 2.5f, make3(-2, 0, 0), &f, &A);
  EXPECT_EQ(A.xx, 0.f);
}

TEST(ObstacleRmp, MetricVariantsDiffer) {
  PolicyParams p;
  p.eta_rep = 0.5f;
  p.eta_damp = 1.0f;  // small gains so the soft normalization is visible
  Vec3f f;
  Sym3f A;
  // d = 2, approaching at 0.1 m/s. Hand-derived: f_rep = 0.11982552, f_damp = 0.00566038,
  // w = 0.0277778; full A_xx = w·s(f_rep+f_damp)², damp A_xx = w·s(f_damp)².
  p.metric = MetricKind::Full;
  obstacleRmp(p, make3(1, 0, 0), 2.f, make3(-0.1f, 0, 0), &f, &A);
  EXPECT_NEAR(f.x, 0.1198255182208879 + 0.005660377358490566, 1e-6);
  EXPECT_NEAR(A.xx, 0.0065126112123069495, 1e-7);
  p.metric = MetricKind::Damp;
  obstacleRmp(p, make3(1, 0, 0), 2.f, make3(-0.1f, 0, 0), &f, &A);
  EXPECT_NEAR(A.xx, 4.288250886938281e-05, 1e-9);
  // Printed metric: a robot at rest feels no obstacle metric.
  obstacleRmp(p, make3(1, 0, 0), 1.f, make3(0, 0, 0), &f, &A);
  EXPECT_EQ(A.xx, 0.f);
}

namespace {
Eigen::Matrix3d full(const double a6[6]) {
  Eigen::Matrix3d m;
  m << a6[0], a6[1], a6[2], a6[1], a6[3], a6[4], a6[2], a6[4], a6[5];
  return m;
}
}  // namespace

TEST(Pinv, MatchesEigenSolverOnRandomPsdOfEveryRank) {
  std::mt19937 gen(7);
  std::normal_distribution<double> n01(0, 1);
  for (int rank = 0; rank <= 3; ++rank) {
    for (int trial = 0; trial < 200; ++trial) {
      Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
      for (int k = 0; k < rank; ++k) {
        Eigen::Vector3d u(n01(gen), n01(gen), n01(gen));
        m += std::exp(2 * n01(gen)) * u * u.transpose();
      }
      const double a6[6] = {m(0, 0), m(0, 1), m(0, 2), m(1, 1), m(1, 2), m(2, 2)};
      const Eigen::Vector3d b(n01(gen), n01(gen), n01(gen));
      double out[3];
      pinvSymApply(a6, b.data(), out);
      // Reference: Eigen's symmetric eigensolver (tridiagonal QR), pinv = V·diag(1/λ⁺)·Vᵀ.
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(full(a6));
      const Eigen::Vector3d lam = es.eigenvalues();
      Eigen::Vector3d inv = Eigen::Vector3d::Zero();
      for (int i = 0; i < 3; ++i)
        if (lam[i] > 1e-10 * lam.cwiseAbs().maxCoeff()) inv[i] = 1.0 / lam[i];
      const Eigen::Vector3d ref =
          es.eigenvectors() * inv.asDiagonal() * es.eigenvectors().transpose() * b;
      for (int i = 0; i < 3; ++i)
        EXPECT_NEAR(out[i], ref[i], 1e-7 * (1 + ref.norm()))
            << "rank " << rank << " trial " << trial;
    }
  }
}

TEST(Combine, HandDerivedAndZeroThreshold) {
  // A1 = diag(1,0,0), f1 = (2,0,0); attractor A = I, f_a = (0,1,0) → f = diag(2,1,1)⁻¹(2,1,0).
  RmpSum s;
  Sym3f a1{1, 0, 0, 0, 0, 0};
  s.add(a1, make3(2, 0, 0));
  double f[3];
  combineWithAttractor(s, make3(0, 1, 0), 1e-12, f);
  EXPECT_NEAR(f[0], 1.0, 1e-12);
  EXPECT_NEAR(f[1], 1.0, 1e-12);
  EXPECT_NEAR(f[2], 0.0, 1e-12);
  // Obstacle-only combination of a rank-1 metric returns f1 projected on its range.
  combine(s, 1e-12, f);
  EXPECT_NEAR(f[0], 2.0, 1e-12);
  // Reference threshold 1e-3 drops a tiny metric entirely.
  RmpSum tiny;
  tiny.add(Sym3f{5e-4f, 0, 0, 0, 0, 0}, make3(100, 0, 0));
  combine(tiny, 1e-3, f);
  EXPECT_EQ(f[0], 0.0);
  combineWithAttractor(tiny, make3(0, 1, 0), 1e-3, f);
  EXPECT_NEAR(f[0], 0.0, 1e-12);
  combineWithAttractor(tiny, make3(0, 1, 0), 1e-12, f);  // kept under the paper threshold
  EXPECT_NEAR(f[0], 5e-4 * 100 / (1 + 5e-4), 1e-6);
}

#include "rmpbench/policy/ray_policy.h"

TEST(AccumulateRay, ScalarFormEqualsGeneralObstacleRmp) {
  // accumulateRay's scalar form vs obstacleRmp(∇d = −dir) + RmpSum::add, random rays and states,
  // both metric variants; float evaluation order differs, so relative 1e-5.
  std::mt19937 gen(3);
  std::uniform_real_distribution<float> u(-1, 1), ud(0, 2.6f);
  for (MetricKind m : {MetricKind::Full, MetricKind::Damp}) {
    PolicyParams p;
    p.metric = m;
    for (int trial = 0; trial < 2000; ++trial) {
      Vec3f dir{u(gen), u(gen), u(gen)};
      dir = (1.f / norm(dir)) * dir;
      const Vec3f vel{2 * u(gen), 2 * u(gen), 2 * u(gen)};
      const float d = ud(gen), scale = 1.f / 1024;
      RmpSum fast, general;
      accumulateRay(p, dir, d, vel, scale, &fast);
      Vec3f f;
      Sym3f A;
      obstacleRmp(p, -dir, d, vel, &f, &A);
      general.add(A, f, scale);
      for (int k = 0; k < 6; ++k)
        ASSERT_NEAR(fast.A[k], general.A[k], 1e-5 * (1e-6 + std::fabs(general.A[k]))) << trial;
      for (int k = 0; k < 3; ++k)
        ASSERT_NEAR(fast.Af[k], general.Af[k], 1e-5 * (1e-6 + std::fabs(general.Af[k]))) << trial;
    }
  }
}
