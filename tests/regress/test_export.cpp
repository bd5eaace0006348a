// Export and record helpers on made-up data: CSV quoting and columns, the OMPL log file names,
// gzip round trip, and which fields count as timings.
#include <gtest/gtest.h>

#include <unistd.h>
#include <filesystem>
#include <fstream>

#include "rmpbench/regress/export.h"
#include "rmpbench/regress/run_data.h"

using namespace rmpbench;

namespace {

RunData twoTrials() {
  RunData r;
  r.path = "made-up";
  r.summary = {{"format_version", 1},
               {"experiment_hash", "h"},
               {"resolved", {{"name", "x y"}}},
               {"planner_order", {"b", "a"}},
               {"cells", nlohmann::json::array()}};
  r.has_trials = true;
  r.trials = {{{"planner", "a"},
               {"world", "o5-s1"},
               {"obstacles", 5},
               {"seed", 1},
               {"outcome", "error"},
               {"success", false},
               {"error", "bad \"thing\", then\nmore"},
               {"smoothness", nullptr}},
              {{"planner", "b"},
               {"world", "o5-s2"},
               {"obstacles", 5},
               {"seed", 2},
               {"outcome", "success"},
               {"success", true},
               {"smoothness", 0.1},
               {"stats", {{"rays", 64}, {"timers", {{"policy", 0.5}}}}}}};
  return r;
}

}  // namespace

TEST(Csv, ColumnsOrderAndQuoting) {
  const std::string csv = trialsCsv(twoTrials());
  std::istringstream in(csv);
  std::string header, row1;
  std::getline(in, header);
  std::getline(in, row1);
  EXPECT_EQ(header.rfind("planner,type,world,obstacles,seed,outcome,success,", 0), 0u);
  // Stats columns: every key of any trial, timers flattened, sorted.
  EXPECT_NE(header.find(",experiment_hash,stats.rays,stats.timers.policy"), std::string::npos)
      << header;
  // Rows in planner_order (b before a); 0.1 as its shortest round-trip text; booleans.
  EXPECT_EQ(row1.rfind("b,,o5-s2,5,2,success,true,,,0.1,", 0), 0u) << row1;
  EXPECT_NE(row1.find(",64,0.5"), std::string::npos) << row1;
  // RFC 4180: quotes doubled, the field quoted, the newline kept inside it.
  EXPECT_NE(csv.find("\"bad \"\"thing\"\", then\nmore\""), std::string::npos) << csv;
}

TEST(Ompl, LogFileNames) {
  EXPECT_EQ(omplLogPath("dir/run.log", 50, false), "dir/run.log");
  EXPECT_EQ(omplLogPath("dir/run.log", 50, true), "dir/run-o50.log");
  EXPECT_EQ(omplLogPath("run", 7, true), "run-o7");
  // Names with spaces lose them (OMPL's reader splits on spaces).
  const std::string log = omplLog(twoTrials(), 5);
  EXPECT_NE(log.find("Experiment x_y-o5\n"), std::string::npos) << log;
  // The error trial: outcome index 5, no time (empty), solved 0.
  EXPECT_NE(log.find("; 0; 5; "), std::string::npos) << log;
  // The setup's counts in the right number (once "1 worlds (seeds)").
  EXPECT_NE(log.find("\"one run = one world: 1 world (seeds) at 5 obstacles\""), std::string::npos)
      << log;
}

/// twoTrials as a sweep: planner "b" at two points of its own key and the swept voxel size,
/// each with the declared parameters of summary.planners.
RunData sweepTrials() {
  RunData r = twoTrials();
  r.summary["planners"] = {
      {{"name", "b"}, {"type", "rmp-ray"}, {"params", {{"eta_rep", 1}, {"rays", 64}}}}};
  r.summary["resolved"]["map"] = {{"voxel_size", 0.2}};
  r.trials[1]["point"] = {{"b.eta_rep", 88}, {"map.voxel_size", 0.4}};
  nlohmann::json t = r.trials[1];
  t["point"] = {{"b.eta_rep", 44}, {"map.voxel_size", 0.4}};
  t["world"] = "o5-s3";
  r.trials.push_back(t);
  return r;
}

TEST(Csv, SweepsGetAPointColumn) {
  // No sweep: no point column (twoTrials above).
  EXPECT_EQ(trialsCsv(twoTrials()).find("point"), std::string::npos);
  const std::string csv = trialsCsv(sweepTrials());
  std::istringstream in(csv);
  std::string header, row1, row2, row3;
  std::getline(in, header);
  std::getline(in, row1);
  std::getline(in, row2);
  std::getline(in, row3);
  EXPECT_EQ(header.rfind("planner,type,world,obstacles,point,seed,", 0), 0u) << header;
  // b's rows by point (JSON order: eta_rep 44 first), the point as quoted JSON text; a's trial
  // has no point (empty).
  EXPECT_EQ(row1.rfind(R"(b,,o5-s3,5,"{""b.eta_rep"":44,""map.voxel_size"":0.4}",2,)", 0), 0u)
      << row1;
  EXPECT_EQ(row2.rfind(R"(b,,o5-s2,5,"{""b.eta_rep"":88,)", 0), 0u) << row2;
  EXPECT_EQ(row3.rfind("a,,o5-s1,5,,1,", 0), 0u) << row3;
}

TEST(Ompl, EachSweepPointIsAPlanner) {
  EXPECT_EQ(omplPlannerName("b", nlohmann::json()), "b");
  EXPECT_EQ(omplPlannerName("b", nlohmann::json::object()), "b");
  EXPECT_EQ(omplPlannerName("b", {{"b.eta_rep", 44}, {"map.voxel_size", 0.4}}),
            "b[eta_rep=44,map.voxel_size=0.4]");
  const std::string log = omplLog(sweepTrials(), 5);
  // b's two points, then a (not declared); the point's own value replaces the declared one and
  // its map value is a property of the planner, not of the experiment.
  EXPECT_NE(log.find("3 planners\nb[eta_rep=44,map.voxel_size=0.4]\n4 common properties\ntype = "
                     "rmp-ray\neta_rep = 44\nrays = 64\nmap.voxel_size = 0.4\n"),
            std::string::npos)
      << log;
  EXPECT_NE(log.find("\nb[eta_rep=88,map.voxel_size=0.4]\n4 common properties\ntype = "
                     "rmp-ray\neta_rep = 88\n"),
            std::string::npos)
      << log;
  EXPECT_NE(log.find("\na\n0 common properties\n"), std::string::npos) << log;
  EXPECT_NE(log.find("1 experiment properties\nobstacles INTEGER = 5\n"), std::string::npos) << log;
  // Without a swept voxel size it stays an experiment property.
  RunData own_keys_only = sweepTrials();
  for (auto& t : own_keys_only.trials)
    if (t.contains("point")) t["point"].erase("map.voxel_size");
  EXPECT_NE(omplLog(own_keys_only, 5)
                .find("2 experiment properties\nobstacles INTEGER = "
                      "5\nvoxel_size REAL = 0.2\n"),
            std::string::npos);
}

TEST(Gzip, RoundTripAndDeterminism) {
  std::string data;
  for (int i = 0; i < 10000; ++i) data += std::to_string(i * 7919 % 1000) + ",";
  const std::string gz = gzipCompress(data);
  EXPECT_LT(gz.size(), data.size() / 2);
  EXPECT_EQ(gz, gzipCompress(data));
  const std::string path =
      (std::filesystem::temp_directory_path() / ("rmpb_gz_" + std::to_string(::getpid()))).string();
  std::ofstream(path, std::ios::binary) << gz;
  EXPECT_EQ(readMaybeGzipFile(path), data);
  std::ofstream(path, std::ios::binary) << "plain text";  // not compressed: read as it is
  EXPECT_EQ(readMaybeGzipFile(path), "plain text");
  std::filesystem::remove(path);
}

TEST(Timings, WhatIsDroppedAndWhatIsKept) {
  const nlohmann::json r = {{"planning_time_s", 1},
                            {"time_per_step_s", 1},
                            {"sim_time_s", 3},
                            {"latency_p50_s", 1},
                            {"steps", 4},
                            {"smoothness", 0.9},
                            {"stats",
                             {{"timers", {{"policy", 1}}},
                              {"iterations_per_s", 5},
                              {"rate_hz", 2},
                              {"batch_trials", 10},
                              {"iterations", 7},
                              {"stop_reason", "time_limit"}}}};
  const nlohmann::json s = withoutTimings(r);
  const nlohmann::json want = {{"sim_time_s", 3},
                               {"steps", 4},
                               {"smoothness", 0.9},
                               {"stats", {{"iterations", 7}, {"stop_reason", "time_limit"}}}};
  EXPECT_EQ(s, want) << s.dump();
}
