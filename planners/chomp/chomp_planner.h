#pragma once
/// The "chomp" planner: CHOMP (chomp_optimizer.h) on the ESDF of the trial's voxel map (trilinear
/// or nearest lookup), judged by the trial's collision checker.
#include <memory>

#include "chomp/chomp_optimizer.h"
#include "rmpbench/core/params.h"
#include "rmpbench/map/field_view.h"
#include "rmpbench/planners/planner.h"

namespace rmpbench {
namespace chomp {

/// Declares the chomp parameters (preset, then every ChompOptions field of chomp_params.h) with
/// the `ours` preset's values as defaults (docs/method.md §6).
void declareChompParams(ParamSchema& schema);
/// Reads validated values back into options (robot_radius_m stays 0: it comes from the trial).
ChompOptions chompOptionsFrom(const ParamValues& values);

/// Distance callable on an ESDF view (metres). Trilinear: trilinear value and FieldView's
/// central-difference gradient (one-voxel step). Nearest: the value of the voxel containing p
/// (as the authors read theirs) and the central difference of the neighbour voxels. Outside the
/// grid the field is clamped to its border (FieldView).
DistanceFn esdfDistance(const FieldView& esdf, DistanceLookup lookup = DistanceLookup::Trilinear);

/// The options plan() runs with on a map of `voxel_m` for a robot of `robot_radius_m`: fd_step_m
/// 0 becomes the voxel size (CPU planner and GPU batch alike).
ChompOptions resolvedOptions(ChompOptions o, double voxel_m, double robot_radius_m);
/// The PlanResult of an optimized trajectory (path start, waypoints, goal; outcome Success for
/// the runner to judge; planning_time_s = summary.wall_time_s; steps and stats per
/// planners/chomp/README.md). The CPU planner and the GPU batch both build theirs with it.
PlanResult chompPlanResult(const PlanningContext& ctx, const Eigen::Matrix3Xd& waypoints,
                           const ChompSummary& summary);

/// CHOMP planner; keeps the optimizer (and its buffers) between trials.
class ChompPlanner final : public Planner {
 public:
  explicit ChompPlanner(const ChompOptions& options);
  /// Optimizes a path from ctx.start_m to ctx.goal_m on ctx.map's ESDF and claims Success; the
  /// runner judges the path (collisions per ctx.checker, the goal) once.
  PlanResult plan(const PlanningContext& ctx) override;

 private:
  ChompOptions options_;  ///< as given (fd_step_m 0 = the map's voxel size)
  ChompOptimizer optimizer_;
};

}  // namespace chomp
}  // namespace rmpbench
