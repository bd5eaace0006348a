#pragma once
/// Internal to rmpb_policy: four float lanes with SSE2 (any x86-64), the lane operations the ray
/// kernels (ray_kernels.h) are written in. simd_v8.h has the same interface for AVX2; each
/// operation is the same IEEE operation in both, so the kernels give the same bits with either.
#include <emmintrin.h>

namespace rmpbench::detail {

/// Per 4-lane mask m: how many lanes below l are in m, and how many are in m.
struct alignas(16) V4PrefixTable {
  int prefix[16][4] = {};
  int count[16] = {};
  constexpr V4PrefixTable() {
    for (int m = 0; m < 16; ++m) {
      int c = 0;
      for (int l = 0; l < 4; ++l) {
        prefix[m][l] = c;
        c += (m >> l) & 1;
      }
      count[m] = c;
    }
  }
};
inline constexpr V4PrefixTable kV4Prefix{};  // built at compile time

struct V4 {
  using F = __m128;   ///< float lanes
  using I = __m128i;  ///< int32 lanes
  /// Double accumulators of four float lanes: lane j of a block adds into slot j.
  struct D {
    __m128d lo, hi;
  };
  /// Tracer: reload ray directions by index every step (SSE2 has no lane permute).
  static constexpr bool kKeepDirections = false;
  static constexpr int kWidth = 4;

  static F set1(float v) { return _mm_set1_ps(v); }
  static F zero() { return _mm_setzero_ps(); }
  static F load(const float* p) { return _mm_load_ps(p); }
  static I loadi(const int* p) { return _mm_load_si128(reinterpret_cast<const __m128i*>(p)); }
  static void store(float* p, F v) { _mm_store_ps(p, v); }
  static F add(F a, F b) { return _mm_add_ps(a, b); }
  static F sub(F a, F b) { return _mm_sub_ps(a, b); }
  static F mul(F a, F b) { return _mm_mul_ps(a, b); }
  static F div(F a, F b) { return _mm_div_ps(a, b); }
  static F min(F a, F b) { return _mm_min_ps(a, b); }  ///< a < b ? a : b
  static F max(F a, F b) { return _mm_max_ps(a, b); }  ///< a > b ? a : b
  static F and_(F a, F b) { return _mm_and_ps(a, b); }
  static F or_(F a, F b) { return _mm_or_ps(a, b); }
  static F andnot(F a, F b) { return _mm_andnot_ps(a, b); }  ///< ~a & b
  static F xor_(F a, F b) { return _mm_xor_ps(a, b); }
  static F lt(F a, F b) { return _mm_cmplt_ps(a, b); }
  static F le(F a, F b) { return _mm_cmple_ps(a, b); }
  static F gt(F a, F b) { return _mm_cmpgt_ps(a, b); }
  static F ge(F a, F b) { return _mm_cmpge_ps(a, b); }
  static F select(F m, F a, F b) { return _mm_or_ps(_mm_and_ps(m, a), _mm_andnot_ps(m, b)); }
  static int movemask(F m) { return _mm_movemask_ps(m); }
  static I truncToInt(F v) { return _mm_cvttps_epi32(v); }
  static I roundToInt(F v) { return _mm_cvtps_epi32(v); }  ///< nearest-even (FixedFpMode)
  static F toFloat(I v) { return _mm_cvtepi32_ps(v); }

  static I iset1(int v) { return _mm_set1_epi32(v); }
  static I iota(int base) { return _mm_setr_epi32(base, base + 1, base + 2, base + 3); }
  static I iadd(I a, I b) { return _mm_add_epi32(a, b); }
  static I igt(I a, I b) { return _mm_cmpgt_epi32(a, b); }
  /// Low 32 bits of a·b per lane (SSE2 has no pmulld: two 32×32→64 products of the even and the
  /// odd lanes, their low halves interleaved back).
  static I imul(I a, I b) {
    const __m128i even = _mm_mul_epu32(a, b);
    const __m128i odd = _mm_mul_epu32(_mm_srli_si128(a, 4), _mm_srli_si128(b, 4));
    return _mm_unpacklo_epi32(_mm_shuffle_epi32(even, _MM_SHUFFLE(0, 0, 2, 0)),
                              _mm_shuffle_epi32(odd, _MM_SHUFFLE(0, 0, 2, 0)));
  }
  static I iand(I a, I b) { return _mm_and_si128(a, b); }
  static I shl23(I a) { return _mm_slli_epi32(a, 23); }
  static F asF(I a) { return _mm_castsi128_ps(a); }
  static I asI(F a) { return _mm_castps_si128(a); }
  static I iselect(F m, I a, I b) { return asI(select(m, asF(a), asF(b))); }

  /// base[idx[l]] per lane.
  static F gather(const float* base, I idx) {
    alignas(16) int i[4];
    _mm_store_si128(reinterpret_cast<__m128i*>(i), idx);
    return _mm_setr_ps(base[i[0]], base[i[1]], base[i[2]], base[i[3]]);
  }
  /// base[perm[l]] per lane, 0 ≤ perm[l] < kWidth (a lane permutation of base[0..kWidth)).
  static F loadPermuted(const float* base, I perm) { return gather(base, perm); }
  /// Lanes below k set (0 ≤ k ≤ 4).
  static F firstLanes(int k) { return _mm_castsi128_ps(_mm_cmpgt_epi32(iset1(k), iota(0))); }
  /// Writes the lanes of `mask` (idx, d) to out_idx/out_d in lane order, returns how many; may
  /// write up to kWidth entries.
  static int compact(int* out_idx, float* out_d, I idx, F d, int mask) {
    alignas(16) int i[4];
    alignas(16) float v[4];
    _mm_store_si128(reinterpret_cast<__m128i*>(i), idx);
    _mm_store_ps(v, d);
    int n = 0;
    for (int l = 0; l < 4; ++l) {  // branch-free
      out_idx[n] = i[l];
      out_d[n] = v[l];
      n += (mask >> l) & 1;
    }
    return n;
  }
  /// Per lane l: how many lanes below l are in `mask`; *count = lanes in mask.
  static I prefix(int mask, int* count) {
    *count = kV4Prefix.count[mask];
    return _mm_load_si128(reinterpret_cast<const __m128i*>(kV4Prefix.prefix[mask]));
  }

  static D dzero() { return D{_mm_setzero_pd(), _mm_setzero_pd()}; }
  /// acc slot j += lane j. `live` (how many lanes of a V8/V16 block hold a hit) has no V4
  /// meaning: a V4 block is one lane quad.
  static void accAdd(D& acc, F v, int /*live*/) {
    acc.lo = _mm_add_pd(acc.lo, _mm_cvtps_pd(v));
    acc.hi = _mm_add_pd(acc.hi, _mm_cvtps_pd(_mm_movehl_ps(v, v)));
  }
  static void accSub(D& acc, F v, int /*live*/) {
    acc.lo = _mm_sub_pd(acc.lo, _mm_cvtps_pd(v));
    acc.hi = _mm_sub_pd(acc.hi, _mm_cvtps_pd(_mm_movehl_ps(v, v)));
  }
  static void accStore(double* out4, const D& acc) {
    _mm_storeu_pd(out4, acc.lo);
    _mm_storeu_pd(out4 + 2, acc.hi);
  }
};

}  // namespace rmpbench::detail
