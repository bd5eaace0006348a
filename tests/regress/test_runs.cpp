// Through the built binary, on a tiny real experiment (3 planners × 2 densities × 3 seeds):
// exact reproducibility (same seeds, 1 and 2 threads, trials equal bit for bit without timing
// fields; GPU vs GPU where there is one), the OMPL export read by OMPL's own
// ompl_benchmark_statistics, the CSV export, and the exit codes of `rmpbench compare`.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "rmpbench/regress/export.h"
#include "rmpbench/regress/run_data.h"

namespace fs = std::filesystem;
using namespace rmpbench;

namespace {

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// Runs a shell command; returns its exit code (stdout and stderr into dir/log).
int sh(const std::string& cmd) {
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

class Runs : public ::testing::Test {
 protected:
  static std::string dir_;
  static std::string bin() { return RMPBENCH_BIN; }

  static void SetUpTestSuite() {
    dir_ =
        (fs::temp_directory_path() / ("rmpbench_regress_" + std::to_string(::getpid()))).string();
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    const nlohmann::json exp = {{"name", "tiny"},
                                {"world",
                                 {{"generator", "reference"},
                                  {"obstacles", {25, 100}},
                                  {"seeds", {{"first", 3}, {"count", 3}}}}},
                                {"map", {{"voxel_size", 0.2}}},
                                {"planners",
                                 {{{"name", "rmp-8"}, {"type", "rmp-ray"}, {"rays", 64}},
                                  {{"name", "esdf"}, {"type", "esdf"}},
                                  {{"name", "chomp"}, {"type", "chomp"}, {"max_iterations", 50}}}}};
    std::ofstream(dir_ + "/tiny.json") << exp.dump(2);
    for (const auto& [out, threads] :
         std::vector<std::pair<std::string, int>>{{"a", 1}, {"b", 2}, {"c", 2}})
      ASSERT_EQ(sh(bin() + " run " + dir_ + "/tiny.json -o " + dir_ + "/" + out + " -q --threads " +
                   std::to_string(threads) + " > " + dir_ + "/run.log 2>&1"),
                0)
          << slurp(dir_ + "/run.log");
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }
};
std::string Runs::dir_;

std::map<std::string, std::string> strippedTrials(const std::string& run_dir) {
  std::map<std::string, std::string> out;
  for (const auto& t : loadRun(run_dir, true).trials)
    out[t["planner"].get<std::string>() + "|" + t["world"].get<std::string>()] =
        withoutTimings(t).dump();
  return out;
}

/// A reader of OMPL's benchmark log written from its documentation (OMPL doc/markdown/
/// benchmark.md, "The benchmark logfile format", an EBNF), independent of the exporter: returns
/// "" when `text` follows the grammar, else what is wrong. Checks every run's field count and
/// that each value fits its property type (BOOLEAN 0/1, INTEGER, REAL, ENUM index).
std::string checkOmplLog(const std::string& text, size_t* runs_seen) {
  std::istringstream in(text);
  std::string line;
  size_t n = 0;
  auto next = [&]() {
    ++n;
    return static_cast<bool>(std::getline(in, line));
  };
  auto fail = [&](const std::string& what) { return "line " + std::to_string(n) + ": " + what; };
  auto ends = [&](const std::string& suffix) {
    return line.size() > suffix.size() &&
           line.compare(line.size() - suffix.size(), suffix.size(), suffix) == 0;
  };
  auto leadingInt = [&](long& v) {
    char* end = nullptr;
    v = std::strtol(line.c_str(), &end, 10);
    return end != line.c_str() && *end == ' ';
  };
  long count = 0;
  if (!next() || line.find(" version ") == std::string::npos) return fail("version");
  if (!next() || line.rfind("Experiment ", 0) != 0 || line.find(' ', 11) != std::string::npos)
    return fail("Experiment <name without spaces>");
  if (!next()) return fail("eof");
  if (ends(" experiment properties")) {
    if (!leadingInt(count)) return fail("property count");
    for (long i = 0; i < count; ++i)
      if (!next() || line.find(" = ") == std::string::npos) return fail("experiment property");
    if (!next()) return fail("eof");
  }
  if (line.rfind("Running on ", 0) != 0) return fail("Running on");
  if (!next() || line.rfind("Starting at ", 0) != 0) return fail("Starting at");
  if (!next() || line != "<<<|") return fail("setup <<<|");
  while (next() && line != "|>>>") {
  }
  if (line != "|>>>") return fail("setup |>>>");
  if (!next() || !ends(" is the random seed") || !leadingInt(count)) return fail("random seed");
  if (!next() || !ends(" seconds per run")) return fail("time limit");
  if (!next() || !ends(" MB per run")) return fail("memory limit");
  if (!next()) return fail("eof");
  if (ends(" runs per planner") && !next()) return fail("eof");
  if (!ends(" seconds spent to collect the data")) return fail("total time");
  std::map<std::string, size_t> enums;  // name -> number of values
  if (!next()) return fail("eof");
  if (ends(" enum types") || ends(" enum type")) {
    if (!leadingInt(count)) return fail("enum count");
    for (long i = 0; i < count; ++i) {
      if (!next() || line.find('|') == std::string::npos) return fail("enum");
      enums[line.substr(0, line.find('|'))] =
          static_cast<size_t>(std::count(line.begin(), line.end(), '|'));
    }
    if (!next()) return fail("eof");
  }
  long planners = 0;
  if (!ends(" planners") || !leadingInt(planners)) return fail("planner count");
  for (long p = 0; p < planners; ++p) {
    if (!next() || line.empty()) return fail("planner name");
    if (!next() || !ends(" common properties") || !leadingInt(count)) return fail("common count");
    for (long i = 0; i < count; ++i)
      if (!next() || line.find(" = ") == std::string::npos) return fail("common property");
    long props = 0;
    if (!next() || !ends(" properties for each run") || !leadingInt(props))
      return fail("run property count");
    std::vector<std::pair<std::string, std::string>> types;  // name, type
    for (long i = 0; i < props; ++i) {
      if (!next()) return fail("eof");
      const size_t sp = line.rfind(' ');
      if (sp == std::string::npos) return fail("property without type");
      types.push_back({line.substr(0, sp), line.substr(sp + 1)});
      const std::string& t = types.back().second;
      if (t != "BOOLEAN" && t != "INTEGER" && t != "REAL" &&
          !(t == "ENUM" && enums.count(line.substr(0, sp))))
        return fail("property type " + t);
    }
    long runs = 0;
    if (!next() || !ends(" runs") || !leadingInt(runs)) return fail("run count");
    for (long r = 0; r < runs; ++r) {
      if (!next()) return fail("eof");
      std::vector<std::string> values;
      size_t at = 0;
      for (size_t k; (k = line.find("; ", at)) != std::string::npos; at = k + 2)
        values.push_back(line.substr(at, k - at));
      if (at != line.size() || values.size() != types.size())
        return fail("run with " + std::to_string(values.size()) + " fields");
      for (size_t i = 0; i < values.size(); ++i) {
        const std::string& v = values[i];
        if (v.empty() || v == "nan" || v == "inf") continue;
        char* end = nullptr;
        const double d = std::strtod(v.c_str(), &end);
        if (*end != 0) return fail(types[i].first + ": not a number: " + v);
        const std::string& t = types[i].second;
        if (t == "BOOLEAN" && v != "0" && v != "1") return fail(types[i].first + ": not 0/1");
        if ((t == "INTEGER" || t == "ENUM") &&
            v.find_first_not_of("-0123456789") != std::string::npos)
          return fail(types[i].first + ": not an integer");
        if (t == "ENUM" && (d < 0 || d >= static_cast<double>(enums[types[i].first])))
          return fail(types[i].first + ": enum index out of range");
      }
      ++*runs_seen;
    }
    if (!next() || line != ".") return fail("planner end '.'");
  }
  if (next()) return fail("text after the last planner");
  return "";
}

}  // namespace

TEST_F(Runs, SameSeedsGiveTheSameTrialsBitForBit) {
  const auto a = strippedTrials(dir_ + "/a"), b = strippedTrials(dir_ + "/b"),
             c = strippedTrials(dir_ + "/c");
  ASSERT_EQ(a.size(), 18u);
  // nlohmann::json prints doubles in shortest round-trip form: equal text = equal bits.
  EXPECT_EQ(a, b) << "1 thread vs 2 threads";
  EXPECT_EQ(b, c) << "two runs with 2 threads";
  // What was dropped are timings only: the records hold them, the stripped ones do not, and
  // the outcome, steps and metrics are still there.
  const RunData run = loadRun(dir_ + "/a", true);
  const nlohmann::json& t = run.trials.front();
  ASSERT_TRUE(t.contains("planning_time_s"));
  const nlohmann::json s = withoutTimings(t);
  EXPECT_FALSE(s.contains("planning_time_s"));
  EXPECT_FALSE(s.contains("time_per_step_s"));
  EXPECT_FALSE(s["stats"].contains("timers"));
  for (const char* k : {"outcome", "steps", "smoothness", "path_length_m", "min_clearance_m",
                        "final_goal_distance_m", "sim_time_s", "seed", "world"})
    EXPECT_TRUE(s.contains(k)) << k;
}

TEST_F(Runs, SameSeedsGiveTheSameTrialsOnTheGpuTwice) {
  // GPU vs GPU: rmp-ray trials batched on the device, twice; skips where there is no GPU (or no
  // CUDA backend in this build: exit code 3).
  const std::string log = dir_ + "/gpu.log";
  for (const char* out : {"g1", "g2"}) {
    const int rc = sh(bin() + " run " + dir_ + "/tiny.json -o " + dir_ + "/" + out +
                      " -q --device gpu --threads 2 > " + log + " 2>&1");
    if (rc == 3) {
      const char* require = std::getenv("RMPBENCH_REQUIRE_GPU");
      if (require && std::string(require) == "1")
        FAIL() << "RMPBENCH_REQUIRE_GPU=1: " << slurp(log);
      GTEST_SKIP() << "no GPU: " << slurp(log);
    }
    ASSERT_EQ(rc, 0) << slurp(log);
  }
  const auto a = strippedTrials(dir_ + "/g1"), b = strippedTrials(dir_ + "/g2");
  ASSERT_EQ(a.size(), 18u);
  EXPECT_EQ(a, b);
}

TEST_F(Runs, CompareExitCodes) {
  const std::string log = " > " + dir_ + "/cmp.out 2> " + dir_ + "/cmp.err";
  // Same experiment, same seeds: nothing changes, but 3 worlds per cell cannot show a drop in
  // success (2^-3 = 0.125 against 0.05 / 12), so the gate could not have failed: inconclusive,
  // exit 1 (docs/formats.md "Too small to fail"; the large cells below can fail and pass).
  EXPECT_EQ(sh(bin() + " compare " + dir_ + "/a " + dir_ + "/b --gate success,smoothness" + log), 1)
      << slurp(dir_ + "/cmp.out") << slurp(dir_ + "/cmp.err");
  EXPECT_NE(
      slurp(dir_ + "/cmp.out").find("result: inconclusive (no cell large enough to detect a drop)"),
      std::string::npos)
      << slurp(dir_ + "/cmp.out");
  EXPECT_NE(slurp(dir_ + "/cmp.err")
                .find("rmpbench: warning: success: 6 of 6 cells are too small to show a "
                      "significant drop (3 worlds each: "),
            std::string::npos)
      << slurp(dir_ + "/cmp.err");
  // stdout and stderr one file (a terminal, `> f 2>&1`): each warning once, in the report (it
  // was printed twice); JSON so stays parseable.
  const std::string both = dir_ + "/cmp.both";
  EXPECT_EQ(sh(bin() + " compare " + dir_ + "/a " + dir_ + "/b > " + both + " 2>&1"), 1);
  const std::string text = slurp(both);
  const std::string warned = "cells are too small to show a significant drop";
  const size_t first = text.find(warned);
  EXPECT_NE(first, std::string::npos) << text;
  EXPECT_EQ(text.find(warned, first + 1), std::string::npos) << text;
  EXPECT_EQ(sh(bin() + " compare " + dir_ + "/a " + dir_ + "/b --json > " + both + " 2>&1"), 1);
  EXPECT_TRUE(nlohmann::json::accept(slurp(both))) << slurp(both);
  // JSON and Markdown.
  // A summary.json alone: smoothness, gated by default, cannot be tested (exit 1) ...
  ASSERT_EQ(sh(bin() + " compare " + dir_ + "/a " + dir_ + "/b/summary.json --json" + log), 1);
  const nlohmann::json r = nlohmann::json::parse(slurp(dir_ + "/cmp.out"));
  EXPECT_EQ(r["cells"].size(), 6u);
  EXPECT_EQ(r["out"]["per_trial_values"], false);
  EXPECT_EQ(r["untested_gates"][0]["metric"], "smoothness");
  // ... so a comparison of summaries gates on success alone (here too small: inconclusive).
  EXPECT_EQ(sh(bin() + " compare " + dir_ + "/a " + dir_ + "/b/summary.json --gate success" + log),
            1)
      << slurp(dir_ + "/cmp.out");
  EXPECT_NE(slurp(dir_ + "/cmp.out").find("result: inconclusive"), std::string::npos);
  EXPECT_EQ(sh(bin() + " compare " + dir_ + "/a " + dir_ + "/b --markdown" + log), 1);
  EXPECT_NE(slurp(dir_ + "/cmp.out").find("| planner | obstacles |"), std::string::npos);
  // A made-up regression: every success of b turned into a collision.
  fs::create_directories(dir_ + "/worse");
  nlohmann::json s = nlohmann::json::parse(slurp(dir_ + "/b/summary.json"));
  for (auto& c : s["cells"]) c["successes"] = 0;
  std::ofstream(dir_ + "/worse/summary.json") << s.dump();
  // 3 seeds per cell cannot show a significant drop: once "result: pass", exit 0; now the gate
  // says it could not fail (exit 1, inconclusive, a warning naming the cells)...
  EXPECT_EQ(sh(bin() + " compare " + dir_ + "/a " + dir_ + "/worse --gate success" + log), 1);
  EXPECT_NE(
      slurp(dir_ + "/cmp.out").find("result: inconclusive (no cell large enough to detect a drop)"),
      std::string::npos)
      << slurp(dir_ + "/cmp.out");
  EXPECT_NE(slurp(dir_ + "/cmp.err").find("too small to show a significant drop"),
            std::string::npos);
  // ...but the pooled counts of a bigger made-up run can.
  nlohmann::json big = nlohmann::json::parse(slurp(dir_ + "/a/summary.json"));
  nlohmann::json big_worse = big;
  for (size_t i = 0; i < big["cells"].size(); ++i) {
    big["cells"][i]["trials"] = 100;
    big["cells"][i]["successes"] = 90;
    big_worse["cells"][i]["trials"] = 100;
    big_worse["cells"][i]["successes"] = 60;
  }
  std::ofstream(dir_ + "/big.json") << big.dump();
  std::ofstream(dir_ + "/big_worse.json") << big_worse.dump();
  EXPECT_EQ(sh(bin() + " compare " + dir_ + "/big.json " + dir_ + "/big_worse.json" + log), 1);
  EXPECT_NE(slurp(dir_ + "/cmp.out").find("result: FAIL (6 tests significantly worse"),
            std::string::npos)
      << slurp(dir_ + "/cmp.out");
  // Bad input: exit 2, one line naming the file.
  EXPECT_EQ(sh(bin() + " compare " + dir_ + "/a " + dir_ + "/missing" + log), 2);
  EXPECT_NE(slurp(dir_ + "/cmp.err").find("missing: no such file"), std::string::npos);
  std::ofstream(dir_ + "/bad.json") << R"({"format_version": 1, "cells": [{"planner": "x"}]})";
  EXPECT_EQ(sh(bin() + " compare " + dir_ + "/a " + dir_ + "/bad.json" + log), 2);
  EXPECT_NE(slurp(dir_ + "/cmp.err").find("cells[0].obstacles"), std::string::npos)
      << slurp(dir_ + "/cmp.err");
  // A different experiment: an error naming the difference, or a warning when allowed.
  nlohmann::json other = nlohmann::json::parse(slurp(dir_ + "/a/summary.json"));
  other["experiment_hash"] = "0000000000000000";
  other["resolved"]["map"]["voxel_size"] = 0.1;
  std::ofstream(dir_ + "/other.json") << other.dump();
  EXPECT_EQ(sh(bin() + " compare " + dir_ + "/a " + dir_ + "/other.json" + log), 2);
  EXPECT_NE(slurp(dir_ + "/cmp.err").find("map.voxel_size: base 0.2, out 0.1"), std::string::npos)
      << slurp(dir_ + "/cmp.err");
  EXPECT_EQ(sh(bin() + " compare " + dir_ + "/a " + dir_ +
               "/other.json --allow-different --gate success" + log),
            1);  // compared: inconclusive (3 worlds per cell), not refused (2)
  EXPECT_NE(slurp(dir_ + "/cmp.out").find("result: inconclusive"), std::string::npos);
  EXPECT_NE(slurp(dir_ + "/cmp.err").find("warning: different experiments"), std::string::npos);
  // OUT stopped early (--limit-trials): exit 1 naming why, exit 0 with --allow-incomplete.
  ASSERT_EQ(
      sh(bin() + " run " + dir_ + "/tiny.json -o " + dir_ + "/early -q --limit-trials 5" + log), 0)
      << slurp(dir_ + "/cmp.err");
  EXPECT_EQ(sh(bin() + " compare " + dir_ + "/a " + dir_ + "/early" + log), 1);
  EXPECT_NE(slurp(dir_ + "/cmp.out")
                .find("result: FAIL (OUT " + dir_ + "/early: incomplete run (5 of 18 trials)"),
            std::string::npos)
      << slurp(dir_ + "/cmp.out");
  // Allowed: no coverage failure, and the cells of at most 3 worlds are inconclusive (exit 1).
  EXPECT_EQ(sh(bin() + " compare " + dir_ + "/a " + dir_ + "/early --allow-incomplete" + log), 1)
      << slurp(dir_ + "/cmp.out");
  EXPECT_NE(slurp(dir_ + "/cmp.out").find("result: inconclusive"), std::string::npos)
      << slurp(dir_ + "/cmp.out");
  EXPECT_NE(slurp(dir_ + "/cmp.err").find("incomplete run (5 of 18 trials)"), std::string::npos);
}

TEST_F(Runs, OmplExportIsReadByOmplsOwnScript) {
  const std::string log = dir_ + "/export.log";
  ASSERT_EQ(sh(bin() + " export --ompl " + dir_ + "/a -o " + dir_ + "/run.log > " + log + " 2>&1"),
            0)
      << slurp(log);
  const std::string o25 = dir_ + "/run-o25.log", o100 = dir_ + "/run-o100.log";
  ASSERT_TRUE(fs::exists(o25) && fs::exists(o100)) << slurp(log);
  const std::string text = slurp(o25);
  EXPECT_NE(text.find("Experiment tiny-o25\n"), std::string::npos);
  EXPECT_NE(text.find("3 planners\nrmp-8\n"), std::string::npos);
  EXPECT_NE(text.find("rays = 64\n"), std::string::npos);
  EXPECT_NE(text.find("outcome|success|"), std::string::npos);
  // The grammar of OMPL's documentation, checked by our own reader (always).
  size_t runs = 0;
  EXPECT_EQ(checkOmplLog(text, &runs), "");
  EXPECT_EQ(checkOmplLog(slurp(o100), &runs), "");
  EXPECT_EQ(runs, 18u);
  // ...which does find mistakes.
  size_t ignored = 0;
  std::string broken = text;
  broken.replace(broken.find("; \n"), 3, "\n");  // a run one field short
  EXPECT_NE(checkOmplLog(broken, &ignored), "");
  // OMPL's own reader.
  const char* reader = "/usr/bin/ompl_benchmark_statistics";
  if (!fs::exists(reader))
    GTEST_SKIP() << reader << " missing (Debian package ompl-demos; scripts/setup.sh installs it)";
  const std::string db = dir_ + "/bench.db";
  ASSERT_EQ(sh(std::string("/usr/bin/python3 ") + reader + " " + o25 + " " + o100 + " -d " + db +
               " > " + log + " 2>&1"),
            0)
      << slurp(log);
  // Read the database back with Python's sqlite3: runs per planner and experiment, successes,
  // the mean time and the enum of outcomes.
  const std::string py = dir_ + "/q.py";
  std::ofstream(py) << "import sqlite3, json, sys\n"
                       "c = sqlite3.connect(sys.argv[1]).cursor()\n"
                       "rows = c.execute('SELECT e.name, p.name, COUNT(*), SUM(r.solved), "
                       "SUM(r.time), SUM(r.steps) FROM runs r JOIN experiments e ON "
                       "r.experimentid = e.id JOIN plannerConfigs p ON r.plannerid = p.id GROUP "
                       "BY e.name, p.name').fetchall()\n"
                       "enums = c.execute(\"SELECT value, description FROM enums WHERE name = "
                       "'outcome'\").fetchall()\n"
                       "obst = c.execute('SELECT name, obstacles FROM experiments').fetchall()\n"
                       "print(json.dumps({'rows': rows, 'enums': enums, 'obstacles': obst}))\n";
  ASSERT_EQ(sh("/usr/bin/python3 " + py + " " + db + " > " + dir_ + "/q.json 2> " + log), 0)
      << slurp(log);
  const nlohmann::json q = nlohmann::json::parse(slurp(dir_ + "/q.json"));
  // Expected from trials.jsonl.
  std::map<std::string, std::tuple<int, int, double, long>> want;
  for (const auto& t : loadRun(dir_ + "/a", true).trials) {
    auto& w = want["tiny-o" + std::to_string(t["obstacles"].get<int>()) + "|" +
                   t["planner"].get<std::string>()];
    std::get<0>(w) += 1;
    std::get<1>(w) += t["success"].get<bool>() ? 1 : 0;
    std::get<2>(w) += t["planning_time_s"].get<double>();
    std::get<3>(w) += t["steps"].get<long>();
  }
  ASSERT_EQ(q["rows"].size(), want.size());
  for (const auto& row : q["rows"]) {
    const std::string key = row[0].get<std::string>() + "|" + row[1].get<std::string>();
    ASSERT_TRUE(want.count(key)) << key;
    EXPECT_EQ(row[2].get<int>(), std::get<0>(want[key])) << key;
    EXPECT_EQ(row[3].get<int>(), std::get<1>(want[key])) << key;
    EXPECT_NEAR(row[4].get<double>(), std::get<2>(want[key]), 1e-12) << key;
    EXPECT_EQ(row[5].get<long>(), std::get<3>(want[key])) << key;
  }
  EXPECT_EQ(q["enums"].size(), 6u);
  EXPECT_EQ(q["enums"][0][1], "success");
  EXPECT_EQ(q["obstacles"].size(), 2u);
}

TEST_F(Runs, CsvExportHasOneRowPerTrial) {
  ASSERT_EQ(sh(bin() + " export --csv " + dir_ + "/a -o " + dir_ + "/t.csv.gz > /dev/null"), 0);
  const std::string csv = readMaybeGzipFile(dir_ + "/t.csv.gz");
  // gzip magic bytes on disk, CSV inside.
  const std::string raw = slurp(dir_ + "/t.csv.gz");
  ASSERT_GE(raw.size(), 2u);
  EXPECT_EQ(static_cast<unsigned char>(raw[0]), 0x1f);
  EXPECT_EQ(static_cast<unsigned char>(raw[1]), 0x8b);
  std::istringstream in(csv);
  std::string header, line;
  std::getline(in, header);
  EXPECT_EQ(header.rfind("planner,type,world,obstacles,seed,outcome,success,", 0), 0u) << header;
  EXPECT_NE(header.find(",stats.timers.policy"), std::string::npos) << header;
  size_t rows = 0;
  while (std::getline(in, line)) ++rows;
  EXPECT_EQ(rows, 18u);
  // Deterministic: two exports of the same run are the same bytes; b (2 threads, other line
  // order) gives the same table except the timing columns, so only a is compared with itself.
  ASSERT_EQ(sh(bin() + " export --csv " + dir_ + "/a -o " + dir_ + "/t2.csv.gz > /dev/null"), 0);
  EXPECT_EQ(raw, slurp(dir_ + "/t2.csv.gz"));
  // Without trials: an error naming what is missing.
  fs::create_directories(dir_ + "/only_summary");
  fs::copy_file(dir_ + "/a/summary.json", dir_ + "/only_summary/summary.json");
  EXPECT_EQ(
      sh(bin() + " export --csv " + dir_ + "/only_summary -o " + dir_ + "/x.csv 2> /dev/null"), 2);
  EXPECT_FALSE(fs::exists(dir_ + "/x.csv"));
}

TEST_F(Runs, ExportSaysWhatItLeavesOut) {
  // An unreadable line (as merge and --resume say: a count and the first line number).
  fs::remove_all(dir_ + "/corrupt");
  fs::copy(dir_ + "/a", dir_ + "/corrupt", fs::copy_options::recursive);
  std::istringstream in(slurp(dir_ + "/a/trials.jsonl"));
  std::string text, line;
  // Line 3 edited to an outcome the runner never writes: unreadable too, as --resume and merge
  // judge it (once exported as a trial with outcome "banana").
  for (int n = 1; std::getline(in, line); ++n) {
    if (n == 3) {
      nlohmann::json j = nlohmann::json::parse(line);
      j["outcome"] = "banana";
      line = j.dump();
    }
    text += (n == 7 ? "garbage{" : line) + "\n";
  }
  std::ofstream(dir_ + "/corrupt/trials.jsonl") << text;
  const std::string log = " > " + dir_ + "/exp.out 2> " + dir_ + "/exp.err";
  ASSERT_EQ(sh(bin() + " export " + dir_ + "/corrupt --csv -o " + dir_ + "/c.csv" + log), 0);
  EXPECT_EQ(slurp(dir_ + "/exp.err"), "rmpbench: warning: " + dir_ +
                                          "/corrupt/trials.jsonl: 2 unreadable lines skipped "
                                          "(the first: line 3)\n");
  EXPECT_EQ(slurp(dir_ + "/exp.out"), "wrote " + dir_ + "/c.csv (16 trials)\n");
  EXPECT_EQ(slurp(dir_ + "/c.csv").find("banana"), std::string::npos);
  ASSERT_EQ(sh(bin() + " export " + dir_ + "/corrupt --ompl -o " + dir_ + "/c.log" + log), 0);
  EXPECT_NE(slurp(dir_ + "/exp.err").find("2 unreadable lines skipped"), std::string::npos);
  // An incomplete run: said, with N of M; one trial is "1 trial".
  ASSERT_EQ(sh(bin() + " run " + dir_ + "/tiny.json -o " + dir_ + "/one -q --limit-trials 1" + log),
            0)
      << slurp(dir_ + "/exp.err");
  ASSERT_EQ(sh(bin() + " export " + dir_ + "/one --csv -o " + dir_ + "/one.csv" + log), 0);
  EXPECT_EQ(slurp(dir_ + "/exp.err"), "rmpbench: warning: " + dir_ +
                                          "/one: incomplete run (1 of 18 trials): the export "
                                          "holds the trials saved so far\n");
  EXPECT_EQ(slurp(dir_ + "/exp.out"), "wrote " + dir_ + "/one.csv (1 trial)\n");
  // A whole, clean run: nothing on stderr.
  ASSERT_EQ(sh(bin() + " export " + dir_ + "/a --csv -o " + dir_ + "/a.csv" + log), 0);
  EXPECT_EQ(slurp(dir_ + "/exp.err"), "");
}

// A parameter sweep through the binary: rmp-ray at two repulsion gains (few rays, 3 seeds) and
// the ESDF policy, which no key names (no point). compare keys cells by planner × point ×
// obstacles; export gives one OMPL planner per point and a point column in the CSV.
class SweepRuns : public ::testing::Test {
 protected:
  static std::string dir_;
  static std::string bin() { return RMPBENCH_BIN; }

  static void SetUpTestSuite() {
    dir_ = (fs::temp_directory_path() / ("rmpbench_regress_sweep_" + std::to_string(::getpid())))
               .string();
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    const nlohmann::json exp = {{"name", "tinysweep"},
                                {"world",
                                 {{"generator", "reference"},
                                  {"obstacles", {25}},
                                  {"seeds", {{"first", 3}, {"count", 3}}}}},
                                {"map", {{"voxel_size", 0.2}}},
                                {"planners",
                                 {{{"name", "rmp-8"}, {"type", "rmp-ray"}, {"rays", 16}},
                                  {{"name", "esdf"}, {"type", "esdf"}}}},
                                {"sweep", {{"rmp-8.eta_rep", {44, 88}}}}};
    std::ofstream(dir_ + "/sweep.json") << exp.dump(2);
    ASSERT_EQ(sh(bin() + " run " + dir_ + "/sweep.json -o " + dir_ + "/a -q --threads 2 > " + dir_ +
                 "/run.log 2>&1"),
              0)
        << slurp(dir_ + "/run.log");
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }
};
std::string SweepRuns::dir_;

TEST_F(SweepRuns, CompareWithItselfHasCellsPerPoint) {
  const std::string log = " > " + dir_ + "/cmp.out 2> " + dir_ + "/cmp.err";
  // A copy: compare refuses one folder as BASE and OUT (exit 2; tests/cli CompareOneRunTwice).
  fs::remove_all(dir_ + "/a-copy");
  fs::copy(dir_ + "/a", dir_ + "/a-copy", fs::copy_options::recursive);
  // 3 worlds per cell: too small to show a drop in success, inconclusive (exit 1; docs/formats.md
  // "Too small to fail"), the cells named with their points.
  ASSERT_EQ(sh(bin() + " compare " + dir_ + "/a " + dir_ + "/a-copy --json" + log), 1)
      << slurp(dir_ + "/cmp.out") << slurp(dir_ + "/cmp.err");
  const nlohmann::json r = nlohmann::json::parse(slurp(dir_ + "/cmp.out"));
  ASSERT_EQ(r["cells"].size(), 3u) << r.dump(1);
  // Planner order (rmp-8, esdf), points in order; per-trial values split by point (3 each).
  EXPECT_EQ(r["cells"][0]["planner"], "rmp-8");
  EXPECT_EQ(r["cells"][0]["point"], (nlohmann::json{{"rmp-8.eta_rep", 44}}));
  EXPECT_EQ(r["cells"][1]["point"], (nlohmann::json{{"rmp-8.eta_rep", 88}}));
  EXPECT_EQ(r["cells"][2]["planner"], "esdf");
  EXPECT_FALSE(r["cells"][2].contains("point"));
  for (const auto& c : r["cells"]) {
    EXPECT_EQ(c["success"]["base"]["trials"], 3) << c.dump();
    EXPECT_EQ(c["planning_time_s"]["base"]["n"], 3) << c.dump();
  }
  EXPECT_EQ(r["regressions"], 0);
  EXPECT_EQ(r["result"], "inconclusive");
  EXPECT_EQ(r["underpowered"]["cells"].size(), 3u);
  EXPECT_EQ(r["underpowered"]["cells"][1]["point"], (nlohmann::json{{"rmp-8.eta_rep", 88}}));
  EXPECT_NE(slurp(dir_ + "/cmp.err")
                .find("(3 worlds each: rmp-8 at 25 obstacles (rmp-8.eta_rep=44), rmp-8 at 25 "
                      "obstacles (rmp-8.eta_rep=88), esdf at 25 obstacles)"),
            std::string::npos)
      << slurp(dir_ + "/cmp.err");
  ASSERT_EQ(sh(bin() + " compare " + dir_ + "/a " + dir_ + "/a-copy" + log), 1);
  const std::string table = slurp(dir_ + "/cmp.out");
  EXPECT_NE(table.find("rmp-8.eta_rep=88"), std::string::npos) << table;
  EXPECT_NE(table.find("result: inconclusive"), std::string::npos) << table;
  ASSERT_EQ(sh(bin() + " compare " + dir_ + "/a " + dir_ + "/a-copy --markdown" + log), 1);
  EXPECT_NE(slurp(dir_ + "/cmp.out").find("| planner | point | obstacles |"), std::string::npos);
}

TEST_F(SweepRuns, LoweredSuccessesAtOnePointAreWorseThereOnly) {
  const std::string log = " > " + dir_ + "/cmp.out 2> " + dir_ + "/cmp.err";
  // The summary's counts scaled up (3 seeds cannot show a significant drop), then eta_rep = 88's
  // successes lowered in the doctored copy only.
  nlohmann::json big = nlohmann::json::parse(slurp(dir_ + "/a/summary.json"));
  ASSERT_EQ(big["cells"].size(), 3u);
  for (auto& c : big["cells"]) {
    c["trials"] = 100;
    c["successes"] = 90;
  }
  nlohmann::json worse = big;
  const nlohmann::json at = {{"rmp-8.eta_rep", 88}};
  int lowered = 0;
  for (auto& c : worse["cells"])
    if (c.value("point", nlohmann::json()) == at) {
      c["successes"] = 60;
      ++lowered;
    }
  ASSERT_EQ(lowered, 1);
  std::ofstream(dir_ + "/big.json") << big.dump();
  std::ofstream(dir_ + "/worse.json") << worse.dump();
  ASSERT_EQ(sh(bin() + " compare " + dir_ + "/big.json " + dir_ + "/worse.json --json" + log), 1)
      << slurp(dir_ + "/cmp.out") << slurp(dir_ + "/cmp.err");
  const nlohmann::json r = nlohmann::json::parse(slurp(dir_ + "/cmp.out"));
  EXPECT_EQ(r["regressions"], 1);
  ASSERT_EQ(r["cells"].size(), 3u);
  for (const auto& c : r["cells"])
    EXPECT_EQ(c["success"]["verdict"], c.value("point", nlohmann::json()) == at ? "worse" : "same")
        << c.dump();
}

TEST_F(SweepRuns, ExportHasOnePlannerPerPoint) {
  const std::string log = dir_ + "/export.log";
  ASSERT_EQ(sh(bin() + " export --ompl " + dir_ + "/a -o " + dir_ + "/run.log > " + log + " 2>&1"),
            0)
      << slurp(log);
  const std::string text = slurp(dir_ + "/run.log");  // one obstacle count: one file
  EXPECT_NE(text.find("3 planners\nrmp-8[eta_rep=44]\n"), std::string::npos) << text;
  EXPECT_NE(text.find("\nrmp-8[eta_rep=88]\n"), std::string::npos) << text;
  EXPECT_NE(text.find("\nesdf\n"), std::string::npos) << text;
  EXPECT_NE(text.find("eta_rep = 88\n"), std::string::npos) << text;
  size_t runs = 0;
  EXPECT_EQ(checkOmplLog(text, &runs), "");
  EXPECT_EQ(runs, 9u);
  // CSV: a point column, one row per trial.
  ASSERT_EQ(sh(bin() + " export --csv " + dir_ + "/a -o " + dir_ + "/t.csv > " + log + " 2>&1"), 0)
      << slurp(log);
  std::istringstream in(slurp(dir_ + "/t.csv"));
  std::string header, line;
  std::getline(in, header);
  EXPECT_EQ(header.rfind("planner,type,world,obstacles,point,seed,", 0), 0u) << header;
  size_t rows = 0, with_point = 0;
  while (std::getline(in, line)) {
    ++rows;
    with_point += line.find("\"{\"\"rmp-8.eta_rep\"\":") != std::string::npos ? 1 : 0;
  }
  EXPECT_EQ(rows, 9u);
  EXPECT_EQ(with_point, 6u);
  // OMPL's own reader: three planner configurations.
  const char* reader = "/usr/bin/ompl_benchmark_statistics";
  if (!fs::exists(reader)) GTEST_SKIP() << reader << " missing (Debian package ompl-demos)";
  const std::string db = dir_ + "/bench.db";
  ASSERT_EQ(sh(std::string("/usr/bin/python3 ") + reader + " " + dir_ + "/run.log -d " + db +
               " > " + log + " 2>&1"),
            0)
      << slurp(log);
  const std::string py = dir_ + "/q.py";
  std::ofstream(py) << "import sqlite3, json, sys\n"
                       "c = sqlite3.connect(sys.argv[1]).cursor()\n"
                       "print(json.dumps(c.execute('SELECT p.name, COUNT(*) FROM runs r JOIN "
                       "plannerConfigs p ON r.plannerid = p.id GROUP BY p.name ORDER BY "
                       "p.name').fetchall()))\n";
  ASSERT_EQ(sh("/usr/bin/python3 " + py + " " + db + " > " + dir_ + "/q.json 2> " + log), 0)
      << slurp(log);
  const nlohmann::json q = nlohmann::json::parse(slurp(dir_ + "/q.json"));
  EXPECT_EQ(q, nlohmann::json::parse(R"([["esdf", 3], ["rmp-8[eta_rep=44]", 3],
                                          ["rmp-8[eta_rep=88]", 3]])"))
      << q.dump();
}

// An unreadable or empty OUT/trials.jsonl: once no warning, smoothness silently untested and
// "result: pass". Now the unreadable-line warning export gives, the records missing, the gated
// metric untested, and exit 1 (--gate success judges without it).
TEST_F(Runs, CompareWithoutOutsTrialRecordsFails) {
  const std::string log = " > " + dir_ + "/cmp.out 2> " + dir_ + "/cmp.err";
  fs::remove_all(dir_ + "/x");
  fs::copy(dir_ + "/b", dir_ + "/x", fs::copy_options::recursive);
  // One long line of "a" (the walkthrough's 100 MB; 1 MB here).
  std::ofstream(dir_ + "/x/trials.jsonl") << std::string(1 << 20, 'a');
  EXPECT_EQ(sh(bin() + " compare " + dir_ + "/a " + dir_ + "/x" + log), 1)
      << slurp(dir_ + "/cmp.out");
  const std::string err = slurp(dir_ + "/cmp.err"), out = slurp(dir_ + "/cmp.out");
  EXPECT_NE(err.find("rmpbench: warning: " + dir_ +
                     "/x/trials.jsonl: 1 unreadable line skipped (the first: line 1)\n"),
            std::string::npos)
      << err;
  EXPECT_NE(err.find("rmpbench: warning: " + dir_ +
                     "/x/trials.jsonl holds 0 of the 18 trials its summary counts"),
            std::string::npos)
      << err;
  EXPECT_NE(err.find("rmpbench: warning: gated smoothness untested in 6 of 6 cells (no trial "
                     "records in OUT)"),
            std::string::npos)
      << err;
  EXPECT_NE(out.find("result: FAIL (gated smoothness untested in every cell"), std::string::npos)
      << out;
  // Empty: the same failure, without the unreadable-line warning.
  std::ofstream(dir_ + "/x/trials.jsonl", std::ios::trunc).flush();
  EXPECT_EQ(sh(bin() + " compare " + dir_ + "/a " + dir_ + "/x" + log), 1);
  EXPECT_EQ(slurp(dir_ + "/cmp.err").find("unreadable"), std::string::npos);
  EXPECT_NE(slurp(dir_ + "/cmp.err").find("holds 0 of the 18 trials"), std::string::npos);
  // Success alone is tested (no untested gate), on 3 worlds per cell: inconclusive, exit 1.
  EXPECT_EQ(sh(bin() + " compare " + dir_ + "/a " + dir_ + "/x --gate success" + log), 1)
      << slurp(dir_ + "/cmp.out");
  EXPECT_NE(slurp(dir_ + "/cmp.out").find("result: inconclusive"), std::string::npos)
      << slurp(dir_ + "/cmp.out");
  // One edited line (line 5's smoothness a string): the warning export gives, its cell falls
  // back to Fisher's test (its records are not its summary's), the others still paired.
  std::istringstream lines(slurp(dir_ + "/b/trials.jsonl"));
  std::ofstream edited(dir_ + "/x/trials.jsonl", std::ios::trunc);
  std::string line;
  for (int n = 1; std::getline(lines, line); ++n) {
    if (n == 5) {
      nlohmann::json t = nlohmann::json::parse(line);
      t["smoothness"] = "a";
      line = t.dump();
    }
    edited << line << "\n";
  }
  edited.close();
  EXPECT_EQ(sh(bin() + " compare " + dir_ + "/a " + dir_ + "/x --json" + log), 1)  // 3 worlds
      << slurp(dir_ + "/cmp.out") << slurp(dir_ + "/cmp.err");
  EXPECT_NE(slurp(dir_ + "/cmp.err")
                .find(dir_ + "/x/trials.jsonl: 1 unreadable line skipped (the first: line 5)"),
            std::string::npos)
      << slurp(dir_ + "/cmp.err");
  const nlohmann::json r = nlohmann::json::parse(slurp(dir_ + "/cmp.out"));
  EXPECT_EQ(r["paired_cells"], 5);
  EXPECT_EQ(r["unpaired_cells"]["OUT's trial records differ from its summary"], 1);
  // Smoothness and time follow the pairing: Wilcoxon's signed-rank test in the paired cells,
  // Mann-Whitney U in the other.
  for (const auto& c : r["cells"])
    for (const char* k : {"smoothness", "planning_time_s"})
      EXPECT_EQ(c[k]["test"], c["success"]["paired"].get<bool>() ? "wilcoxon" : "mann-whitney")
          << c.dump();
  // export says the same of the same file.
  EXPECT_EQ(sh(bin() + " export " + dir_ + "/x --csv -o " + dir_ + "/x.csv" + log), 0);
  EXPECT_NE(slurp(dir_ + "/cmp.err")
                .find(dir_ + "/x/trials.jsonl: 1 unreadable line skipped (the first: line 5)"),
            std::string::npos)
      << slurp(dir_ + "/cmp.err");
}
