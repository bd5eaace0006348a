#include <gtest/gtest.h>

#include <cmath>

#include "rmpbench/experiment/stats.h"

using namespace rmpbench;

TEST(Wilson, KnownValues) {
  // 8 of 10 at 95 %: [0.4902, 0.9433] (Wilson 1927; e.g. Newcombe 1998, table I).
  const auto ci = wilson95(8, 10);
  EXPECT_NEAR(ci.first, 0.4902, 1e-4);
  EXPECT_NEAR(ci.second, 0.9433, 1e-4);
  const auto zero = wilson95(0, 20);
  EXPECT_DOUBLE_EQ(zero.first, 0.0);
  EXPECT_NEAR(zero.second, 0.1611, 1e-4);
  const auto none = wilson95(0, 0);
  EXPECT_EQ(none.first, 0.0);
  EXPECT_EQ(none.second, 1.0);
}

TEST(Percentile, LinearInterpolationLikeNumpy) {
  EXPECT_DOUBLE_EQ(percentile({1, 2, 3, 4}, 0.5), 2.5);
  EXPECT_NEAR(percentile({4, 1, 3, 2, 5}, 0.1), 1.4, 1e-12);
  EXPECT_DOUBLE_EQ(percentile({7}, 0.9), 7.0);
  EXPECT_TRUE(std::isnan(percentile({}, 0.5)));
}
