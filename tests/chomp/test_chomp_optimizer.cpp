// Tests of the CHOMP optimizer core with analytic distance functions (no map, no world).
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <random>

#include "chomp/chomp_optimizer.h"
#include "distance_fields.h"
#include "rmpbench/core/error.h"

namespace rmpbench {
namespace chomp {
namespace {

using test_support::emptyDistance;
using test_support::sphereDistance;

/// A curved trajectory of n waypoints from a to b: the line plus a smooth bulge along +y and +z,
/// so velocity, curvature and the projection all matter in the gradient.
Eigen::Matrix3Xd bulgedLine(const Eigen::Vector3d& a, const Eigen::Vector3d& b, int n,
                            double bulge_m) {
  Eigen::Matrix3Xd xi(3, n);
  for (int i = 0; i < n; ++i) {
    const double t = static_cast<double>(i + 1) / (n + 1);
    xi.col(i) =
        a + t * (b - a) +
        bulge_m * std::sin(M_PI * t) * Eigen::Vector3d(0, 1.0, 0.4 * std::sin(2 * M_PI * t));
  }
  return xi;
}

/// Central finite differences of U over every waypoint coordinate.
Eigen::Matrix3Xd finiteDifferenceGradient(ChompOptimizer& opt, const DistanceFn& dist, double h) {
  const Eigen::Matrix3Xd xi0 = opt.waypoints();
  Eigen::Matrix3Xd g(3, xi0.cols());
  for (Eigen::Index i = 0; i < xi0.cols(); ++i)
    for (int k = 0; k < 3; ++k) {
      Eigen::Matrix3Xd xi = xi0;
      xi(k, i) += h;
      opt.setTrajectory(opt.start(), opt.goal(), xi);
      const double up = opt.cost(dist).total;
      xi(k, i) -= 2 * h;
      opt.setTrajectory(opt.start(), opt.goal(), xi);
      const double down = opt.cost(dist).total;
      g(k, i) = (up - down) / (2 * h);
    }
  opt.setTrajectory(opt.start(), opt.goal(), xi0);
  return g;
}

/// Small problem: 4 m line, a sphere of radius 0.6 m whose centre is 0.35 m off the line, with a
/// wide ε = 0.5 m so that waypoints sit in all three pieces of c(D) (inside, ramp, free).
struct SmallProblem {
  Eigen::Vector3d start{0, 0, 0}, goal{4, 0, 0};
  DistanceFn dist = sphereDistance(Eigen::Vector3d(2.0, 0.35, 0.1), 0.6);
  ChompOptions options(int n, GradientKind kind) const {
    ChompOptions o;
    o.waypoints = n;
    o.epsilon_m = 0.5;
    o.gradient = kind;
    return o;
  }
};

TEST(ChompSolve, TridiagonalCholeskyMatchesDenseLdlt) {
  // Tolerance 1e-10 relative to the solution's largest entry: the banded and the dense solver
  // are both backward stable, and these matrices have condition numbers below ~2e4.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  for (int n : {1, 2, 7, 200}) {
    for (int variant = 0; variant < 2; ++variant) {
      Eigen::VectorXd diag(n), off(std::max(n - 1, 0));
      for (int i = 0; i < n; ++i) diag[i] = variant == 0 ? 2.0 : 2.5 + uni(rng);
      for (int i = 0; i + 1 < n; ++i) off[i] = variant == 0 ? -1.0 : uni(rng);
      TridiagonalCholesky chol;
      if (variant == 0)
        chol.factorSecondDifference(n);
      else
        chol.factor(diag, off);
      Eigen::MatrixXd dense = Eigen::MatrixXd::Zero(n, n);
      for (int i = 0; i < n; ++i) dense(i, i) = diag[i];
      for (int i = 0; i + 1 < n; ++i) dense(i, i + 1) = dense(i + 1, i) = off[i];
      Eigen::Matrix3Xd rhs(3, n);
      for (int i = 0; i < n; ++i) rhs.col(i) = Eigen::Vector3d(uni(rng), uni(rng), uni(rng));
      const Eigen::MatrixXd expected = dense.ldlt().solve(rhs.transpose()).transpose();
      Eigen::Matrix3Xd x = rhs;
      chol.solveInPlace(x);
      EXPECT_LE((x - expected).cwiseAbs().maxCoeff(), 1e-10 * expected.cwiseAbs().maxCoeff())
          << "n=" << n << " variant=" << variant;
    }
  }
}

TEST(ChompGradient, ExactGradientMatchesFiniteDifferences) {
  // U is C¹ (c is C¹ in D, the sphere distance is smooth away from its centre), so central
  // differences with h = 1e-6 m agree to ~1e-8; tolerance 1e-6 relative to the largest entry.
  SmallProblem p;
  for (double bulge : {0.0, 0.3}) {
    ChompOptimizer opt(p.options(20, GradientKind::Exact));
    opt.setTrajectory(p.start, p.goal, bulgedLine(p.start, p.goal, 20, bulge));
    Eigen::Matrix3Xd grad;
    const ChompCost cost = opt.costAndGradient(p.dist, &grad);
    ASSERT_GT(cost.obstacle, 0.0);  // the test must exercise the obstacle term
    const Eigen::Matrix3Xd fd = finiteDifferenceGradient(opt, p.dist, 1e-6);
    const double scale = fd.cwiseAbs().maxCoeff();
    ASSERT_GT(scale, 1.0);
    EXPECT_LE((grad - fd).cwiseAbs().maxCoeff(), 1e-6 * scale) << "bulge " << bulge;
  }
}

TEST(ChompGradient, FunctionalGradientApproximatesFiniteDifferences) {
  // Zucker's functional gradient is the Euler–Lagrange derivative of the continuous functional;
  // it differs from the exact discrete gradient by O(Δt²) of the path variation. Measured on this
  // problem (4 m path, ε = 0.5 m): relative error 0.25 at n = 20, 0.022 at n = 80, 0.0021 at
  // n = 320. Bounds: 0.35, 0.035, 0.004, and the error must shrink by at least 6× per 4× in n
  // (second order gives 16×; c'' jumps at D = 0 and D = ε, which slows it locally).
  SmallProblem p;
  const int ns[3] = {20, 80, 320};
  const double bound[3] = {0.35, 0.035, 0.004};
  double err[3];
  for (int k = 0; k < 3; ++k) {
    const int n = ns[k];
    ChompOptimizer opt(p.options(n, GradientKind::Functional));
    opt.setTrajectory(p.start, p.goal, bulgedLine(p.start, p.goal, n, 0.3));
    Eigen::Matrix3Xd grad;
    opt.costAndGradient(p.dist, &grad);
    const Eigen::Matrix3Xd fd = finiteDifferenceGradient(opt, p.dist, 1e-6);
    err[k] = (grad - fd).norm() / fd.norm();
    std::printf("functional gradient, n = %d: relative error %.3g\n", n, err[k]);
    EXPECT_LE(err[k], bound[k]) << "n = " << n;
    if (k > 0) {
      EXPECT_LE(err[k], err[k - 1] / 6) << "n = " << n;
    }
  }
}

TEST(ChompGradient, SmoothnessGradientIsExact) {
  // Without obstacle weight both gradient kinds are ∇(w_s f_smooth) = w_s (Aξ + b), exact.
  SmallProblem p;
  for (GradientKind kind : {GradientKind::Functional, GradientKind::Exact}) {
    ChompOptions o = p.options(20, kind);
    o.w_collision = 0.0;
    ChompOptimizer opt(o);
    opt.setTrajectory(p.start, p.goal, bulgedLine(p.start, p.goal, 20, 0.3));
    Eigen::Matrix3Xd grad;
    opt.costAndGradient(p.dist, &grad);
    const Eigen::Matrix3Xd fd = finiteDifferenceGradient(opt, p.dist, 1e-6);
    EXPECT_LE((grad - fd).cwiseAbs().maxCoeff(), 1e-7);
  }
}

TEST(ChompOptimize, EmptyWorldStaysStraight) {
  // No obstacle cost and the straight, uniformly spaced line is the minimum of f_smooth: the
  // update is zero up to rounding (deviation bound 1e-9 m) and the cost change is zero.
  ChompOptimizer opt;
  const Eigen::Vector3d a(1, 1, 1), b(9, 9, 9);
  opt.initialize(a, b);
  const ChompSummary s = opt.optimize(emptyDistance());
  EXPECT_EQ(s.stop_reason, StopReason::Converged);
  EXPECT_EQ(s.final_cost.obstacle, 0.0);
  const Eigen::Vector3d dir = (b - a).normalized();
  double deviation_m = 0;
  for (Eigen::Index i = 0; i < opt.waypoints().cols(); ++i) {
    const Eigen::Vector3d r = opt.waypoints().col(i) - a;
    deviation_m = std::max(deviation_m, (r - dir * dir.dot(r)).norm());
  }
  EXPECT_LT(deviation_m, 1e-9);
}

TEST(ChompOptimize, SphereOnTheLineIsCleared) {
  // A sphere of radius 1 m centred 0.1 m off the line (1,1,1)→(9,9,9) (exactly on the line the
  // projected gradient vanishes by symmetry — a stationary point of CHOMP). Default options.
  const Eigen::Vector3d a(1, 1, 1), b(9, 9, 9), c(5.0, 5.1, 5.0);
  const DistanceFn dist = sphereDistance(c, 1.0);
  for (GradientKind kind : {GradientKind::Functional, GradientKind::Exact}) {
    ChompOptions o;
    o.gradient = kind;
    ChompOptimizer opt(o);
    opt.initialize(a, b);
    const ChompSummary s = opt.optimize(dist);
    EXPECT_GT(s.initial_cost.obstacle, 0.5);
    EXPECT_GT(s.iterations, 1);
    // Every waypoint and every segment is outside the sphere.
    double min_clearance_m = 1e9;
    Eigen::Vector3d prev = a;
    for (Eigen::Index i = 0; i <= opt.waypoints().cols(); ++i) {
      const Eigen::Vector3d next =
          i < opt.waypoints().cols() ? Eigen::Vector3d(opt.waypoints().col(i)) : b;
      const Eigen::Vector3d seg = next - prev;
      const double t = std::clamp((c - prev).dot(seg) / seg.squaredNorm(), 0.0, 1.0);
      min_clearance_m = std::min(min_clearance_m, (prev + t * seg - c).norm() - 1.0);
      prev = next;
    }
    EXPECT_GT(min_clearance_m, 0.0) << "kind " << static_cast<int>(kind);
  }
}

TEST(ChompOptimize, CostDecreasesMonotonicallyForSmallSteps) {
  // With λ = 1e5 (steps 100× smaller than default) the first-order decrease dominates: every
  // U_k <= U_{k−1} (no slack beyond 1e-12 relative for rounding), for both gradient kinds.
  const Eigen::Vector3d a(0, 0, 0), b(4, 0, 0);
  const DistanceFn dist = sphereDistance(Eigen::Vector3d(2.0, 0.2, 0.0), 0.6);
  for (GradientKind kind : {GradientKind::Functional, GradientKind::Exact}) {
    ChompOptions o;
    o.waypoints = 40;
    o.lambda = 1e5;
    o.max_iterations = 300;
    o.tolerance = 0.0;
    o.gradient = kind;
    ChompOptimizer opt(o);
    opt.initialize(a, b);
    const ChompSummary s = opt.optimize(dist);
    const std::vector<double>& h = opt.costHistory();
    ASSERT_EQ(h.size(), static_cast<size_t>(s.iterations) + 1);
    ASSERT_EQ(s.iterations, 300);
    for (size_t k = 1; k < h.size(); ++k)
      ASSERT_LE(h[k], h[k - 1] * (1 + 1e-12)) << "iteration " << k;
    EXPECT_LT(h.back(), 0.9 * h.front());  // and it actually made progress
  }
}

TEST(ChompOptimize, StopsAtTheIterationCap) {
  const DistanceFn dist = sphereDistance(Eigen::Vector3d(5.0, 5.1, 5.0), 1.0);
  ChompOptions o;
  o.max_iterations = 7;
  o.tolerance = 0.0;
  ChompOptimizer opt(o);
  opt.initialize(Eigen::Vector3d(1, 1, 1), Eigen::Vector3d(9, 9, 9));
  const ChompSummary s = opt.optimize(dist);
  EXPECT_EQ(s.iterations, 7);
  EXPECT_EQ(s.stop_reason, StopReason::MaxIterations);
}

TEST(ChompOptimize, MaxStepLimitsEveryWaypointMove) {
  const DistanceFn dist = sphereDistance(Eigen::Vector3d(5.0, 5.1, 5.0), 1.0);
  ChompOptions o;
  o.max_iterations = 1;
  o.max_step_m = 0.01;
  ChompOptimizer opt(o);
  opt.initialize(Eigen::Vector3d(1, 1, 1), Eigen::Vector3d(9, 9, 9));
  const Eigen::Matrix3Xd before = opt.waypoints();
  opt.optimize(dist);
  const double largest_m = std::sqrt((opt.waypoints() - before).colwise().squaredNorm().maxCoeff());
  EXPECT_LE(largest_m, 0.01 + 1e-12);
  EXPECT_GT(largest_m, 0.0099);  // the unlimited step is far larger, so the limit binds
}

TEST(ChompOptimize, QuinticInitIsOnTheLineWithMinimumJerkTiming) {
  ChompOptions o;
  o.waypoints = 9;
  o.init = InitKind::Quintic;
  ChompOptimizer opt(o);
  const Eigen::Vector3d a(0, 0, 0), b(10, 0, 0);
  opt.initialize(a, b);
  const Eigen::Matrix3Xd& xi = opt.waypoints();
  EXPECT_NEAR(xi(0, 4), 5.0, 1e-12);  // symmetric: τ = 0.5 → s = 0.5
  EXPECT_NEAR(xi(0, 0), 10 * (10 * 1e-3 - 15 * 1e-4 + 6 * 1e-5), 1e-12);  // τ = 0.1
  EXPECT_EQ(xi.row(1).cwiseAbs().maxCoeff(), 0.0);
  for (int i = 1; i < 9; ++i) EXPECT_GT(xi(0, i), xi(0, i - 1));
}

TEST(ChompOptions, InvalidValuesAreInputErrors) {
  ChompOptions o;
  o.epsilon_m = 0.0;
  EXPECT_THROW(ChompOptimizer{o}, InputError);
  o = ChompOptions();
  o.waypoints = 0;
  EXPECT_THROW(ChompOptimizer{o}, InputError);
  o = ChompOptions();
  o.lambda = -1;
  EXPECT_THROW(ChompOptimizer{o}, InputError);
}

}  // namespace
}  // namespace chomp
}  // namespace rmpbench
