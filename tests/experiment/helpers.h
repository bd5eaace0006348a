#pragma once
// Shared helpers of the experiment tests: scratch directories, small worlds, the deterministic
// part of a trial line, test doubles registered as planner types.
#include <unistd.h>

#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "rmpbench/experiment/runner.h"
#include "rmpbench/planners/planner.h"
#include "rmpbench/worlds/world.h"
#include "rmpbench/worlds/world_io.h"

namespace rmpbench::test_support {

inline std::string tempDir(const std::string& name) {
  const std::filesystem::path p = std::filesystem::temp_directory_path() /
                                  ("rmpbench_test_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(p);
  return p.string();
}

/// A walled 10 m arena from (1,1,1) to (9,9,9), optionally with a sphere of radius 1 m at its
/// centre (on the straight line between start and goal).
/// Run options of a quiet two-thread run into `dir` (the runner tests' default).
inline RunOptions runOptions(const std::string& dir) {
  RunOptions o;
  o.out_dir = dir;
  o.progress = false;
  o.threads = 2;
  return o;
}

inline World arena(bool sphere) {
  World w;
  w.bounds = {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(10, 10, 10)};
  w.wall_thickness_m = 0.2;
  w.start_m = {1, 1, 1};
  w.goal_m = {9, 9, 9};
  std::vector<CsgNode> children;
  if (sphere) children.push_back(CsgNode::sphere({5, 5, 5}, 1.0));
  w.geometry = CsgNode::combine(CsgOp::Union, std::move(children));
  return w;
}

/// A trial line without its wall-clock figures (times measured, not computed).
inline nlohmann::json deterministicPart(nlohmann::json t) {
  for (const char* k : {"planning_time_s", "time_per_step_s"}) t.erase(k);
  if (t.contains("stats") && t["stats"].is_object())
    for (const char* k :
         {"timers", "solve_time_s", "simplify_time_s", "iterations_per_s", "batch_time_s",
          "collision_check_s", "iteration_time_median_s", "iteration_time_total_s"})
      t["stats"].erase(k);
  return t;
}

inline std::set<std::string> deterministicView(const std::vector<nlohmann::json>& trials) {
  std::set<std::string> out;
  for (const auto& t : trials) out.insert(deterministicPart(t).dump());
  return out;
}

/// The type `base` of `reg` under the name `name`, each of its CPU planners wrapped in a test
/// double `Wrapper(std::unique_ptr<Planner>)`; no batch form.
template <class Wrapper>
PlannerType wrappedCpuType(const PlannerRegistry& reg, const std::string& base,
                           const std::string& name) {
  PlannerType t = reg.get(base);
  t.type = name;
  const auto make = t.make;
  t.make = [make](const ParamValues& v) -> std::unique_ptr<Planner> {
    return std::make_unique<Wrapper>(make(v));
  };
  t.make_batch = nullptr;
  return t;
}

}  // namespace rmpbench::test_support
