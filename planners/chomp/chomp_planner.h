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
