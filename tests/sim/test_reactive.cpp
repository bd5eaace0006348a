// Closed-loop behaviour of the reactive planners on hand-made worlds.
#include <gtest/gtest.h>

#include "rmpbench/map/voxel_map.h"
#include "rmpbench/planners/planner.h"
#include "rmpbench/sim/collision.h"
#include "rmpbench/sim/metrics.h"
#include "rmpbench/worlds/world.h"

using namespace rmpbench;

namespace {

World emptyWorld() {
  World w;
  w.bounds = {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(10.4, 10.4, 10.4)};
  w.wall_thickness_m = 0.2;
  w.geometry = CsgNode::combine(CsgOp::Union, {});
  return w;
}

PlanResult planOnce(const std::string& type, const nlohmann::json& params, const World& w,
                    double voxel_m = 0.2) {
  const PlannerType& t = PlannerRegistry::instance().get(type);
  auto planner = t.make(t.schema.parse(JsonIn(params, "planner")));
  MapOptions mo;
  mo.voxel_size_m = voxel_m;
  const VoxelMap map = buildMap(w, mo);
  AnalyticChecker checker(w);
  return planner->plan(makePlanningContext(w, map, checker));
}

}  // namespace

TEST(RmpRay, EmptyWorldGoesStraightToTheGoal) {
  const World w = emptyWorld();
  const PlanResult r = planOnce("rmp-ray", {{"rays", 1024}}, w);
  ASSERT_EQ(r.outcome, Outcome::Success);
  EXPECT_LE((r.path_m.back() - w.goal_m).norm(), 0.05);
  // The walls are symmetric about the start–goal diagonal, so the path stays on it.
  EXPECT_GT(smoothness(r.path_m), 0.999);
  EXPECT_NEAR(pathLength(r.path_m), (w.goal_m - w.start_m).norm(), 0.01 * 13.86);
}

TEST(RmpRay, SphereOnTheLineIsAvoided) {
  World w = emptyWorld();
  // Slightly off the diagonal so the symmetric saddle is not hit exactly.
  w.geometry = CsgNode::combine(CsgOp::Union, {CsgNode::sphere({5.2, 5.0, 4.8}, 1.2)});
  const PlanResult r = planOnce("rmp-ray", {{"rays", 1024}}, w);
  EXPECT_EQ(r.outcome, Outcome::Success) << outcomeName(r.outcome);
  EXPECT_GT(minClearance(w, r.path_m), 0.0);
  EXPECT_GT(pathLength(r.path_m), (w.goal_m - w.start_m).norm());  // it went around
}

TEST(Esdf, EmptyWorldWithoutWallsSucceeds) {
  // Without walls (in the walled arena the single nearest-wall term at the goal, 1.2 m from three
  // walls, outweighs the attractor: the ESDF baseline's known weakness).
  World w = emptyWorld();
  w.wall_thickness_m = 0.0;
  const PlanResult r = planOnce("esdf", nlohmann::json::object(), w);
  EXPECT_EQ(r.outcome, Outcome::Success);
  EXPECT_GT(smoothness(r.path_m), 0.999);
}

TEST(Reactive, IntegratorsDifferButBothReachTheGoal) {
  const World w = emptyWorld();
  const PlannerType& t = PlannerRegistry::instance().get("rmp-ray");
  for (auto integ : {Integrator::Trapezoidal, Integrator::Euler}) {
    auto planner = t.make(t.schema.parse(JsonIn(nlohmann::json{{"rays", 256}}, "p")));
    MapOptions mo;
    const VoxelMap map = buildMap(w, mo);
    AnalyticChecker checker(w);
    PlanningContext ctx = makePlanningContext(w, map, checker);
    ctx.sim.integrator = integ;
    const PlanResult r = planner->plan(ctx);
    EXPECT_EQ(r.outcome, Outcome::Success);
  }
}

TEST(Reactive, StepBudgetGivesTimeout) {
  const World w = emptyWorld();
  const PlannerType& t = PlannerRegistry::instance().get("rmp-ray");
  auto planner = t.make(t.schema.parse(JsonIn(nlohmann::json{{"rays", 64}}, "p")));
  const VoxelMap map = buildMap(w, MapOptions{});
  AnalyticChecker checker(w);
  PlanningContext ctx = makePlanningContext(w, map, checker);
  ctx.sim.max_steps = 10;
  const PlanResult r = planner->plan(ctx);
  EXPECT_EQ(r.outcome, Outcome::Timeout);
  EXPECT_EQ(r.steps, 10);
  EXPECT_EQ(r.path_m.size(), 11u);
}

namespace {

/// A cup open toward the start, its bottom between the start and the goal: the attractor pulls
/// the robot into it and the obstacle terms hold it off the bottom, a local minimum.
World cupWorld() {
  World w = emptyWorld();
  const double lo = 3.2, hi = 7.2, t = 0.4, c = 0.5 * (lo + hi);
  const double x0 = 3.8, x1 = 6.4;  // the cup's extent along x; bottom at x1 − t … x1
  using V = Eigen::Vector3d;
  w.geometry = CsgNode::combine(
      CsgOp::Union,
      {CsgNode::box(V(x1 - 0.5 * t, c, c), V(t, hi - lo, hi - lo)),                // bottom
       CsgNode::box(V(0.5 * (x0 + x1), lo + 0.5 * t, c), V(x1 - x0, t, hi - lo)),  // y sides
       CsgNode::box(V(0.5 * (x0 + x1), hi - 0.5 * t, c), V(x1 - x0, t, hi - lo)),
       CsgNode::box(V(0.5 * (x0 + x1), c, lo + 0.5 * t), V(x1 - x0, hi - lo, t)),  // z sides
       CsgNode::box(V(0.5 * (x0 + x1), c, hi - 0.5 * t), V(x1 - x0, hi - lo, t))});
  w.start_m = V(1.5, c + 0.05, c - 0.03);
  w.goal_m = V(9.0, c, c);
  return w;
}

}  // namespace

TEST(Reactive, CupTrapEndsStuck) {
  // The local minimum of a purely reactive policy: neither a collision nor a timeout but stuck,
  // within the step budget, in front of the cup's bottom.
  const World w = cupWorld();
  for (const char* type : {"rmp-ray", "esdf"}) {
    SCOPED_TRACE(type);
    const nlohmann::json params =
        std::string(type) == "rmp-ray" ? nlohmann::json{{"rays", 1024}} : nlohmann::json::object();
    const PlanResult r = planOnce(type, params, w);
    EXPECT_EQ(r.outcome, Outcome::Stuck) << outcomeName(r.outcome) << " after " << r.steps;
    EXPECT_LT(r.steps, 2000);
    EXPECT_GT(minClearance(w, r.path_m), 0.0);
    EXPECT_GT(r.path_m.back().x(), 3.8);  // inside the cup
    EXPECT_LT(r.path_m.back().x(), 6.0);
  }
}

TEST(Esdf, ClosedLoopPassesOneSphere) {
  // One sphere near the start–goal line, no walls (see EmptyWorldWithoutWallsSucceeds): the ESDF
  // pair pushes the robot around it. With the gradient's sign flipped it would be pulled in.
  World w = emptyWorld();
  w.wall_thickness_m = 0.0;
  w.geometry = CsgNode::combine(CsgOp::Union, {CsgNode::sphere({5.4, 5.0, 4.9}, 1.0)});
  // metres (r = 2.4 m) keeps more than 0.1 m; the default reference form acts in voxel units
  // (r = 2.4 voxels = 0.48 m, docs/method.md §1.8) and passes closer.
  for (const auto& [preset, clearance] : {std::pair<const char*, double>{"metres", 0.1},
                                          std::pair<const char*, double>{"reference", 0.05}}) {
    SCOPED_TRACE(preset);
    const PlanResult r = planOnce("esdf", {{"preset", preset}}, w);
    EXPECT_EQ(r.outcome, Outcome::Success) << outcomeName(r.outcome) << " after " << r.steps;
    EXPECT_GT(minClearance(w, r.path_m), clearance);
    EXPECT_GT(pathLength(r.path_m), (w.goal_m - w.start_m).norm() + 0.01);  // it went around
  }
}
