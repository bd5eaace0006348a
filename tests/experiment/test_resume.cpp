// --resume continues only the same resolved experiment: edited parameters are refused with a
// message naming them, a removed planner is allowed, a corrupted line is reported and redone.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "helpers.h"
#include "rmpbench/core/error.h"
#include "rmpbench/experiment/runner.h"
#include "toy/toy_planner.h"

using namespace rmpbench;
using namespace rmpbench::test_support;
namespace fs = std::filesystem;

namespace {

nlohmann::json experiment() {
  return nlohmann::json::parse(R"({
    "name": "resume",
    "world": {"generator": "reference", "obstacles": [10], "seeds": {"first": 0, "count": 2}},
    "map": {"voxel_size": 0.2},
    "sim": {"max_steps": 300},
    "planners": [{"name": "rmp-8", "type": "rmp-ray", "rays": 64},
                 {"name": "esdf", "type": "esdf"}]})");
}

/// The InputError message of resuming `dir` with `doc` ("" if it ran).
std::string resumeError(const nlohmann::json& doc, const std::string& dir) {
  RunOptions o = runOptions(dir);
  o.resume = true;
  try {
    runExperiment(parseExperiment(doc, "exp.json"), o);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

std::vector<std::string> lines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> out;
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

}  // namespace

// Kills: resume that ignores the stored experiment (the issue's 4096-ray summary of 64-ray
// trials), and a comparison so strict that removing a planner is refused.
TEST(Resume, RefusesAnEditedExperimentAndAcceptsARemovedPlanner) {
  const std::string dir = tempDir("resume_edit");
  RunOptions o = runOptions(dir);
  o.limit_trials = 2;  // an unfinished run
  runExperiment(parseExperiment(experiment(), "exp.json"), o);
  ASSERT_TRUE(fs::exists(dir + "/experiment.json"));

  nlohmann::json rays = experiment();
  rays["planners"][0]["rays"] = 4096;
  const std::string e1 = resumeError(rays, dir);
  EXPECT_NE(e1.find("planners[rmp-8].params.rays: stored 64, now 4096"), std::string::npos) << e1;

  nlohmann::json voxel = experiment();
  voxel["map"]["voxel_size"] = 0.1;
  const std::string e2 = resumeError(voxel, dir);
  EXPECT_NE(e2.find("map.voxel_size: stored 0.2, now 0.1"), std::string::npos) << e2;

  nlohmann::json added = experiment();
  added["planners"].push_back({{"name", "esdf-2"}, {"type", "esdf"}});
  added["world"]["seeds"]["count"] = 3;
  const std::string e3 = resumeError(added, dir);
  EXPECT_NE(e3.find("planner 'esdf-2' added"), std::string::npos) << e3;
  EXPECT_NE(e3.find("world.worlds: 2 entries stored, 3 now"), std::string::npos) << e3;

  RunOptions both = runOptions(dir);
  both.resume = both.force = true;
  EXPECT_THROW(runExperiment(parseExperiment(experiment(), "exp.json"), both), InputError);

  // A refused resume leaves the stored experiment as it was.
  nlohmann::json removed = experiment();
  removed["planners"].erase(1);  // esdf gone
  RunOptions r = runOptions(dir);
  r.resume = true;
  const nlohmann::json s = runExperiment(parseExperiment(removed, "exp.json"), r);
  EXPECT_TRUE(s["complete"].get<bool>());
  EXPECT_EQ(s["trials_total"], 2);
  for (const auto& c : s["cells"]) EXPECT_EQ(c["planner"], "rmp-8");
  EXPECT_EQ(s["planners"].size(), 1u);
  // Its records stay in trials.jsonl (a later resume of the full experiment finds them).
  const nlohmann::json full = runExperiment(parseExperiment(experiment(), "exp.json"), r);
  EXPECT_TRUE(full["complete"].get<bool>());
  EXPECT_EQ(full["trials_saved"], 4);
  EXPECT_EQ(readTrials(dir + "/trials.jsonl").size(), 4u);
  fs::remove_all(dir);
}

// Kills: resume that silently skips an unreadable line (its trial never rerun) or keeps it.
TEST(Resume, CorruptedMiddleLineIsReportedAndRedone) {
  static const PlannerRegistry registry = registryWithToy();
  const nlohmann::json doc = nlohmann::json::parse(R"({
    "world": {"generator": "reference", "obstacles": [5], "seeds": {"first": 0, "count": 4}},
    "map": {"voxel_size": 0.4},
    "planners": [{"type": "toy"}]})");
  const ExperimentConfig cfg = parseExperiment(doc, "exp.json", ".", &registry);
  const std::string dir = tempDir("resume_corrupt");
  RunOptions o = runOptions(dir);
  o.threads = 1;
  runExperiment(cfg, o);
  const std::string path = dir + "/trials.jsonl";
  std::vector<std::string> original = lines(path);
  ASSERT_EQ(original.size(), 4u);
  const nlohmann::json lost = nlohmann::json::parse(original[1]);
  {
    std::ofstream out(path);
    out << original[0] << "\n"
        << original[1].substr(0, 40) << "#garbage\n"
        << original[2] << "\n"
        << original[3] << "\n";
  }
  o.resume = true;
  o.progress = true;
  ::testing::internal::CaptureStderr();
  const nlohmann::json s = runExperiment(cfg, o);
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find("1 unreadable line in "), std::string::npos) << err;
  EXPECT_NE(err.find("(line 2)"), std::string::npos) << err;
  EXPECT_NE(err.find("1 trial to run (3 done)"), std::string::npos) << err;
  EXPECT_TRUE(s["complete"].get<bool>());
  const auto trials = readTrialFile(path);
  EXPECT_TRUE(trials.bad_lines.empty());
  ASSERT_EQ(trials.records.size(), 4u);
  EXPECT_EQ(deterministicPart(trials.records.back()), deterministicPart(lost));  // redone, same
  fs::remove_all(dir);
}
