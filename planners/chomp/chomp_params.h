#pragma once
/// The one declaration of the CHOMP options (docs/method.md §6): the planner's schema, its
/// parameter parsing and ChompOptimizer::setOptions's validation all derive from it, so their
/// ranges cannot differ. robot_radius_m is not a parameter (it comes from the trial).
#include "chomp/chomp_optimizer.h"
#include "rmpbench/core/declare.h"

namespace rmpbench {
namespace chomp {

template <class V>
void visitParams(V& v, ChompOptions& o) {
  v.field("waypoints", o.waypoints, Range{1, 100000}, "",
          "interior waypoints n (start and goal fixed)");
  v.field("w_smooth", o.w_smooth, Range{0, 1e12}, "",
          "weight of f_smooth = 1/2 |K xi + e|^2 (unscaled K)");
  v.field("w_collision", o.w_collision, Range{0, 1e12}, "",
          "weight of f_obs = sum c(D) |q'| (arc-length)");
  v.field("epsilon_m", o.epsilon_m, Range::above(0, 1e6), "m",
          "clearance epsilon where the obstacle cost starts");
  v.field("lambda", o.lambda, Range::above(0, 1e12), "",
          "step 1/eta with eta = lambda * sqrt(iteration)");
  v.field("max_iterations", o.max_iterations, Range{0, 1e8}, "",
          "iteration cap (the swept CHOMP variant label)");
  v.field("tolerance", o.tolerance, Range{0, 1}, "", "convergence tolerance of stop_rule");
  v.field("time_limit_s", o.time_limit_s, Range::above(0, 1e9), "s",
          "wall-time limit of the optimizer");
  v.field("max_step_m", o.max_step_m, Range{0, 1e6}, "m",
          "largest waypoint move per update; 0 = unlimited");
  v.choice("init", o.init, {{"straight", InitKind::Straight}, {"quintic", InitKind::Quintic}},
           "initial path: straight line, or the line with minimum-jerk (quintic) timing");
  v.choice("gradient", o.gradient,
           {{"functional", GradientKind::Functional}, {"exact", GradientKind::Exact}},
           "obstacle gradient (objective ours): Zucker's functional gradient, or the exact "
           "discrete one");
  v.choice("objective", o.objective,
           {{"ours", Objective::Ours}, {"reference", Objective::Reference}},
           "cost and gradient: ours, or the authors' ((N-1)-scaled smoothness, potential gradient "
           "by central differences)");
  v.choice("stop_rule", o.stop_rule,
           {{"relative", StopRule::Relative}, {"reference", StopRule::Reference}},
           "convergence: |dU| < tolerance |U|, or the authors' |dU|/(U+1) from update 7");
  v.choice("solver", o.solver, {{"banded", Solver::Banded}, {"dense", Solver::Dense}},
           "A^-1 by a tridiagonal Cholesky, or the authors' dense LDLT every update");
  v.choice("lookup", o.lookup,
           {{"trilinear", DistanceLookup::Trilinear}, {"nearest", DistanceLookup::Nearest}},
           "ESDF lookup: trilinear between voxel centres, or the containing voxel");
  v.field("fd_step_m", o.fd_step_m, Range{0, 1e6}, "m",
          "central-difference step of the reference potential gradient; 0 = the voxel size");
}

}  // namespace chomp
}  // namespace rmpbench
