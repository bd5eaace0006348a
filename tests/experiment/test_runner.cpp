// The trial engine: resume gives the same trials as an uninterrupted run; bad experiments and
// worlds give one-line errors naming the field or file.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>

#include "rmpbench/core/error.h"
#include "rmpbench/experiment/runner.h"
#include "rmpbench/worlds/world_io.h"

using namespace rmpbench;
namespace fs = std::filesystem;

namespace {

nlohmann::json smallExperiment() {
  return nlohmann::json::parse(R"({
    "name": "test",
    "world": {"generator": "reference", "obstacles": [10, 30], "seeds": {"first": 3, "count": 3}},
    "map": {"voxel_size": 0.25},
    "sim": {"max_steps": 600},
    "planners": [{"name": "rmp-64", "type": "rmp-ray", "rays": 64},
                 {"name": "esdf", "type": "esdf"}]})");
}

std::string tempDir(const std::string& name) {
  const fs::path p =
      fs::temp_directory_path() / ("rmpbench_test_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  return p.string();
}

// Deterministic fields of a trial (wall-clock times excluded).
std::set<std::string> deterministicView(const std::vector<nlohmann::json>& trials) {
  std::set<std::string> out;
  for (auto t : trials) {
    for (const char* k : {"planning_time_s", "time_per_step_s"}) t.erase(k);
    if (t.contains("stats")) t["stats"].erase("timers");
    out.insert(t.dump());
  }
  return out;
}

std::string errorOf(const nlohmann::json& doc) {
  try {
    parseExperiment(doc, "exp.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Runner, ResumeAfterInterruptionEqualsUninterrupted) {
  const ExperimentConfig cfg = parseExperiment(smallExperiment(), "test");
  RunOptions full;
  full.out_dir = tempDir("full");
  full.threads = 2;
  full.progress = false;
  const nlohmann::json s_full = runExperiment(cfg, full);
  EXPECT_TRUE(s_full["complete"].get<bool>());
  const auto trials_full = readTrials(full.out_dir + "/trials.jsonl");
  ASSERT_EQ(trials_full.size(), 12u);

  RunOptions part = full;
  part.out_dir = tempDir("part");
  part.limit_trials = 5;  // "killed" after 5 trials
  const nlohmann::json s_part = runExperiment(cfg, part);
  EXPECT_FALSE(s_part["complete"].get<bool>());
  ASSERT_EQ(readTrials(part.out_dir + "/trials.jsonl").size(), 5u);
  // A kill mid-write leaves a partial line: resume must drop it.
  { std::ofstream(part.out_dir + "/trials.jsonl", std::ios::app) << "{\"planner\": \"rmp"; }
  EXPECT_THROW(runExperiment(cfg, part), InputError);  // exists, neither --resume nor --force
  part.limit_trials = -1;
  part.resume = true;
  const nlohmann::json s_res = runExperiment(cfg, part);
  EXPECT_TRUE(s_res["complete"].get<bool>());
  const auto trials_res = readTrials(part.out_dir + "/trials.jsonl");
  EXPECT_EQ(trials_res.size(), 12u);
  EXPECT_EQ(deterministicView(trials_res), deterministicView(trials_full));
  EXPECT_EQ(s_res["cells"].size(), s_full["cells"].size());
  fs::remove_all(full.out_dir);
  fs::remove_all(part.out_dir);
}

TEST(Runner, StartInsideObstacleNamesTheFile) {
  const std::string dir = tempDir("inside");
  fs::create_directories(dir);
  World w;
  w.bounds = {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(10, 10, 10)};
  w.start_m = {2, 2, 2};
  w.goal_m = {8, 8, 8};
  w.geometry = CsgNode::combine(CsgOp::Union, {CsgNode::sphere({2, 2, 2}, 0.5)});
  saveWorld(dir + "/bad.json", w);
  nlohmann::json doc = smallExperiment();
  doc["world"] = {{"files", {"bad.json"}}};
  const ExperimentConfig cfg = parseExperiment(doc, "exp.json", dir);
  RunOptions opt;
  opt.out_dir = dir + "/out";
  opt.progress = false;
  try {
    runExperiment(cfg, opt);
    FAIL() << "expected an error";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("bad.json"), std::string::npos) << msg;
    EXPECT_NE(msg.find("start"), std::string::npos) << msg;
  }
  fs::remove_all(dir);
}

TEST(Experiment, ErrorsNameTheField) {
  nlohmann::json d = smallExperiment();
  d["colour"] = 1;
  EXPECT_NE(errorOf(d).find("colour"), std::string::npos);
  d = smallExperiment();
  d["planners"][0]["type"] = "warp-drive";
  EXPECT_NE(errorOf(d).find("planners[0].type"), std::string::npos) << errorOf(d);
  d = smallExperiment();
  d["planners"][0]["rays"] = -4;
  EXPECT_NE(errorOf(d).find("planners[0].rays"), std::string::npos) << errorOf(d);
  d = smallExperiment();
  d["map"]["voxel_size"] = -0.1;
  EXPECT_NE(errorOf(d).find("map.voxel_size"), std::string::npos) << errorOf(d);
  d = smallExperiment();
  d["planners"][1]["name"] = "rmp-64";
  EXPECT_NE(errorOf(d).find("duplicate"), std::string::npos) << errorOf(d);
  d = smallExperiment();
  d["sim"]["dt_s"] = "fast";
  EXPECT_NE(errorOf(d).find("sim.dt_s"), std::string::npos) << errorOf(d);
  d = smallExperiment();
  d["world"]["seeds"] = {{"first", 0}, {"count", 0}};
  EXPECT_NE(errorOf(d).find("world.seeds.count"), std::string::npos) << errorOf(d);
}

TEST(Experiment, MissingFileIsAnInputError) {
  EXPECT_THROW(loadExperiment("/nonexistent/exp.json"), InputError);
}
