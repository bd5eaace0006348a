// Rng: reference vectors of the published algorithms, determinism, and distribution moments.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <set>

#include "rmpbench/worlds/rng.h"

namespace rmpbench {
namespace {

TEST(Rng, SplitMix64ReferenceValues) {
  // Vigna's splitmix64.c seeded with 1234567: first outputs as published with the algorithm.
  uint64_t state = 1234567;
  EXPECT_EQ(splitMix64(state), 6457827717110365317ULL);
  EXPECT_EQ(splitMix64(state), 3203168211198807973ULL);
  EXPECT_EQ(splitMix64(state), 9817491932198370423ULL);
}

TEST(Rng, Xoshiro256StarStarReferenceValues) {
  // State {1, 2, 3, 4}: output 1 = rotl(2 * 5, 7) * 9 = 11520; the update leaves s1 = 0, so
  // output 2 = 0; then s1 = 262149, output 3 = rotl(262149 * 5, 7) * 9 = 1509978240 (by hand).
  Rng r = Rng::fromState(1, 2, 3, 4);
  EXPECT_EQ(r.next(), 11520ULL);
  EXPECT_EQ(r.next(), 0ULL);
  EXPECT_EQ(r.next(), 1509978240ULL);
  EXPECT_EQ(r.next(), 1215971899390074240ULL);
}

TEST(Rng, SeedingIsFourSplitMixOutputs) {
  uint64_t sm = 1234567;
  const uint64_t a = splitMix64(sm), b = splitMix64(sm), c = splitMix64(sm), d = splitMix64(sm);
  Rng seeded(1234567);
  Rng manual = Rng::fromState(a, b, c, d);
  for (int i = 0; i < 100; ++i) ASSERT_EQ(seeded.next(), manual.next());
}

TEST(Rng, PinnedOutputs) {
  // Computed once from the two verified pieces above (seeding + engine); pinned so any change to
  // the generator (which would silently change every world) fails here.
  Rng r(42);
  EXPECT_EQ(r.next(), 1546998764402558742ULL);
  EXPECT_EQ(r.next(), 6990951692964543102ULL);
  EXPECT_EQ(r.next(), 12544586762248559009ULL);
  Rng u(42);
  EXPECT_EQ(u.uniform(), static_cast<double>(1546998764402558742ULL >> 11) * 0x1.0p-53);
  // normal() is pure IEEE arithmetic plus sqrt and log: the same bits everywhere (see rng.h).
  Rng n(2023);
  const double z0 = n.normal(0, 1), z1 = n.normal(0, 1), z2 = n.normal(0, 1);
  char buf[128];
  std::snprintf(buf, sizeof buf, "%.17g %.17g %.17g", z0, z1, z2);
  EXPECT_STREQ(buf, "1.0020435475687028 2.0822900609339645 -1.8383524305721008");
}

TEST(Rng, SameSeedSameStreamDifferentSeedDifferentStream) {
  Rng a(7), b(7), c(8);
  int same = 0;
  for (int i = 0; i < 1000; ++i) {
    const uint64_t x = a.next();
    ASSERT_EQ(x, b.next());
    same += x == c.next();
  }
  EXPECT_EQ(same, 0);
}

TEST(Rng, UniformMoments) {
  // n = 1e6: mean 0.5 +- 4 * sqrt(1/12 / n) = 0.0012, variance 1/12 +- 4 * sqrt(1/180 / n).
  Rng r(1);
  const int n = 1000000;
  double s = 0, s2 = 0, lo = 1, hi = 0;
  for (int i = 0; i < n; ++i) {
    const double x = r.uniform();
    s += x;
    s2 += x * x;
    lo = std::min(lo, x);
    hi = std::max(hi, x);
  }
  const double mean = s / n, var = s2 / n - mean * mean;
  EXPECT_NEAR(mean, 0.5, 4 * std::sqrt(1.0 / 12 / n));
  EXPECT_NEAR(var, 1.0 / 12, 4 * std::sqrt(1.0 / 180 / n));
  EXPECT_GE(lo, 0.0);
  EXPECT_LT(hi, 1.0);
  for (int i = 0; i < 1000; ++i) {
    const double x = r.uniform(-2.0, 3.0);
    ASSERT_GE(x, -2.0);
    ASSERT_LT(x, 3.0);
  }
}

TEST(Rng, NormalMoments) {
  // n = 1e6 draws of N(1, 0.2): mean within 4 sigma/sqrt(n) = 8e-4; std within
  // 4 sigma/sqrt(2n) = 5.7e-4; the fourth moment (kurtosis 3 +- 4 sqrt(96/n) ~ 0.04) checks
  // the shape, not just two moments.
  Rng r(3);
  const int n = 1000000;
  double s = 0, s2 = 0, s4 = 0;
  for (int i = 0; i < n; ++i) {
    const double x = r.normal(1.0, 0.2);
    s += x;
    s2 += x * x;
    const double z = (x - 1.0) / 0.2;
    s4 += z * z * z * z;
  }
  const double mean = s / n, stddev = std::sqrt(s2 / n - mean * mean);
  EXPECT_NEAR(mean, 1.0, 4 * 0.2 / std::sqrt(n));
  EXPECT_NEAR(stddev, 0.2, 4 * 0.2 / std::sqrt(2.0 * n));
  EXPECT_NEAR(s4 / n, 3.0, 4 * std::sqrt(96.0 / n));
}

TEST(Rng, BelowIsUnbiasedAndInRange) {
  // Chi-square over 6 bins with 600000 draws: 5 degrees of freedom, p = 1e-4 critical value 25.7.
  Rng r(5);
  const int n = 600000;
  int counts[6] = {};
  for (int i = 0; i < n; ++i) ++counts[r.below(6)];
  double chi2 = 0;
  for (int c : counts) chi2 += (c - n / 6.0) * (c - n / 6.0) / (n / 6.0);
  EXPECT_LT(chi2, 25.7);
  EXPECT_EQ(r.below(1), 0u);
  const uint64_t big = (1ULL << 63) + 12345;
  for (int i = 0; i < 1000; ++i) ASSERT_LT(r.below(big), big);
}

TEST(Rng, DeriveGivesDistinctDeterministicSeeds) {
  std::set<uint64_t> seen;
  for (uint64_t i = 0; i < 10000; ++i) {
    const uint64_t d = Rng::derive(77, i);
    EXPECT_EQ(d, Rng::derive(77, i));
    seen.insert(d);
  }
  EXPECT_EQ(seen.size(), 10000u);
  EXPECT_NE(Rng::derive(77, 0), Rng::derive(78, 0));
  EXPECT_NE(Rng::derive(77, 0), 77u);
}

}  // namespace
}  // namespace rmpbench
