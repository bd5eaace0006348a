#include "chomp/chomp_planner.h"

#include "rmpbench/core/error.h"
#include "rmpbench/core/system.h"
#include "rmpbench/map/voxel_map.h"
#include "rmpbench/sim/collision.h"

namespace rmpbench {
namespace chomp {

void declareChompParams(ParamSchema& s) {
  s.addInt("waypoints", 200, 1, 100000, "interior waypoints n (start and goal fixed)");
  s.addDouble("w_smooth", 0.1, 0.0, 1e12, "weight of f_smooth = 1/2 |K xi + e|^2 (unscaled K)");
  s.addDouble("w_collision", 40.0, 0.0, 1e12, "weight of f_obs = sum c(D) |q'| (arc-length)");
  s.addDouble("epsilon_m", 0.1, 1e-9, 1e6, "clearance epsilon where the obstacle cost starts, m");
  s.addDouble("lambda", 1000.0, 1e-12, 1e12, "step 1/eta with eta = lambda * sqrt(iteration)");
  s.addInt("max_iterations", 250, 0, 100000000, "iteration cap (the swept CHOMP variant label)");
  s.addDouble("tolerance", 1e-4, 0.0, 1.0, "converged when |dU| <= tolerance * |U|");
  s.addDouble("time_limit_s", 10.0, 1e-9, 1e9, "wall-time limit of the optimizer, s");
  s.addDouble("max_step_m", 0.0, 0.0, 1e6, "largest waypoint move per update, m; 0 = unlimited");
  s.addChoice("init", "straight", {"straight", "quintic"},
              "initial path: straight line, or the line with minimum-jerk (quintic) timing");
  s.addChoice("gradient", "functional", {"functional", "exact"},
              "obstacle gradient: Zucker's functional gradient, or the exact discrete one");
}

ChompOptions chompOptionsFrom(const ParamValues& v) {
  ChompOptions o;
  o.waypoints = static_cast<int>(v.getInt("waypoints"));
  o.w_smooth = v.getDouble("w_smooth");
  o.w_collision = v.getDouble("w_collision");
  o.epsilon_m = v.getDouble("epsilon_m");
  o.lambda = v.getDouble("lambda");
  o.max_iterations = static_cast<int>(v.getInt("max_iterations"));
  o.tolerance = v.getDouble("tolerance");
  o.time_limit_s = v.getDouble("time_limit_s");
  o.max_step_m = v.getDouble("max_step_m");
  o.init = v.getString("init") == "quintic" ? InitKind::Quintic : InitKind::Straight;
  o.gradient = v.getString("gradient") == "exact" ? GradientKind::Exact : GradientKind::Functional;
  return o;
}

DistanceFn esdfDistance(const FieldView& esdf) {
  return [esdf](const Eigen::Vector3d& p, Eigen::Vector3d* grad) {
    const float x = static_cast<float>(p.x()), y = static_cast<float>(p.y()),
                z = static_cast<float>(p.z());
    float g[3];
    esdf.gradient(x, y, z, g);
    *grad = Eigen::Vector3d(g[0], g[1], g[2]);
    return static_cast<double>(esdf.trilinear(x, y, z));
  };
}

ChompPlanner::ChompPlanner(const ChompOptions& options) : optimizer_(options) {}

PlanResult ChompPlanner::plan(const PlanningContext& ctx) {
  RMPB_CHECK(ctx.map != nullptr);
  ChompOptions options = optimizer_.options();
  options.robot_radius_m = ctx.sim.robot_radius_m;
  optimizer_.setOptions(options);
  optimizer_.initialize(ctx.start_m, ctx.goal_m);
  const DistanceFn distance = esdfDistance(ctx.map->esdfView());
  const ChompSummary summary = optimizer_.optimize(distance);

  PlanResult result;
  const Eigen::Matrix3Xd& xi = optimizer_.waypoints();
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
  return result;
}

}  // namespace chomp
}  // namespace rmpbench
