#include "chomp/chomp_planner.h"

#include "chomp/chomp_params.h"
#include "rmpbench/core/error.h"
#include "rmpbench/core/param_archive.h"
#include "rmpbench/core/system.h"
#include "rmpbench/map/voxel_map.h"
#include "rmpbench/sim/collision.h"

namespace rmpbench {
namespace chomp {

void declareChompParams(ParamSchema& s) {
  std::vector<std::pair<std::string, nlohmann::json>> table;
  for (const char* name : {"ours", "reference"})
    table.emplace_back(name, toJson(chompPreset(name)));
  // Default: the authors' optimizer, the form that produced the paper's CHOMP curves
  // (docs/method.md §6.3a); ours is the named alternative beside it.
  s.addPresets("preset", "reference", std::move(table),
               "reference (default: the paper authors' optimizer, dense solve), or ours: gives "
               "every field below; a field given overrides it");
  declareParams(s, chompPreset("reference"));
}

ChompOptions chompOptionsFrom(const ParamValues& v) {
  const ChompOptions base = chompPreset(v.isSet("preset") ? v.getString("preset") : "reference");
  return paramsFrom(v, base);
}

DistanceFn esdfDistance(const FieldView& esdf, DistanceLookup lookup) {
  // core::EsdfDistance: the lookup the GPU batch runs too (same source lines).
  const core::EsdfDistance d{esdf, lookup};
  return [d](const Eigen::Vector3d& p, Eigen::Vector3d* grad) {
    if (!grad) return d.value(p.data());
    double g[3];
    const double v = d.valueAndGradient(p.data(), g);
    *grad = Eigen::Vector3d(g[0], g[1], g[2]);
    return v;
  };
}

ChompOptions resolvedOptions(ChompOptions o, double voxel_m, double robot_radius_m) {
  if (o.fd_step_m == 0.0) o.fd_step_m = voxel_m;
  o.robot_radius_m = robot_radius_m;
  return o;
}

PlanResult chompPlanResult(const PlanningContext& ctx, const Eigen::Matrix3Xd& xi,
                           const ChompSummary& summary) {
  PlanResult result;
  result.path_m.reserve(static_cast<size_t>(xi.cols()) + 2);
  result.path_m.push_back(ctx.start_m);
  for (Eigen::Index i = 0; i < xi.cols(); ++i) result.path_m.push_back(xi.col(i));
  result.path_m.push_back(ctx.goal_m);

  // The optimizer's own verdict is its path; the runner judges collisions and the goal once
  // (docs/method.md §5), so no re-check here (it would also bias the planning time).
  result.outcome = Outcome::Success;
  result.planning_time_s = summary.wall_time_s;
  result.steps = summary.iterations;
  result.stats = {{"iterations", summary.iterations},
                  {"converged", summary.stop_reason == StopReason::Converged},
                  {"stop_reason", stopReasonName(summary.stop_reason)},
                  {"initial_total_cost", summary.initial_cost.total},
                  {"final_smooth_cost", summary.final_cost.smooth},
                  {"final_obstacle_cost", summary.final_cost.obstacle},
                  {"final_total_cost", summary.final_cost.total},
                  {"iterations_per_s",
                   summary.wall_time_s > 0 ? summary.iterations / summary.wall_time_s : 0.0}};
  result.stats.update(iterationStats(summary));
  return result;
}

// 0.2: any positive step, to validate the options now; plan() sets the map's voxel size.
ChompPlanner::ChompPlanner(const ChompOptions& options)
    : options_(options), optimizer_(resolvedOptions(options, 0.2, 0.0)) {}

PlanResult ChompPlanner::plan(const PlanningContext& ctx) {
  RMPB_CHECK(ctx.map != nullptr);
  const FieldView esdf = ctx.map->esdfView();
  const ChompOptions options = resolvedOptions(options_, esdf.voxel_size_m, ctx.sim.robot_radius_m);
  optimizer_.setOptions(options);
  optimizer_.initialize(ctx.start_m, ctx.goal_m);
  const DistanceFn distance = esdfDistance(esdf, options.lookup);
  const ChompSummary summary = optimizer_.optimize(distance);
  return chompPlanResult(ctx, optimizer_.waypoints(), summary);
}

}  // namespace chomp
}  // namespace rmpbench
