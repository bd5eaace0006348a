// esdf: the baseline of the paper (§III-C): one obstacle RMP per step from the ESDF pair
// (EsdfPairSource: distance d, direction −∇d̂), combined with the goal attractor
// (ObstacleReactivePolicy) and integrated in closed loop (simulateReactive).
#include <memory>

#include "rmpbench/map/voxel_map.h"
#include "rmpbench/planners/planner.h"
#include "rmpbench/policy/presets.h"
#include "rmpbench/sim/field_sources.h"
#include "rmpbench/sim/reactive.h"

namespace rmpbench {

namespace {

class EsdfPlanner final : public Planner {
 public:
  explicit EsdfPlanner(const ParamValues& v)
      : policy_(policyParamsFrom(v)),
        trilinear_(v.getString("lookup") == "trilinear"),
        observation_period_s_(v.getDouble("observation_period_s")) {}
  PlanResult plan(const PlanningContext& ctx) override {
    EsdfPairSource source(policy_, trilinear_, ctx.map->esdfView());
    ObstacleReactivePolicy policy(policy_, source, observation_period_s_);
    PlanResult r = simulateReactive(policy, ctx);
    if (observation_period_s_ > 0) r.stats["observations"] = policy.observations();
    return r;
  }

 private:
  PolicyParams policy_;
  bool trilinear_;
  double observation_period_s_;
};

}  // namespace

void registerEsdfPlanner(PlannerRegistry& registry) {
  PlannerType t;
  t.type = "esdf";
  t.doc = "ESDF-gradient RMP baseline: one obstacle policy from the ESDF distance and gradient";
  declarePolicyParams(t.schema);
  t.schema.addChoice("lookup", "trilinear", {"nearest", "trilinear"},
                     "ESDF distance lookup (the gradient is always trilinear central differences)");
  t.schema.addDouble("observation_period_s", 0.0, 0.0, 1e3,
                     "time between observations (s; the last ESDF pair is held in between); "
                     "0 = observe every control step");
  t.make = [](const ParamValues& v) { return std::make_unique<EsdfPlanner>(v); };
  registry.add(std::move(t));
}

}  // namespace rmpbench
