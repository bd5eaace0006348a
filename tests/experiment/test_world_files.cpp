// World files are read and parsed once per process (docs/architecture.md "World files"): the
// preflight and the trials use the world the parse read (the bytes its hash is of), a parse that
// shares the cache reads only a file changed since, and a file edited between runs is still
// another experiment for --resume.
#include <gtest/gtest.h>

#include <filesystem>

#include "helpers.h"
#include "rmpbench/core/error.h"
#include "rmpbench/core/json_check.h"
#include "rmpbench/experiment/runner.h"
#include "rmpbench/experiment/world_files.h"

using namespace rmpbench;
using namespace rmpbench::test_support;
namespace fs = std::filesystem;

namespace {

nlohmann::json experiment() {
  return nlohmann::json::parse(R"({
    "name": "files",
    "world": {"files": ["w.json"]},
    "map": {"voxel_size": 0.5},
    "sim": {"max_steps": 50},
    "planners": [{"type": "esdf"}]})");
}

/// The arena with its sphere and the start at the sphere's centre: refused by every check.
World startInsideTheSphere() {
  World w = arena(true);
  w.start_m = {5, 5, 5};
  return w;
}

}  // namespace

// Kills: a preflight (or trial) that reads the world file again. The file is replaced after the
// parse by a world whose start lies inside an obstacle, then removed: the old preflight refused
// the run ("w.json: start: ... inside an obstacle", then "w.json: cannot open file"); the run
// goes on in the world that was parsed, and experiment.json holds that world's hash.
TEST(WorldFiles, TheRunUsesTheWorldTheParseRead) {
  const std::string dir = tempDir("world_files_run");
  fs::create_directories(dir);
  saveWorld(dir + "/w.json", arena(false));
  const ExperimentConfig cfg = parseExperiment(experiment(), "e.json", dir);
  ASSERT_EQ(cfg.worlds.size(), 1u);
  ASSERT_NE(cfg.worlds[0].loaded, nullptr);

  saveWorld(dir + "/w.json", startInsideTheSphere());
  EXPECT_EQ(materializeWorld(cfg, cfg.worlds[0]).start_m, Eigen::Vector3d(1, 1, 1));
  RunOptions check = runOptions(dir + "/out");
  check.check_only = true;
  EXPECT_EQ(runExperiment(cfg, check)["trials_todo"], 1);

  fs::remove(dir + "/w.json");
  const nlohmann::json s = runExperiment(cfg, runOptions(dir + "/out"));
  EXPECT_TRUE(s["complete"].get<bool>());
  EXPECT_EQ(s["trials_saved"], 1);
  const nlohmann::json stored = readJsonFile(dir + "/out/experiment.json");
  EXPECT_EQ(stored["resolved"]["world"]["worlds"][0]["hash"], cfg.worlds[0].file_hash);
  EXPECT_EQ(stored["resolved"]["world"]["worlds"][0]["obstacles"], 0);
  EXPECT_EQ(cfg.world_files->reads(), 1u);
  fs::remove_all(dir);
}

// Kills: a read per copy of the world (a sweep over map./sim. keys runs one copy per variant,
// and the old preflight read the file once for each), and a preflight that keeps a copy of the
// parsed world per copy rather than the parse's one object (a 1 M-obstacle world held twice).
TEST(WorldFiles, ASweepsCopiesOfAWorldShareItsOneRead) {
  const std::string dir = tempDir("world_files_sweep");
  fs::create_directories(dir);
  saveWorld(dir + "/w.json", arena(true));
  nlohmann::json doc = experiment();
  doc["sweep"] = {{"map.voxel_size", {0.5, 1.0}}};
  const ExperimentConfig cfg = parseExperiment(doc, "e.json", dir);
  ASSERT_EQ(cfg.worlds.size(), 2u);
  EXPECT_NE(cfg.worlds[0].loaded, nullptr);
  EXPECT_EQ(cfg.worlds[0].loaded, cfg.worlds[1].loaded);
  EXPECT_EQ(cfg.worlds[1].obstacles, 1);
  for (const WorldSpec& w : cfg.worlds)
    EXPECT_EQ(sharedWorld(cfg, w).get(), &cfg.worlds[0].loaded->world);
  fs::remove(dir + "/w.json");
  RunOptions check = runOptions(dir + "/out");
  check.check_only = true;
  EXPECT_EQ(runExperiment(cfg, check)["trials_todo"], 2);
  EXPECT_EQ(cfg.world_files->reads(), 1u);
  fs::remove_all(dir);
}

// Kills: a shared cache that serves a changed file from its earlier read (reproduce parses each
// experiment once per planner and once to run), or one that reads an unchanged file again; and
// a cached entry that hides a file removed since (the same error as without a cache).
TEST(WorldFiles, AParseSharingTheCacheReadsOnlyAFileChangedSince) {
  const std::string dir = tempDir("world_files_cache");
  fs::create_directories(dir);
  saveWorld(dir + "/w.json", arena(false));
  const auto cache = std::make_shared<WorldFileCache>();
  const ExperimentConfig a = parseExperiment(experiment(), "e.json", dir, nullptr, cache);
  const ExperimentConfig b = parseExperiment(experiment(), "e.json", dir, nullptr, cache);
  EXPECT_EQ(cache->reads(), 1u);
  EXPECT_EQ(a.worlds[0].loaded, b.worlds[0].loaded);
  EXPECT_EQ(b.world_files, cache);

  saveWorld(dir + "/w.json", arena(true));  // another file at the path (written and renamed)
  const ExperimentConfig c = parseExperiment(experiment(), "e.json", dir, nullptr, cache);
  EXPECT_EQ(cache->reads(), 2u);
  EXPECT_NE(c.worlds[0].file_hash, a.worlds[0].file_hash);
  EXPECT_EQ(c.worlds[0].obstacles, 1);
  EXPECT_EQ(a.worlds[0].obstacles, 0);  // an earlier parse keeps the world it read
  EXPECT_EQ(materializeWorld(a, a.worlds[0]).geometry.primitiveCount(), 0u);

  fs::remove(dir + "/w.json");
  for (const auto& with : {cache, std::shared_ptr<WorldFileCache>()}) {
    try {
      (void)parseExperiment(experiment(), "e.json", dir, nullptr, with);
      ADD_FAILURE() << "a removed world file parsed";
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()), "e.json: world.files[0]: cannot read world file '" + dir +
                                           "/w.json' (no such regular file)");
    }
  }
  fs::remove_all(dir);
}

// Kills: a resume that takes a world file edited since the run for the same experiment (its
// trials were run in another world). The hash of the file's bytes tells them apart, as before
// the files were read once.
TEST(WorldFiles, AWorldFileEditedBetweenRunsIsAnotherExperimentForResume) {
  const std::string dir = tempDir("world_files_resume");
  fs::create_directories(dir);
  saveWorld(dir + "/w.json", arena(false));
  runExperiment(parseExperiment(experiment(), "e.json", dir), runOptions(dir + "/out"));
  RunOptions resume = runOptions(dir + "/out");
  resume.resume = true;
  EXPECT_EQ(runExperiment(parseExperiment(experiment(), "e.json", dir), resume)["trials_saved"], 1);

  saveWorld(dir + "/w.json", arena(true));
  try {
    runExperiment(parseExperiment(experiment(), "e.json", dir), resume);
    ADD_FAILURE() << "resumed with an edited world file";
  } catch (const UsageError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("holds a different experiment (world.worlds[0].hash: stored "),
              std::string::npos)
        << m;
    EXPECT_NE(m.find("world.worlds[0].obstacles: stored 0, now 1"), std::string::npos) << m;
  }
  fs::remove_all(dir);
}
