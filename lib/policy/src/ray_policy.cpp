#include "rmpbench/policy/ray_policy.h"

#include "rmpbench/core/error.h"
#include "rmpbench/policy/halton.h"

namespace rmpbench {

RayPolicyCpu::RayPolicyCpu(int num_rays, const PolicyParams& policy, const RaycastParams& raycast)
    : policy_(policy), raycast_(raycast) {
  if (num_rays < 1) throw InputError("rays: must be >= 1, got " + std::to_string(num_rays));
  dirs_.resize(static_cast<size_t>(num_rays));
  for (int i = 0; i < num_rays; ++i) dirs_[i] = haltonDirection(static_cast<unsigned>(i));
}

namespace {
/// The field value at the ray origin is shared by every ray: when it already reaches past the
/// policy radius, sphereTrace's first step ends every ray without a hit.
bool noRayCanHit(const FieldView& f, const RaycastParams& rp, Vec3f x) {
  if (!f.insideGrid(x.x, x.y, x.z)) return false;
  const float v = rp.trilinear ? f.trilinear(x.x, x.y, x.z) : f.nearest(x.x, x.y, x.z);
  return v >= rp.surface_eps_m && v >= rp.max_length_m;
}
}  // namespace

RayPolicyEval RayPolicyCpu::evaluate(const FieldView& esdf, Vec3f x, Vec3f v) const {
  RayPolicyEval out;
  if (noRayCanHit(esdf, raycast_, x)) return out;
  const float scale = policy_.normalize_by_rays ? 1.f / static_cast<float>(dirs_.size()) : 1.f;
  for (const Vec3f& dir : dirs_) {
    const float d = sphereTrace(esdf, raycast_, x, dir);
    if (d < 0.f || d >= policy_.radius_m) continue;
    ++out.rays_hit;
    accumulateRay(policy_, dir, d, v, scale, &out.obstacles);
  }
  return out;
}

void RayPolicyCpu::hitDistances(const FieldView& esdf, Vec3f x, std::vector<float>& out) const {
  out.resize(dirs_.size());
  for (size_t i = 0; i < dirs_.size(); ++i) out[i] = sphereTrace(esdf, raycast_, x, dirs_[i]);
}

}  // namespace rmpbench
