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

RayPolicyEval RayPolicyCpu::evaluate(const FieldView& esdf, Vec3f x, Vec3f v) const {
  RayPolicyEval out;
  const int n = numRays();
  const float scale = policy_.normalize_by_rays ? 1.f / static_cast<float>(n) : 1.f;
  // The first step samples the field at x for every ray: take it once. It decides all rays when
  // x is off the map or on a surface (every ray hits at 0) or the free distance already reaches
  // past the policy radius (no ray can hit).
  float t0;
  const bool first_done = sphereTraceStep(esdf, raycast_, toGridRay(esdf, x, dirs_[0]), 0.f, &t0);
  if (first_done && t0 < 0.f) return out;
  if (first_done || raycast_.max_steps <= 1) {  // a hit at t0 (or out of steps after one)
    const float hit = t0;
    if (hit >= policy_.radius_m) return out;
    for (int i = 0; i < n; ++i) accumulateRay(policy_, dirs_[i], hit, v, scale, &out.obstacles);
    out.rays_hit = n;
    return out;
  }
  // Sphere tracing is latency-bound (each step waits for its field lookup), so kLanes independent
  // rays are kept in flight and a finished lane takes the next ray: the loads overlap.
  constexpr int kLanes = 8;
  float t[kLanes];
  int ray[kLanes], steps[kLanes];
  GridRay grid_ray[kLanes];
  int next_ray = 0, active = 0;
  for (int l = 0; l < kLanes; ++l) {
    ray[l] = next_ray < n ? next_ray++ : -1;
    if (ray[l] >= 0) grid_ray[l] = toGridRay(esdf, x, dirs_[ray[l]]);
    t[l] = t0;
    steps[l] = 1;
    active += ray[l] >= 0 ? 1 : 0;
  }
  while (active > 0) {
    for (int l = 0; l < kLanes; ++l) {
      if (ray[l] < 0) continue;
      float next;
      bool done = sphereTraceStep(esdf, raycast_, grid_ray[l], t[l], &next);
      if (!done && ++steps[l] >= raycast_.max_steps) done = true;  // out of steps: hit at next
      if (!done) {
        t[l] = next;
        continue;
      }
      if (next >= 0.f && next < policy_.radius_m) {
        ++out.rays_hit;
        accumulateRay(policy_, dirs_[ray[l]], next, v, scale, &out.obstacles);
      }
      if (next_ray < n) {
        ray[l] = next_ray++;
        grid_ray[l] = toGridRay(esdf, x, dirs_[ray[l]]);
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

void RayPolicyCpu::hitDistances(const FieldView& esdf, Vec3f x, std::vector<float>& out) const {
  out.resize(dirs_.size());
  for (size_t i = 0; i < dirs_.size(); ++i) out[i] = sphereTrace(esdf, raycast_, x, dirs_[i]);
}

}  // namespace rmpbench
