// esdf: the baseline of the paper (§III-C): one obstacle RMP per step from one ESDF pair
// (esdf::EsdfSource, in the form of its preset: docs/method.md §1.8), combined with the goal
// attractor (ObstacleReactivePolicy) and integrated in closed loop (simulateReactive).
#include <memory>

#include "esdf/esdf_form.h"
#include "rmpbench/core/param_archive.h"
#include "rmpbench/map/voxel_map.h"
#include "rmpbench/planners/planner.h"
#include "rmpbench/policy/presets.h"
#include "rmpbench/sim/reactive.h"

namespace rmpbench {

namespace {

class EsdfPlanner final : public Planner {
 public:
  explicit EsdfPlanner(const ParamValues& v) {
    const esdf::Preset& base =
        esdf::preset(v.isSet("preset") ? v.getString("preset") : esdf::presets().front().name);
    policy_ = paramsFrom(v, base.policy);
    options_ = paramsFrom(v, base.options);
  }
  PlanResult plan(const PlanningContext& ctx) override {
    esdf::EsdfSource source(policy_, options_, ctx.map->esdfView());
    ObstacleReactivePolicy policy(policy_, source, options_.observation_period_s);
    PlanResult r = simulateReactive(policy, ctx);
    if (options_.observation_period_s > 0) r.stats["observations"] = policy.observations();
    return r;
  }

 private:
  PolicyParams policy_;
  esdf::EsdfOptions options_;
};

}  // namespace

void registerEsdfPlanner(PlannerRegistry& registry) {
  PlannerType t;
  t.type = "esdf";
  t.doc = "ESDF RMP baseline: one obstacle policy per step from one distance-field pair";
  std::vector<std::pair<std::string, nlohmann::json>> table;
  for (const auto& p : esdf::presets()) {
    nlohmann::json values = toJson(p.policy);
    values.update(toJson(p.options));
    table.emplace_back(p.name, std::move(values));
  }
  const esdf::Preset& def = esdf::presets().front();
  t.schema.addPresets("preset", def.name, std::move(table),
                      "reference (published code: voxel units, nearest voxel, nearest-site "
                      "direction), paper (the same, nu_rep 1.4), metres (signed metres, "
                      "trilinear, central differences): gives every field below");
  declareParams(t.schema, def.policy);
  declareParams(t.schema, def.options);
  // The policy table's words are the ray planner's (rays, metres); here there is one pair per
  // step and its distance is in `units` (docs/method.md §1.8).
  t.schema
      .redescribe("radius_m",
                  "policy radius r, in `units` (voxels: 2.4 = 2.4 voxels): a distance d >= r "
                  "gives no obstacle policy",
                  "")
      .redescribe("nu_rep_m",
                  "obstacle repulsive length scale ν_rep, in `units` (voxels by default; the _m "
                  "is the shared name's, not the unit)",
                  "")
      .redescribe("eta_damp",
                  "obstacle damping gain η_damp, 1/m in either `units` (d/ν_damp has none, the "
                  "velocity is in m/s)",
                  "1/m")
      .redescribe("nu_damp_m",
                  "obstacle damping length scale ν_damp, in `units` (voxels by default; the _m "
                  "is the shared name's, not the unit)",
                  "")
      .redescribe("normalize_by_rays",
                  "no effect here: the one pair per step has scale 1 (kept so the policy presets "
                  "apply unchanged)",
                  "");
  t.make = [](const ParamValues& v) { return std::make_unique<EsdfPlanner>(v); };
  registry.add(std::move(t));
}

}  // namespace rmpbench
