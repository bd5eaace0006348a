// esdf: the baseline of the paper (§III-C): one obstacle RMP per step from the ESDF pair
// (EsdfPairSource: distance d, direction −∇d̂), combined with the goal attractor
// (ObstacleReactivePolicy) and integrated in closed loop (simulateReactive).
#include <memory>

#include "rmpbench/core/param_archive.h"
#include "rmpbench/map/voxel_map.h"
#include "rmpbench/planners/planner.h"
#include "rmpbench/policy/presets.h"
#include "rmpbench/sim/field_sources.h"
#include "rmpbench/sim/reactive.h"

namespace rmpbench {

namespace {

/// esdf's own parameter (the policy ones are declared in presets.h).
struct EsdfOptions {
  bool trilinear = true;
  double observation_period_s = 0.0;
};
template <class V>
void visitParams(V& v, EsdfOptions& o) {
  v.choice("lookup", o.trilinear, {{"nearest", false}, {"trilinear", true}},
           "ESDF distance lookup (the gradient is always trilinear central differences)");
  v.field("observation_period_s", o.observation_period_s, Range{0, 1e3}, "s",
          "time between observations (the last ESDF pair is held in between); 0 = observe every "
          "control step");
}

class EsdfPlanner final : public Planner {
 public:
  explicit EsdfPlanner(const ParamValues& v)
      : policy_(policyParamsFrom(v)), options_(paramsFrom<EsdfOptions>(v)) {}
  PlanResult plan(const PlanningContext& ctx) override {
    EsdfPairSource source(policy_, options_.trilinear, ctx.map->esdfView());
    ObstacleReactivePolicy policy(policy_, source, options_.observation_period_s);
    PlanResult r = simulateReactive(policy, ctx);
    if (options_.observation_period_s > 0) r.stats["observations"] = policy.observations();
    return r;
  }

 private:
  PolicyParams policy_;
  EsdfOptions options_;
};

}  // namespace

void registerEsdfPlanner(PlannerRegistry& registry) {
  PlannerType t;
  t.type = "esdf";
  t.doc = "ESDF-gradient RMP baseline: one obstacle policy from the ESDF distance and gradient";
  declarePolicyParams(t.schema);
  declareParams(t.schema, EsdfOptions{});
  t.make = [](const ParamValues& v) { return std::make_unique<EsdfPlanner>(v); };
  registry.add(std::move(t));
}

}  // namespace rmpbench
