#include "chomp/chomp_planner.h"

#include "rmpbench/core/error.h"
#include "rmpbench/core/system.h"
#include "rmpbench/map/voxel_map.h"
#include "rmpbench/sim/collision.h"

namespace rmpbench {
namespace chomp {

void declareChompParams(ParamSchema& s) {
  const nlohmann::json unset;  // null: the preset's value
  s.addChoice("preset", "ours", {"ours", "reference"},
              "ours, or reference (the paper authors' optimizer); sets the fields marked preset");
  s.addInt("waypoints", unset, 1, 100000,
           "interior waypoints n (start and goal fixed); preset: ours 200, reference 198");
  s.addDouble("w_smooth", 0.1, 0.0, 1e12, "weight of f_smooth = 1/2 |K xi + e|^2 (unscaled K)");
  s.addDouble("w_collision", 40.0, 0.0, 1e12, "weight of f_obs = sum c(D) |q'| (arc-length)");
  s.addDouble("epsilon_m", 0.1, 1e-9, 1e6, "clearance epsilon where the obstacle cost starts, m");
  s.addDouble("lambda", 1000.0, 1e-12, 1e12, "step 1/eta with eta = lambda * sqrt(iteration)");
  s.addInt("max_iterations", 250, 0, 100000000, "iteration cap (the swept CHOMP variant label)");
  s.addDouble("tolerance", 1e-4, 0.0, 1.0, "convergence tolerance of stop_rule");
  s.addDouble("time_limit_s", 10.0, 1e-9, 1e9, "wall-time limit of the optimizer, s");
  s.addDouble("max_step_m", 0.0, 0.0, 1e6, "largest waypoint move per update, m; 0 = unlimited");
  s.addChoice("init", "straight", {"straight", "quintic"},
              "initial path: straight line, or the line with minimum-jerk (quintic) timing");
  s.addChoice("gradient", "functional", {"functional", "exact"},
              "obstacle gradient: Zucker's functional gradient, or the exact discrete one");
  auto preset_choice = [&](const char* name, std::vector<std::string> choices, const char* doc) {
    s.add({name, ParamType::Choice, unset, 0, 0, std::move(choices), doc});
  };
  preset_choice("objective", {"ours", "reference"},
                "cost and gradient: ours, or the authors' ((N-1)-scaled smoothness, potential "
                "gradient by central differences); preset");
  preset_choice("stop_rule", {"relative", "reference"},
                "convergence: |dU| < tolerance |U|, or the authors' |dU|/(U+1) from update 7; "
                "preset");
  preset_choice("solver", {"banded", "dense"},
                "A^-1 by a tridiagonal Cholesky, or the authors' dense LDLT every update; preset");
  preset_choice("lookup", {"trilinear", "nearest"},
                "ESDF lookup: trilinear between voxel centres, or the containing voxel; preset");
  s.addDouble("fd_step_m", 0.0, 0.0, 1e6,
              "central-difference step of the reference potential gradient, m; 0 = voxel size");
}

ChompOptions chompOptionsFrom(const ParamValues& v) {
  ChompOptions o = chompPreset(v.getString("preset"));
  if (v.isSet("waypoints")) o.waypoints = static_cast<int>(v.getInt("waypoints"));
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
  if (v.isSet("objective"))
    o.objective = v.getString("objective") == "reference" ? Objective::Reference : Objective::Ours;
  if (v.isSet("stop_rule"))
    o.stop_rule =
        v.getString("stop_rule") == "reference" ? StopRule::Reference : StopRule::Relative;
  if (v.isSet("solver"))
    o.solver = v.getString("solver") == "dense" ? Solver::Dense : Solver::Banded;
  if (v.isSet("lookup"))
    o.lookup =
        v.getString("lookup") == "nearest" ? DistanceLookup::Nearest : DistanceLookup::Trilinear;
  o.fd_step_m = v.getDouble("fd_step_m");
  return o;
}

DistanceFn esdfDistance(const FieldView& esdf, DistanceLookup lookup) {
  if (lookup == DistanceLookup::Nearest) {
    return [esdf](const Eigen::Vector3d& p, Eigen::Vector3d* grad) {
      const float x = static_cast<float>(p.x()), y = static_cast<float>(p.y()),
                  z = static_cast<float>(p.z());
      if (grad) {
        const float h = esdf.voxel_size_m;
        *grad = Eigen::Vector3d(esdf.nearest(x + h, y, z) - esdf.nearest(x - h, y, z),
                                esdf.nearest(x, y + h, z) - esdf.nearest(x, y - h, z),
                                esdf.nearest(x, y, z + h) - esdf.nearest(x, y, z - h)) /
                (2.0 * h);
      }
      return static_cast<double>(esdf.nearest(x, y, z));
    };
  }
  return [esdf](const Eigen::Vector3d& p, Eigen::Vector3d* grad) {
    const float x = static_cast<float>(p.x()), y = static_cast<float>(p.y()),
                z = static_cast<float>(p.z());
    if (grad) {
      float g[3];
      esdf.gradient(x, y, z, g);
      *grad = Eigen::Vector3d(g[0], g[1], g[2]);
    }
    return static_cast<double>(esdf.trilinear(x, y, z));
  };
}

namespace {
/// Options as the optimizer takes them: fd_step_m 0 means `voxel_m`.
ChompOptions resolved(ChompOptions o, double voxel_m) {
  if (o.fd_step_m == 0.0) o.fd_step_m = voxel_m;
  return o;
}
}  // namespace

// 0.2: any positive step, to validate the options now; plan() sets the map's voxel size.
ChompPlanner::ChompPlanner(const ChompOptions& options)
    : options_(options), optimizer_(resolved(options, 0.2)) {}

PlanResult ChompPlanner::plan(const PlanningContext& ctx) {
  RMPB_CHECK(ctx.map != nullptr && ctx.checker != nullptr);
  const FieldView esdf = ctx.map->esdfView();
  ChompOptions options = resolved(options_, esdf.voxel_size_m);
  options.robot_radius_m = ctx.sim.robot_radius_m;
  optimizer_.setOptions(options);
  optimizer_.initialize(ctx.start_m, ctx.goal_m);
  const DistanceFn distance = esdfDistance(esdf, options.lookup);
  const ChompSummary summary = optimizer_.optimize(distance);

  PlanResult result;
  const Eigen::Matrix3Xd& xi = optimizer_.waypoints();
  result.path_m.reserve(static_cast<size_t>(xi.cols()) + 2);
  result.path_m.push_back(ctx.start_m);
  for (Eigen::Index i = 0; i < xi.cols(); ++i) result.path_m.push_back(xi.col(i));
  result.path_m.push_back(ctx.goal_m);

  const double check_t0_s = monotonicSeconds();
  int colliding_segments = 0;
  for (size_t i = 0; i + 1 < result.path_m.size(); ++i)
    if (ctx.checker->segmentCollides(result.path_m[i], result.path_m[i + 1],
                                     ctx.sim.robot_radius_m))
      ++colliding_segments;
  const double check_s = monotonicSeconds() - check_t0_s;

  result.outcome = colliding_segments == 0 ? Outcome::Success : Outcome::Collision;
  result.planning_time_s = summary.wall_time_s;
  result.steps = summary.iterations;
  result.stats = {{"iterations", summary.iterations},
                  {"converged", summary.stop_reason == StopReason::Converged},
                  {"stop_reason", stopReasonName(summary.stop_reason)},
                  {"initial_total_cost", summary.initial_cost.total},
                  {"final_smooth_cost", summary.final_cost.smooth},
                  {"final_obstacle_cost", summary.final_cost.obstacle},
                  {"final_total_cost", summary.final_cost.total},
                  {"colliding_segments", colliding_segments},
                  {"collision_check_s", check_s},
                  {"iterations_per_s",
                   summary.wall_time_s > 0 ? summary.iterations / summary.wall_time_s : 0.0}};
  result.stats.update(iterationStats(summary));
  return result;
}

}  // namespace chomp
}  // namespace rmpbench
