#pragma once
/// Internal to rmpb_policy: the ray policy on SIMD lanes, written once over a lane type V (V4:
/// SSE2, V8: AVX2; simd_v4.h) and compiled in ray_simd_sse2.cpp and ray_simd_avx2.cpp. The
/// including file defines RMPB_SIMD_FN (empty, or the AVX2 target attribute) and includes this
/// header's dependencies first. Everything has internal linkage: the two builds never mix.
///
/// Phase 1 traces up to kMaxRaysInFlight rays at once (fewer for small N; the count depends on
/// N only), as vectors of V::kWidth lanes stepped in turn; a finished lane takes the next ray in
/// lane order, and hits go to a buffer in lane order (branch-free). Phase 2 (HitTerms) sums the RMP
/// terms of the buffered hits whenever it fills and at the end. Both phases perform exactly the
/// float operations of sphereTraceStep() and accumulateRay() (same operands, same order,
/// IEEE-rounded, no FMA: the library builds with -ffp-contract=off) except e^x and ln(1 + x)
/// (simd_math.h) and the flush-to-zero mode (fp_mode.h); the schedule and the double sums (4
/// slots: the i-th hit of a buffer flush into slot i mod 4) do not depend on V, so V4 and V8
/// give the same bits. HitTerms also runs with V16 (simd_v16.h, the AVX-512 build: comparisons
/// give lane masks, which and_/andnot/select take first), the same operations and slot order.
#include "ray_simd.h"
#include "simd_math.h"

namespace rmpbench::detail {
namespace {

constexpr int kMaxRaysInFlight = 24;  // memory-level parallelism for the ESDF loads
constexpr int kHitCap = 256;          // hit buffer entries
constexpr int kHitFlushAt = kHitCap - kMaxRaysInFlight - 4;  // ≤ 252 after a round; 256 padded

/// Phase 2: the accumulateRay() terms of buffered hits (ray index, distance), V lanes at a time.
template <class V>
struct HitTerms {
  using F = typename V::F;
  const RayJob& job;
  typename V::D acc[9];  // A[0..5], Af[0..2]

  RMPB_SIMD_FN explicit HitTerms(const RayJob& j) : job(j) {
    for (auto& a : acc) a = V::dzero();
  }

  /// Sums `count` hits; pads idx/d up to a multiple of V::kWidth (within kHitCap). Three passes
  /// over the buffer, so the long exp/log chains of many hits overlap in the CPU.
  RMPB_SIMD_FN void run(int* idx, float* d, int count) {
    if (count == 0) return;
    const int padded = (count + V::kWidth - 1) / V::kWidth * V::kWidth;
    for (int i = count; i < padded; ++i) {
      idx[i] = idx[count - 1];
      d[i] = d[count - 1];
    }
    alignas(64) float ux_s[kHitCap], uy_s[kHitCap], uz_s[kHitCap], fm_s[kHitCap], gq_s[kHitCap];
    const PolicyParams& p = job.policy;
    const F zero = V::zero();
    {  // pass 1: directions, f_rep, f_damp, f = f_rep + f_damp, g (the metric's argument)
      const F nu_rep = V::set1(p.nu_rep_m), sign = V::set1(-0.f), eta_rep = V::set1(p.eta_rep);
      const F eta_damp = V::set1(p.eta_damp), nu_damp = V::set1(p.nu_damp_m);
      const F eps_damp = V::set1(p.eps_damp);
      const F vx = V::set1(job.vel_mps.x), vy = V::set1(job.vel_mps.y);
      const F vz = V::set1(job.vel_mps.z);
      const bool full = p.metric == MetricKind::Full;
      for (int i = 0; i < padded; i += V::kWidth) {
        const F dm = V::load(d + i);
        const typename V::I ri = V::loadi(idx + i);
        const F ux = V::gather(job.ux, ri), uy = V::gather(job.uy, ri), uz = V::gather(job.uz, ri);
        const F f_rep = V::mul(eta_rep, expLanes<V>(V::div(V::xor_(dm, sign), nu_rep)));
        const F dt = V::add(V::add(V::mul(vx, ux), V::mul(vy, uy)), V::mul(vz, uz));
        const F closing = V::and_(V::gt(dt, zero), dt);  // fmaxf(0, dot)
        const F d_pos = V::and_(V::gt(dm, zero), dm);    // fmaxf(d, 0)
        const F den = V::add(V::div(d_pos, nu_damp), eps_damp);
        const F f_damp = V::mul(V::mul(V::div(eta_damp, den), closing), closing);
        const F fm = V::add(f_rep, f_damp);
        V::store(ux_s + i, ux);
        V::store(uy_s + i, uy);
        V::store(uz_s + i, uz);
        V::store(fm_s + i, fm);
        V::store(gq_s + i, full ? fm : f_damp);
      }
    }
    {  // pass 2: q = g / h(g), softNormH: e − e²/2 for e < 1e-3, ln(1 + e) otherwise
      const F m2c = V::set1(-2.f * p.c_obstacle), c = V::set1(p.c_obstacle);
      const F half = V::set1(0.5f), small = V::set1(1e-3f);
      for (int i = 0; i < padded; i += V::kWidth) {
        const F gg = V::load(gq_s + i);
        const F e = expLanes<V>(V::mul(m2c, gg));
        const F hs = V::select(V::lt(e, small), V::sub(e, V::mul(V::mul(half, e), e)),
                               log1pLanes<V>(V::max(e, small)));  // in its domain
        V::store(gq_s + i, V::div(gg, V::add(gg, V::mul(c, hs))));
      }
    }
    // pass 3: a = w_r·q²·scale, the A and A·f terms
    const F r = V::set1(p.radius_m), two = V::set1(2.f), one = V::set1(1.f);
    const F sc = V::set1(job.scale);
    typename V::D acc_l[9];
    for (int k = 0; k < 9; ++k) acc_l[k] = acc[k];
    for (int i = 0; i < padded; i += V::kWidth) {
      const F dm = V::load(d + i), q = V::load(gq_s + i), fm = V::load(fm_s + i);
      const F ux = V::load(ux_s + i), uy = V::load(uy_s + i), uz = V::load(uz_s + i);
      const F qd = V::div(dm, r);  // weightWr
      const F wv = V::add(V::sub(V::mul(qd, qd), V::mul(two, qd)), one);
      F w = V::select(V::le(dm, zero), one, wv);
      w = V::andnot(V::ge(dm, r), w);
      F a = V::mul(V::mul(V::mul(w, q), q), sc);
      if (i + V::kWidth > count) a = V::and_(V::firstLanes(count - i), a);  // padding: nothing
      const F ax = V::mul(a, ux), ay = V::mul(a, uy), az = V::mul(a, uz);
      const int live = count - i;  // lanes holding a hit (V8, V16: which lane quads are added)
      V::accAdd(acc_l[0], V::mul(ax, ux), live);
      V::accAdd(acc_l[1], V::mul(ax, uy), live);
      V::accAdd(acc_l[2], V::mul(ax, uz), live);
      V::accAdd(acc_l[3], V::mul(ay, uy), live);
      V::accAdd(acc_l[4], V::mul(ay, uz), live);
      V::accAdd(acc_l[5], V::mul(az, uz), live);
      V::accSub(acc_l[6], V::mul(fm, ax), live);
      V::accSub(acc_l[7], V::mul(fm, ay), live);
      V::accSub(acc_l[8], V::mul(fm, az), live);
    }
    for (int k = 0; k < 9; ++k) acc[k] = acc_l[k];
  }

  /// Adds the sums to *sum (slots in a fixed order).
  RMPB_SIMD_FN void finish(RmpSum* sum) const {
    for (int k = 0; k < 6; ++k) sum->A[k] += slotSum(acc[k]);
    for (int k = 0; k < 3; ++k) sum->Af[k] += slotSum(acc[6 + k]);
  }

 private:
  RMPB_SIMD_FN static double slotSum(const typename V::D& a) {
    double v[4];
    V::accStore(v, a);
    return (v[0] + v[1]) + (v[2] + v[3]);
  }
};

/// The accumulateRay() terms of n observation pairs (directions job.ux/uy/uz[i], distances d[i]),
/// in chunks of the hit buffer: HitTerms' float operations, so the LiDAR beam policy on the CPU
/// rounds like the ray policy's phase 2.
template <class V>
RMPB_SIMD_FN void sumPairs(const RayJob& job, const float* d, int n, RmpSum* sum) {
  HitTerms<V> terms(job);
  alignas(64) int idx[kHitCap];
  alignas(64) float dd[kHitCap];
  for (int i0 = 0; i0 < n; i0 += kHitFlushAt) {
    const int m = n - i0 < kHitFlushAt ? n - i0 : kHitFlushAt;
    for (int i = 0; i < m; ++i) {
      idx[i] = i0 + i;
      dd[i] = d[i0 + i];
    }
    terms.run(idx, dd, m);
  }
  terms.finish(sum);
}

/// Phase 1, per lane: the ray parameter t (metres), the direction in voxels per metre, the ray
/// index (≥ n: no ray) and the steps taken.
template <class V>
struct Lanes {
  typename V::F t, dx, dy, dz;
  typename V::I idx, steps;
};

/// How the tracer reads the field: the voxel containing the point with its index formed in float
/// (exact up to kMaxFloatIndexVoxels, the cheapest) or in int32 lanes (up to kMaxSimdVoxels), or
/// FieldView::trilinearG's interpolation (int32 indices), the same float operations in the same
/// order.
enum class Lookup { FloatIndex, IntIndex, Trilinear };

/// Phase 1: constants of the tracing loop, and one step of V::kWidth lanes.
template <class V, Lookup kLookup>
struct Tracer {
  using F = typename V::F;
  using I = typename V::I;
  const float *ux, *uy, *uz;
  const float* data;
  F ox, oy, oz, s, zero, nxf, nyf, nzf, stride_i, stride_j, eps, min_step, max_len, radius;
  F minus_one, t0v;
  I nv, onei, last_step, nyi, nzi;
  F org_x, org_y, org_z, voxel, half, one;
  I nx_last, ny_last, nz_last;

  RMPB_SIMD_FN explicit Tracer(const RayJob& j)
      : ux(j.ux),
        uy(j.uy),
        uz(j.uz),
        data(j.data),
        ox(V::set1(j.ox)),
        oy(V::set1(j.oy)),
        oz(V::set1(j.oz)),
        s(V::set1(j.inv_voxel_size)),
        zero(V::zero()),
        nxf(V::set1(static_cast<float>(j.nx))),
        nyf(V::set1(static_cast<float>(j.ny))),
        nzf(V::set1(static_cast<float>(j.nz))),
        stride_i(V::set1(static_cast<float>(j.ny * j.nz))),
        stride_j(V::set1(static_cast<float>(j.nz))),
        eps(V::set1(j.surface_eps_m)),
        min_step(V::set1(j.min_step_m)),
        max_len(V::set1(j.max_length_m)),
        radius(V::set1(j.policy.radius_m)),
        minus_one(V::set1(-1.f)),
        t0v(V::set1(j.t0_m)),
        nv(V::iset1(j.n)),
        onei(V::iset1(1)),
        last_step(V::iset1(j.max_steps - 1)),
        nyi(V::iset1(j.ny)),
        nzi(V::iset1(j.nz)),
        org_x(V::set1(j.origin_m[0])),
        org_y(V::set1(j.origin_m[1])),
        org_z(V::set1(j.origin_m[2])),
        voxel(V::set1(j.voxel_size_m)),
        half(V::set1(0.5f)),
        one(V::set1(1.f)),
        nx_last(V::iset1(j.nx - 1)),
        ny_last(V::iset1(j.ny - 1)),
        nz_last(V::iset1(j.nz - 1)) {}

  /// floorf per lane, for |g| < 2^31 (truncation, minus one where it rounded up).
  RMPB_SIMD_FN static F floorLanes(F g, F one_f) {
    const F t = V::toFloat(V::truncToInt(g));
    return V::sub(t, V::and_(V::gt(t, g), one_f));
  }
  /// FieldView::clampi per lane: 0 below 0, last above last.
  RMPB_SIMD_FN static I clampLanes(I v, I last) {
    const I zero_i = V::iset1(0);
    v = V::iselect(V::asF(V::igt(zero_i, v)), zero_i, v);
    return V::iselect(V::asF(V::igt(v, last)), last, v);
  }

  /// The field at row + k per lane; lanes outside `in` read voxel 0.
  RMPB_SIMD_FN inline __attribute__((always_inline)) F at(I row, I k, I in) const {
    return V::gather(data, V::iand(V::iadd(row, k), in));
  }

  /// FieldView::trilinearG(gx, gy, gz) per lane (lanes outside `inside` read voxel 0).
  RMPB_SIMD_FN inline __attribute__((always_inline)) F trilinear(F gx, F gy, F gz, F inside) const {
    // trilinearG: back to metres, then trilinear(): grid coordinates of the voxel centres.
    const F px = V::sub(V::mul(V::sub(V::add(org_x, V::mul(gx, voxel)), org_x), s), half);
    const F py = V::sub(V::mul(V::sub(V::add(org_y, V::mul(gy, voxel)), org_y), s), half);
    const F pz = V::sub(V::mul(V::sub(V::add(org_z, V::mul(gz, voxel)), org_z), s), half);
    const F fx = floorLanes(px, one), fy = floorLanes(py, one), fz = floorLanes(pz, one);
    const F tx = V::sub(px, fx), ty = V::sub(py, fy), tz = V::sub(pz, fz);
    const I ix = V::truncToInt(fx), iy = V::truncToInt(fy), iz = V::truncToInt(fz);
    const I onei1 = V::iset1(1);
    const I i0 = clampLanes(ix, nx_last), i1 = clampLanes(V::iadd(ix, onei1), nx_last);
    const I j0 = clampLanes(iy, ny_last), j1 = clampLanes(V::iadd(iy, onei1), ny_last);
    const I k0 = clampLanes(iz, nz_last), k1 = clampLanes(V::iadd(iz, onei1), nz_last);
    const I in = V::asI(inside);
    const I r00 = V::imul(V::iadd(V::imul(i0, nyi), j0), nzi);  // rows (i, j) · nz
    const I r10 = V::imul(V::iadd(V::imul(i1, nyi), j0), nzi);
    const I r01 = V::imul(V::iadd(V::imul(i0, nyi), j1), nzi);
    const I r11 = V::imul(V::iadd(V::imul(i1, nyi), j1), nzi);
    const F ux_ = V::sub(one, tx), uy_ = V::sub(one, ty), uz_ = V::sub(one, tz);
    const F c00 = V::add(V::mul(at(r00, k0, in), ux_), V::mul(at(r10, k0, in), tx));
    const F c10 = V::add(V::mul(at(r01, k0, in), ux_), V::mul(at(r11, k0, in), tx));
    const F c01 = V::add(V::mul(at(r00, k1, in), ux_), V::mul(at(r10, k1, in), tx));
    const F c11 = V::add(V::mul(at(r01, k1, in), ux_), V::mul(at(r11, k1, in), tx));
    const F c0 = V::add(V::mul(c00, uy_), V::mul(c10, ty));
    const F c1 = V::add(V::mul(c01, uy_), V::mul(c11, ty));
    return V::add(V::mul(c0, uz_), V::mul(c1, tz));
  }

  /// Lanes holding rays first .. first + kWidth − 1 at their first step.
  RMPB_SIMD_FN Lanes<V> start(int first) const {
    Lanes<V> l{t0v, zero, zero, zero, V::iota(first), onei};
    if constexpr (V::kKeepDirections) {
      const I lane = V::iota(0);
      l.dx = V::mul(V::loadPermuted(ux + first, lane), s);
      l.dy = V::mul(V::loadPermuted(uy + first, lane), s);
      l.dz = V::mul(V::loadPermuted(uz + first, lane), s);
    }
    return l;
  }

  /// One sphereTraceStep() of each lane; a finished lane takes ray next_ray (in lane order) and a
  /// hit is appended to hit_idx/hit_d. Returns a non-zero mask while any lane holds a ray.
  RMPB_SIMD_FN inline __attribute__((always_inline)) int step(Lanes<V>& l, int& next_ray,
                                                              int& num_hits, int* hit_idx,
                                                              float* hit_d) const {
    const I alive = V::igt(nv, l.idx);
    if constexpr (!V::kKeepDirections) {  // reload by ray index (idx < n + kSoaPadding)
      l.dx = V::mul(V::gather(ux, l.idx), s);
      l.dy = V::mul(V::gather(uy, l.idx), s);
      l.dz = V::mul(V::gather(uz, l.idx), s);
    }
    const F gx = V::add(ox, V::mul(l.t, l.dx));
    const F gy = V::add(oy, V::mul(l.t, l.dy));
    const F gz = V::add(oz, V::mul(l.t, l.dz));
    const F inside = V::and_(V::and_(V::and_(V::ge(gx, zero), V::ge(gy, zero)),
                                     V::and_(V::ge(gz, zero), V::lt(gx, nxf))),
                             V::and_(V::lt(gy, nyf), V::lt(gz, nzf)));
    F val;
    if constexpr (kLookup == Lookup::Trilinear) {
      val = trilinear(gx, gy, gz, inside);
    } else if constexpr (kLookup == Lookup::IntIndex) {  // (i·ny + j)·nz + k < 2^31 in int32;
                                                         // outside lanes read voxel 0
      const I idx =
          V::iadd(V::imul(V::iadd(V::imul(V::truncToInt(gx), nyi), V::truncToInt(gy)), nzi),
                  V::truncToInt(gz));
      val = V::gather(data, V::iand(idx, V::asI(inside)));
    } else {
      const F fi = V::toFloat(V::truncToInt(gx));
      const F fj = V::toFloat(V::truncToInt(gy));
      const F fk = V::toFloat(V::truncToInt(gz));
      const F fidx = V::add(V::add(V::mul(fi, stride_i), V::mul(fj, stride_j)), fk);
      val = V::gather(data, V::truncToInt(V::and_(fidx, inside)));
    }
    const F at_t =
        V::or_(V::andnot(inside, V::asF(alive)), V::lt(val, eps));  // left the map or on a surface
    const F nt = V::add(l.t, V::max(val, min_step));  // val > min_step ? val : min_step
    const F miss = V::ge(nt, max_len);
    const I steps1 = V::iadd(l.steps, onei);
    const F out_of_steps = V::asF(V::igt(steps1, last_step));
    const F done = V::and_(V::or_(V::or_(at_t, miss), out_of_steps), V::asF(alive));
    const F res = V::select(at_t, l.t, V::select(miss, minus_one, nt));
    const F hit = V::and_(done, V::and_(V::ge(res, zero), V::lt(res, radius)));
    num_hits += V::compact(hit_idx + num_hits, hit_d + num_hits, l.idx, res, V::movemask(hit));
    // Refill: lane l, if done, takes ray next_ray + (done lanes below l).
    int started;
    const I below = V::prefix(V::movemask(done), &started);
    const int first = next_ray;
    next_ray += started;
    const I fresh = V::iadd(V::iset1(first), below);
    l.idx = V::iselect(done, fresh, l.idx);
    l.t = V::select(done, t0v, nt);
    l.steps = V::iselect(done, onei, steps1);
    if constexpr (V::kKeepDirections) {  // the fresh rays' directions, permuted into place
      l.dx = V::select(done, V::mul(V::loadPermuted(ux + first, below), s), l.dx);
      l.dy = V::select(done, V::mul(V::loadPermuted(uy + first, below), s), l.dy);
      l.dz = V::select(done, V::mul(V::loadPermuted(uz + first, below), s), l.dz);
    }
    return V::movemask(V::asF(alive));
  }
};

/// Phases 1 and 2 with kRays rays in flight.
template <class V, int kRays, Lookup kLookup>
RMPB_SIMD_FN int traceAndSum(const RayJob& job, RmpSum* sum) {
  constexpr int kGroups = kRays / V::kWidth;
  static_assert(kGroups * V::kWidth == kRays && kRays <= kMaxRaysInFlight, "whole vectors");
  const Tracer<V, kLookup> tr(job);
  HitTerms<V> terms(job);
  alignas(32) int hit_idx[kHitCap];
  alignas(32) float hit_d[kHitCap];
  int total = 0, num_hits = 0, next_ray = kRays;
  Lanes<V> lanes[kGroups];
  for (int g = 0; g < kGroups; ++g) lanes[g] = tr.start(g * V::kWidth);
  for (;;) {
    int alive_any = 0;
#pragma GCC unroll 8
    for (int g = 0; g < kGroups; ++g)
      alive_any |= tr.step(lanes[g], next_ray, num_hits, hit_idx, hit_d);
    if (num_hits > kHitFlushAt) {
      total += num_hits;
      terms.run(hit_idx, hit_d, num_hits);
      num_hits = 0;
    }
    if (alive_any == 0) break;
  }
  total += num_hits;
  terms.run(hit_idx, hit_d, num_hits);
  terms.finish(sum);
  return total;
}

/// evaluateRays with the field lookup chosen.
template <class V, Lookup kLookup>
RMPB_SIMD_FN int evaluateRaysWith(const RayJob& job, RmpSum* sum) {
  // 24 rays in flight hide the latency of the ESDF loads; fewer when N is small, so that no
  // vector idles. The count depends on N only: both builds run the same schedule.
  if (job.n <= 8) return traceAndSum<V, 8, kLookup>(job, sum);
  if (job.n <= 16) return traceAndSum<V, 16, kLookup>(job, sum);
  return traceAndSum<V, kMaxRaysInFlight, kLookup>(job, sum);
}

/// The ray policy of job into *sum; returns the number of hits. Runs under FixedFpMode.
template <class V>
RMPB_SIMD_FN int evaluateRays(const RayJob& job, RmpSum* sum) {
  const long long voxels = static_cast<long long>(job.nx) * job.ny * job.nz;
  if (job.trilinear) return evaluateRaysWith<V, Lookup::Trilinear>(job, sum);
  return voxels > kMaxFloatIndexVoxels ? evaluateRaysWith<V, Lookup::IntIndex>(job, sum)
                                       : evaluateRaysWith<V, Lookup::FloatIndex>(job, sum);
}

}  // namespace
}  // namespace rmpbench::detail
