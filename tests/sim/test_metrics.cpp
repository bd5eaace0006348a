#include <gtest/gtest.h>

#include <cmath>

#include "rmpbench/sim/metrics.h"

using namespace rmpbench;
using V = Eigen::Vector3d;

TEST(Smoothness, StraightIsOneRightAnglesAreHalf) {
  EXPECT_DOUBLE_EQ(smoothness({V(0, 0, 0), V(1, 0, 0), V(2, 0, 0), V(3, 0, 0)}), 1.0);
  // A 90° turn at every segment: 1 − (π/2)/π = 0.5.
  EXPECT_NEAR(smoothness({V(0, 0, 0), V(1, 0, 0), V(1, 1, 0), V(0, 1, 0), V(0, 0, 0)}), 0.5, 1e-12);
  // One 90° turn between two segments, one straight pair: (0.5 + 1) / 2.
  EXPECT_NEAR(smoothness({V(0, 0, 0), V(1, 0, 0), V(2, 0, 0), V(2, 1, 0)}), 0.75, 1e-12);
  // A reversal counts 0; zero-length segments are skipped.
  EXPECT_NEAR(smoothness({V(0, 0, 0), V(1, 0, 0), V(1, 0, 0), V(0, 0, 0)}), 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(smoothness({V(0, 0, 0)}), 1.0);
}

TEST(PathLength, SumOfSegments) {
  EXPECT_DOUBLE_EQ(pathLength({V(0, 0, 0), V(3, 4, 0), V(3, 4, 12)}), 17.0);
  EXPECT_DOUBLE_EQ(pathLength({}), 0.0);
}
