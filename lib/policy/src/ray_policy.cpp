#include "rmpbench/policy/ray_policy.h"

#include "fp_mode.h"
#include "ray_simd.h"
#include "rmpbench/core/error.h"
#include "rmpbench/policy/halton.h"

namespace rmpbench {

namespace {

// The vectorized path (ray_simd.h, ray_kernels.h: SSE2 or AVX2) evaluates the float operations
// of sphereTraceStep() and accumulateRay() (same operands, same order, no FMA) with its own e^x
// and ln(1 + x); the order of the double sums differs from a per-ray loop.

/// The reference schedule (8 scalar rays in flight), for grids too large for the int32 voxel
/// indices of the SIMD path (above 2^31 voxels).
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
  dirs_soa_stride_ = num_rays + detail::kSoaPadding;
  dirs_soa_.assign(3 * static_cast<size_t>(dirs_soa_stride_), 0.f);
  for (int i = 0; i < num_rays; ++i) {
    dirs_soa_[i] = dirs_[i].x;
    dirs_soa_[dirs_soa_stride_ + i] = dirs_[i].y;
    dirs_soa_[2 * dirs_soa_stride_ + i] = dirs_[i].z;
  }
}

RayPolicyEval RayPolicyCpu::evaluate(const FieldView& esdf, Vec3f x, Vec3f v, CpuSimd simd) const {
  if (simd == CpuSimd::Avx2 && !detail::cpuHasAvx2())
    throw ResourceError("CpuSimd::Avx2 requested, but this CPU has no AVX2");
  if (simd == CpuSimd::Avx512 && !detail::cpuHasAvx512())
    throw ResourceError("CpuSimd::Avx512 requested, but this CPU has no AVX-512F (with AVX2, FMA)");
  // The same rounding whatever the caller set. The work is in a function the compiler may not
  // inline, so none of its arithmetic can be scheduled before the mode switch.
  const detail::FixedFpMode fp_mode;
  return evaluateInFixedMode(esdf, x, v, simd);
}

__attribute__((noinline)) RayPolicyEval RayPolicyCpu::evaluateInFixedMode(const FieldView& esdf,
                                                                          Vec3f x, Vec3f v,
                                                                          CpuSimd simd) const {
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
  if (voxels > detail::kMaxSimdVoxels)
    return evaluateScalar(dirs_, policy_, raycast_, esdf, x, v, t0, scale);

  detail::RayJob job{};
  job.ux = dirs_soa_.data();
  job.uy = job.ux + dirs_soa_stride_;
  job.uz = job.uy + dirs_soa_stride_;
  job.n = n;
  job.data = esdf.data;
  job.nx = esdf.nx;
  job.ny = esdf.ny;
  job.nz = esdf.nz;
  job.ox = ray0.ox;
  job.oy = ray0.oy;
  job.oz = ray0.oz;
  job.inv_voxel_size = esdf.inv_voxel_size;
  for (int a = 0; a < 3; ++a) job.origin_m[a] = esdf.origin_m[a];
  job.voxel_size_m = esdf.voxel_size_m;
  job.trilinear = raycast_.trilinear;
  job.surface_eps_m = raycast_.surface_eps_m;
  job.min_step_m = raycast_.min_step_m;
  job.max_length_m = raycast_.max_length_m;
  job.max_steps = raycast_.max_steps;
  job.t0_m = t0;
  job.policy = policy_;
  job.vel_mps = v;
  job.scale = scale;
  if (simd == CpuSimd::Auto)
    simd = detail::cpuHasAvx512() ? CpuSimd::Avx512
                                  : (detail::cpuHasAvx2() ? CpuSimd::Avx2 : CpuSimd::Sse2);
  switch (simd) {
    case CpuSimd::Avx512:
      out.rays_hit = detail::evaluateAvx512(job, &out.obstacles);
      break;
    case CpuSimd::Avx2:
      out.rays_hit = detail::evaluateAvx2(job, &out.obstacles);
      break;
    default:
      out.rays_hit = detail::evaluateSse2(job, &out.obstacles);
      break;
  }
  return out;
}

bool cpuHasAvx2() { return detail::cpuHasAvx2(); }
bool cpuHasAvx512() { return detail::cpuHasAvx512(); }

void RayPolicyCpu::hitDistances(const FieldView& esdf, Vec3f x, std::vector<float>& out) const {
  out.resize(dirs_.size());
  for (size_t i = 0; i < dirs_.size(); ++i) out[i] = sphereTrace(esdf, raycast_, x, dirs_[i]);
}

}  // namespace rmpbench
