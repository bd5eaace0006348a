// What a run (and --check) promises before its first trial, as a new user found it broken
// (walkthrough 2026-12-18): a judge that cannot take the worlds refused up front, a resume of
// another build's run refused as merge refuses it, settings that act on some planners only or on
// none warned of, the header counting what the table shows, the resume notes saying what they do.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "helpers.h"
#include "rmpbench/core/error.h"
#include "rmpbench/core/json_check.h"
#include "rmpbench/core/system.h"
#include "rmpbench/experiment/merge.h"
#include "rmpbench/experiment/runner.h"

using namespace rmpbench;
using namespace rmpbench::test_support;
namespace fs = std::filesystem;

namespace {

nlohmann::json small() {
  return nlohmann::json::parse(R"({
    "name": "contract",
    "world": {"generator": "reference", "obstacles": [10], "seeds": [0, 1]},
    "map": {"voxel_size": 0.5},
    "sim": {"max_steps": 50},
    "planners": [{"name": "rmp-8", "type": "rmp-ray", "rays": 64}, {"type": "esdf"}]})");
}

/// The warnings (stderr) of `run --check` of `doc` as e.json.
std::string checkWarnings(const nlohmann::json& doc) {
  RunOptions o = runOptions(tempDir("contract_warn"));
  o.check_only = true;
  ::testing::internal::CaptureStderr();
  runExperiment(parseExperiment(doc, "e.json"), o);
  return ::testing::internal::GetCapturedStderr();
}

void setBuild(const std::string& dir, const std::string& version) {
  nlohmann::json s = readJsonFile(dir + "/summary.json");
  s["build"]["version"] = version;
  std::ofstream(dir + "/summary.json") << s.dump(2) << "\n";
}

}  // namespace

// Kills: --check passing checker fcl with CSG worlds, whose every trial then errored (exit 1).
TEST(RunContract, FclWithCsgWorldsIsRefusedBeforeAnyTrial) {
  nlohmann::json d = small();
  d["world"] = {{"generator", "csg"}, {"obstacles", {50}}, {"seeds", {0}}};
  d["checker"] = "fcl";
  const std::string dir = tempDir("contract_fcl");
  for (bool check : {true, false}) {
    RunOptions o = runOptions(dir);
    o.check_only = check;
    try {
      runExperiment(parseExperiment(d, "e.json"), o);
      ADD_FAILURE() << "fcl accepted a CSG world (check " << check << ")";
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()),
                "e.json: checker: 'fcl' needs union-only worlds; world o50-s0 has "
                "intersection/difference nodes (use 'analytic' or 'auto')");
    }
    EXPECT_FALSE(fs::exists(dir));  // before anything is written
  }
  d["checker"] = "auto";  // FCL where it can, analytic for CSG
  RunOptions o = runOptions(dir);
  o.check_only = true;
  EXPECT_EQ(runExperiment(parseExperiment(d, "e.json"), o)["trials_todo"], 2);
  d["checker"] = "fcl";
  d["world"]["generator"] = "reference";  // unions only
  EXPECT_EQ(runExperiment(parseExperiment(d, "e.json"), o)["trials_todo"], 2);
}

// Kills: --resume continuing another build's run silently and filing its trials under this build
// (merge refuses the same), and --allow-other-build not recording the builds.
TEST(RunContract, ResumeOfAnotherBuildsRunIsRefusedUnlessAllowed) {
  const ExperimentConfig cfg = parseExperiment(small(), "e.json");
  const std::string dir = tempDir("contract_build");
  RunOptions o = runOptions(dir);
  o.limit_trials = 2;
  runExperiment(cfg, o);
  setBuild(dir, "0.0.9+deadbeef0000");
  o.limit_trials = -1;
  o.resume = true;
  const std::string refusal = dir + ": run by build \"0.0.9+deadbeef0000\", this build is \"" +
                              buildVersion() +
                              "\" (runs of different builds do not resume; --allow-other-build "
                              "continues it and lists both builds in summary.json)";
  for (bool check : {true, false}) {
    o.check_only = check;
    try {
      runExperiment(cfg, o);
      ADD_FAILURE() << "resumed another build's run (check " << check << ")";
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()), refusal);
    }
  }
  // A first segment killed before its summary: experiment.json names the build.
  {
    nlohmann::json e = readJsonFile(dir + "/experiment.json");
    EXPECT_EQ(e["build_version"], buildVersion());
    e["build_version"] = "0.0.9+deadbeef0000";
    std::ofstream(dir + "/experiment.json") << e.dump(2) << "\n";
    fs::rename(dir + "/summary.json", dir + "/summary.old");
    o.check_only = true;
    EXPECT_THROW(runExperiment(cfg, o), InputError);
    fs::rename(dir + "/summary.old", dir + "/summary.json");
  }
  o.check_only = false;
  o.allow_other_build = true;
  ::testing::internal::CaptureStderr();
  const nlohmann::json s = runExperiment(cfg, o);
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_TRUE(s["complete"].get<bool>());
  EXPECT_EQ(s["builds"], nlohmann::json({"0.0.9+deadbeef0000", buildVersion()}));
  EXPECT_EQ(s["build"]["version"], buildVersion());
  EXPECT_NE(err.find("[run] resume: trials of build \"0.0.9+deadbeef0000\" continued by build"),
            std::string::npos)
      << err;
  // The list stays with the run: resumed again by this build, both are still named, and merge
  // refuses to join it with a run of this build alone.
  o.allow_other_build = false;
  EXPECT_THROW(runExperiment(cfg, o), InputError);  // the list holds another build
  o.allow_other_build = true;
  EXPECT_EQ(runExperiment(cfg, o)["builds"], s["builds"]);
  const std::string one = tempDir("contract_build_one");
  runExperiment(cfg, runOptions(one));
  EXPECT_EQ(readJsonFile(one + "/summary.json").count("builds"), 0u);  // one build: no list
  MergeOptions m;
  m.inputs = {dir, one};
  m.out_dir = tempDir("contract_build_merged");
  try {
    mergeRuns(m);
    ADD_FAILURE() << "merged a run of two builds with a run of one";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(" by [\"0.0.9+deadbeef0000\",\""), std::string::npos) << msg;
    EXPECT_NE(msg.find("(shards of different builds do not merge; --allow-other-build joins "
                       "them)"),
              std::string::npos)
        << msg;
  }
  // --allow-other-build joins them (a shard begun after a rebuild beside shards continued across
  // it): every build named once, the first input's as build.version.
  m.allow_other_build = true;
  m.force = true;
  const MergeResult joined = mergeRuns(m);
  EXPECT_EQ(joined.summary["builds"], s["builds"]);
  EXPECT_EQ(joined.summary["build"]["version"],
            readJsonFile(dir + "/summary.json")["build"]["version"]);
  EXPECT_TRUE(joined.summary["complete"].get<bool>());
  m.inputs = {one, dir};  // in the order the inputs first name them
  EXPECT_EQ(mergeRuns(m).summary["builds"], nlohmann::json({buildVersion(), "0.0.9+deadbeef0000"}));
  m.allow_other_build = false;
  m.inputs = {dir};  // alone it merges, and keeps its list
  EXPECT_EQ(mergeRuns(m).summary["builds"], s["builds"]);
  fs::remove_all(m.out_dir);
  fs::remove_all(dir);
  fs::remove_all(one);
}

// Kills: sim.robot_radius_m > 0 and sim.vehicle multirotor accepted without a word although the
// reactive planners plan for a point and only they fly the vehicle model.
TEST(RunContract, SettingsSomePlannersIgnoreAreWarningsNamingThem) {
  nlohmann::json d = small();
  d["planners"].push_back({{"type", "chomp"}});
  d["planners"].push_back({{"name", "rrt"}, {"type", "ompl"}});
  EXPECT_EQ(checkWarnings(d), "");
  d["sim"]["robot_radius_m"] = 0.3;
  EXPECT_EQ(checkWarnings(d),
            "rmpbench: warning: e.json: sim.robot_radius_m: 0.3 m is not planned for by rmp-8, "
            "esdf: the reactive planners plan for a point (their paths are judged with the "
            "radius; CHOMP and OMPL plan with it; docs/method.md §5.1)\n");
  d["sim"].erase("robot_radius_m");
  d["sim"]["vehicle"] = "multirotor";
  EXPECT_EQ(checkWarnings(d),
            "rmpbench: warning: e.json: sim.vehicle: multirotor has no effect on chomp, rrt: only "
            "the reactive planners fly the vehicle model (CHOMP's and OMPL's paths are judged as "
            "planned; docs/method.md §5.1a)\n");
  // Only the planners they concern: none left, no warning.
  nlohmann::json r = small();
  r["sim"]["vehicle"] = "multirotor";
  EXPECT_EQ(parseExperiment(r, "e.json").warnings.size(), 0u);
  r = small();
  r["planners"] = {{{"type", "chomp"}}};
  r["sim"]["robot_radius_m"] = 0.3;
  EXPECT_EQ(parseExperiment(r, "e.json").warnings.size(), 0u);
  // Swept: once, with the swept name and the largest value.
  d["sim"].erase("vehicle");
  d["sweep"] = {{"sim.robot_radius_m", {0, 0.2, 0.4}},
                {"sim.vehicle", {"point-mass", "multirotor"}}};
  const std::vector<std::string> w = parseExperiment(d, "e.json").warnings;
  ASSERT_EQ(w.size(), 2u);
  EXPECT_EQ(w[0].rfind("e.json: sweep.sim.robot_radius_m: up to 0.4 m is not planned for by rmp-8, "
                       "esdf: ",
                       0),
            0u)
      << w[0];
  EXPECT_EQ(w[1].rfind("e.json: sweep.sim.vehicle: multirotor has no effect on chomp, rrt: ", 0),
            0u)
      << w[1];
}

// Kills: a sweep over keys that change nothing (gpu_math on the CPU, the TSDF truncation that no
// planner reads, a multirotor field where no point flies one) run without a word.
TEST(RunContract, SweptKeysWithoutEffectAreWarnedOnce) {
  nlohmann::json d = small();
  d["sweep"] = {{"rmp-8.gpu_math", {"exact", "fast"}},
                {"map.tsdf_truncation_vox", {1, 2}},
                {"sim.vehicle_tau_s", {0.1, 0.2}}};
  EXPECT_EQ(checkWarnings(d),
            "rmpbench: warning: e.json: sweep.map.tsdf_truncation_vox: has no effect: no planner "
            "reads the TSDF (only rmpbench map --tsdf-npy writes it); its sweep points run the "
            "same trials\n"
            "rmpbench: warning: e.json: sweep.sim.vehicle_tau_s: has no effect with sim.vehicle "
            "point-mass (only multirotor reads it); its sweep points run the same trials\n"
            "rmpbench: warning: e.json: sweep.rmp-8.gpu_math: has no effect on the CPU, where "
            "every trial of rmp-8 runs (gpu_math sets the GPU's ray arithmetic); its sweep "
            "points run the same trials\n");
  // A multirotor at some point: its fields act there.
  d["sweep"] = {{"sim.vehicle_tau_s", {0.1, 0.2}}};
  d["sim"]["vehicle"] = "multirotor";
  EXPECT_EQ(parseExperiment(d, "e.json").warnings.size(), 0u);
  // The truncation given without a sweep: the same, without the points.
  d = small();
  d["map"]["tsdf_truncation_vox"] = 2;
  EXPECT_EQ(parseExperiment(d, "e.json").warnings,
            std::vector<std::string>{"e.json: map.tsdf_truncation_vox: has no effect: no planner "
                                     "reads the TSDF (only rmpbench map --tsdf-npy writes it)"});
}

// Kills: a declared non-exact gpu_math on a CPU run (experiments/gpu_math.json run with
// --device cpu) without a word; exact (the default) and a swept key (warned above) say nothing.
TEST(RunContract, DeclaredGpuMathOnTheCpuIsWarned) {
  nlohmann::json d = small();
  d["planners"][0]["gpu_math"] = "fast_half";
  EXPECT_EQ(checkWarnings(d),
            "rmpbench: warning: e.json: rmp-8.gpu_math: 'fast_half' has no effect on the CPU, "
            "where every trial of rmp-8 runs with the exact arithmetic (gpu_math sets the "
            "GPU's)\n");
  d["planners"][0]["gpu_math"] = "exact";
  EXPECT_EQ(checkWarnings(d), "");
  d["planners"][0]["gpu_math"] = "fast";
  d["sweep"] = {{"rmp-8.eta_rep", {22, 44}}};  // derived configs keep the declared value
  const std::string w = checkWarnings(d);
  EXPECT_NE(w.find("e.json: rmp-8.gpu_math: 'fast' has no effect on the CPU"), std::string::npos)
      << w;
  EXPECT_EQ(w.find("rmp-8.gpu_math", w.find("rmp-8.gpu_math") + 1), std::string::npos) << w;
}

// Kills: the header counting internal lists ("7 with sweep variants" for 8 table rows, "6
// worlds" for 3 worlds at 2 voxel sizes).
TEST(RunContract, TheHeaderCountsTheTableRowsAndTheWorldsAsListed) {
  nlohmann::json d = small();
  d["world"]["seeds"] = {0, 1, 2};
  d["sweep"] = {{"rmp-8.eta_rep", {22, 44, 88}}, {"map.voxel_size", {0.5, 0.25}}};
  RunOptions o = runOptions(tempDir("contract_header"));
  o.check_only = true;
  o.progress = true;
  const ExperimentConfig cfg = parseExperiment(d, "e.json");
  ASSERT_EQ(cfg.planners.size(), 7u);  // 6 rmp-8 configs + esdf (its variants are world copies)
  ASSERT_EQ(cfg.worlds.size(), 6u);
  o.check_only = false;
  o.limit_trials = 1;
  ::testing::internal::CaptureStderr();
  runExperiment(cfg, o);
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find("[run] contract: 24 trials to run (0 done) of 2 planners (8 with sweep "
                     "points) on 3 worlds (6 with map variants), 2 threads\n"),
            std::string::npos)
      << err;
  fs::remove_all(o.out_dir);
}

// Kills: "holds shard 1/1, not 1/3" for an unsharded folder, and lines of another experiment
// said to be "redone" (they are no trials of this one).
TEST(RunContract, ResumeMessagesSayWhatTheFolderHoldsAndWhatIsDone) {
  const ExperimentConfig cfg = parseExperiment(small(), "e.json");
  const std::string dir = tempDir("contract_notes");
  RunOptions o = runOptions(dir);
  runExperiment(cfg, o);
  o.resume = true;
  o.shard = 1;
  o.shards = 3;
  try {
    runExperiment(cfg, o);
    ADD_FAILURE() << "resumed an unsharded run as a shard";
  } catch (const UsageError& e) {
    EXPECT_EQ(std::string(e.what()), "--resume: " + dir +
                                         " holds an unsharded run, not shard 1/3 (resume each "
                                         "shard into its own directory)");
  }
  o.shards = 1;
  {
    std::ofstream out(dir + "/trials.jsonl", std::ios::app);
    nlohmann::json r = readTrials(dir + "/trials.jsonl")[0];
    r["experiment_hash"] = "0000000000000000";
    out << r.dump() << "\n";
  }
  ::testing::internal::CaptureStderr();
  runExperiment(cfg, o);
  std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find("[run] resume: 1 line of another experiment (hash) dropped (not a trial of "
                     "this one)\n"),
            std::string::npos)
      << err;
  fs::remove_all(dir);
}
