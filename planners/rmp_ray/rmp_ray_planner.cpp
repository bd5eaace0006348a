// rmp-ray: the paper's planner. N Halton rays sphere-traced through the ESDF (FieldRaySource), one
// obstacle RMP per ray, combined with the goal attractor (ObstacleReactivePolicy) and integrated in
// closed loop (simulateReactive).
#include <memory>

#include "rmp_ray/rmp_ray_gpu.h"
#include "rmp_ray/rmp_ray_options.h"
#include "rmpbench/core/param_archive.h"
#include "rmpbench/map/voxel_map.h"
#include "rmpbench/planners/planner.h"
#include "rmpbench/policy/presets.h"
#include "rmpbench/policy/ray_policy.h"
#include "rmpbench/sim/field_sources.h"
#include "rmpbench/sim/reactive.h"

namespace rmpbench {

namespace {

class RmpRayPlanner final : public Planner {
 public:
  explicit RmpRayPlanner(const ParamValues& v)
      : values_(v), policy_(policyParamsFrom(v)), options_(paramsFrom<RmpRayOptions>(v)) {}

  PlanResult plan(const PlanningContext& ctx) override {
    const RaycastParams rp = raycastParamsFrom(values_, policy_, ctx.map->grid.voxel_size_m);
    if (!cpu_ || cpu_voxel_m_ != ctx.map->grid.voxel_size_m) {
      cpu_ = std::make_unique<RayPolicyCpu>(options_.rays, policy_, rp);  // once per map resolution
      cpu_voxel_m_ = ctx.map->grid.voxel_size_m;
    }
    FieldRaySource source(*cpu_, ctx.map->esdfView());
    ObstacleReactivePolicy policy(policy_, source, options_.observation_period_s);
    PlanResult r = simulateReactive(policy, ctx);
    r.stats["rays"] = options_.rays;
    if (options_.observation_period_s > 0) r.stats["observations"] = policy.observations();
    return r;
  }

 private:
  ParamValues values_;
  PolicyParams policy_;
  RmpRayOptions options_;
  std::unique_ptr<RayPolicyCpu> cpu_;
  double cpu_voxel_m_ = 0;
};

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
