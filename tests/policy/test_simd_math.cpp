// The ray kernels' own e^x and ln(1 + x) (lib/policy/src/simd_math.h, SSE2 build) against
// double-precision std::exp / std::log1p, in ulp of the float result. The AVX2 build runs the same
// operations; RayPolicySimd.Avx2EqualsSse2Bitwise checks that end to end.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "simd_v4.h"

#define RMPB_SIMD_FN
#include "simd_math.h"

using namespace rmpbench::detail;

namespace {

/// |y − exact| in units of the float spacing at exact.
double ulpError(float y, double exact) {
  const float e = static_cast<float>(exact);
  const double ulp = std::nextafter(std::fabs(e), INFINITY) - std::fabs(e);
  return std::fabs(static_cast<double>(y) - exact) / ulp;
}

template <class Fn>
std::vector<float> lanes4(const std::vector<float>& x, Fn fn) {
  std::vector<float> y(x.size());
  for (size_t i = 0; i + 4 <= x.size(); i += 4) _mm_storeu_ps(&y[i], fn(_mm_loadu_ps(&x[i])));
  return y;
}

std::vector<float> grid(double lo, double hi, int n) {
  std::vector<float> x(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) x[i] = static_cast<float>(lo + (hi - lo) * i / (n - 1));
  return x;
}

}  // namespace

TEST(SimdMath, ExpWithinTwoUlpOverTheNormalRange) {  // −87.33654: e^x = FLT_MIN
  std::vector<float> x = grid(-87.33654, 88.0, 1 << 20);
  for (float v : {0.f, -0.f, 1e-8f, -1e-8f, -1e-30f, 0.5f, -0.5f, -87.f, 88.f}) x.push_back(v);
  while (x.size() % 4) x.push_back(0.f);
  const std::vector<float> y = lanes4(x, [](__m128 v) { return expLanes<V4>(v); });
  double worst = 0;
  float worst_x = 0;
  for (size_t i = 0; i < x.size(); ++i) {
    const double err = ulpError(y[i], std::exp(static_cast<double>(x[i])));
    if (!(err <= worst)) worst = err, worst_x = x[i];  // a NaN result sticks
  }
  std::printf("expLanes: max error %.3f ulp (at x = %.9g)\n", worst, worst_x);
  EXPECT_LE(worst, 2.0);
}

TEST(SimdMath, ExpIsZeroBelowTheNormalFloats) {
  std::vector<float> x = {-87.4f, -88.f, -100.f, -1e30f};
  const std::vector<float> y = lanes4(x, [](__m128 v) { return expLanes<V4>(v); });
  for (float v : y) EXPECT_EQ(v, 0.f);
}

TEST(SimdMath, Log1pWithinTwoUlpOnZeroToOne) {
  std::vector<float> x = grid(0.0, 1.0, 1 << 20);
  for (float v : {1e-3f, 1e-6f, 1e-30f, 1.f}) x.push_back(v);
  while (x.size() % 4) x.push_back(0.5f);
  const std::vector<float> y = lanes4(x, [](__m128 v) { return log1pLanes<V4>(v); });
  double worst = 0;
  float worst_x = 0;
  for (size_t i = 1; i < x.size(); ++i) {  // x[0] = 0: exact 0, checked below
    const double err = ulpError(y[i], std::log1p(static_cast<double>(x[i])));
    if (!(err <= worst)) worst = err, worst_x = x[i];  // a NaN result sticks
  }
  std::printf("log1pLanes: max error %.3f ulp (at x = %.9g)\n", worst, worst_x);
  EXPECT_LE(worst, 2.0);
  EXPECT_EQ(y[0], 0.f);
}
