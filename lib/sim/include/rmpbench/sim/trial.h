#pragma once
/// Types of one planning trial shared by every planner and the runner: the problem a planner
/// sees, its outcome, and the path it produced.
#include <Eigen/Core>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "rmpbench/sim/sim_settings.h"

namespace rmpbench {

class World;
struct VoxelMap;
class CollisionChecker;

/// Outcome of a trial. Success: reached the goal collision-free within the budget. Error: the
/// trial threw (the runner records the message and goes on); never a planner's own verdict.
enum class Outcome { Success, Collision, Stuck, Timeout, NoSolution, Error };
/// "success", "collision", "stuck", "timeout", "no_solution", "error"
const char* outcomeName(Outcome o);

/// Everything a planner may read for one trial; owned by the runner, valid during plan().
struct PlanningContext {
  const World* world = nullptr;   ///< the true (analytic) world
  const VoxelMap* map = nullptr;  ///< voxel map built from it (ESDF/TSDF)
  /// Judge of collisions (analytic or FCL). Never null in a trial: the runner always provides
  /// it; a planner may use it in its loop but the runner judges the returned path once.
  const CollisionChecker* checker = nullptr;
  Eigen::Vector3d start_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d goal_m = Eigen::Vector3d::Zero();
  uint64_t seed = 0;  ///< trial seed for stochastic planners
  SimSettings sim;    ///< integrator, dt, budgets, robot radius
};

/// The context of a trial from world.start_m to world.goal_m on `map`, judged by `checker`.
PlanningContext makePlanningContext(const World& world, const VoxelMap& map,
                                    const CollisionChecker& checker, const SimSettings& sim = {},
                                    uint64_t seed = 0);

/// What a planner returns. The runner computes the common metrics from `path_m`.
struct PlanResult {
  Outcome outcome = Outcome::NoSolution;  ///< the planner's own verdict (runner re-checks)
  std::vector<Eigen::Vector3d> path_m;    ///< positions, start first
  /// Planning time, one definition for every planner (docs/method.md §5): the compute the
  /// planner spends producing its path (reactive: observation, obstacle sum, combination and
  /// integration of every step; CHOMP: the optimizer; OMPL: solve + simplify), never what the
  /// simulator or the runner does to judge it (collision checks, goal tests). Per-stage seconds
  /// go in stats["timers"] (e.g. "policy", "integrate", "collision").
  double planning_time_s = 0;
  int steps = 0;                                    ///< integration steps or optimizer iterations
  nlohmann::json stats = nlohmann::json::object();  ///< planner-specific figures
};

}  // namespace rmpbench
