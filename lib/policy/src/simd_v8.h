#pragma once
/// Internal to rmpb_policy: eight float lanes with AVX2, the interface of simd_v4.h (see there).
/// Every function carries its own target attribute, so this header is safe in a baseline TU; call
/// into it only from code that runs after cpuHasAvx2().
#include <immintrin.h>

#include <cstdint>

#define RMPB_AVX2_FN __attribute__((target("avx2,popcnt")))
#define RMPB_V8 __attribute__((target("avx2,popcnt"), always_inline)) static inline

namespace rmpbench::detail {

/// Per 8-lane mask m, eight 4-bit fields: compact = the lane of the j-th set bit (j below the
/// popcount), prefix = the number of set bits below lane l.
struct V8Tables {
  uint32_t compact[256] = {};
  uint32_t prefix[256] = {};
  constexpr V8Tables() {
    for (uint32_t m = 0; m < 256; ++m) {
      uint32_t c = 0, p = 0, below = 0;
      for (uint32_t l = 0; l < 8; ++l) {
        p |= below << (4 * l);
        if ((m >> l) & 1) c |= l << (4 * below++);
      }
      compact[m] = c;
      prefix[m] = p;
    }
  }
};
inline constexpr V8Tables kV8Tables{};  // built at compile time

struct V8 {
  using F = __m256;
  using I = __m256i;
  using D = __m256d;  ///< slot j of lanes j and j + 4
  /// Tracer: directions stay in the lanes; a refill permutes the fresh ones into place.
  static constexpr bool kKeepDirections = true;
  static constexpr int kWidth = 8;

  RMPB_V8 F set1(float v) { return _mm256_set1_ps(v); }
  RMPB_V8 F zero() { return _mm256_setzero_ps(); }
  RMPB_V8 F load(const float* p) { return _mm256_load_ps(p); }
  RMPB_V8 I loadi(const int* p) { return _mm256_load_si256(reinterpret_cast<const __m256i*>(p)); }
  RMPB_V8 void store(float* p, F v) { _mm256_store_ps(p, v); }
  RMPB_V8 F add(F a, F b) { return _mm256_add_ps(a, b); }
  RMPB_V8 F sub(F a, F b) { return _mm256_sub_ps(a, b); }
  RMPB_V8 F mul(F a, F b) { return _mm256_mul_ps(a, b); }
  RMPB_V8 F div(F a, F b) { return _mm256_div_ps(a, b); }
  RMPB_V8 F min(F a, F b) { return _mm256_min_ps(a, b); }
  RMPB_V8 F max(F a, F b) { return _mm256_max_ps(a, b); }
  RMPB_V8 F and_(F a, F b) { return _mm256_and_ps(a, b); }
  RMPB_V8 F or_(F a, F b) { return _mm256_or_ps(a, b); }
  RMPB_V8 F andnot(F a, F b) { return _mm256_andnot_ps(a, b); }
  RMPB_V8 F xor_(F a, F b) { return _mm256_xor_ps(a, b); }
  RMPB_V8 F lt(F a, F b) { return _mm256_cmp_ps(a, b, _CMP_LT_OS); }
  RMPB_V8 F le(F a, F b) { return _mm256_cmp_ps(a, b, _CMP_LE_OS); }
  RMPB_V8 F gt(F a, F b) { return _mm256_cmp_ps(a, b, _CMP_GT_OS); }
  RMPB_V8 F ge(F a, F b) { return _mm256_cmp_ps(a, b, _CMP_GE_OS); }
  RMPB_V8 F select(F m, F a, F b) { return _mm256_blendv_ps(b, a, m); }
  RMPB_V8 int movemask(F m) { return _mm256_movemask_ps(m); }
  RMPB_V8 I truncToInt(F v) { return _mm256_cvttps_epi32(v); }
  RMPB_V8 I roundToInt(F v) { return _mm256_cvtps_epi32(v); }
  RMPB_V8 F toFloat(I v) { return _mm256_cvtepi32_ps(v); }

  RMPB_V8 I iset1(int v) { return _mm256_set1_epi32(v); }
  RMPB_V8 I iota(int b) {
    return _mm256_setr_epi32(b, b + 1, b + 2, b + 3, b + 4, b + 5, b + 6, b + 7);
  }
  RMPB_V8 I iadd(I a, I b) { return _mm256_add_epi32(a, b); }
  RMPB_V8 I igt(I a, I b) { return _mm256_cmpgt_epi32(a, b); }
  RMPB_V8 I imul(I a, I b) { return _mm256_mullo_epi32(a, b); }  ///< low 32 bits of a·b
  RMPB_V8 I iand(I a, I b) { return _mm256_and_si256(a, b); }
  RMPB_V8 I shl23(I a) { return _mm256_slli_epi32(a, 23); }
  RMPB_V8 F asF(I a) { return _mm256_castsi256_ps(a); }
  RMPB_V8 I asI(F a) { return _mm256_castps_si256(a); }
  RMPB_V8 I iselect(F m, I a, I b) { return asI(_mm256_blendv_ps(asF(b), asF(a), m)); }

  RMPB_V8 F gather(const float* base, I idx) { return _mm256_i32gather_ps(base, idx, 4); }
  RMPB_V8 F loadPermuted(const float* base, I perm) {
    return _mm256_permutevar8x32_ps(_mm256_loadu_ps(base), perm);
  }
  RMPB_V8 F firstLanes(int k) { return asF(_mm256_cmpgt_epi32(iset1(k), iota(0))); }
  RMPB_V8 int compact(int* out_idx, float* out_d, I idx, F d, int mask) {
    const I perm = nibbles(kV8Tables.compact[mask]);  // lanes of mask first, in lane order
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(out_idx),
                        _mm256_permutevar8x32_epi32(idx, perm));
    _mm256_storeu_ps(out_d, _mm256_permutevar8x32_ps(d, perm));
    return __builtin_popcount(static_cast<unsigned>(mask));
  }
  RMPB_V8 I prefix(int mask, int* count) {
    *count = __builtin_popcount(static_cast<unsigned>(mask));
    return nibbles(kV8Tables.prefix[mask]);
  }

  RMPB_V8 D dzero() { return _mm256_setzero_pd(); }
  /// acc slot j += lane j, then lane j + 4 where lanes 4–7 hold a hit (live > 4).
  RMPB_V8 void accAdd(D& acc, F v, int live) {
    acc = _mm256_add_pd(acc, _mm256_cvtps_pd(_mm256_castps256_ps128(v)));
    if (live > 4) acc = _mm256_add_pd(acc, _mm256_cvtps_pd(_mm256_extractf128_ps(v, 1)));
  }
  RMPB_V8 void accSub(D& acc, F v, int live) {
    acc = _mm256_sub_pd(acc, _mm256_cvtps_pd(_mm256_castps256_ps128(v)));
    if (live > 4) acc = _mm256_sub_pd(acc, _mm256_cvtps_pd(_mm256_extractf128_ps(v, 1)));
  }
  RMPB_V8 void accStore(double* out4, const D& acc) { _mm256_storeu_pd(out4, acc); }

 private:
  /// The eight 4-bit fields of `packed`, one per lane.
  RMPB_V8 I nibbles(uint32_t packed) {
    return _mm256_and_si256(_mm256_srlv_epi32(_mm256_set1_epi32(static_cast<int>(packed)),
                                              _mm256_setr_epi32(0, 4, 8, 12, 16, 20, 24, 28)),
                            _mm256_set1_epi32(15));
  }
};

}  // namespace rmpbench::detail
