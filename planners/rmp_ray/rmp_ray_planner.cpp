// rmp-ray: the paper's planner. N Halton rays sphere-traced through the ESDF, one obstacle RMP per
// ray, combined with the goal attractor and integrated in closed loop.
#include <memory>

#include "rmpbench/core/param_archive.h"
#include "rmp_ray/rmp_ray_gpu.h"
#include "rmpbench/map/voxel_map.h"
#include "rmpbench/planners/planner.h"
#include "rmpbench/policy/presets.h"
#include "rmpbench/policy/ray_policy.h"
#include "rmpbench/sim/reactive.h"

namespace rmpbench {

namespace {

Vec3f toVec3f(const Eigen::Vector3d& v) {
  return Vec3f{static_cast<float>(v.x()), static_cast<float>(v.y()), static_cast<float>(v.z())};
}

class RayReactivePolicy final : public ReactivePolicy {
 public:
  RayReactivePolicy(const RayPolicyCpu& rays, FieldView esdf) : rays_(rays), esdf_(esdf) {}
  Eigen::Vector3d acceleration(const Eigen::Vector3d& x, const Eigen::Vector3d& v,
                               const Eigen::Vector3d& goal) override {
    const Vec3f xf = toVec3f(x), vf = toVec3f(v);
    const RayPolicyEval e = rays_.evaluate(esdf_, xf, vf);
    const Vec3f fa = attractorForce(rays_.policy(), xf, toVec3f(goal), vf);
    double f[3];
    combineWithAttractor(e.obstacles, fa, rays_.policy().zero_threshold, f);
    return Eigen::Vector3d(f[0], f[1], f[2]);
  }

 private:
  const RayPolicyCpu& rays_;
  FieldView esdf_;
};

class RmpRayPlanner final : public Planner {
 public:
  explicit RmpRayPlanner(const ParamValues& v)
      : values_(v), policy_(policyParamsFrom(v)), rays_(static_cast<int>(v.getInt("rays"))) {}

  PlanResult plan(const PlanningContext& ctx) override {
    const RaycastParams rp = raycastParamsFrom(values_, policy_, ctx.map->grid.voxel_size_m);
    if (!cpu_ || cpu_voxel_m_ != ctx.map->grid.voxel_size_m) {
      cpu_ = std::make_unique<RayPolicyCpu>(rays_, policy_, rp);  // once per map resolution
      cpu_voxel_m_ = ctx.map->grid.voxel_size_m;
    }
    RayReactivePolicy policy(*cpu_, ctx.map->esdfView());
    PlanResult r = simulateReactive(policy, ctx);
    r.stats["rays"] = rays_;
    return r;
  }

 private:
  ParamValues values_;
  PolicyParams policy_;
  int rays_;
  std::unique_ptr<RayPolicyCpu> cpu_;
  double cpu_voxel_m_ = 0;
};

/// rmp-ray's own parameter (the policy and raycast ones are declared in presets.h, raycast.h).
struct RmpRayOptions {
  int rays = 1024;
};
template <class V>
void visitParams(V& v, RmpRayOptions& o) {
  v.field("rays", o.rays, Range{1, 1 << 24}, "", "number of Halton rays N (paper: n², n = 4…256)");
}

}  // namespace

void registerRmpRayPlanner(PlannerRegistry& registry) {
  PlannerType t;
  t.type = "rmp-ray";
  t.doc = "raycasting RMP planner (paper): N Halton rays through the ESDF, one RMP per ray";
  declareParams(t.schema, RmpRayOptions{});
  declarePolicyParams(t.schema);
  declareRaycastParams(t.schema);
  t.make = [](const ParamValues& v) { return std::make_unique<RmpRayPlanner>(v); };
  t.make_batch = rmpRayBatchFactory();
  registry.add(std::move(t));
}

}  // namespace rmpbench
