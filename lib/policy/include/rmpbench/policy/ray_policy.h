#pragma once
/// CPU ray policy (paper eq. 8): N Halton rays sphere-traced through the ESDF, one obstacle RMP
/// per ray, summed. Directions are precomputed; evaluate() does not allocate.
#include <vector>

#include "rmpbench/map/field_view.h"
#include "rmpbench/policy/raycast.h"
#include "rmpbench/policy/rmp_math.h"

namespace rmpbench {

/// Result of one evaluation: the (normalized) obstacle sum and how many rays hit within r.
struct RayPolicyEval {
  RmpSum obstacles;
  int rays_hit = 0;
};

/// Per-ray obstacle contribution of a ray of direction `dir` hitting at distance d (shared with
/// the GPU kernel): ∇d = −dir. `scale` = 1/N when normalizing by ray count.
RMPB_HD void accumulateRay(const PolicyParams& p, Vec3f dir, float d_m, Vec3f vel, float scale,
                           RmpSum* sum) {
  Vec3f f;
  Sym3f A;
  obstacleRmp(p, -dir, d_m, vel, &f, &A);
  sum->add(A, f, scale);
}

class RayPolicyCpu {
 public:
  /// N ≥ 1 rays (InputError otherwise).
  RayPolicyCpu(int num_rays, const PolicyParams& policy, const RaycastParams& raycast);
  int numRays() const { return static_cast<int>(dirs_.size()); }
  const std::vector<Vec3f>& directions() const { return dirs_; }
  /// Sums the obstacle RMPs of all rays at (x, ẋ). No allocation.
  RayPolicyEval evaluate(const FieldView& esdf, Vec3f x_m, Vec3f v_mps) const;
  /// Per-ray hit distances (negative = no hit within r), for tests and figures.
  void hitDistances(const FieldView& esdf, Vec3f x_m, std::vector<float>& out) const;
  const PolicyParams& policy() const { return policy_; }
  const RaycastParams& raycast() const { return raycast_; }

 private:
  std::vector<Vec3f> dirs_;
  PolicyParams policy_;
  RaycastParams raycast_;
};

/// ESDF policy (baseline, SPEC §1): one query, d = ESDF(x) in metres (signed), ∇d = normalized
/// ESDF gradient. Returns the obstacle sum (one term; zero outside the radius).
RMPB_HD RmpSum esdfObstacleSum(const FieldView& esdf, const PolicyParams& p, bool trilinear,
                               Vec3f x_m, Vec3f v_mps) {
  RmpSum sum;
  if (!esdf.insideGrid(x_m.x, x_m.y, x_m.z)) return sum;
  const float d = trilinear ? esdf.trilinear(x_m.x, x_m.y, x_m.z) : esdf.nearest(x_m.x, x_m.y, x_m.z);
  if (d >= p.radius_m) return sum;
  float g[3];
  esdf.gradient(x_m.x, x_m.y, x_m.z, g);
  const float gn = sqrtf(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
  if (!(gn > 1e-9f)) return sum;
  const Vec3f grad{g[0] / gn, g[1] / gn, g[2] / gn};
  Vec3f f;
  Sym3f A;
  obstacleRmp(p, grad, d, v_mps, &f, &A);
  sum.add(A, f);
  return sum;
}

}  // namespace rmpbench
