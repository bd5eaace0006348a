// The trial engine: resume gives the same trials as an uninterrupted run; bad experiments and
// worlds give one-line errors naming the field or file.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <fstream>
#include <set>

#include "helpers.h"
#include "rmpbench/core/error.h"
#include "rmpbench/experiment/merge.h"
#include "rmpbench/experiment/runner.h"
#include "rmpbench/worlds/world_io.h"

using namespace rmpbench;
using namespace rmpbench::test_support;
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

// Kills: a stop request that interrupts nothing reported as an interruption (exit 130 after a
// complete run), and a stop request that does not stop taking trials.
TEST(Runner, StopRequestStopsTakingTrialsAndIsAnInterruptionOnlyIfTrialsAreLeft) {
  const ExperimentConfig cfg = parseExperiment(smallExperiment(), "test");
  std::atomic<bool> stop{true};
  RunOptions opt;
  opt.out_dir = tempDir("stop");
  opt.threads = 2;
  opt.progress = false;
  opt.stop = &stop;
  const nlohmann::json s_stopped = runExperiment(cfg, opt);  // stopped before the first trial
  EXPECT_TRUE(s_stopped["interrupted"].get<bool>());
  EXPECT_EQ(s_stopped["trials_saved"], 0);
  stop = false;
  opt.resume = true;
  EXPECT_TRUE(runExperiment(cfg, opt)["complete"].get<bool>());
  stop = true;  // e.g. SIGINT while the last trial was being recorded
  const nlohmann::json s_done = runExperiment(cfg, opt);
  EXPECT_TRUE(s_done["complete"].get<bool>());
  EXPECT_FALSE(s_done["interrupted"].get<bool>());
  fs::remove_all(opt.out_dir);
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

// Kills: a trial seed (or any trial input) that depends on the worker thread or on the order in
// which threads take worlds: OMPL's RRTConnect paths are a function of the trial seed only.
TEST(Runner, ThreadCountDoesNotChangeTrials) {
  const nlohmann::json doc = nlohmann::json::parse(R"({
    "world": {"generator": "reference", "obstacles": [20], "seeds": {"first": 0, "count": 6}},
    "map": {"voxel_size": 0.4},
    "planners": [{"name": "rrt", "type": "ompl", "algorithm": "RRTConnect", "time_limit_s": 5}]})");
  const ExperimentConfig cfg = parseExperiment(doc, "exp.json");
  RunOptions one;
  one.out_dir = tempDir("threads1");
  one.threads = 1;
  one.progress = false;
  RunOptions two = one;
  two.out_dir = tempDir("threads2");
  two.threads = 2;
  runExperiment(cfg, one);
  runExperiment(cfg, two);
  const auto a = readTrials(one.out_dir + "/trials.jsonl");
  const auto b = readTrials(two.out_dir + "/trials.jsonl");
  ASSERT_EQ(a.size(), 6u);
  int solved = 0;
  for (const auto& t : a) solved += t["success"].get<bool>() ? 1 : 0;
  EXPECT_GE(solved, 3);  // the paths compared are real paths
  EXPECT_EQ(deterministicView(a), deterministicView(b));
  fs::remove_all(one.out_dir);
  fs::remove_all(two.out_dir);
}

// sim_time_s is simulated time: steps × dt_s for a reactive planner, null for CHOMP's iterations
// and OMPL's vertices (once 65 iterations × dt "3.25 s", a number that meant nothing).
TEST(Runner, SimTimeIsNullForPlannersWithoutSimulatedTime) {
  const nlohmann::json doc = nlohmann::json::parse(R"({
    "world": {"generator": "reference", "obstacles": [10], "seeds": {"first": 0, "count": 1}},
    "map": {"voxel_size": 0.4},
    "sim": {"dt_s": 0.05, "max_steps": 400},
    "planners": [{"name": "esdf", "type": "esdf"},
                 {"name": "chomp", "type": "chomp", "max_iterations": 20},
                 {"name": "rrt", "type": "ompl", "algorithm": "RRTConnect", "time_limit_s": 1}]})");
  RunOptions opt;
  opt.out_dir = tempDir("simtime");
  opt.progress = false;
  runExperiment(parseExperiment(doc, "exp.json"), opt);
  const auto trials = readTrials(opt.out_dir + "/trials.jsonl");
  ASSERT_EQ(trials.size(), 3u);
  for (const auto& t : trials) {
    ASSERT_TRUE(t.contains("sim_time_s")) << t.dump();
    if (t["planner"] == "esdf") {
      ASSERT_TRUE(t["sim_time_s"].is_number()) << t.dump();
      EXPECT_DOUBLE_EQ(t["sim_time_s"].get<double>(), t["steps"].get<int>() * 0.05);
    } else {
      EXPECT_TRUE(t["sim_time_s"].is_null()) << t.dump();
      EXPECT_GT(t["steps"].get<int>(), 0) << t.dump();
    }
  }
  fs::remove_all(opt.out_dir);
}

// The per-stage timing block: every stage present, the planners' time under their types, and no
// stage counted twice (the stages of one thread never overlap, so their sum is at most
// threads × wall; a nested or repeated clock would break that on a run this long).
TEST(Runner, SummaryTimingBlockCoversEveryStageOnce) {
  const ExperimentConfig cfg = parseExperiment(smallExperiment(), "test");
  RunOptions opt;
  opt.out_dir = tempDir("timing");
  opt.threads = 2;
  opt.progress = false;
  const nlohmann::json s = runExperiment(cfg, opt);
  ASSERT_TRUE(s.contains("timing")) << s.dump();
  const nlohmann::json& t = s["timing"];
  EXPECT_EQ(t["threads"], 2);
  double sum = 0;
  for (const char* k : {"worlds_s", "maps_s", "gpu_batches_s", "judging_s", "output_s"}) {
    ASSERT_TRUE(t.contains(k) && t[k].is_number()) << k;
    EXPECT_GE(t[k].get<double>(), 0.0) << k;
    sum += t[k].get<double>();
  }
  EXPECT_EQ(t["gpu_batches_s"].get<double>(), 0.0);  // a CPU run
  EXPECT_GT(t["worlds_s"].get<double>(), 0.0);
  EXPECT_GT(t["maps_s"].get<double>(), 0.0);
  EXPECT_GT(t["judging_s"].get<double>(), 0.0);
  ASSERT_EQ(t["cpu_planners_s"].size(), 2u) << t.dump();
  for (const char* type : {"rmp-ray", "esdf"}) {
    EXPECT_GT(t["cpu_planners_s"][type].get<double>(), 0.0) << type;
    sum += t["cpu_planners_s"][type].get<double>();
  }
  EXPECT_LE(sum, 2.0 * t["wall_s"].get<double>()) << t.dump();
  EXPECT_EQ(t["trials_run"], s["trials_saved"]) << t.dump();  // a fresh run plans every trial
  // The same block on disk, and its one-line rendering names every stage.
  std::ifstream in(opt.out_dir + "/summary.json");
  const nlohmann::json disk = nlohmann::json::parse(in);
  EXPECT_EQ(disk["timing"], t);
  const std::string line = formatRunTiming(t);
  EXPECT_EQ(std::count(line.begin(), line.end(), '\n'), 1) << line;
  for (const char* word :
       {"wall", "worlds", "maps", "GPU batches", "rmp-ray", "esdf", "judging", "output"})
    EXPECT_NE(line.find(word), std::string::npos) << word << ": " << line;
  EXPECT_EQ(formatRunTiming(nlohmann::json()), "");
  EXPECT_EQ(t["invocations"], 1);
  // A resume of the finished run plans nothing: it keeps the timing of the trials that ran (once
  // it wrote its own block of 0 trials over it) and counts itself in.
  opt.resume = true;
  const nlohmann::json again = runExperiment(cfg, opt);
  const nlohmann::json& a = again["timing"];
  EXPECT_EQ(a["trials_run"], t["trials_run"]) << a.dump();
  EXPECT_EQ(a["invocations"], 2) << a.dump();
  EXPECT_EQ(a["threads"], 2);
  EXPECT_EQ(again["trials_saved"], s["trials_saved"]);
  EXPECT_GT(a["wall_s"].get<double>(), t["wall_s"].get<double>());
  for (const char* k : {"worlds_s", "maps_s", "judging_s", "output_s"})
    EXPECT_GE(a[k].get<double>(), t[k].get<double>()) << k;
  for (const char* type : {"rmp-ray", "esdf"})
    EXPECT_GE(a["cpu_planners_s"][type].get<double>(), t["cpu_planners_s"][type].get<double>());
  const std::string resumed = formatRunTiming(a);
  EXPECT_NE(resumed.find("for " + std::to_string(t["trials_run"].get<int>()) +
                         " trials run in 2 invocations (--resume)"),
            std::string::npos)
      << resumed;
}

// A run resumed in segments: the timing block sums them (trials_run every trial of the folder,
// invocations the segments), threads the largest; --force starts the count over.
TEST(Runner, ResumedSegmentsSumTheirTiming) {
  const ExperimentConfig cfg = parseExperiment(smallExperiment(), "test");
  RunOptions opt;
  opt.out_dir = tempDir("timing_segments");
  opt.threads = 1;
  opt.progress = false;
  opt.limit_trials = 1;
  const nlohmann::json first = runExperiment(cfg, opt);
  ASSERT_EQ(first["trials_saved"], 1);
  opt.resume = true;
  opt.limit_trials = -1;
  opt.threads = 2;
  const nlohmann::json second = runExperiment(cfg, opt);
  ASSERT_TRUE(second["complete"].get<bool>());
  const nlohmann::json& t = second["timing"];
  EXPECT_EQ(t["trials_run"], second["trials_saved"]) << t.dump();
  EXPECT_EQ(t["invocations"], 2);
  EXPECT_EQ(t["threads"], 2);
  EXPECT_GT(t["wall_s"].get<double>(), first["timing"]["wall_s"].get<double>());
  opt.resume = false;
  opt.force = true;
  opt.threads = 1;
  const nlohmann::json over = runExperiment(cfg, opt);
  EXPECT_EQ(over["timing"]["invocations"], 1);
  EXPECT_EQ(over["timing"]["trials_run"], over["trials_saved"]);
  // A summary.json that is not this experiment's (or no JSON at all): nothing to add to.
  opt.force = false;
  opt.resume = true;
  for (const char* text : {"{\"experiment_hash\": 5, \"timing\": {\"wall_s\": 1e6}}", "{cut"}) {
    std::ofstream(opt.out_dir + "/summary.json") << text;
    const nlohmann::json r = runExperiment(cfg, opt);
    EXPECT_EQ(r["timing"]["invocations"], 1) << text;
    EXPECT_EQ(r["timing"]["trials_run"], 0) << text;
    EXPECT_LT(r["timing"]["wall_s"].get<double>(), 1e6) << text;
  }
}

// --force leaves no record file of the run it replaces (once a trials.jsonl.gz stayed beside the
// new trials.jsonl: the folder held two experiments' trials, and readers that take the .gz read
// the old one); a folder holding only trials.jsonl.gz (a committed run) is refused without it,
// by a run as by --resume; merge --force replaces such an OUT whole too.
TEST(Runner, ForceLeavesNoRecordOfTheRunItReplaces) {
  const ExperimentConfig cfg = parseExperiment(smallExperiment(), "test");
  const std::string dir = tempDir("force_records");
  RunOptions opt = runOptions(dir);
  opt.limit_trials = 2;
  (void)runExperiment(cfg, opt);
  const auto stale = [&dir](const std::string& name) {
    std::ofstream(dir + "/" + name) << "{\"stale\": true}\n";
  };
  stale("trials.jsonl.gz");
  opt.force = true;
  opt.limit_trials = 3;
  nlohmann::json s = runExperiment(cfg, opt);
  EXPECT_FALSE(fs::exists(dir + "/trials.jsonl.gz"));
  EXPECT_EQ(s["trials_saved"], 3);
  EXPECT_EQ(readTrials(dir + "/trials.jsonl").size(), 3u);
  EXPECT_TRUE(fs::exists(dir + "/experiment.json"));

  // Kept only gzipped: refused without --force (a plain run and a resume alike), nothing touched.
  fs::rename(dir + "/trials.jsonl", dir + "/trials.jsonl.gz");
  for (const bool resume : {false, true}) {
    RunOptions plain = runOptions(dir);
    plain.resume = resume;
    try {
      (void)runExperiment(cfg, plain);
      ADD_FAILURE() << "ran beside a trials.jsonl.gz (resume " << resume << ")";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(dir + " holds trials.jsonl.gz: gunzip it to continue, "
                                                 "or use --force to plan again"),
                std::string::npos)
          << e.what();
    }
    EXPECT_FALSE(fs::exists(dir + "/trials.jsonl"));
  }
  opt.limit_trials = 1;
  s = runExperiment(cfg, opt);
  EXPECT_FALSE(fs::exists(dir + "/trials.jsonl.gz"));
  EXPECT_EQ(s["trials_saved"], 1);

  // merge into an OUT that holds a run kept gzipped: refused, then replaced whole with --force.
  const std::string out = tempDir("force_records_merged");
  fs::create_directories(out);
  std::ofstream(out + "/trials.jsonl.gz") << "{\"stale\": true}\n";
  MergeOptions m;
  m.inputs = {dir};
  m.out_dir = out;
  try {
    (void)mergeRuns(m);
    ADD_FAILURE() << "merged beside a trials.jsonl.gz";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(out + "/trials.jsonl.gz: exists (use --force to replace "
                                               "it)"),
              std::string::npos)
        << e.what();
  }
  m.force = true;
  (void)mergeRuns(m);
  EXPECT_FALSE(fs::exists(out + "/trials.jsonl.gz"));
  EXPECT_EQ(readTrials(out + "/trials.jsonl").size(), 1u);
  fs::remove_all(dir);
  fs::remove_all(out);
}

// A stop that comes before the output is made (while the worlds are checked) touches nothing:
// no OUT, and a --force run keeps the trials it would have started over.
TEST(Runner, StopBeforeTheOutputWritesNothing) {
  const ExperimentConfig cfg = parseExperiment(smallExperiment(), "test");
  const std::atomic<bool> stop{true};
  RunOptions opt;
  opt.out_dir = tempDir("stop_before") + "/out";
  opt.threads = 1;
  opt.progress = false;
  opt.stop = &stop;
  const nlohmann::json s = runExperiment(cfg, opt);
  EXPECT_TRUE(s.value("nothing_written", false)) << s.dump();
  EXPECT_EQ(s["trials_saved"], 0);
  EXPECT_EQ(s["trials_total"], 12);
  EXPECT_FALSE(fs::exists(fs::path(opt.out_dir).parent_path()));

  fs::create_directories(opt.out_dir);
  { std::ofstream(opt.out_dir + "/trials.jsonl") << "{\"kept\": 1}\n"; }
  opt.force = true;
  EXPECT_TRUE(runExperiment(cfg, opt).value("nothing_written", false));
  std::ifstream in(opt.out_dir + "/trials.jsonl");
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "{\"kept\": 1}");
  fs::remove_all(fs::path(opt.out_dir).parent_path());
}
