// The AVX-512 build of the ray policy (docs/method.md §4, "CPU implementation"), the result bits
// of the SSE2 and AVX2 builds (ray_kernels.h): those trace kRays rays in flight and append each
// finished ray's hit to the hit buffer in (round, lane) order; the bits of the sums are fixed by
// that order (slot = position in the buffer flush mod 4) and by the flush points. Two loops:
// - fused (rays up to kFusedMaxRayVoxels long): that schedule itself in one or two zmm vectors
//   (lanes 0–15, 16–23), mask registers instead of blends, compress for the hits, expand for
//   the refill;
// - trace + replay (longer rays, for which the fused loop is bound by each ray's step latency):
//   a ray's own result, its step count k and its hit distance, does not depend on when it is
//   traced, so
//   1. trace: 3 zmm vectors of 16 lanes, each lane refilled with the next ray when its ray ends
//      (expand), the finished rays listed (compress) and then stored per ray, with the float
//      operations of sphereTraceStep() in the order of ray_kernels.h's Tracer;
//   2. replay: the kRays-lane schedule is rerun from the step counts alone (integers: each
//      lane's finishing round), which gives the hit buffer the same entries in the same order
//      and flushes it at the same rounds.
// Both sum with ray_kernels.h's HitTerms on 16 lanes (simd_v16.h): the same float operations,
// the lane quads added to the 4 double slots in buffer order. Rays are traced in windows of
// kWindow ahead of the replay (no allocation). Trilinear lookups, grids above kMaxSimdVoxels and
// step budgets the replay's int32 rounds cannot hold take the AVX2 build (evaluateRays<V8>). The
// functions carry the AVX-512 target and run only after cpuHasAvx512().
#include <immintrin.h>

#include <atomic>
#include <cstring>

// GCC 12's AVX-512 intrinsics pass _mm512_undefined_*() as the unused merge source, which
// -Wmaybe-uninitialized reports at every call site (a false positive: the full-width forms write
// every lane); the window buffers are written by ensureAhead before any read, which it cannot see.
// GCC only: clang has no -Wmaybe-uninitialized ("unknown warning group" in the fuzz build).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#pragma GCC diagnostic ignored "-Wuninitialized"

#include "ray_simd.h"
#include "simd_v16.h"
#include "simd_v8.h"

#define RMPB_AVX512_FN __attribute__((target("avx512f,avx2,fma,popcnt,bmi,bmi2")))
#define RMPB_SIMD_FN RMPB_AVX512_FN
#include "ray_kernels.h"

namespace rmpbench::detail {
namespace {

constexpr int kDeadSteps = 1 << 30;  ///< step count of a ray index ≥ n: its lane never finishes
constexpr int kWindow = 1024;        ///< rays traced per window
constexpr int kTraceGroups = 3;      ///< zmm vectors of 16 rays traced at once
/// Window buffers: up to kMaxRaysInFlight rays kept from the last window, kWindow traced, one
/// vector of overshoot and the padding the replay's expand-loads may read past n.
constexpr int kWindowBuf = kMaxRaysInFlight + kWindow + 16 + 2 * kMaxRaysInFlight + 16;

/// Phase 1: the tracing constants of a job (zmm broadcasts).
struct Trace16 {
  const float *ux, *uy, *uz;
  const float* data;
  int n, max_steps;
  __m512 ox, oy, oz, s, zero, nxf, nyf, nzf, stride_i, stride_j, eps, min_step, max_len, radius;
  __m512 minus_one, t0;
  __m512i nyi, nzi, one_i, last_call, radius_bits;

  RMPB_AVX512_FN explicit Trace16(const RayJob& j)
      : ux(j.ux),
        uy(j.uy),
        uz(j.uz),
        data(j.data),
        n(j.n),
        max_steps(j.max_steps),
        ox(_mm512_set1_ps(j.ox)),
        oy(_mm512_set1_ps(j.oy)),
        oz(_mm512_set1_ps(j.oz)),
        s(_mm512_set1_ps(j.inv_voxel_size)),
        zero(_mm512_setzero_ps()),
        nxf(_mm512_set1_ps(static_cast<float>(j.nx))),
        nyf(_mm512_set1_ps(static_cast<float>(j.ny))),
        nzf(_mm512_set1_ps(static_cast<float>(j.nz))),
        stride_i(_mm512_set1_ps(static_cast<float>(j.ny * j.nz))),
        stride_j(_mm512_set1_ps(static_cast<float>(j.nz))),
        eps(_mm512_set1_ps(j.surface_eps_m)),
        min_step(_mm512_set1_ps(j.min_step_m)),
        max_len(_mm512_set1_ps(j.max_length_m)),
        radius(_mm512_set1_ps(j.policy.radius_m)),
        minus_one(_mm512_set1_ps(-1.f)),
        t0(_mm512_set1_ps(j.t0_m)),
        nyi(_mm512_set1_epi32(j.ny)),
        nzi(_mm512_set1_epi32(j.nz)),
        one_i(_mm512_set1_epi32(1)),
        last_call(_mm512_set1_epi32(j.max_steps - 1)),
        radius_bits(_mm512_castps_si512(radius)) {}
};

/// Up to 16 rays in flight in one vector; a lane whose ray ends takes the next ray of the window.
struct Lanes16 {
  __m512 t, dx, dy, dz;  ///< ray parameter (metres), direction in voxels per metre
  __m512i ray, call;     ///< ray offset in the window; the number of the lane's next step call
  __mmask16 active;
};

/// Tracer::step() of ray_kernels.h for the active lanes of l: the same float operations on the
/// same operands (grid point, bounds test, voxel index, lookup, next parameter, the three ways
/// to finish, the result), masks instead of blends. Returns the lanes whose ray ended, with
/// *out = its hit distance, or −1 where it does not hit within the radius.
template <Lookup kLookup>
RMPB_AVX512_FN inline __attribute__((always_inline)) __mmask16 step16(
    const Trace16& c, Lanes16& l, __m512* out, __mmask16* hit_out = nullptr) {
  const __mmask16 a = l.active;
  const __m512 gx = _mm512_add_ps(c.ox, _mm512_mul_ps(l.t, l.dx));
  const __m512 gy = _mm512_add_ps(c.oy, _mm512_mul_ps(l.t, l.dy));
  const __m512 gz = _mm512_add_ps(c.oz, _mm512_mul_ps(l.t, l.dz));
  __mmask16 in = _mm512_mask_cmp_ps_mask(a, gx, c.zero, _CMP_GE_OS);
  in = _mm512_mask_cmp_ps_mask(in, gy, c.zero, _CMP_GE_OS);
  in = _mm512_mask_cmp_ps_mask(in, gz, c.zero, _CMP_GE_OS);
  in = _mm512_mask_cmp_ps_mask(in, gx, c.nxf, _CMP_LT_OS);
  in = _mm512_mask_cmp_ps_mask(in, gy, c.nyf, _CMP_LT_OS);
  in = _mm512_mask_cmp_ps_mask(in, gz, c.nzf, _CMP_LT_OS);
  __m512i idx;
  if constexpr (kLookup == Lookup::IntIndex) {  // (i·ny + j)·nz + k < 2^31 in int32
    idx = _mm512_add_epi32(
        _mm512_mullo_epi32(_mm512_add_epi32(_mm512_mullo_epi32(_mm512_cvttps_epi32(gx), c.nyi),
                                            _mm512_cvttps_epi32(gy)),
                           c.nzi),
        _mm512_cvttps_epi32(gz));
  } else {  // i·ny·nz + (j·nz + k): exact integers below 2^24, so fused = unfused, any order
    const __m512 fi = _mm512_cvtepi32_ps(_mm512_cvttps_epi32(gx));
    const __m512 fj = _mm512_cvtepi32_ps(_mm512_cvttps_epi32(gy));
    const __m512 fk = _mm512_cvtepi32_ps(_mm512_cvttps_epi32(gz));
    idx = _mm512_cvttps_epi32(_mm512_fmadd_ps(fi, c.stride_i, _mm512_fmadd_ps(fj, c.stride_j, fk)));
  }
  const __m512 val = _mm512_mask_i32gather_ps(c.zero, in, idx, c.data, 4);  // lanes in only
  const __mmask16 at_t = _kor_mask16(_kandn_mask16(in, a),  // left the map or on a surface
                                     _mm512_mask_cmp_ps_mask(in, val, c.eps, _CMP_LT_OS));
  const __m512 nt = _mm512_add_ps(l.t, _mm512_max_ps(val, c.min_step));
  const __mmask16 miss = _mm512_mask_cmp_ps_mask(a, nt, c.max_len, _CMP_GE_OS);
  const __mmask16 out_of_steps = _mm512_mask_cmpge_epi32_mask(a, l.call, c.last_call);
  const __mmask16 done = _kor_mask16(_kor_mask16(at_t, miss), out_of_steps);  // all within a
  __m512 res = _mm512_mask_mov_ps(nt, miss, c.minus_one);
  res = _mm512_mask_mov_ps(res, at_t, l.t);
  // A hit: 0 ≤ res < radius. res is t > 0, nt > 0 or −1, so the float bits compare as unsigned.
  const __mmask16 hit = _mm512_mask_cmplt_epu32_mask(done, _mm512_castps_si512(res), c.radius_bits);
  *out = _mm512_mask_mov_ps(c.minus_one, hit, res);
  if (hit_out) *hit_out = hit;
  l.t = nt;
  l.call = _mm512_add_epi32(l.call, c.one_i);
  l.active = _kandn_mask16(done, a);
  return done;
}

/// Traces rays first .. first + count − 1 (1 ≤ count ≤ kWindow): ray first + i's step count
/// (the number of step calls after the shared first step, the last one included) to k_out[i]
/// and its hit distance (−1: none) to d_out[i]. kTraceGroups vectors in flight; a finished lane
/// takes the next ray (expand), the finished rays go to lists (compress) that are then scattered.
template <Lookup kLookup>
RMPB_AVX512_FN void traceWindow(const Trace16& c, int first, int count, int* k_out, float* d_out) {
  alignas(64) int fin_ray[kWindow + 16];
  alignas(64) int fin_k[kWindow + 16];
  alignas(64) float fin_d[kWindow + 16];
  // The window's directions in voxels per metre (GridRay's dir · inv_voxel_size), once per ray.
  alignas(64) float dx[kWindow + 16], dy[kWindow + 16], dz[kWindow + 16];
  for (int i = 0; i < count; i += 16) {
    _mm512_store_ps(dx + i, _mm512_mul_ps(_mm512_loadu_ps(c.ux + first + i), c.s));
    _mm512_store_ps(dy + i, _mm512_mul_ps(_mm512_loadu_ps(c.uy + first + i), c.s));
    _mm512_store_ps(dz + i, _mm512_mul_ps(_mm512_loadu_ps(c.uz + first + i), c.s));
  }
  const __m512i iota = _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
  int next = 0, num_fin = 0;
  Lanes16 l[kTraceGroups];
  for (int g = 0; g < kTraceGroups; ++g) {
    const int take = count - next < 16 ? (count - next > 0 ? count - next : 0) : 16;
    const __mmask16 m = take == 16 ? __mmask16(0xFFFF) : __mmask16((1u << take) - 1u);
    l[g].t = c.t0;
    l[g].dx = _mm512_maskz_loadu_ps(m, dx + next);
    l[g].dy = _mm512_maskz_loadu_ps(m, dy + next);
    l[g].dz = _mm512_maskz_loadu_ps(m, dz + next);
    l[g].ray = _mm512_add_epi32(_mm512_set1_epi32(next), iota);
    l[g].call = c.one_i;
    l[g].active = m;
    next += take;
  }
  for (;;) {
    int any = 0;
#pragma GCC unroll 4
    for (int g = 0; g < kTraceGroups; ++g) {
      if (l[g].active == 0) continue;
      __m512 out;
      const __m512i call = l[g].call;
      const __mmask16 done = step16<kLookup>(c, l[g], &out);
      _mm512_storeu_si512(fin_ray + num_fin, _mm512_maskz_compress_epi32(done, l[g].ray));
      _mm512_storeu_si512(fin_k + num_fin, _mm512_maskz_compress_epi32(done, call));
      _mm512_storeu_ps(fin_d + num_fin, _mm512_maskz_compress_ps(done, out));
      const int ended = __builtin_popcount(done);
      num_fin += ended;
      const int take = ended < count - next ? ended : count - next;
      const __mmask16 fresh =
          take == ended ? done : __mmask16(_pdep_u32((1u << take) - 1u, done));  // the first
      l[g].ray = _mm512_mask_expand_epi32(l[g].ray, fresh,
                                          _mm512_add_epi32(_mm512_set1_epi32(next), iota));
      l[g].dx = _mm512_mask_expandloadu_ps(l[g].dx, fresh, dx + next);
      l[g].dy = _mm512_mask_expandloadu_ps(l[g].dy, fresh, dy + next);
      l[g].dz = _mm512_mask_expandloadu_ps(l[g].dz, fresh, dz + next);
      l[g].t = _mm512_mask_mov_ps(l[g].t, fresh, c.t0);
      l[g].call = _mm512_mask_mov_epi32(l[g].call, fresh, c.one_i);
      l[g].active = _kor_mask16(l[g].active, fresh);
      next += take;
      any |= l[g].active;
    }
    if (any == 0) break;
  }
  for (int i = 0; i < num_fin; ++i) {
    k_out[fin_ray[i]] = fin_k[i];
    d_out[fin_ray[i]] = fin_d[i];
  }
}

/// The rays ahead of the replay: their step counts k[i] and hit distances d[i] for ray indices
/// base + i, traced kWindow at a time.
template <Lookup kLookup>
struct TraceWindow {
  const Trace16& tc;
  int base = 0;    ///< ray index of k[0] and d[0]
  int traced = 0;  ///< rays 0 .. traced − 1 are traced
  bool padded = false;
  alignas(64) int k[kWindowBuf];
  alignas(64) float d[kWindowBuf];

  RMPB_AVX512_FN explicit TraceWindow(const Trace16& c) : tc(c) {}

  /// Makes rays next .. next + ahead − 1 available (ahead ≤ kMaxRaysInFlight); past n, entries
  /// of dead rays (kDeadSteps, −1).
  RMPB_AVX512_FN void ensureAhead(int next, int ahead) {
    const int n = tc.n;
    if (traced < n && traced - next < ahead) {
      const int keep = traced - next;
      std::memmove(k, k + (next - base), sizeof(int) * static_cast<size_t>(keep));
      std::memmove(d, d + (next - base), sizeof(float) * static_cast<size_t>(keep));
      base = next;
      const int more = n - traced < kWindow ? n - traced : kWindow;
      traceWindow<kLookup>(tc, traced, more, k + keep, d + keep);
      traced += more;
    }
    if (traced == n && !padded) {
      for (int i = n - base; i < n - base + kMaxRaysInFlight; ++i) {
        k[i] = kDeadSteps;
        d[i] = -1.f;
      }
      padded = true;
    }
  }
};

/// One lane group of the replay in one round: the lanes in `f` finish — their hits (d ≥ 0) go to
/// the buffer in lane order — and take rays next, next + 1, … in lane order (step counts and
/// distances from k_next / d_next), each ending its own step count after round `rv`. Returns the
/// number of lanes that finished.
RMPB_AVX512_FN inline __attribute__((always_inline)) int retireAndRefill(
    __mmask16 f, __m512i rv, const int* k_next, const float* d_next, int next, __m512i iota,
    __m512& d, __m512i& idx, __m512i& end, int* hit_idx, float* hit_d, int& num_hits) {
  const __mmask16 h = _mm512_mask_cmp_ps_mask(f, d, _mm512_setzero_ps(), _CMP_GE_OS);
  _mm512_storeu_si512(hit_idx + num_hits, _mm512_maskz_compress_epi32(h, idx));
  _mm512_storeu_ps(hit_d + num_hits, _mm512_maskz_compress_ps(h, d));
  num_hits += __builtin_popcount(h);
  end = _mm512_mask_add_epi32(end, f, _mm512_maskz_expandloadu_epi32(f, k_next), rv);
  d = _mm512_mask_expandloadu_ps(d, f, d_next);
  idx = _mm512_mask_expand_epi32(idx, f, _mm512_add_epi32(_mm512_set1_epi32(next), iota));
  return __builtin_popcount(f);
}

/// Sums the `count` buffered hits in buffer order (traceAndSum's flush, shared by both loops
/// below), adds them to `total` and empties the buffer.
RMPB_AVX512_FN inline void flushHits(HitTerms<V16>& terms, int* hit_idx, float* hit_d, int& count,
                                     int& total) {
  total += count;
  terms.run(hit_idx, hit_d, count);
  count = 0;
}

/// Phase 2 and 3: the kRays-lane schedule of ray_kernels.h's traceAndSum replayed from the step
/// counts, its hit buffer summed by HitTerms<V16>. Lanes 0–15 in one vector (a), 16–23 in another
/// (b, kRays = 24 only). A lane holds a ray index, its hit distance and the round in which it
/// finishes; a ray taken at the end of round R with k steps finishes in round R + k (the first
/// rays: R = −1). In each round the finishing lanes' hits go to the buffer in lane order (a, then
/// b: compress), and the same lanes take the next rays in lane order (expand).
template <int kRays, Lookup kLookup>
RMPB_AVX512_FN int replayAndSum(const RayJob& job, RmpSum* sum) {
  static_assert(kRays == 8 || kRays == 16 || kRays == 24, "the schedules of traceAndSum");
  const Trace16 tc(job);
  HitTerms<V16> terms(job);
  alignas(64) int hit_idx[kHitCap + 16];  // whole-vector stores past the entries
  alignas(64) float hit_d[kHitCap + 16];
  const int n = job.n;
  TraceWindow<kLookup> w(tc);
  w.ensureAhead(0, kRays);
  const int* kbuf = w.k;
  const float* dbuf = w.d;
  constexpr __mmask16 kMaskA = kRays >= 16 ? 0xFFFF : 0x00FF;
  constexpr __mmask16 kMaskB = kRays == 24 ? 0x00FF : 0x0000;
  const __m512i iota = _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
  const __m512i dead = _mm512_set1_epi32(kDeadSteps);
  const __m512i minus1 = _mm512_set1_epi32(-1);
  // Round −1: lanes 0 .. kRays − 1 take rays 0 .. kRays − 1.
  __m512i idx_a = iota, idx_b = _mm512_add_epi32(iota, _mm512_set1_epi32(16));
  __m512i end_a =
      _mm512_mask_add_epi32(dead, kMaskA, _mm512_maskz_loadu_epi32(kMaskA, kbuf), minus1);
  __m512i end_b =
      _mm512_mask_add_epi32(dead, kMaskB, _mm512_maskz_loadu_epi32(kMaskB, kbuf + 16), minus1);
  __m512 d_a = _mm512_maskz_loadu_ps(kMaskA, dbuf), d_b = _mm512_maskz_loadu_ps(kMaskB, dbuf + 16);
  int next = kRays, finished = 0, num_hits = 0, total = 0;
  for (int round = 0; finished < n; ++round) {
    const __m512i rv = _mm512_set1_epi32(round);
    const __mmask16 fa = _mm512_cmpeq_epi32_mask(end_a, rv);
    const __mmask16 fb = kRays == 24 ? _mm512_cmpeq_epi32_mask(end_b, rv) : __mmask16(0);
    if ((fa | fb) == 0) continue;
    w.ensureAhead(next, kRays);
    // lanes 0–15, then 16–23: hits and refills in lane order, as in the schedule
    const int ca = retireAndRefill(fa, rv, kbuf + (next - w.base), dbuf + (next - w.base), next,
                                   iota, d_a, idx_a, end_a, hit_idx, hit_d, num_hits);
    next += ca;
    finished += ca;
    if constexpr (kRays == 24) {
      const int cb = retireAndRefill(fb, rv, kbuf + (next - w.base), dbuf + (next - w.base), next,
                                     iota, d_b, idx_b, end_b, hit_idx, hit_d, num_hits);
      next += cb;
      finished += cb;
    }
    if (num_hits > kHitFlushAt) flushHits(terms, hit_idx, hit_d, num_hits, total);
  }
  flushHits(terms, hit_idx, hit_d, num_hits, total);
  terms.finish(sum);
  return total;
}

/// One step of the fused schedule for lanes l (lane numbers base .. base + 15): the hits go to
/// the buffer in lane order, the finished lanes take rays next, next + 1, … in lane order.
template <Lookup kLookup>
RMPB_AVX512_FN inline __attribute__((always_inline)) void fusedStep(const Trace16& c, Lanes16& l,
                                                                    int& next, int& num_hits,
                                                                    int* hit_idx, float* hit_d,
                                                                    __m512i iota) {
  __m512 out;
  __mmask16 hit;
  const __mmask16 done = step16<kLookup>(c, l, &out, &hit);
  _mm512_storeu_si512(hit_idx + num_hits, _mm512_maskz_compress_epi32(hit, l.ray));
  _mm512_storeu_ps(hit_d + num_hits, _mm512_maskz_compress_ps(hit, out));
  num_hits += __builtin_popcount(hit);
  const int ended = __builtin_popcount(done);
  const int left = c.n - next > 0 ? c.n - next : 0;
  const int take = ended < left ? ended : left;
  const __mmask16 fresh =
      take == ended ? done : __mmask16(_pdep_u32((1u << take) - 1u, done));  // rays below n
  l.ray = _mm512_mask_expand_epi32(l.ray, done, _mm512_add_epi32(_mm512_set1_epi32(next), iota));
  l.dx = _mm512_mask_mul_ps(l.dx, fresh, _mm512_maskz_expandloadu_ps(fresh, c.ux + next), c.s);
  l.dy = _mm512_mask_mul_ps(l.dy, fresh, _mm512_maskz_expandloadu_ps(fresh, c.uy + next), c.s);
  l.dz = _mm512_mask_mul_ps(l.dz, fresh, _mm512_maskz_expandloadu_ps(fresh, c.uz + next), c.s);
  l.t = _mm512_mask_mov_ps(l.t, fresh, c.t0);
  l.call = _mm512_mask_mov_epi32(l.call, fresh, c.one_i);
  l.active = _kor_mask16(l.active, fresh);
  next += ended;
}

/// traceAndSum of ray_kernels.h with kRays lanes in one or two zmm vectors (lanes 0–15, 16–23).
template <int kRays, Lookup kLookup>
RMPB_AVX512_FN int fusedAndSum(const RayJob& job, RmpSum* sum) {
  const Trace16 c(job);
  HitTerms<V16> terms(job);
  alignas(64) int hit_idx[kHitCap + 16];
  alignas(64) float hit_d[kHitCap + 16];
  const __m512i iota = _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
  const int n = job.n;
  auto lanesBelow = [](int k) {
    return k >= 16 ? __mmask16(0xFFFF) : k <= 0 ? __mmask16(0) : __mmask16((1u << k) - 1u);
  };
  Lanes16 a, b;
  a.active = __mmask16(lanesBelow(kRays) & lanesBelow(n));
  b.active = __mmask16(lanesBelow(kRays - 16) & lanesBelow(n - 16));
  a.ray = iota;
  b.ray = _mm512_add_epi32(iota, _mm512_set1_epi32(16));
  a.dx = _mm512_mul_ps(_mm512_maskz_loadu_ps(a.active, c.ux), c.s);
  a.dy = _mm512_mul_ps(_mm512_maskz_loadu_ps(a.active, c.uy), c.s);
  a.dz = _mm512_mul_ps(_mm512_maskz_loadu_ps(a.active, c.uz), c.s);
  b.dx = _mm512_mul_ps(_mm512_maskz_loadu_ps(b.active, c.ux + 16), c.s);
  b.dy = _mm512_mul_ps(_mm512_maskz_loadu_ps(b.active, c.uy + 16), c.s);
  b.dz = _mm512_mul_ps(_mm512_maskz_loadu_ps(b.active, c.uz + 16), c.s);
  a.t = b.t = c.t0;
  a.call = b.call = c.one_i;
  int next = kRays, num_hits = 0, total = 0;
  while ((a.active | b.active) != 0) {
    if (a.active) fusedStep<kLookup>(c, a, next, num_hits, hit_idx, hit_d, iota);
    if (kRays == 24 && b.active) fusedStep<kLookup>(c, b, next, num_hits, hit_idx, hit_d, iota);
    if (num_hits > kHitFlushAt) flushHits(terms, hit_idx, hit_d, num_hits, total);
  }
  flushHits(terms, hit_idx, hit_d, num_hits, total);
  terms.finish(sum);
  return total;
}

template <Lookup kLookup>
RMPB_AVX512_FN int fusedWith(const RayJob& job, RmpSum* sum) {
  if (job.n <= 8) return fusedAndSum<8, kLookup>(job, sum);
  if (job.n <= 16) return fusedAndSum<16, kLookup>(job, sum);
  return fusedAndSum<kMaxRaysInFlight, kLookup>(job, sum);
}

template <Lookup kLookup>
RMPB_AVX512_FN int replayWith(const RayJob& job, RmpSum* sum) {
  if (job.n <= 8) return replayAndSum<8, kLookup>(job, sum);
  if (job.n <= 16) return replayAndSum<16, kLookup>(job, sum);
  return replayAndSum<kMaxRaysInFlight, kLookup>(job, sum);
}

std::atomic<Avx512Schedule> g_avx512_schedule{Avx512Schedule::Auto};

/// Rays up to this many voxels long take the fused loop [ours: measured on the project's VM,
/// 4096 rays: fused 6 % faster at 12 voxels (0.2 m), the replay 11 % faster at 48 (0.05 m)].
constexpr float kFusedMaxRayVoxels = 24.f;

}  // namespace

void setAvx512Schedule(Avx512Schedule s) { g_avx512_schedule.store(s); }

RMPB_AVX512_FN int evaluateAvx512(const RayJob& job, RmpSum* sum) {
  static_assert(kMaxRaysInFlight == 24, "the replay holds 24 lanes in two vectors");
  const long long voxels = static_cast<long long>(job.nx) * job.ny * job.nz;
  // The replay's rounds stay below kDeadSteps: at most (n / 8 + 1) · max_steps of them.
  const bool rounds_fit = (static_cast<long long>(job.n) / 8 + 2) * job.max_steps < kDeadSteps / 2;
  // The hit test compares float bits as unsigned (step16), which needs radius_m > 0.
  if (job.trilinear || !rounds_fit || !(job.policy.radius_m > 0.f))
    return evaluateRays<V8>(job, sum);
  // Short rays (at most kFusedMaxRayVoxels voxels long): the fused loop; longer rays, whose
  // 24-lane loop is bound by the per-ray latency chain: trace apart and replay. Same bits.
  const Avx512Schedule forced = g_avx512_schedule.load(std::memory_order_relaxed);
  const bool fused = forced == Avx512Schedule::Auto
                         ? job.max_length_m * job.inv_voxel_size <= kFusedMaxRayVoxels
                         : forced == Avx512Schedule::Fused;
  if (fused)
    return voxels > kMaxFloatIndexVoxels ? fusedWith<Lookup::IntIndex>(job, sum)
                                         : fusedWith<Lookup::FloatIndex>(job, sum);
  return voxels > kMaxFloatIndexVoxels ? replayWith<Lookup::IntIndex>(job, sum)
                                       : replayWith<Lookup::FloatIndex>(job, sum);
}

bool cpuHasAvx512() {
  static const bool has = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx2") &&
                          __builtin_cpu_supports("fma") && __builtin_cpu_supports("popcnt") &&
                          __builtin_cpu_supports("bmi") && __builtin_cpu_supports("bmi2");
  return has;
}

}  // namespace rmpbench::detail
