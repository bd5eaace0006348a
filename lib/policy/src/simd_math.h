#pragma once
/// Internal to rmpb_policy: e^x and ln(1 + x) on float lanes (V = V4 or V8) for the ray policy.
/// Plain IEEE operations in a fixed order, no FMA and no library call: the same bits with V4 and
/// V8 and on every x86-64, whatever the C library. tests/policy measures
/// the error against double-precision std::exp/std::log1p. The including file defines
/// RMPB_SIMD_FN (empty, or the AVX2 target attribute).

namespace rmpbench::detail {
namespace {

/// e^x: ≤ 2 ulp for −87.3 ≤ x ≤ 88; 0 below −87.3 (e^x under the normal floats); x > 88 clamps.
template <class V>
RMPB_SIMD_FN inline __attribute__((always_inline)) typename V::F expLanes(typename V::F x) {
  const typename V::F lo = V::set1(-87.33654f);
  const auto underflow = V::lt(x, lo);  // a lane mask (V16) or all-ones lanes
  x = V::min(V::max(x, lo), V::set1(88.f));
  // x = n·ln2 + r, |r| ≤ ln2/2, with ln2 in two parts (C1 has 9 significant bits: n·C1 is exact).
  const typename V::I n = V::roundToInt(V::mul(x, V::set1(1.44269504088896341f)));
  const typename V::F fn = V::toFloat(n);
  typename V::F r = V::sub(x, V::mul(fn, V::set1(0.693359375f)));
  r = V::sub(r, V::mul(fn, V::set1(-2.12194440e-4f)));
  // e^r = 1 + r + r²·p(r), p the minimax polynomial of Cephes' expf.
  typename V::F p = V::set1(1.9875691500e-4f);
  p = V::add(V::mul(p, r), V::set1(1.3981999507e-3f));
  p = V::add(V::mul(p, r), V::set1(8.3334519073e-3f));
  p = V::add(V::mul(p, r), V::set1(4.1665795894e-2f));
  p = V::add(V::mul(p, r), V::set1(1.6666665459e-1f));
  p = V::add(V::mul(p, r), V::set1(5.0000001201e-1f));
  const typename V::F y = V::add(V::add(V::mul(V::mul(p, r), r), r), V::set1(1.f));
  // · 2^n: −126 ≤ n ≤ 127 after the clamp, a normal float.
  const typename V::F scale = V::asF(V::shl23(V::iadd(n, V::iset1(127))));
  return V::andnot(underflow, V::mul(y, scale));
}

/// ln(1 + x) for 0 ≤ x ≤ 1 (softNormH's e): 2·atanh(s), s = x / (2 + x) ≤ 1/3, by its series to
/// s¹⁵ (truncation below 2e-9 relative). ≤ 2 ulp on [0, 1].
template <class V>
RMPB_SIMD_FN inline __attribute__((always_inline)) typename V::F log1pLanes(typename V::F x) {
  const typename V::F s = V::div(x, V::add(V::set1(2.f), x));
  const typename V::F z = V::mul(s, s);
  typename V::F p = V::set1(1.f / 15.f);
  p = V::add(V::mul(p, z), V::set1(1.f / 13.f));
  p = V::add(V::mul(p, z), V::set1(1.f / 11.f));
  p = V::add(V::mul(p, z), V::set1(1.f / 9.f));
  p = V::add(V::mul(p, z), V::set1(1.f / 7.f));
  p = V::add(V::mul(p, z), V::set1(1.f / 5.f));
  p = V::add(V::mul(p, z), V::set1(1.f / 3.f));
  // 2s·(1 + z·p) with 2s = x − x·s: x is exact, so the rounding of s enters only through x·s.
  const typename V::F two_s = V::sub(x, V::mul(x, s));
  return V::add(two_s, V::mul(two_s, V::mul(z, p)));
}

}  // namespace
}  // namespace rmpbench::detail
