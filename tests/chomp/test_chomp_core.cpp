// Host tests of the RMPB_HD CHOMP core (rmpbench/planners/chomp_core.h) that the GPU batch runs
// too (docs/method.md §6.5): the dense solve's phases, run serially here, against the banded
// solve (bitwise: every product with a structural zero of tridiag(−1, 2, −1) is an exact zero)
// and against Eigen's LDLT (residual, tolerance 1e-12 relative: cond(A) ≈ 1.6e4 at n = 198, a
// backward-stable solve leaves ~1e-16·cond); and the block decomposition of those phases
// (several "threads" run one after the other per phase) against the serial run (bitwise).
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <array>
#include <random>
#include <vector>

#include "chomp/chomp_optimizer.h"
#include "rmpbench/planners/chomp_core.h"

namespace rmpbench {
namespace chomp {
namespace {

Eigen::Matrix3Xd randomRhs(int n, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::Matrix3Xd x(3, n);
  for (int i = 0; i < n; ++i) x.col(i) = Eigen::Vector3d(g(rng), g(rng), g(rng));
  return x;
}

Eigen::MatrixXd secondDifference(int n) {
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i) {
    a(i, i) = 2.0;
    if (i + 1 < n) a(i, i + 1) = a(i + 1, i) = -1.0;
  }
  return a;
}

TEST(ChompCore, DenseSolveEqualsTheBandedSolveBitForBit) {
  for (int n : {1, 2, 3, 17, 198, 250}) {
    const Eigen::Matrix3Xd b = randomRhs(n, 7 + n);
    Eigen::Matrix3Xd banded = b, dense = b;
    TridiagonalCholesky chol;
    chol.factorSecondDifference(n);
    chol.solveInPlace(banded);
    std::vector<double> tri(static_cast<size_t>(core::triIndex(n, 0)));
    core::denseSolveSerial(tri.data(), n, dense.data());
    for (int i = 0; i < n; ++i)
      for (int a = 0; a < 3; ++a)
        ASSERT_EQ(dense(a, i), banded(a, i)) << "n " << n << " waypoint " << i << " axis " << a;
  }
}

TEST(ChompCore, DenseSolveSolvesTheSystemAsEigensLdlt) {
  const int n = 198;
  const Eigen::MatrixXd a = secondDifference(n);
  const Eigen::Matrix3Xd b = randomRhs(n, 3);
  Eigen::Matrix3Xd x = b;
  std::vector<double> tri(static_cast<size_t>(core::triIndex(n, 0)));
  core::denseSolveSerial(tri.data(), n, x.data());
  const Eigen::MatrixXd ldlt = a.ldlt().solve(Eigen::MatrixXd(b.transpose()));
  const double scale = ldlt.cwiseAbs().maxCoeff();
  EXPECT_LE((Eigen::MatrixXd(x.transpose()) - ldlt).cwiseAbs().maxCoeff(), 1e-12 * scale);
  const Eigen::MatrixXd residual = a * Eigen::MatrixXd(x.transpose()) - b.transpose();
  EXPECT_LE(residual.cwiseAbs().maxCoeff(), 1e-12 * b.cwiseAbs().maxCoeff());
}

/// The device's phase order with `nt` threads, each phase's threads run one after the other (a
/// barrier between phases), thread 0's held values kept apart from the others'.
void denseSolveThreads(std::vector<double>& tri, int n, double* x, int nt) {
  for (int t = 0; t < nt; ++t) core::denseLoadSecondDifference(tri.data(), n, t, nt);
  for (int k = 0; k < n; ++k) {
    for (int t = 0; t < nt; ++t) core::denseFactorColumn(tri.data(), n, k, t, nt);
    for (int t = 0; t < nt; ++t) core::denseFactorTrailing(tri.data(), n, k, t, nt);
  }
  std::vector<std::array<double, 3>> held(static_cast<size_t>(nt), {0, 0, 0});
  for (int j = 0; j <= n; ++j)
    for (int t = 0; t < nt; ++t)
      core::denseForwardColumn(tri.data(), n, j, x, held[t].data(), t, nt);
  for (int j = n - 1; j >= -1; --j)
    for (int t = 0; t < nt; ++t)
      core::denseBackwardColumn(tri.data(), n, j, x, held[t].data(), t, nt);
}

TEST(ChompCore, BlockPhasesEqualTheSerialSolve) {
  for (int n : {1, 5, 64, 198}) {
    for (int nt : {2, 3, 32, 256}) {
      const Eigen::Matrix3Xd b = randomRhs(n, 100 + n);
      Eigen::Matrix3Xd serial = b, block = b;
      std::vector<double> tri(static_cast<size_t>(core::triIndex(n, 0)));
      core::denseSolveSerial(tri.data(), n, serial.data());
      denseSolveThreads(tri, n, block.data(), nt);
      ASSERT_EQ(block, serial) << "n " << n << " threads " << nt;
    }
  }
}

TEST(ChompCore, SecondDifferenceFactorIsTheCholeskyFactor) {
  const int n = 50;
  std::vector<double> inv_diag(n), sub(n);
  core::secondDifferenceFactor(n, inv_diag.data(), sub.data());
  const Eigen::MatrixXd l = secondDifference(n).llt().matrixL();
  for (int i = 0; i < n; ++i) {
    EXPECT_NEAR(1.0 / inv_diag[i], l(i, i), 1e-14);
    if (i + 1 < n) {
      EXPECT_NEAR(sub[i], l(i + 1, i), 1e-14);
    }
  }
}

TEST(ChompCore, StepScaleCapsTheLargestMove) {
  core::Params p;
  p.n = 3;
  p.lambda = 10.0;
  const double step[9] = {1, 0, 0, 0, 3, 4, 0, 0, 2};  // largest waypoint move 5
  EXPECT_EQ(core::stepScale(p, 4, step, 3), 1.0 / (10.0 * 2.0));
  p.max_step_m = 0.1;  // 5 / 20 = 0.25 > 0.1: scaled to 0.1 / 5
  EXPECT_NEAR(core::stepScale(p, 4, step, 3) * 5.0, 0.1, 1e-15);
}

}  // namespace
}  // namespace chomp
}  // namespace rmpbench
