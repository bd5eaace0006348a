// esdf: the baseline of the paper (§III-C): one obstacle RMP per step from the ESDF distance (m,
// signed) and its normalized gradient, combined with the goal attractor.
#include <memory>

#include "rmpbench/core/param_archive.h"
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

class EsdfReactivePolicy final : public ReactivePolicy {
 public:
  EsdfReactivePolicy(const PolicyParams& p, bool trilinear, FieldView esdf)
      : p_(p), trilinear_(trilinear), esdf_(esdf) {}
  Eigen::Vector3d acceleration(const Eigen::Vector3d& x, const Eigen::Vector3d& v,
                               const Eigen::Vector3d& goal) override {
    const Vec3f xf = toVec3f(x), vf = toVec3f(v);
    const RmpSum obs = esdfObstacleSum(esdf_, p_, trilinear_, xf, vf);
    double f[3];
    combineWithAttractor(obs, attractorForce(p_, xf, toVec3f(goal), vf), p_.zero_threshold, f);
    return Eigen::Vector3d(f[0], f[1], f[2]);
  }

 private:
  PolicyParams p_;
  bool trilinear_;
  FieldView esdf_;
};

class EsdfPlanner final : public Planner {
 public:
  explicit EsdfPlanner(const ParamValues& v)
      : policy_(policyParamsFrom(v)), trilinear_(v.getString("lookup") == "trilinear") {}
  PlanResult plan(const PlanningContext& ctx) override {
    EsdfReactivePolicy policy(policy_, trilinear_, ctx.map->esdfView());
    return simulateReactive(policy, ctx);
  }

 private:
  PolicyParams policy_;
  bool trilinear_;
};

/// esdf's own parameter (the policy ones are declared in presets.h).
struct EsdfOptions {
  bool trilinear = true;
};
template <class V>
void visitParams(V& v, EsdfOptions& o) {
  v.choice("lookup", o.trilinear, {{"nearest", false}, {"trilinear", true}},
           "ESDF distance lookup (the gradient is always trilinear central differences)");
}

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
