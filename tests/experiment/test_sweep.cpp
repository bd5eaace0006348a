// Sweeps (grid, random, Latin hypercube over planner, map and sim parameters), --shard K/N and
// merge: every trial carries its point and equals the trial of an experiment written with that
// point's values; shards are disjoint and complete; a merge of shards summarizes like the
// unsharded run; bad sweeps and foreign shards are refused naming the key or directory.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include "helpers.h"
#include "rmpbench/core/error.h"
#include "rmpbench/experiment/merge.h"
#include "rmpbench/experiment/runner.h"

using namespace rmpbench;
using namespace rmpbench::test_support;

namespace {

nlohmann::json base() {
  return nlohmann::json::parse(R"({
    "name": "sweep",
    "world": {"generator": "reference", "obstacles": [10], "seeds": {"first": 0, "count": 2}},
    "map": {"voxel_size": 0.2},
    "sim": {"max_steps": 300},
    "planners": [{"name": "rmp-8", "type": "rmp-ray", "rays": 64},
                 {"name": "esdf", "type": "esdf"}]})");
}

nlohmann::json gridDoc() {
  nlohmann::json d = base();
  d["sweep"] = {{"rmp-8.eta_rep", {44, 88}}, {"map.voxel_size", {0.2, 0.4}}};
  return d;
}

std::string inputError(const nlohmann::json& doc) {
  try {
    parseExperiment(doc, "exp.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

/// A summary without what a rerun measures anew: build host/date/threads, *_s cell timings.
nlohmann::json comparable(nlohmann::json s) {
  s["build"] = {{"version", s["build"]["version"]}};
  s.erase("timing");  // wall times of the run (a merged summary has none)
  for (auto& c : s["cells"]) {
    std::vector<std::string> drop;
    for (const auto& [k, v] : c.items())
      if (k.size() > 2 && k.compare(k.size() - 2, 2, "_s") == 0) drop.push_back(k);
    for (const auto& k : drop) c.erase(k);
  }
  return s;
}

std::map<std::string, nlohmann::json> byKey(const std::vector<nlohmann::json>& trials) {
  std::map<std::string, nlohmann::json> out;
  for (const auto& t : trials) {
    nlohmann::json d = deterministicPart(t);
    d.erase("experiment_hash");
    out[t["planner"].get<std::string>() + "|" + t["world"].get<std::string>() + "|" +
        t.value("point", nlohmann::json()).dump()] = d;
  }
  return out;
}

}  // namespace

// Kills: a grid missing combinations or repeating one, env keys applied to the wrong trials,
// unswept planners not rerun on each map variant, and resolved experiments without the sweep.
TEST(Sweep, GridExpandsIntoDerivedPlannersAndMapVariants) {
  const ExperimentConfig cfg = parseExperiment(gridDoc(), "exp.json");
  ASSERT_EQ(cfg.points.size(), 4u);
  ASSERT_EQ(cfg.envs.size(), 2u);
  // Keys sorted ("map.voxel_size" < "rmp-8.eta_rep"), the last fastest.
  EXPECT_EQ(cfg.points[0].values, nlohmann::json({{"map.voxel_size", 0.2}, {"rmp-8.eta_rep", 44}}));
  EXPECT_EQ(cfg.points[1].values, nlohmann::json({{"map.voxel_size", 0.2}, {"rmp-8.eta_rep", 88}}));
  EXPECT_EQ(cfg.points[3].values, nlohmann::json({{"map.voxel_size", 0.4}, {"rmp-8.eta_rep", 88}}));
  EXPECT_EQ(cfg.points[1].env, 0);
  EXPECT_EQ(cfg.points[2].env, 1);
  ASSERT_EQ(cfg.planners.size(), 5u);  // 4 derived rmp-8 + esdf
  EXPECT_EQ(cfg.planners[1].params.getDouble("eta_rep"), 88);
  EXPECT_EQ(cfg.planners[4].point, -1);
  ASSERT_EQ(cfg.worlds.size(), 4u);  // 2 worlds x 2 map variants
  EXPECT_DOUBLE_EQ(mapFor(cfg, cfg.worlds[3]).voxel_size_m, 0.4);
  const nlohmann::json r = resolvedExperiment(cfg);
  ASSERT_TRUE(r.contains("sweep"));
  EXPECT_EQ(r["sweep"]["points"].size(), 4u);
  EXPECT_EQ(r["world"]["worlds"].size(), 2u);
  EXPECT_FALSE(resolvedExperiment(parseExperiment(base(), "exp.json")).contains("sweep"));
}

// Kills: another planner's keys multiplying a planner's trials (a grid over two planners' gains
// runs each planner once per value of its own gain).
TEST(Sweep, APlannerRunsOncePerValueOfItsOwnKeys) {
  nlohmann::json d = base();
  d["sweep"] = {{"rmp-8.eta_rep", {44, 88}}, {"esdf.eta_rep", {10, 20, 40}}};
  const ExperimentConfig cfg = parseExperiment(d, "exp.json");
  EXPECT_EQ(cfg.points.size(), 6u);
  ASSERT_EQ(cfg.planners.size(), 5u);  // rmp-8 x 2, esdf x 3
  EXPECT_EQ(cfg.planners[1].point_values, nlohmann::json({{"rmp-8.eta_rep", 88}}));
  EXPECT_EQ(cfg.planners[4].point_values, nlohmann::json({{"esdf.eta_rep", 40}}));
  EXPECT_EQ(cfg.planners[4].params.getDouble("eta_rep"), 40);
  EXPECT_EQ(cfg.worlds.size(), 2u);  // no map/sim key: the worlds once
  RunOptions o = runOptions(tempDir("sweep_two"));
  o.progress = true;
  ::testing::internal::CaptureStderr();
  const nlohmann::json s = runExperiment(cfg, o);
  const std::string err = ::testing::internal::GetCapturedStderr();
  // The header counts the declared planners (once "of 5 planners" for these 2).
  EXPECT_NE(err.find("10 trials to run (0 done) of 2 planners (5 with sweep points) on 2 worlds,"),
            std::string::npos)
      << err;
  EXPECT_EQ(s["trials_total"], 10);
  EXPECT_EQ(s["cells"].size(), 5u);
}

// Kills: a sweep that records one point but runs another (each swept trial must equal the trial
// of the plain experiment written with the point's values), and summaries not keyed by point.
TEST(Sweep, EveryTrialEqualsThePlainExperimentAtItsPoint) {
  const std::string dir = tempDir("sweep_grid");
  const nlohmann::json summary =
      runExperiment(parseExperiment(gridDoc(), "exp.json"), runOptions(dir));
  EXPECT_TRUE(summary["complete"].get<bool>());
  EXPECT_EQ(summary["trials_total"], 12);  // rmp-8: 4 points x 2 worlds; esdf: 2 maps x 2 worlds
  EXPECT_EQ(summary["cells"].size(), 6u);
  EXPECT_EQ(summary["planner_order"], nlohmann::json({"rmp-8", "esdf"}));
  const auto swept = readTrials(dir + "/trials.jsonl");
  for (const auto& t : swept) ASSERT_TRUE(t.contains("point")) << t.dump();

  nlohmann::json plain = base();
  plain["map"]["voxel_size"] = 0.4;
  plain["planners"][0]["eta_rep"] = 88;
  const std::string dir2 = tempDir("sweep_plain");
  runExperiment(parseExperiment(plain, "exp.json"), runOptions(dir2));
  const auto one = byKey(readTrials(dir2 + "/trials.jsonl"));
  const auto all = byKey(swept);
  const std::string rmp_point = R"({"map.voxel_size":0.4,"rmp-8.eta_rep":88})";
  const std::string esdf_point = R"({"map.voxel_size":0.4})";
  for (const char* w : {"o10-s0", "o10-s1"}) {
    auto a = all.at(std::string("rmp-8|") + w + "|" + rmp_point);
    auto e = all.at(std::string("esdf|") + w + "|" + esdf_point);
    a.erase("point");
    e.erase("point");
    EXPECT_EQ(a, one.at(std::string("rmp-8|") + w + "|null"));
    EXPECT_EQ(e, one.at(std::string("esdf|") + w + "|null"));
  }
  const std::string table = formatSummaryTable(summary);
  EXPECT_NE(table.find("map.voxel_size=0.4 rmp-8.eta_rep=88"), std::string::npos) << table;
}

// Kills: samples that depend on anything but the seed, values outside the ranges, a Latin
// hypercube that is not one value per stratum, log-uniform sampling done linearly.
TEST(Sweep, SamplesAreSeededStratifiedAndInRange) {
  auto sampled = [](const std::string& mode, int seed) {
    nlohmann::json d = base();
    d["sweep"] = {{"sample", mode},
                  {"count", 10},
                  {"seed", seed},
                  {"params",
                   {{"rmp-8.eta_rep", {{"min", 1}, {"max", 1000}, {"log", true}}},
                    {"sim.goal_tolerance_m", {{"min", 0.1}, {"max", 0.5}}},
                    {"rmp-8.preset", {{"values", {"paper", "reference"}}}}}}};
    return parseExperiment(d, "exp.json");
  };
  const ExperimentConfig a = sampled("latin_hypercube", 3), b = sampled("latin_hypercube", 3);
  const ExperimentConfig c = sampled("latin_hypercube", 4), r = sampled("random", 3);
  ASSERT_EQ(a.points.size(), 10u);
  EXPECT_EQ(resolvedExperiment(a), resolvedExperiment(b));
  EXPECT_NE(resolvedExperiment(a)["sweep"]["points"], resolvedExperiment(c)["sweep"]["points"]);
  std::set<int> strata_log, strata_lin;
  int presets_paper = 0;
  for (const auto& p : a.points) {
    const double eta = p.values["rmp-8.eta_rep"].get<double>();
    const double tol = p.values["sim.goal_tolerance_m"].get<double>();
    ASSERT_GE(eta, 1);
    ASSERT_LE(eta, 1000);
    ASSERT_GE(tol, 0.1);
    ASSERT_LE(tol, 0.5);
    strata_log.insert(static_cast<int>(std::log10(std::max(eta, 1.0)) / 3.0 * 10.0 - 1e-9));
    strata_lin.insert(static_cast<int>((tol - 0.1) / 0.4 * 10.0));
    presets_paper += p.values["rmp-8.preset"] == "paper" ? 1 : 0;
  }
  EXPECT_GE(strata_log.size(), 9u);  // integer rounding may merge the lowest strata (1, 2 -> 1)
  EXPECT_EQ(strata_lin.size(), 10u);
  EXPECT_EQ(presets_paper, 5);  // a list of 2 values over 10 strata: 5 each
  EXPECT_EQ(r.points.size(), 10u);
  EXPECT_EQ(a.envs.size(), 10u);  // every point has its own goal tolerance
}

// Kills: bad sweeps that are ignored or fail with a message not naming the key.
TEST(Sweep, BadSweepsAreOneInputErrorNamingTheKey) {
  struct Case {
    nlohmann::json sweep;
    std::string expected;
  };
  const std::vector<Case> cases = {
      {{{"rmp-9.eta_rep", {1, 2}}}, "sweep.rmp-9.eta_rep: unknown sweep key"},
      {{{"rmp-8.eta_rpe", {1, 2}}}, "sweep.rmp-8.eta_rpe: unknown sweep key"},
      {{{"map.voxel_size", nlohmann::json::array()}}, "sweep.map.voxel_size: empty list"},
      {{{"map.voxel_size", {0.2, -1}}}, "sweep.map.voxel_size: must be in"},
      {{{"rmp-8.rays", {64, 64}}}, "sweep.rmp-8.rays[1]: duplicate value 64"},
      {{{"sim.max_steps", 5}}, "sweep.sim.max_steps: expected a list"},
      {{{"sample", "sobol"},
        {"count", 3},
        {"params", {{"sim.dt_s", {{"min", 0.01}, {"max", 0.02}}}}}},
       "sweep.sample: expected random|latin_hypercube"},
      {{{"sample", "random"},
        {"count", 3},
        {"params", {{"rmp-8.eta_rep", {{"min", 0}, {"max", 9}, {"log", true}}}}}},
       "sweep.params.rmp-8.eta_rep.min: a log-uniform range needs min > 0"},
      {{{"sample", "random"},
        {"count", 3},
        {"params", {{"sim.goal_tolerance_m", {{"min", 0.1}, {"max", 1e9}}}}}},
       "sweep.sim.goal_tolerance_m: must be in"},
      {nlohmann::json::object(), "sweep: is empty: name at least one key"},
      {nlohmann::json::array(), "sweep: expected an object"},
  };
  for (const auto& c : cases) {
    nlohmann::json d = base();
    d["sweep"] = c.sweep;
    const std::string e = inputError(d);
    EXPECT_NE(e.find(c.expected), std::string::npos) << c.sweep.dump() << " -> " << e;
    EXPECT_EQ(e.find('\n'), std::string::npos) << e;
  }
  // The key is named once ("sweep.rmp-8.eta_rpe: unknown sweep key: unknown parameter of rmp-8
  // (known: ...)"), not again after "unknown sweep key:".
  nlohmann::json d = base();
  d["sweep"] = {{"rmp-8.eta_rpe", {1, 2}}};
  const std::string e = inputError(d);
  EXPECT_NE(e.find("unknown sweep key: unknown parameter of rmp-8"), std::string::npos) << e;
  EXPECT_EQ(e.find("rmp-8.eta_rpe", e.find("rmp-8.eta_rpe") + 1), std::string::npos) << e;
}

// Kills: shards that overlap or miss trials, a merge that summarizes differently from the
// unsharded run, and merges that accept duplicates silently or miss a missing shard.
TEST(Shard, ShardsAreDisjointCompleteAndMergeLikeTheUnshardedRun) {
  const std::string root = tempDir("shard");
  const nlohmann::json doc = gridDoc();
  const nlohmann::json whole =
      runExperiment(parseExperiment(doc, "exp.json"), runOptions(root + "/whole"));
  std::set<std::string> seen;
  size_t total = 0;
  std::vector<std::string> dirs;
  for (int k = 1; k <= 3; ++k) {
    RunOptions o = runOptions(root + "/shard-" + std::to_string(k));
    o.shard = k;
    o.shards = 3;
    const nlohmann::json s = runExperiment(parseExperiment(doc, "exp.json"), o);
    EXPECT_TRUE(s["complete"].get<bool>());
    EXPECT_EQ(s["shard"], std::to_string(k) + "/3");
    total += s["trials_total"].get<size_t>();
    for (const auto& [key, t] : byKey(readTrials(o.out_dir + "/trials.jsonl")))
      EXPECT_TRUE(seen.insert(key).second) << key << " in two shards";
    dirs.push_back(o.out_dir);
  }
  EXPECT_EQ(total, 12u);
  EXPECT_EQ(seen.size(), 12u);

  MergeOptions m;
  m.inputs = dirs;
  m.out_dir = root + "/merged";
  const MergeResult r = mergeRuns(m);
  EXPECT_EQ(r.missing, 0u);
  EXPECT_EQ(r.duplicates, 0u);
  EXPECT_EQ(comparable(r.summary).dump(2), comparable(whole).dump(2));
  std::ifstream in(m.out_dir + "/summary.json");
  EXPECT_EQ(comparable(nlohmann::json::parse(in)), comparable(whole));
  EXPECT_EQ(byKey(readTrials(m.out_dir + "/trials.jsonl")),
            byKey(readTrials(root + "/whole/trials.jsonl")));

  // A shard and a copy of it, and one missing: the duplicates counted, incomplete.
  std::filesystem::copy(dirs[0], root + "/copy-1");
  m.inputs = {dirs[0], root + "/copy-1", dirs[1]};
  m.out_dir = root + "/merged2";
  const MergeResult r2 = mergeRuns(m);
  EXPECT_GT(r2.duplicates, 0u);
  EXPECT_GT(r2.missing, 0u);
  EXPECT_FALSE(r2.summary["complete"].get<bool>());
  // Exists already: refused without --force.
  EXPECT_THROW(mergeRuns(m), InputError);
  m.force = true;
  EXPECT_NO_THROW(mergeRuns(m));

  // One directory twice, also spelled differently or through a symlink: refused, naming both.
  std::filesystem::create_directory_symlink(dirs[0], root + "/link-1");
  for (const std::string& again : {dirs[0], dirs[0] + "/", root + "/./shard-1", root + "/link-1"}) {
    m.inputs = {dirs[0], dirs[1], again};
    m.out_dir = root + "/merged-twice";
    try {
      mergeRuns(m);
      ADD_FAILURE() << "merged " << dirs[0] << " with itself as " << again;
    } catch (const InputError& e) {
      const std::string why = again == dirs[0] ? ": given twice as an input"
                                               : ": the same directory as the input " + dirs[0];
      EXPECT_EQ(std::string(e.what()), again + why + " (give each run directory once)");
    }
    EXPECT_FALSE(std::filesystem::exists(m.out_dir));
  }
  // A shard of another experiment: refused, naming it.
  nlohmann::json other = doc;
  other["sim"]["max_steps"] = 299;
  RunOptions o = runOptions(root + "/other");
  o.shard = 1;
  o.shards = 3;
  runExperiment(parseExperiment(other, "exp.json"), o);
  m.inputs = {dirs[0], root + "/other"};
  m.out_dir = root + "/merged3";
  try {
    mergeRuns(m);
    ADD_FAILURE() << "merged shards of two experiments";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(root + "/other: holds experiment"), std::string::npos)
        << e.what();
  }
  // Another build: refused.
  const std::string fake = root + "/fake";
  std::filesystem::copy(dirs[1], fake);
  std::ifstream sin(fake + "/summary.json");
  nlohmann::json s = nlohmann::json::parse(sin);
  s["build"]["version"] = "0.0.0-other";
  std::ofstream(fake + "/summary.json") << s.dump();
  m.inputs = {dirs[0], fake};
  EXPECT_THROW(mergeRuns(m), InputError);
  // Resuming a shard directory as another shard: refused.
  RunOptions wrong = runOptions(dirs[0]);
  wrong.resume = true;
  wrong.shard = 2;
  wrong.shards = 3;
  EXPECT_THROW(runExperiment(parseExperiment(doc, "exp.json"), wrong), InputError);
}

// Kills: a shard assignment that depends on the planner list order or on the thread count.
TEST(Shard, AssignmentIsAFunctionOfTheTrialKeyAlone) {
  const std::string root = tempDir("shard_order");
  nlohmann::json doc = base();
  nlohmann::json reversed = base();
  std::swap(reversed["planners"][0], reversed["planners"][1]);
  RunOptions a = runOptions(root + "/a"), b = runOptions(root + "/b");
  a.shard = b.shard = 2;
  a.shards = b.shards = 2;
  b.threads = 1;
  runExperiment(parseExperiment(doc, "exp.json"), a);
  runExperiment(parseExperiment(reversed, "exp.json"), b);
  std::set<std::string> ka, kb;
  for (const auto& [k, t] : byKey(readTrials(a.out_dir + "/trials.jsonl"))) ka.insert(k);
  for (const auto& [k, t] : byKey(readTrials(b.out_dir + "/trials.jsonl"))) kb.insert(k);
  EXPECT_EQ(ka, kb);
}

// Kills: a resume that loses the point of kept trials (reruns them, or counts them twice), and
// one that continues an edited sweep.
TEST(Sweep, ResumeContinuesTheSameSweepOnlyAndNamesAnEditedOne) {
  const std::string dir = tempDir("sweep_resume");
  RunOptions o = runOptions(dir);
  o.limit_trials = 5;
  runExperiment(parseExperiment(gridDoc(), "exp.json"), o);
  RunOptions r = runOptions(dir);
  r.resume = true;
  const nlohmann::json s = runExperiment(parseExperiment(gridDoc(), "exp.json"), r);
  EXPECT_TRUE(s["complete"].get<bool>());
  EXPECT_EQ(s["trials_saved"], 12);
  EXPECT_EQ(readTrials(dir + "/trials.jsonl").size(), 12u);  // 5 kept + 7 run, none twice
  nlohmann::json edited = gridDoc();
  edited["sweep"]["rmp-8.eta_rep"] = {44, 99};
  try {
    runExperiment(parseExperiment(edited, "exp.json"), r);
    ADD_FAILURE() << "resumed an edited sweep";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("sweep."), std::string::npos) << e.what();
  }
}

// The order of a grid axis's values is no part of the experiment (docs/formats.md "sweep"): a
// trial names its point by its values and its seed does not depend on the point, so a grid
// written in another order hashes alike and resumes the run (once refused as "a different
// experiment"), its trials those of the run in the first order. A sample's values list keeps its
// order: it decides which value each draw takes.
TEST(Sweep, AGridAxisInAnotherOrderIsTheSameExperiment) {
  nlohmann::json reordered = gridDoc();
  reordered["sweep"]["rmp-8.eta_rep"] = {88, 44};
  reordered["sweep"]["map.voxel_size"] = {0.4, 0.2};
  const ExperimentConfig a = parseExperiment(gridDoc(), "exp.json");
  const ExperimentConfig b = parseExperiment(reordered, "exp.json");
  EXPECT_EQ(experimentHash(resolvedExperiment(a)), experimentHash(resolvedExperiment(b)));
  EXPECT_EQ(resumeIncompatibility(resolvedExperiment(a), resolvedExperiment(b)), "");

  const std::string whole = tempDir("sweep_order_whole"), dir = tempDir("sweep_order");
  (void)runExperiment(a, runOptions(whole));
  RunOptions o = runOptions(dir);
  o.limit_trials = 5;
  (void)runExperiment(a, o);
  RunOptions r = runOptions(dir);
  r.resume = true;
  const nlohmann::json s = runExperiment(b, r);
  EXPECT_TRUE(s["complete"].get<bool>());
  EXPECT_EQ(readTrials(dir + "/trials.jsonl").size(), 12u);  // 5 kept + 7 run, none twice
  EXPECT_EQ(byKey(readTrials(dir + "/trials.jsonl")), byKey(readTrials(whole + "/trials.jsonl")));

  nlohmann::json sample = base(), other = base();
  sample["sweep"] = {{"sample", "random"},
                     {"count", 4},
                     {"params", {{"rmp-8.eta_rep", {{"values", {44, 88, 176}}}}}}};
  other["sweep"] = sample["sweep"];
  other["sweep"]["params"]["rmp-8.eta_rep"]["values"] = {176, 88, 44};
  EXPECT_NE(experimentHash(resolvedExperiment(parseExperiment(sample, "exp.json"))),
            experimentHash(resolvedExperiment(parseExperiment(other, "exp.json"))));
  std::filesystem::remove_all(whole);
  std::filesystem::remove_all(dir);
}
