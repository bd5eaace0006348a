#include "rmpbench/policy/ray_policy.h"

#include <emmintrin.h>

#include "rmpbench/core/error.h"
#include "rmpbench/policy/halton.h"

namespace rmpbench {

namespace {

// The SSE2 path below evaluates exactly the float operations of sphereTraceStep() and
// accumulateRay() (same operands, same order, IEEE-rounded; no FMA), four rays per vector; only
// the order of the double sums differs.

constexpr int kGroups = 2;               // two groups of 4 lanes: 8 rays in flight
constexpr int kHitCap = 256;             // hit buffer (ray index, distance) between the two phases
constexpr int kMaxGridVoxels = 1 << 24;  // voxel indices are formed exactly in float below this

struct alignas(16) LaneTables {
  int prefix[16][4];  // for done-mask m: how many lanes below l are done
  int count[16];
  LaneTables() {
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
const LaneTables kTables;

inline __m128 select(__m128 mask, __m128 a, __m128 b) {
  return _mm_or_ps(_mm_and_ps(mask, a), _mm_andnot_ps(mask, b));
}
inline __m128i selecti(__m128i mask, __m128i a, __m128i b) {
  return _mm_or_si128(_mm_and_si128(mask, a), _mm_andnot_si128(mask, b));
}

/// Phase 2: the accumulateRay() terms of `count` hits (ray index, distance), four at a time.
/// The library calls (expf, log1pf) run in their own loops so no vector state lives across them.
struct HitAccumulator {
  const Vec3f* dirs;
  PolicyParams p;
  Vec3f vel;
  float scale;
  __m128d acc[9];  // A[0..5], Af[0..2], two lanes each

  void init() {
    for (__m128d& a : acc) a = _mm_setzero_pd();
  }

  void run(int* idx, float* d, int count) {
    if (count == 0) return;
    const int padded = (count + 3) & ~3;
    for (int i = count; i < padded; ++i) {
      idx[i] = idx[count - 1];
      d[i] = d[count - 1];
    }
    alignas(16) float arg[kHitCap], e1[kHitCap], e2[kHitCap], fmag[kHitCap], g[kHitCap];
    alignas(16) float dx[kHitCap], dy[kHitCap], dz[kHitCap];
    const __m128 nu_rep = _mm_set1_ps(p.nu_rep_m), sign = _mm_set1_ps(-0.f);
    for (int i = 0; i < padded; i += 4) {
      _mm_store_ps(arg + i, _mm_div_ps(_mm_xor_ps(_mm_load_ps(d + i), sign), nu_rep));
    }
    for (int i = 0; i < padded; ++i) e1[i] = expf(arg[i]);
    for (int i = 0; i < padded; ++i) {
      const Vec3f& u = dirs[idx[i]];
      dx[i] = u.x;
      dy[i] = u.y;
      dz[i] = u.z;
    }
    const __m128 eta_rep = _mm_set1_ps(p.eta_rep), eta_damp = _mm_set1_ps(p.eta_damp);
    const __m128 nu_damp = _mm_set1_ps(p.nu_damp_m), eps_damp = _mm_set1_ps(p.eps_damp);
    const __m128 vx = _mm_set1_ps(vel.x), vy = _mm_set1_ps(vel.y), vz = _mm_set1_ps(vel.z);
    const __m128 m2c = _mm_set1_ps(-2.f * p.c_obstacle), zero = _mm_setzero_ps();
    const bool full = p.metric == MetricKind::Full;
    for (int i = 0; i < padded; i += 4) {
      const __m128 dm = _mm_load_ps(d + i);
      const __m128 ux = _mm_load_ps(dx + i), uy = _mm_load_ps(dy + i), uz = _mm_load_ps(dz + i);
      const __m128 f_rep = _mm_mul_ps(eta_rep, _mm_load_ps(e1 + i));
      const __m128 dt =
          _mm_add_ps(_mm_add_ps(_mm_mul_ps(vx, ux), _mm_mul_ps(vy, uy)), _mm_mul_ps(vz, uz));
      const __m128 closing = _mm_and_ps(_mm_cmpgt_ps(dt, zero), dt);  // fmaxf(0, dot)
      const __m128 d_pos = _mm_and_ps(_mm_cmpgt_ps(dm, zero), dm);    // fmaxf(d, 0)
      const __m128 den = _mm_add_ps(_mm_div_ps(d_pos, nu_damp), eps_damp);
      const __m128 f_damp = _mm_mul_ps(_mm_mul_ps(_mm_div_ps(eta_damp, den), closing), closing);
      const __m128 fm = _mm_add_ps(f_rep, f_damp);
      const __m128 gg = full ? fm : f_damp;
      _mm_store_ps(fmag + i, fm);
      _mm_store_ps(g + i, gg);
      _mm_store_ps(arg + i, _mm_mul_ps(m2c, gg));
    }
    for (int i = 0; i < padded; ++i) e2[i] = expf(arg[i]);
    // softNormH: e − e²/2 for e < 1e-3, log1pf(e) otherwise.
    const __m128 half = _mm_set1_ps(0.5f), small = _mm_set1_ps(1e-3f);
    for (int i = 0; i < padded; i += 4) {
      const __m128 e = _mm_load_ps(e2 + i);
      _mm_store_ps(arg + i, _mm_sub_ps(e, _mm_mul_ps(_mm_mul_ps(half, e), e)));
      const int lt = _mm_movemask_ps(_mm_cmplt_ps(e, small));
      if (lt != 15) {
        for (int l = 0; l < 4; ++l)
          if (!((lt >> l) & 1)) arg[i + l] = log1pf(e2[i + l]);
      }
    }
    const __m128 c = _mm_set1_ps(p.c_obstacle), r = _mm_set1_ps(p.radius_m);
    const __m128 two = _mm_set1_ps(2.f), one = _mm_set1_ps(1.f), sc = _mm_set1_ps(scale);
    for (int i = 0; i < padded; i += 4) {
      const __m128 dm = _mm_load_ps(d + i);
      const __m128 ux = _mm_load_ps(dx + i), uy = _mm_load_ps(dy + i), uz = _mm_load_ps(dz + i);
      const __m128 gg = _mm_load_ps(g + i), fm = _mm_load_ps(fmag + i);
      const __m128 h = _mm_add_ps(gg, _mm_mul_ps(c, _mm_load_ps(arg + i)));
      const __m128 q = _mm_div_ps(gg, h);
      // weightWr
      const __m128 qd = _mm_div_ps(dm, r);
      const __m128 wv = _mm_add_ps(_mm_sub_ps(_mm_mul_ps(qd, qd), _mm_mul_ps(two, qd)), one);
      __m128 w = select(_mm_cmple_ps(dm, zero), one, wv);
      w = _mm_andnot_ps(_mm_cmpge_ps(dm, r), w);
      __m128 a = _mm_mul_ps(_mm_mul_ps(_mm_mul_ps(w, q), q), sc);
      if (i + 4 > count) {  // padding lanes contribute nothing
        alignas(16) static const int masks[4][4] = {
            {0, 0, 0, 0}, {-1, 0, 0, 0}, {-1, -1, 0, 0}, {-1, -1, -1, 0}};
        a = _mm_and_ps(a, _mm_load_ps(reinterpret_cast<const float*>(masks[count - i])));
      }
      const __m128 ax = _mm_mul_ps(a, ux), ay = _mm_mul_ps(a, uy), az = _mm_mul_ps(a, uz);
      const __m128 terms[9] = {_mm_mul_ps(ax, ux), _mm_mul_ps(ax, uy), _mm_mul_ps(ax, uz),
                               _mm_mul_ps(ay, uy), _mm_mul_ps(ay, uz), _mm_mul_ps(az, uz),
                               _mm_mul_ps(fm, ax), _mm_mul_ps(fm, ay), _mm_mul_ps(fm, az)};
      for (int k = 0; k < 6; ++k) {
        acc[k] = _mm_add_pd(acc[k], _mm_cvtps_pd(terms[k]));
        acc[k] = _mm_add_pd(acc[k], _mm_cvtps_pd(_mm_movehl_ps(terms[k], terms[k])));
      }
      for (int k = 6; k < 9; ++k) {
        acc[k] = _mm_sub_pd(acc[k], _mm_cvtps_pd(terms[k]));
        acc[k] = _mm_sub_pd(acc[k], _mm_cvtps_pd(_mm_movehl_ps(terms[k], terms[k])));
      }
    }
  }

  void finish(RmpSum* sum) const {
    alignas(16) double v[2];
    for (int k = 0; k < 9; ++k) {
      _mm_store_pd(v, acc[k]);
      const double s = v[0] + v[1];
      if (k < 6)
        sum->A[k] += s;
      else
        sum->Af[k - 6] += s;
    }
  }
};

/// The reference schedule (8 scalar rays in flight), for trilinear lookups and grids too large
/// for the float voxel indices of the SSE2 path.
RayPolicyEval evaluateScalar(const std::vector<Vec3f>& dirs, const PolicyParams& policy,
                             const RaycastParams& raycast, const FieldView& esdf, Vec3f x, Vec3f v,
                             float t0, float scale) {
  RayPolicyEval out;
  const int n = static_cast<int>(dirs.size());
  constexpr int kLanes = 8;
  float t[kLanes];
  int ray[kLanes], steps[kLanes];
  GridRay grid_ray[kLanes];
  int next_ray = 0, active = 0;
  for (int l = 0; l < kLanes; ++l) {
    ray[l] = next_ray < n ? next_ray++ : -1;
    if (ray[l] >= 0) grid_ray[l] = toGridRay(esdf, x, dirs[ray[l]]);
    t[l] = t0;
    steps[l] = 1;
    active += ray[l] >= 0 ? 1 : 0;
  }
  while (active > 0) {
    for (int l = 0; l < kLanes; ++l) {
      if (ray[l] < 0) continue;
      float next;
      bool done = sphereTraceStep(esdf, raycast, grid_ray[l], t[l], &next);
      if (!done && ++steps[l] >= raycast.max_steps) done = true;  // out of steps: hit at next
      if (!done) {
        t[l] = next;
        continue;
      }
      if (next >= 0.f && next < policy.radius_m) {
        ++out.rays_hit;
        accumulateRay(policy, dirs[ray[l]], next, v, scale, &out.obstacles);
      }
      if (next_ray < n) {
        ray[l] = next_ray++;
        grid_ray[l] = toGridRay(esdf, x, dirs[ray[l]]);
        t[l] = t0;
        steps[l] = 1;
      } else {
        ray[l] = -1;
        --active;
      }
    }
  }
  return out;
}

}  // namespace

RayPolicyCpu::RayPolicyCpu(int num_rays, const PolicyParams& policy, const RaycastParams& raycast)
    : policy_(policy), raycast_(raycast) {
  if (num_rays < 1) throw InputError("rays: must be >= 1, got " + std::to_string(num_rays));
  dirs_.resize(static_cast<size_t>(num_rays));
  for (int i = 0; i < num_rays; ++i) dirs_[i] = haltonDirection(static_cast<unsigned>(i));
}

RayPolicyEval RayPolicyCpu::evaluate(const FieldView& esdf, Vec3f x, Vec3f v) const {
  RayPolicyEval out;
  const int n = numRays();
  const float scale = policy_.normalize_by_rays ? 1.f / static_cast<float>(n) : 1.f;
  // The first step samples the field at x for every ray: take it once. It decides all rays when
  // x is off the map or on a surface (every ray hits at 0) or the free distance already reaches
  // past the policy radius (no ray can hit).
  float t0;
  const GridRay ray0 = toGridRay(esdf, x, dirs_[0]);
  const bool first_done = sphereTraceStep(esdf, raycast_, ray0, 0.f, &t0);
  if (first_done && t0 < 0.f) return out;
  if (first_done || raycast_.max_steps <= 1) {  // a hit at t0 (or out of steps after one)
    const float hit = t0;
    if (hit >= policy_.radius_m) return out;
    for (int i = 0; i < n; ++i) accumulateRay(policy_, dirs_[i], hit, v, scale, &out.obstacles);
    out.rays_hit = n;
    return out;
  }
  const long long voxels = static_cast<long long>(esdf.nx) * esdf.ny * esdf.nz;
  if (raycast_.trilinear || voxels > kMaxGridVoxels)
    return evaluateScalar(dirs_, policy_, raycast_, esdf, x, v, t0, scale);

  // Phase 1: sphere tracing, 4 rays per SSE2 vector, kGroups vectors in flight, branch-free: a
  // finished lane takes the next ray; hits go to a buffer as (ray index, distance). Phase 2
  // (HitAccumulator::run) sums their RMP terms whenever the buffer fills, and at the end.
  HitAccumulator hits_acc{dirs_.data(), policy_, v, scale, {}};
  hits_acc.init();
  alignas(16) int hit_idx[kHitCap];
  alignas(16) float hit_d[kHitCap];
  int num_hits = 0;

  const Vec3f* dirs = dirs_.data();
  const float* data = esdf.data;
  const __m128 ox = _mm_set1_ps(ray0.ox), oy = _mm_set1_ps(ray0.oy), oz = _mm_set1_ps(ray0.oz);
  const __m128 s = _mm_set1_ps(esdf.inv_voxel_size), zero = _mm_setzero_ps();
  const __m128 nxf = _mm_set1_ps(static_cast<float>(esdf.nx));
  const __m128 nyf = _mm_set1_ps(static_cast<float>(esdf.ny));
  const __m128 nzf = _mm_set1_ps(static_cast<float>(esdf.nz));
  const __m128 stride_i = _mm_set1_ps(static_cast<float>(esdf.ny * esdf.nz));
  const __m128 stride_j = _mm_set1_ps(static_cast<float>(esdf.nz));
  const __m128 eps = _mm_set1_ps(raycast_.surface_eps_m);
  const __m128 min_step = _mm_set1_ps(raycast_.min_step_m);
  const __m128 max_len = _mm_set1_ps(raycast_.max_length_m);
  const __m128 radius = _mm_set1_ps(policy_.radius_m), minus_one = _mm_set1_ps(-1.f);
  const __m128 t0v = _mm_set1_ps(t0);
  const __m128i nv = _mm_set1_epi32(n), onei = _mm_set1_epi32(1);
  const __m128i last_step = _mm_set1_epi32(raycast_.max_steps - 1);

  int next_ray = 0;
  // One sphere-tracing step of a group of four lanes; a finished lane takes the next ray.
  auto step = [&](__m128 & t, __m128i & idx, __m128i & steps) __attribute__((always_inline)) {
    const __m128i alive = _mm_cmplt_epi32(idx, nv);
    alignas(16) int ri[4];
    _mm_store_si128(reinterpret_cast<__m128i*>(ri), _mm_and_si128(idx, alive));
    const Vec3f &u0 = dirs[ri[0]], &u1 = dirs[ri[1]], &u2 = dirs[ri[2]], &u3 = dirs[ri[3]];
    const __m128 dx = _mm_mul_ps(_mm_setr_ps(u0.x, u1.x, u2.x, u3.x), s);
    const __m128 dy = _mm_mul_ps(_mm_setr_ps(u0.y, u1.y, u2.y, u3.y), s);
    const __m128 dz = _mm_mul_ps(_mm_setr_ps(u0.z, u1.z, u2.z, u3.z), s);
    const __m128 tg = t;
    const __m128 gx = _mm_add_ps(ox, _mm_mul_ps(tg, dx));
    const __m128 gy = _mm_add_ps(oy, _mm_mul_ps(tg, dy));
    const __m128 gz = _mm_add_ps(oz, _mm_mul_ps(tg, dz));
    const __m128 inside =
        _mm_and_ps(_mm_and_ps(_mm_and_ps(_mm_cmpge_ps(gx, zero), _mm_cmpge_ps(gy, zero)),
                              _mm_and_ps(_mm_cmpge_ps(gz, zero), _mm_cmplt_ps(gx, nxf))),
                   _mm_and_ps(_mm_cmplt_ps(gy, nyf), _mm_cmplt_ps(gz, nzf)));
    const __m128 fi = _mm_cvtepi32_ps(_mm_cvttps_epi32(gx));
    const __m128 fj = _mm_cvtepi32_ps(_mm_cvttps_epi32(gy));
    const __m128 fk = _mm_cvtepi32_ps(_mm_cvttps_epi32(gz));
    const __m128 fidx =
        _mm_add_ps(_mm_add_ps(_mm_mul_ps(fi, stride_i), _mm_mul_ps(fj, stride_j)), fk);
    alignas(16) int vi[4];
    _mm_store_si128(reinterpret_cast<__m128i*>(vi), _mm_cvttps_epi32(_mm_and_ps(fidx, inside)));
    const __m128 val = _mm_setr_ps(data[vi[0]], data[vi[1]], data[vi[2]], data[vi[3]]);
    const __m128 at_t = _mm_or_ps(_mm_andnot_ps(inside, _mm_castsi128_ps(alive)),
                                  _mm_cmplt_ps(val, eps));  // left the map or on a surface
    const __m128 nt = _mm_add_ps(tg, select(_mm_cmpgt_ps(val, min_step), val, min_step));
    const __m128 miss = _mm_cmpge_ps(nt, max_len);
    const __m128i steps1 = _mm_add_epi32(steps, onei);
    const __m128 out_of_steps = _mm_castsi128_ps(_mm_cmpgt_epi32(steps1, last_step));
    const __m128 done =
        _mm_and_ps(_mm_or_ps(_mm_or_ps(at_t, miss), out_of_steps), _mm_castsi128_ps(alive));
    const __m128 res = select(at_t, tg, select(miss, minus_one, nt));
    const __m128 hit =
        _mm_and_ps(done, _mm_and_ps(_mm_cmpge_ps(res, zero), _mm_cmplt_ps(res, radius)));
    const int hm = _mm_movemask_ps(hit);
    alignas(16) float rd[4];
    _mm_store_ps(rd, res);
    for (int l = 0; l < 4; ++l) {  // branch-free compaction
      hit_idx[num_hits] = ri[l];
      hit_d[num_hits] = rd[l];
      num_hits += (hm >> l) & 1;
    }
    const int dm = _mm_movemask_ps(done);
    const __m128i done_i = _mm_castps_si128(done);
    const __m128i fresh =
        _mm_add_epi32(_mm_set1_epi32(next_ray),
                      _mm_load_si128(reinterpret_cast<const __m128i*>(kTables.prefix[dm])));
    next_ray += kTables.count[dm];
    idx = selecti(done_i, fresh, idx);
    t = select(done, t0v, nt);
    steps = selecti(done_i, onei, steps1);
    return _mm_movemask_epi8(alive);
  };
  __m128 ta = t0v, tb = t0v;
  __m128i ia = _mm_setr_epi32(0, 1, 2, 3), ib = _mm_setr_epi32(4, 5, 6, 7);
  __m128i sa = onei, sb = onei;
  next_ray = 8;
  for (;;) {
    const int alive_any = step(ta, ia, sa) | step(tb, ib, sb);
    if (num_hits > kHitCap - 4 * kGroups - 4) {
      out.rays_hit += num_hits;
      hits_acc.run(hit_idx, hit_d, num_hits);
      num_hits = 0;
    }
    if (alive_any == 0) break;
  }
  out.rays_hit += num_hits;
  hits_acc.run(hit_idx, hit_d, num_hits);
  hits_acc.finish(&out.obstacles);
  return out;
}

void RayPolicyCpu::hitDistances(const FieldView& esdf, Vec3f x, std::vector<float>& out) const {
  out.resize(dirs_.size());
  for (size_t i = 0; i < dirs_.size(); ++i) out[i] = sphereTrace(esdf, raycast_, x, dirs_[i]);
}

}  // namespace rmpbench
