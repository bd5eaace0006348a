// roundToFloat (lib/core float_round.h) in the pattern GCC 12.2 miscompiles: neighbouring array
// elements rounded in one basic block of a noinline function whose input and output cannot alias
// (docs/architecture.md, "Compiler notes"). The expected value is computed independently of any
// float conversion (frexp/ldexp, round to nearest even at 24 bits), exact for normal numbers.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "rmpbench/core/float_round.h"

namespace rmpbench {
namespace {

struct Trio {
  double x[3];
  double out[3];
  double prev[3];
};

/// Reference: x rounded to a 24-bit significand, ties to even (std::nearbyint in the default
/// rounding mode), i.e. the nearest float for |x| in the normal float range.
double referenceRound(double x) {
  int e = 0;
  const double fr = std::frexp(x, &e);  // x = fr * 2^e, 0.5 <= |fr| < 1
  return std::ldexp(std::nearbyint(std::ldexp(fr, 24)), e - 24);
}

// The shapes that lost their rounding with a plain static_cast<double>(static_cast<float>(x))
// under GCC 12.2 -O2/-O3 (the Vec3f hand-over in lidar_trial.h was the first).
__attribute__((noinline)) void roundLoop(Trio& t) {
  for (int k = 0; k < 3; ++k) t.out[k] = roundToFloat(t.x[k]);
}
__attribute__((noinline)) void roundArray(Trio& t) {
  const double xd[3] = {roundToFloat(t.x[0]), roundToFloat(t.x[1]), roundToFloat(t.x[2])};
  for (int k = 0; k < 3; ++k) t.out[k] = xd[k];
}
__attribute__((noinline)) void roundThenDouble(Trio& t) {  // the velocity estimate's shape
  for (int k = 0; k < 3; ++k) t.out[k] = (roundToFloat(t.x[k]) - t.prev[k]) * 4.0;
}
__attribute__((noinline)) void roundPair(const double* __restrict x, double* __restrict out) {
  out[0] = roundToFloat(x[0]);
  out[1] = roundToFloat(x[1]);
}
// The same loop with the plain cast: what the compiler does with it (reported, not asserted).
__attribute__((noinline)) void plainLoop(Trio& t) {
  for (int k = 0; k < 3; ++k) t.out[k] = static_cast<double>(static_cast<float>(t.x[k]));
}

Trio inputs(int salt) {
  Trio t{};
  for (int k = 0; k < 3; ++k) {
    t.x[k] = 1.0 + 0.37 * std::sin(0.4 + k + salt);  // not representable as float
    t.prev[k] = 0.25 * k;
  }
  return t;
}

TEST(FloatRound, ReferenceIsFloatRounding) {
  EXPECT_EQ(referenceRound(1.0), 1.0);
  EXPECT_EQ(referenceRound(1.0 + std::ldexp(1.0, -24)), 1.0);  // tie -> even
  EXPECT_EQ(referenceRound(1.0 + 3 * std::ldexp(1.0, -24)), 1.0 + std::ldexp(1.0, -22));
  EXPECT_EQ(referenceRound(-0.1), -0.100000001490116119384765625);  // (double)0.1f, negated
}

TEST(FloatRound, NeighbouringElementsAreRounded) {
  for (int salt = 0; salt < 50; ++salt) {
    const Trio in = inputs(salt);
    for (int k = 0; k < 3; ++k) ASSERT_NE(in.x[k], referenceRound(in.x[k])) << salt << " " << k;
    Trio t = in;
    roundLoop(t);
    for (int k = 0; k < 3; ++k) EXPECT_EQ(t.out[k], referenceRound(in.x[k])) << "loop " << k;
    t = in;
    roundArray(t);
    for (int k = 0; k < 3; ++k) EXPECT_EQ(t.out[k], referenceRound(in.x[k])) << "array " << k;
    t = in;
    roundThenDouble(t);
    for (int k = 0; k < 3; ++k)
      EXPECT_EQ(t.out[k], (referenceRound(in.x[k]) - in.prev[k]) * 4.0) << "then-double " << k;
    double pair[2];
    roundPair(in.x, pair);
    for (int k = 0; k < 2; ++k) EXPECT_EQ(pair[k], referenceRound(in.x[k])) << "pair " << k;
  }
}

// Not a check of our code: says whether this compiler drops the plain round trip (GCC 12.2 -O2/-O3
// does), so a test log shows why roundToFloat is needed.
TEST(FloatRound, PlainCastProbe) {
  Trio t = inputs(1);
  plainLoop(t);
  int unrounded = 0;
  for (int k = 0; k < 3; ++k) unrounded += t.out[k] != referenceRound(t.x[k]);
  std::printf("plain static_cast<double>(static_cast<float>(x)) in a 3-element loop: %d of 3 %s\n",
              unrounded, unrounded ? "NOT rounded (compiler drops the round trip)" : "rounded");
  SUCCEED();
}

}  // namespace
}  // namespace rmpbench
