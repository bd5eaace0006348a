// Tests of the "chomp" planner through the registry, on voxel maps of analytic worlds.
#include <gtest/gtest.h>

#include "rmpbench/map/voxel_map.h"
#include "rmpbench/planners/planner.h"
#include "rmpbench/sim/collision.h"
#include "rmpbench/worlds/generator.h"
#include "rmpbench/worlds/world.h"

namespace rmpbench {
namespace {

World worldWith(std::vector<CsgNode> obstacles) {
  World w;
  w.bounds = Aabb{Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(10.4, 10.4, 10.4)};
  w.wall_thickness_m = 0.2;
  w.geometry = CsgNode::combine(CsgOp::Union, std::move(obstacles));
  return w;
}

PlanResult planOn(const World& world, double voxel_m, const std::vector<std::string>& overrides,
                  double robot_radius_m = 0.0) {
  MapOptions mo;
  mo.voxel_size_m = voxel_m;
  mo.build_tsdf = false;
  const VoxelMap map = buildMap(world, mo);
  const AnalyticChecker checker(world);
  PlanningContext ctx = makePlanningContext(world, map, checker);
  ctx.sim.robot_radius_m = robot_radius_m;
  const PlannerType& type = PlannerRegistry::instance().get("chomp");
  const nlohmann::json empty = nlohmann::json::object();
  // These tests exercise the `ours` optimizer: it is named first (the default preset is
  // `reference`, tests/chomp/test_chomp_reference.cpp); a preset in `overrides` replaces it.
  std::vector<std::string> all = {"preset=ours"};
  all.insert(all.end(), overrides.begin(), overrides.end());
  const ParamValues values = type.schema.override(type.schema.parse(JsonIn(empty, "chomp")), all);
  return type.make(values)->plan(ctx);
}

void expectCollisionFree(const World& world, const PlanResult& r, double radius_m) {
  ASSERT_GE(r.path_m.size(), 2u);
  for (size_t i = 0; i + 1 < r.path_m.size(); ++i)
    ASSERT_FALSE(world.segmentCollides(r.path_m[i], r.path_m[i + 1], radius_m)) << "segment " << i;
}

TEST(ChompPlanner, RegisteredWithEveryParameter) {
  const PlannerType& type = PlannerRegistry::instance().get("chomp");
  for (const char* name : {"preset", "waypoints", "w_smooth", "w_collision", "epsilon_m", "lambda",
                           "max_iterations", "tolerance", "time_limit_s", "max_step_m", "init",
                           "gradient", "objective", "stop_rule", "solver", "lookup", "fd_step_m"})
    EXPECT_NE(type.schema.find(name), nullptr) << name;
  EXPECT_EQ(type.schema.find("preset")->default_value, "reference");
  EXPECT_EQ(type.schema.find("waypoints")->default_value, 198);  // the `reference` preset value
  EXPECT_EQ(type.schema.find("max_iterations")->default_value, 250);
  EXPECT_EQ(type.schema.find("lambda")->default_value, 1000.0);
}

TEST(ChompPlanner, EmptyWorldSucceedsWithAStraightPath) {
  const World world = worldWith({});
  const PlanResult r = planOn(world, 0.2, {});
  EXPECT_EQ(r.outcome, Outcome::Success);
  ASSERT_EQ(r.path_m.size(), 202u);
  EXPECT_EQ(r.path_m.front(), world.start_m);
  EXPECT_EQ(r.path_m.back(), world.goal_m);
  const Eigen::Vector3d dir = (world.goal_m - world.start_m).normalized();
  double deviation_m = 0;
  for (const Eigen::Vector3d& p : r.path_m) {
    const Eigen::Vector3d v = p - world.start_m;
    deviation_m = std::max(deviation_m, (v - dir * dir.dot(v)).norm());
  }
  EXPECT_LT(deviation_m, 1e-9);
  EXPECT_TRUE(r.stats.at("converged").get<bool>());
  EXPECT_EQ(r.steps, r.stats.at("iterations").get<int>());
}

TEST(ChompPlanner, SphereOnTheLineIsClearedOnTheEsdf) {
  // Radius-1 m sphere 0.1 m off the start–goal line; 0.1 m voxels; judged by the analytic world.
  const World world = worldWith({CsgNode::sphere(Eigen::Vector3d(5.0, 5.1, 5.0), 1.0)});
  const PlanResult r = planOn(world, 0.1, {});
  EXPECT_EQ(r.outcome, Outcome::Success) << r.stats.dump();
  expectCollisionFree(world, r, 0.0);
  EXPECT_GT(r.stats.at("initial_total_cost").get<double>(),
            r.stats.at("final_total_cost").get<double>());
}

TEST(ChompPlanner, SphereRobotKeepsItsRadiusClear) {
  const World world = worldWith({CsgNode::sphere(Eigen::Vector3d(5.0, 5.1, 5.0), 1.0)});
  const PlanResult r = planOn(world, 0.1, {}, 0.2);
  EXPECT_EQ(r.outcome, Outcome::Success) << r.stats.dump();
  expectCollisionFree(world, r, 0.2);
}

TEST(ChompPlanner, ClaimsItsPathAndLeavesTheVerdictToTheRunner) {
  // Random reference worlds: CHOMP returns start..goal and claims it; the runner judges
  // collisions once (tests/experiment: a claimed path through a sphere is recorded `collision`).
  for (uint64_t seed = 0; seed < 5; ++seed) {
    GeneratorConfig gc;
    gc.obstacles = 60;
    gc.seed = seed;
    const World world = generateWorld(gc);
    const PlanResult r = planOn(world, 0.2, {"max_iterations=100"});
    ASSERT_GE(r.path_m.size(), 2u);
    EXPECT_EQ(r.path_m.front(), world.start_m);
    EXPECT_EQ(r.path_m.back(), world.goal_m);
    EXPECT_EQ(r.outcome, Outcome::Success) << "seed " << seed;
    EXPECT_LE(r.steps, 100);
    EXPECT_GT(r.planning_time_s, 0.0);
  }
}

}  // namespace
}  // namespace rmpbench
