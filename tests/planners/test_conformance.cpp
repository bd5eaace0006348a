// Conformance suite over EVERY registered planner type (as OMPL's TestPlanner): declared defaults
// parse and round-trip through the printed description; an empty arena is solved; the path
// starts at the start; the same seed gives the same path; a start inside an obstacle or a goal
// outside the arena gives a clear outcome or an InputError, never a crash or a success.
#include <gtest/gtest.h>

#include "rmpbench/core/error.h"
#include "rmpbench/experiment/trial_world.h"
#include "toy/toy_planner.h"

using namespace rmpbench;

namespace {

const PlannerRegistry& registry() {
  static const PlannerRegistry r = test_support::registryWithToy();
  return r;
}

std::vector<std::string> typeNames() {
  std::vector<std::string> out;
  for (const auto& t : registry().types()) out.push_back(t.type);
  return out;
}

/// A walled 10 m arena without obstacles, start (3,3,3), goal (7,7,7): 3 m from the walls, so
/// no obstacle term of a default policy reaches the goal (the ESDF baseline stops 0.15 m short
/// of a goal 1.3 m from a corner).
World emptyArena() {
  World w;
  w.bounds = {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(10, 10, 10)};
  w.wall_thickness_m = 0.2;
  w.start_m = {3, 3, 3};
  w.goal_m = {7, 7, 7};
  w.geometry = CsgNode::combine(CsgOp::Union, {});
  return w;
}

SimSettings sim() {
  SimSettings s;
  s.max_steps = 1500;
  return s;
}

class Conformance : public ::testing::TestWithParam<std::string> {
 protected:
  const PlannerType& type() const { return registry().get(GetParam()); }
  ParamValues defaults() const {
    const nlohmann::json empty = nlohmann::json::object();
    return type().schema.parse(JsonIn(empty, GetParam()));
  }
  std::unique_ptr<Planner> make() const { return type().make(defaults()); }
};

/// Plans `world` with default parameters; InputError is a clear answer, so it is passed on.
PlanResult planOn(Planner& planner, const TrialWorld& tw, uint64_t seed) {
  return planner.plan(tw.context(sim(), seed));
}

TEST_P(Conformance, DefaultsParseAndRoundTripThroughTheDescription) {
  const ParamValues v = defaults();
  const nlohmann::json described = type().schema.describe();
  ASSERT_EQ(described.size(), type().schema.decls().size());
  for (const auto& d : described) {
    const std::string name = d["name"];
    ASSERT_TRUE(v.json().contains(name)) << name;
    if (!d["default"].is_null()) {
      EXPECT_EQ(v.json()[name], d["default"]) << name;
    }
  }
  // The values as written to a summary read back to the same values.
  nlohmann::json written = nlohmann::json::object();
  // Every value is resolved (kills a preset that leaves its fields null in the summary).
  for (const auto& [k, x] : v.json().items()) {
    EXPECT_FALSE(x.is_null()) << k;
    if (!x.is_null()) written[k] = x;
  }
  EXPECT_EQ(type().schema.parse(JsonIn(written, GetParam())).json(), v.json());
  EXPECT_NE(make(), nullptr);
}

TEST_P(Conformance, SolvesAnEmptyArenaFromTheStart) {
  const auto tw = buildTrialWorld(emptyArena(), MapOptions{}, "analytic");
  const PlanResult r = planOn(*make(), *tw, 7);
  ASSERT_FALSE(r.path_m.empty());
  EXPECT_EQ(r.path_m.front(), tw->world.start_m);  // exactly: the runner requires it
  EXPECT_EQ(outcomeName(judgeTrial(*tw, sim(), r)), std::string("success"))
      << "steps " << r.steps << ", ends at " << r.path_m.back().transpose() << ", "
      << r.stats.dump();
}

TEST_P(Conformance, SameSeedSamePath) {
  const auto tw = buildTrialWorld(emptyArena(), MapOptions{}, "analytic");
  auto a = make(), b = make();
  const PlanResult first = planOn(*a, *tw, 11);
  EXPECT_EQ(planOn(*b, *tw, 11).path_m, first.path_m);  // a fresh instance
  EXPECT_EQ(planOn(*a, *tw, 11).path_m, first.path_m);  // the same instance again
}

TEST_P(Conformance, StartInsideAnObstacleIsNotASuccess) {
  World w = emptyArena();
  w.geometry = CsgNode::combine(CsgOp::Union, {CsgNode::sphere(w.start_m, 0.5)});
  const auto tw = buildTrialWorld(w, MapOptions{}, "analytic");
  try {
    const PlanResult r = planOn(*make(), *tw, 3);
    EXPECT_NE(judgeTrial(*tw, sim(), r), Outcome::Success);
  } catch (const InputError&) {
  }
}

TEST_P(Conformance, GoalOutsideTheArenaIsNotASuccess) {
  World w = emptyArena();
  w.goal_m = {12, 12, 12};
  const auto tw = buildTrialWorld(w, MapOptions{}, "analytic");
  try {
    const PlanResult r = planOn(*make(), *tw, 3);
    EXPECT_NE(judgeTrial(*tw, sim(), r), Outcome::Success);
  } catch (const InputError&) {
  }
}

INSTANTIATE_TEST_SUITE_P(EveryRegisteredType, Conformance, ::testing::ValuesIn(typeNames()),
                         [](const auto& info) {
                           std::string n = info.param;
                           for (char& c : n)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return n;
                         });

}  // namespace
