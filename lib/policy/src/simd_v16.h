#pragma once
/// Internal to rmpb_policy: sixteen float lanes with AVX-512F, the part of simd_v4.h's interface
/// that HitTerms (ray_kernels.h) and simd_math.h use, for the AVX-512 build
/// (ray_simd_avx512.cpp). Comparisons give lane masks (M = __mmask16) instead of all-ones lanes;
/// and_/andnot/select with a mask give the same values as the all-ones forms (the lane, or +0).
/// Every float operation is the same IEEE operation as in V4 and V8, so HitTerms<V16> gives their
/// bits, provided the double sums keep the slot order (accAdd). Every function carries its own
/// target attribute; call into it only after cpuHasAvx512().
#include <immintrin.h>

#define RMPB_V16 __attribute__((target("avx512f,avx2,fma,popcnt"), always_inline)) static inline

namespace rmpbench::detail {

struct V16 {
  using F = __m512;
  using I = __m512i;
  using M = __mmask16;
  using D = __m256d;  ///< slot j of lanes j, j + 4, j + 8, j + 12, in that order
  static constexpr int kWidth = 16;

  RMPB_V16 F set1(float v) { return _mm512_set1_ps(v); }
  RMPB_V16 F zero() { return _mm512_setzero_ps(); }
  RMPB_V16 F load(const float* p) { return _mm512_load_ps(p); }
  RMPB_V16 I loadi(const int* p) { return _mm512_load_si512(p); }
  RMPB_V16 void store(float* p, F v) { _mm512_store_ps(p, v); }
  RMPB_V16 F add(F a, F b) { return _mm512_add_ps(a, b); }
  RMPB_V16 F sub(F a, F b) { return _mm512_sub_ps(a, b); }
  RMPB_V16 F mul(F a, F b) { return _mm512_mul_ps(a, b); }
  RMPB_V16 F div(F a, F b) { return _mm512_div_ps(a, b); }
  RMPB_V16 F min(F a, F b) { return _mm512_min_ps(a, b); }  ///< a < b ? a : b, as minps
  RMPB_V16 F max(F a, F b) { return _mm512_max_ps(a, b); }  ///< a > b ? a : b, as maxps
  RMPB_V16 F xor_(F a, F b) {
    return _mm512_castsi512_ps(_mm512_xor_si512(_mm512_castps_si512(a), _mm512_castps_si512(b)));
  }
  RMPB_V16 F and_(M m, F v) { return _mm512_maskz_mov_ps(m, v); }     ///< v where m, else +0
  RMPB_V16 F andnot(M m, F v) { return _mm512_maskz_mov_ps(~m, v); }  ///< +0 where m, else v
  RMPB_V16 F select(M m, F a, F b) { return _mm512_mask_blend_ps(m, b, a); }  ///< m ? a : b
  RMPB_V16 M lt(F a, F b) { return _mm512_cmp_ps_mask(a, b, _CMP_LT_OS); }
  RMPB_V16 M le(F a, F b) { return _mm512_cmp_ps_mask(a, b, _CMP_LE_OS); }
  RMPB_V16 M gt(F a, F b) { return _mm512_cmp_ps_mask(a, b, _CMP_GT_OS); }
  RMPB_V16 M ge(F a, F b) { return _mm512_cmp_ps_mask(a, b, _CMP_GE_OS); }
  RMPB_V16 I roundToInt(F v) { return _mm512_cvtps_epi32(v); }  ///< MXCSR: nearest-even
  RMPB_V16 F toFloat(I v) { return _mm512_cvtepi32_ps(v); }
  RMPB_V16 I iset1(int v) { return _mm512_set1_epi32(v); }
  RMPB_V16 I iadd(I a, I b) { return _mm512_add_epi32(a, b); }
  RMPB_V16 I shl23(I a) { return _mm512_slli_epi32(a, 23); }
  RMPB_V16 F asF(I a) { return _mm512_castsi512_ps(a); }
  RMPB_V16 F gather(const float* base, I idx) { return _mm512_i32gather_ps(idx, base, 4); }
  /// Lanes below k (0 ≤ k ≤ 16).
  RMPB_V16 M firstLanes(int k) { return k >= 16 ? M(0xFFFF) : M((1u << k) - 1u); }

  RMPB_V16 D dzero() { return _mm256_setzero_pd(); }
  /// acc slot j += lane j, then lane j + 4, j + 8, j + 12: the lane quads in order, a quad only
  /// where it holds a hit (live = hits in this vector, ≥ 1), as V8 adds its upper quad.
  RMPB_V16 void accAdd(D& acc, F v, int live) {
    const __m512d lo = _mm512_cvtps_pd(_mm512_castps512_ps256(v));
    acc = _mm256_add_pd(acc, _mm512_castpd512_pd256(lo));
    if (live > 4) acc = _mm256_add_pd(acc, _mm512_extractf64x4_pd(lo, 1));
    if (live > 8) {
      const __m512d hi = _mm512_cvtps_pd(
          _mm256_castpd_ps(_mm512_extractf64x4_pd(_mm512_castps_pd(v), 1)));  // lanes 8–15
      acc = _mm256_add_pd(acc, _mm512_castpd512_pd256(hi));
      if (live > 12) acc = _mm256_add_pd(acc, _mm512_extractf64x4_pd(hi, 1));
    }
  }
  RMPB_V16 void accSub(D& acc, F v, int live) {
    const __m512d lo = _mm512_cvtps_pd(_mm512_castps512_ps256(v));
    acc = _mm256_sub_pd(acc, _mm512_castpd512_pd256(lo));
    if (live > 4) acc = _mm256_sub_pd(acc, _mm512_extractf64x4_pd(lo, 1));
    if (live > 8) {
      const __m512d hi =
          _mm512_cvtps_pd(_mm256_castpd_ps(_mm512_extractf64x4_pd(_mm512_castps_pd(v), 1)));
      acc = _mm256_sub_pd(acc, _mm512_castpd512_pd256(hi));
      if (live > 12) acc = _mm256_sub_pd(acc, _mm512_extractf64x4_pd(hi, 1));
    }
  }
  RMPB_V16 void accStore(double* out4, const D& acc) { _mm256_storeu_pd(out4, acc); }
};

}  // namespace rmpbench::detail
