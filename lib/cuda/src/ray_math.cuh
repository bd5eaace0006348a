#pragma once
/// Internal: the per-ray work of the batched GPU paths in two arithmetic modes (docs/method.md,
/// "GPU arithmetic modes").
/// - Exact (kFast = false): the float operations of sphereTraceStep (nearest lookup) and
///   accumulateRay, same operands and order; the library is built with -fmad=false, so hit
///   distances are bitwise the CPU's. Only the bookkeeping differs: the bounds test runs on the
///   integer voxel indices (0 ≤ floor(g) < n, equal to the float test for finite g) and the voxel
///   index is 32-bit (callers keep grids below 2³¹ voxels).
/// - Fast (kFast = true): o + t·d by FMA, hardware e^x / ln(x) and approximate division
///   (__expf, __logf, __fdividef), per-thread sums in float; the field may be IEEE half.
#include <cuda_fp16.h>

#include "kernels.h"
#include "rmpbench/policy/observation.h"
#include "rmpbench/policy/raycast.h"

namespace rmpbench::cuda_detail {

/// A field cell: float, or IEEE half stored as its 16 bits.
__device__ __forceinline__ float loadCell(const float* cells, unsigned i) {
  return __ldg(cells + i);
}
__device__ __forceinline__ float loadCell(const unsigned short* cells, unsigned i) {
  return __half2float(__ushort_as_half(__ldg(cells + i)));
}

/// The per-step constants of a nearest-voxel trace.
struct TraceGeom {
  int nx, ny, nz;
  float surface_eps_m, min_step_m, max_length_m;
  int max_steps;
};

__device__ __forceinline__ TraceGeom traceGeom(const FieldView& f, const RaycastParams& rp) {
  return TraceGeom{f.nx,        f.ny, f.nz, rp.surface_eps_m, rp.min_step_m, rp.max_length_m,
                   rp.max_steps};
}

/// sphereTraceStep with the nearest lookup, for a grid point that is finite: true when the ray is
/// finished (*t_out = hit distance, or −1 past max_length_m), else *t_out = the next parameter.
template <bool kFast, class Cell>
__device__ __forceinline__ bool traceStep(const Cell* __restrict__ cells, const TraceGeom& g,
                                          const GridRay& r, float t, float* t_out) {
  float gx, gy, gz;
  if (kFast) {
    gx = fmaf(t, r.dx, r.ox);
    gy = fmaf(t, r.dy, r.oy);
    gz = fmaf(t, r.dz, r.oz);
  } else {  // separate multiply and add (no contraction: -fmad=false), as the host rounds
    gx = r.ox + t * r.dx;
    gy = r.oy + t * r.dy;
    gz = r.oz + t * r.dz;
  }
  // floor(g) in [0, n) ⟺ 0 ≤ g < n for finite g; for g ≥ 0, floor = the truncation of nearestG.
  const int i = __float2int_rd(gx), j = __float2int_rd(gy), k = __float2int_rd(gz);
  if (static_cast<unsigned>(i) >= static_cast<unsigned>(g.nx) ||
      static_cast<unsigned>(j) >= static_cast<unsigned>(g.ny) ||
      static_cast<unsigned>(k) >= static_cast<unsigned>(g.nz)) {
    *t_out = t;
    return true;
  }
  const unsigned idx =
      (static_cast<unsigned>(i) * static_cast<unsigned>(g.ny) + static_cast<unsigned>(j)) *
          static_cast<unsigned>(g.nz) +
      static_cast<unsigned>(k);
  const float v = loadCell(cells, idx);
  if (v < g.surface_eps_m) {
    *t_out = t;
    return true;
  }
  const float next = t + (v > g.min_step_m ? v : g.min_step_m);
  *t_out = next >= g.max_length_m ? -1.f : next;
  return next >= g.max_length_m;
}

/// The first step of every ray from grid origin o (it samples the field at o whatever the
/// direction): true if it decides all rays, with *t0 = their common hit distance (or −1).
template <bool kFast, class Cell>
__device__ __forceinline__ bool firstStep(const Cell* __restrict__ cells, const FieldView& f,
                                          const TraceGeom& g, const float o[3], float* t0) {
  if (!f.insideGridG(o[0], o[1], o[2])) {  // also a non-finite origin, as sphereTraceStep
    *t0 = 0.f;
    return true;
  }
  return traceStep<kFast>(cells, g, GridRay{o[0], o[1], o[2], 0.f, 0.f, 0.f}, 0.f, t0);
}

/// A whole trace (as sphereTrace, nearest lookup) after a first step that did not decide:
/// starts at t0 with one step taken.
template <bool kFast, class Cell>
__device__ __forceinline__ float traceFrom(const Cell* __restrict__ cells, const TraceGeom& g,
                                           const GridRay& r, float t0) {
  float t = t0;
  for (int step = 1; step < g.max_steps; ++step) {
    float next;
    if (traceStep<kFast>(cells, g, r, t, &next)) return next;
    t = next;
  }
  return t;
}

/// accumulateRay's terms in fast arithmetic, added to acc[9] (A: xx xy xz yy yz zz, then Af).
__device__ __forceinline__ void accumulateRayFast(const PolicyParams& p, Vec3f dir, float d_m,
                                                  Vec3f vel, float scale, float acc[9]) {
  const float f_rep = p.eta_rep * __expf(__fdividef(-d_m, p.nu_rep_m));
  const float closing = fmaxf(0.f, fmaf(vel.z, dir.z, fmaf(vel.y, dir.y, vel.x * dir.x)));
  const float d_pos = fmaxf(d_m, 0.f);
  const float f_damp =
      __fdividef(p.eta_damp, __fdividef(d_pos, p.nu_damp_m) + p.eps_damp) * closing * closing;
  const float f_mag = f_rep + f_damp;
  const float gm = p.metric == MetricKind::Full ? f_mag : f_damp;
  const float c = p.c_obstacle;
  const float e = __expf(-2.f * c * gm);
  const float h = gm + c * (e < 1e-3f ? e - 0.5f * e * e : __logf(1.f + e));
  const float q = __fdividef(gm, h);
  float w = 0.f;
  if (d_m < p.radius_m) {
    const float qd = __fdividef(d_m, p.radius_m);
    w = d_m <= 0.f ? 1.f : fmaf(qd, qd, fmaf(-2.f, qd, 1.f));
  }
  const float a = w * q * q * scale;
  const float ax = a * dir.x, ay = a * dir.y, az = a * dir.z;
  acc[0] = fmaf(ax, dir.x, acc[0]);
  acc[1] = fmaf(ax, dir.y, acc[1]);
  acc[2] = fmaf(ax, dir.z, acc[2]);
  acc[3] = fmaf(ay, dir.y, acc[3]);
  acc[4] = fmaf(ay, dir.z, acc[4]);
  acc[5] = fmaf(az, dir.z, acc[5]);
  acc[6] = fmaf(-f_mag, ax, acc[6]);
  acc[7] = fmaf(-f_mag, ay, acc[7]);
  acc[8] = fmaf(-f_mag, az, acc[8]);
}

/// accumulateRay added to the double accumulator acc[kSumWidth] (as the exact kernels do).
__device__ __forceinline__ void accumulateRayExact(const PolicyParams& p, Vec3f dir, float d_m,
                                                   Vec3f vel, float scale, double acc[kSumWidth]) {
  RmpSum s;
  accumulateRay(p, dir, d_m, vel, scale, &s);
  for (int k = 0; k < 6; ++k) acc[k] += s.A[k];
  for (int k = 0; k < 3; ++k) acc[6 + k] += s.Af[k];
}

}  // namespace rmpbench::cuda_detail
