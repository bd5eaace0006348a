// The runner judges every path once, whatever the planner claims: a toy planner that claims
// Success through a sphere, short of the goal, with no path, or that throws.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>

#include "helpers.h"
#include "rmpbench/core/error.h"
#include "rmpbench/experiment/runner.h"
#include "toy/toy_planner.h"

using namespace rmpbench;
using namespace rmpbench::test_support;
namespace fs = std::filesystem;

namespace {

const PlannerRegistry& registry() {
  static const PlannerRegistry r = registryWithToy();
  return r;
}

std::map<std::string, nlohmann::json> byKey(const std::vector<nlohmann::json>& trials) {
  std::map<std::string, nlohmann::json> out;
  for (const auto& t : trials)
    out[t["planner"].get<std::string>() + "@" + t["world"].get<std::string>()] = t;
  return out;
}

}  // namespace

// Kills: the runner's re-judging disabled (collision claimed as success), its "reached the goal"
// check removed (short path claimed as success), finiteOrNull returning -1, file worlds with -1
// obstacles.
TEST(RunnerJudge, ClaimedSuccessIsJudgedOnce) {
  const std::string dir = tempDir("judge");
  fs::create_directories(dir);
  saveWorld(dir + "/sphere.json", arena(true));
  saveWorld(dir + "/empty.json", arena(false));
  const nlohmann::json doc = {{"world", {{"files", {"sphere.json", "empty.json"}}}},
                              {"planners",
                               {{{"name", "line"}, {"type", "toy"}},
                                {{"name", "half"}, {"type", "toy"}, {"mode", "short"}},
                                {{"name", "nothing"}, {"type", "toy"}, {"mode", "empty"}}}}};
  const ExperimentConfig cfg = parseExperiment(doc, "exp.json", dir, &registry());
  RunOptions opt;
  opt.out_dir = dir + "/out";
  opt.progress = false;
  const nlohmann::json summary = runExperiment(cfg, opt);
  auto t = byKey(readTrials(opt.out_dir + "/trials.jsonl"));
  ASSERT_EQ(t.size(), 6u);
  EXPECT_EQ(t["line@sphere.json"]["outcome"], "collision");
  EXPECT_EQ(t["line@sphere.json"]["planner_outcome"], "success");
  EXPECT_EQ(t["line@empty.json"]["outcome"], "success");
  EXPECT_EQ(t["half@empty.json"]["outcome"], "no_solution");
  EXPECT_EQ(t["half@sphere.json"]["outcome"], "collision");  // halfway = the sphere's centre
  EXPECT_EQ(t["nothing@empty.json"]["outcome"], "no_solution");
  EXPECT_TRUE(t["nothing@empty.json"]["min_clearance_m"].is_null());
  EXPECT_TRUE(t["nothing@empty.json"]["final_goal_distance_m"].is_null());
  EXPECT_NEAR(t["line@empty.json"]["min_clearance_m"].get<double>(), 0.8, 1e-9);  // to the walls
  EXPECT_EQ(t["line@sphere.json"]["obstacles"], 1);  // the file's primitive count
  EXPECT_EQ(t["line@empty.json"]["obstacles"], 0);
  for (const auto& [k, r] : t) {
    EXPECT_EQ(r["format_version"], 1) << k;
    EXPECT_EQ(r["experiment_hash"], summary["experiment_hash"]) << k;
  }
  EXPECT_EQ(summary["format_version"], 1);
  EXPECT_EQ(summary["errors"], 0);
  fs::remove_all(dir);
}

// Kills: an exception that aborts the run (or is swallowed without a record).
TEST(RunnerJudge, ThrowingTrialIsRecordedAndTheRunGoesOn) {
  const std::string dir = tempDir("throw");
  const nlohmann::json doc = {
      {"world", {{"generator", "reference"}, {"obstacles", 5}, {"seeds", {1, 2, 3}}}},
      {"map", {{"voxel_size", 0.4}}},
      {"planners",
       {{{"name", "bad"}, {"type", "toy"}, {"mode", "throw"}},
        {{"name", "good"}, {"type", "toy"}}}}};
  const ExperimentConfig cfg = parseExperiment(doc, "exp.json", ".", &registry());
  RunOptions opt;
  opt.out_dir = dir;
  opt.progress = false;
  opt.threads = 2;
  const nlohmann::json summary = runExperiment(cfg, opt);
  EXPECT_EQ(summary["errors"], 3);
  EXPECT_EQ(summary["trials_saved"], 6);
  EXPECT_TRUE(summary["complete"].get<bool>());
  int errors = 0, good = 0;
  for (const auto& r : readTrials(dir + "/trials.jsonl")) {
    if (r["planner"] == "bad") {
      EXPECT_EQ(r["outcome"], "error");
      EXPECT_EQ(r["error"], "toy planner: asked to throw");
      ++errors;
    } else {
      EXPECT_NE(r["outcome"], "error");
      ++good;
    }
  }
  EXPECT_EQ(errors, 3);
  EXPECT_EQ(good, 3);
  // Summary cell of the throwing planner: 3 trials, all "error", no figures.
  for (const auto& c : summary["cells"])
    if (c["planner"] == "bad") {
      EXPECT_EQ(c["outcomes"]["error"], 3);
      EXPECT_EQ(c["planning_time_s"]["n"], 0);
    }
  fs::remove_all(dir);
}

// Kills: preflight skipped (the bad world would fail mid-run after other trials were written).
TEST(RunnerJudge, BadWorldFailsBeforeAnyOutput) {
  const std::string dir = tempDir("preflight");
  fs::create_directories(dir);
  World bad = arena(false);
  bad.goal_m = {9.9, 9.9, 9.9};  // in the wall: outside the free arena
  saveWorld(dir + "/ok.json", arena(false));
  saveWorld(dir + "/bad.json", bad);
  const nlohmann::json doc = {{"world", {{"files", {"ok.json", "bad.json"}}}},
                              {"planners", {{{"type", "toy"}}}}};
  const ExperimentConfig cfg = parseExperiment(doc, "exp.json", dir, &registry());
  RunOptions opt;
  opt.out_dir = dir + "/out";
  opt.progress = false;
  opt.threads = 1;
  try {
    runExperiment(cfg, opt);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.json: goal"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("outside the arena"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(opt.out_dir));
  fs::remove_all(dir);
}
