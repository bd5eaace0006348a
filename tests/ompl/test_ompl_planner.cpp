// The "ompl" planner type: paths found, collision-free against the analytic world, seeded
// determinism, and parameter validation.
#include <gtest/gtest.h>

#include <string>
#include <thread>
#include <vector>

#include "rmpbench/collision/fcl_checker.h"
#include "rmpbench/core/error.h"
#include "rmpbench/planners/planner.h"
#include "rmpbench/sim/collision.h"
#include "rmpbench/worlds/generator.h"
#include "rmpbench/worlds/world.h"

namespace rmpbench {
namespace {

using Eigen::Vector3d;
using nlohmann::json;

World arena() {
  World w;
  w.bounds = Aabb{Vector3d(0, 0, 0), Vector3d(10.4, 10.4, 10.4)};
  w.wall_thickness_m = 0.2;
  w.geometry = CsgNode::combine(CsgOp::Union, {});
  return w;
}

World boxWorld() {
  World w = arena();
  w.geometry.children.push_back(CsgNode::box(Vector3d(5, 5, 5), Vector3d(6, 6, 6)));
  return w;
}

const PlannerType& omplType() { return PlannerRegistry::instance().get("ompl"); }

std::unique_ptr<Planner> makeOmpl(const json& params) {
  return omplType().make(omplType().schema.parse(JsonIn(params, "planner")));
}

PlanningContext context(const World& w, const CollisionChecker& checker, uint64_t seed,
                        double radius_m = 0.0) {
  PlanningContext ctx;
  ctx.world = &w;
  ctx.checker = &checker;
  ctx.start_m = w.start_m;
  ctx.goal_m = w.goal_m;
  ctx.seed = seed;
  ctx.sim.robot_radius_m = radius_m;
  return ctx;
}

/// The path starts at start, ends at goal and no segment touches the analytic world.
void expectValidPath(const World& w, const PlanResult& r, double radius_m) {
  ASSERT_EQ(r.outcome, Outcome::Success) << r.stats.dump();
  ASSERT_GE(r.path_m.size(), 2u);
  EXPECT_LT((r.path_m.front() - w.start_m).norm(), 1e-9);
  EXPECT_LT((r.path_m.back() - w.goal_m).norm(), 1e-6);
  for (size_t i = 1; i < r.path_m.size(); ++i)
    EXPECT_FALSE(w.segmentCollides(r.path_m[i - 1], r.path_m[i], radius_m)) << "segment " << i;
  EXPECT_GT(r.planning_time_s, 0.0);
  // Its stages, for the summary's timers_s: they make up the planning time.
  const nlohmann::json& tm = r.stats.at("timers");
  EXPECT_EQ(tm.at("ompl/solve").get<double>() + tm.at("ompl/simplify").get<double>(),
            r.planning_time_s);
  EXPECT_TRUE(r.stats["exact_solution"].get<bool>());
  EXPECT_GT(r.stats["states"].get<int>(), 1);
}

TEST(OmplPlanner, EmptyWorldRRTConnect) {
  const World w = arena();
  const AnalyticChecker checker(w);
  auto planner = makeOmpl(json::object());
  const PlanResult r = planner->plan(context(w, checker, 1));
  expectValidPath(w, r, 0.0);
  EXPECT_EQ(r.stats["algorithm"], "RRTConnect");
}

TEST(OmplPlanner, BigBoxEveryAlgorithm) {
  const World w = boxWorld();
  ASSERT_TRUE(w.segmentCollides(w.start_m, w.goal_m, 0.0));
  const FclChecker checker(w);
  for (const char* algorithm : {"RRTConnect", "RRTstar", "InformedRRTstar", "PRM"}) {
    for (double radius_m : {0.0, 0.2}) {
      SCOPED_TRACE(std::string(algorithm) + " r " + std::to_string(radius_m));
      auto planner = makeOmpl({{"algorithm", algorithm}, {"time_limit_s", 0.3}});
      expectValidPath(w, planner->plan(context(w, checker, 7, radius_m)), radius_m);
    }
  }
}

TEST(OmplPlanner, SimplifyShortensAndStaysFree) {
  const World w = boxWorld();
  const AnalyticChecker checker(w);
  const PlanResult raw = makeOmpl(json::object())->plan(context(w, checker, 3, 0.2));
  const PlanResult simple = makeOmpl({{"simplify", true}})->plan(context(w, checker, 3, 0.2));
  expectValidPath(w, raw, 0.2);
  expectValidPath(w, simple, 0.2);
  EXPECT_LE(simple.stats["path_length_m"].get<double>(),
            raw.stats["path_length_m"].get<double>() + 1e-9);
  EXPECT_GT(simple.stats["simplify_time_s"].get<double>(), 0.0);
}

TEST(OmplPlanner, DeterministicForASeed) {
  const World w = boxWorld();
  const AnalyticChecker checker(w);
  auto planner = makeOmpl({{"range_m", 1.5}});
  const PlanResult a = planner->plan(context(w, checker, 42));
  const PlanResult b = makeOmpl({{"range_m", 1.5}})->plan(context(w, checker, 42));
  const PlanResult c = planner->plan(context(w, checker, 43));
  ASSERT_EQ(a.outcome, Outcome::Success);
  ASSERT_EQ(a.path_m.size(), b.path_m.size());
  for (size_t i = 0; i < a.path_m.size(); ++i) EXPECT_EQ(a.path_m[i], b.path_m[i]) << i;
  EXPECT_EQ(a.steps, b.steps);
  bool differs = a.path_m.size() != c.path_m.size();
  for (size_t i = 0; !differs && i < a.path_m.size(); ++i) differs = a.path_m[i] != c.path_m[i];
  EXPECT_TRUE(differs) << "another seed should give another path";
}

TEST(OmplPlanner, DeterministicAcrossThreads) {
  const World w = boxWorld();
  const FclChecker checker(w);
  PlanResult r[2];
  std::vector<std::thread> threads;
  for (int k = 0; k < 2; ++k)
    threads.emplace_back([&, k] { r[k] = makeOmpl(json::object())->plan(context(w, checker, 5)); });
  for (auto& t : threads) t.join();
  ASSERT_EQ(r[0].outcome, Outcome::Success);
  ASSERT_EQ(r[0].path_m.size(), r[1].path_m.size());
  for (size_t i = 0; i < r[0].path_m.size(); ++i) EXPECT_EQ(r[0].path_m[i], r[1].path_m[i]) << i;
}

TEST(OmplPlanner, RandomReferenceWorlds) {
  for (uint64_t seed : {1, 2, 3}) {
    GeneratorConfig cfg;
    cfg.obstacles = 100;
    cfg.seed = seed;
    const World w = generateWorld(cfg);
    const FclChecker checker(w);
    SCOPED_TRACE("world seed " + std::to_string(seed));
    expectValidPath(w, makeOmpl({{"simplify", true}})->plan(context(w, checker, seed, 0.1)), 0.1);
  }
}

TEST(OmplPlanner, StartInCollisionIsNoSolution) {
  World w = boxWorld();
  w.start_m = Vector3d(5, 5, 5);
  const AnalyticChecker checker(w);
  const PlanResult r = makeOmpl({{"time_limit_s", 0.1}})->plan(context(w, checker, 1));
  EXPECT_EQ(r.outcome, Outcome::NoSolution);
  EXPECT_FALSE(r.stats["exact_solution"].get<bool>());
}

TEST(OmplPlanner, InvalidAlgorithmNamesTheParameter) {
  try {
    makeOmpl({{"algorithm", "BITstar"}});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("algorithm"), std::string::npos) << e.what();
  }
  EXPECT_THROW(makeOmpl({{"time_limit_s", -1.0}}), InputError);
  EXPECT_THROW(makeOmpl({{"bogus", 1}}), InputError);
}

}  // namespace
}  // namespace rmpbench
