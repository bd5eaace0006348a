// summarizeTrials on hand-built trials: every figure computed here by hand.
#include <gtest/gtest.h>

#include <sstream>

#include "rmpbench/core/text_table.h"
#include "rmpbench/experiment/runner.h"

using namespace rmpbench;

namespace {

nlohmann::json trial(const std::string& outcome, double smooth, double time_s, double length_m,
                     double policy_timer_s) {
  nlohmann::json t = {{"planner", "p"},
                      {"obstacles", 10},
                      {"outcome", outcome},
                      {"success", outcome == "success"},
                      {"smoothness", smooth},
                      {"planning_time_s", time_s},
                      {"time_per_step_s", time_s / 10},
                      {"path_length_m", length_m},
                      {"stats", {{"timers", {{"policy", policy_timer_s}}}}}};
  return t;
}

const nlohmann::json& cell(const nlohmann::json& s, const std::string& planner, int obstacles) {
  for (const auto& c : s["cells"])
    if (c["planner"] == planner && c["obstacles"] == obstacles) return c;
  static const nlohmann::json none;
  ADD_FAILURE() << "no cell " << planner << " " << obstacles;
  return none;
}

}  // namespace

// Kills: rates over the wrong denominator, smoothness over failures too, percentiles that round
// to an order statistic instead of interpolating, errors counted as figures, cells mixed.
TEST(Summary, HandBuiltTrials) {
  std::vector<nlohmann::json> trials = {
      trial("success", 0.9, 1.0, 10.0, 0.1), trial("success", 0.7, 3.0, 12.0, 0.3),
      trial("success", 0.8, 2.0, 11.0, 0.2), trial("collision", 0.1, 4.0, 5.0, 0.4),
      trial("stuck", 0.2, 5.0, 6.0, 0.5)};
  nlohmann::json err = {{"planner", "p"},
                        {"obstacles", 10},
                        {"outcome", "error"},
                        {"success", false},
                        {"error", "boom"}};
  trials.push_back(err);
  nlohmann::json other = trial("success", 0.5, 9.0, 1.0, 9.0);
  other["obstacles"] = 20;
  trials.push_back(other);

  const nlohmann::json s = summarizeTrials(trials);
  ASSERT_EQ(s["cells"].size(), 2u);
  const auto& c = cell(s, "p", 10);
  EXPECT_EQ(c["trials"], 6);
  EXPECT_EQ(c["successes"], 3);
  EXPECT_DOUBLE_EQ(c["success_rate"].get<double>(), 0.5);
  // Wilson 95 % for 3 of 6: centre (p + z²/2n)/(1 + z²/n), half-width z√(p(1−p)/n +
  // z²/4n²)/(1+z²/n).
  EXPECT_NEAR(c["ci95"][0].get<double>(), 0.187616, 1e-6);
  EXPECT_NEAR(c["ci95"][1].get<double>(), 0.812384, 1e-6);
  EXPECT_EQ(c["outcomes"],
            (nlohmann::json{{"success", 3}, {"collision", 1}, {"stuck", 1}, {"error", 1}}));
  // Smoothness of successes only {0.7, 0.8, 0.9}: p10 at rank 0.2 → 0.72, p90 at 1.8 → 0.88.
  EXPECT_NEAR(c["smoothness"]["median"].get<double>(), 0.8, 1e-12);
  EXPECT_NEAR(c["smoothness"]["p10"].get<double>(), 0.72, 1e-12);
  EXPECT_NEAR(c["smoothness"]["p90"].get<double>(), 0.88, 1e-12);
  EXPECT_EQ(c["smoothness"]["n"], 3);
  // Planning time of every trial with figures {1..5} (the error has none): p90 at rank 3.6 → 4.6.
  EXPECT_EQ(c["planning_time_s"]["n"], 5);
  EXPECT_NEAR(c["planning_time_s"]["median"].get<double>(), 3.0, 1e-12);
  EXPECT_NEAR(c["planning_time_s"]["p90"].get<double>(), 4.6, 1e-12);
  EXPECT_NEAR(c["planning_time_s"]["p10"].get<double>(), 1.4, 1e-12);
  EXPECT_NEAR(c["planning_time_success_s"]["median"].get<double>(), 2.0, 1e-12);
  EXPECT_NEAR(c["path_length_m"]["p90"].get<double>(), 11.8, 1e-12);
  // Per-stage timers: median per cell.
  EXPECT_NEAR(c["timers_s"]["policy"]["median"].get<double>(), 0.3, 1e-12);
  const auto& o = cell(s, "p", 20);
  EXPECT_EQ(o["trials"], 1);
  EXPECT_DOUBLE_EQ(o["smoothness"]["median"].get<double>(), 0.5);
  EXPECT_EQ(s["trials"], 7);
}

TEST(Summary, LatencyAndThroughputAreSeparateColumns) {
  // Two CPU trials (alone: amortized = latency) and two GPU trials of one batch of 8 trials
  // that took 0.04 s (amortized 0.005 s each), each with its own device time 0.02 / 0.03 s.
  std::vector<nlohmann::json> cpu = {trial("success", 1, 0.1, 1, 0),
                                     trial("timeout", 1, 0.3, 1, 0)};
  cpu[1]["stuck"] = true;
  std::vector<nlohmann::json> gpu = {trial("success", 1, 0.02, 1, 0),
                                     trial("success", 1, 0.03, 1, 0)};
  for (auto& t : gpu) {
    t["planner"] = "g";
    t["stats"]["batch_time_s"] = 0.04;
    t["stats"]["batch_trials"] = 8;
  }
  std::vector<nlohmann::json> all = cpu;
  all.insert(all.end(), gpu.begin(), gpu.end());
  const nlohmann::json s = summarizeTrials(all);
  const auto& c = cell(s, "p", 10);
  EXPECT_NEAR(c["latency_s"]["median"].get<double>(), 0.2, 1e-12);
  EXPECT_NEAR(c["amortized_time_s"]["median"].get<double>(), 0.2, 1e-12);
  EXPECT_NEAR(c["throughput_trials_per_s"].get<double>(), 2 / 0.4, 1e-9);
  EXPECT_EQ(c["batched_trials"], 0);
  EXPECT_EQ(c["stuck_labelled"], 1);
  const auto& g = cell(s, "g", 10);
  EXPECT_NEAR(g["latency_s"]["median"].get<double>(), 0.025, 1e-12);  // never the batch share
  EXPECT_NEAR(g["amortized_time_s"]["median"].get<double>(), 0.005, 1e-12);
  EXPECT_NEAR(g["throughput_trials_per_s"].get<double>(), 200.0, 1e-9);  // 2 / (2 · 0.005)
  EXPECT_EQ(g["batched_trials"], 2);
  EXPECT_EQ(g["stuck_labelled"], 0);
}

TEST(Summary, TableRoundsAndSaysMedian) {
  nlohmann::json t = trial("success", 0.99996, 0.0012346, 1, 0);  // 1.2346 ms
  const std::string table = formatSummaryTable(summarizeTrials({t}));
  EXPECT_NE(table.find("median smooth"), std::string::npos) << table;
  // Latency over all trials (the figures use the successful ones), and the reciprocal of the mean
  // compute time, never named "trials/s" like the progress line's wall-clock rate.
  EXPECT_NE(table.find("median lat_ms (all)"), std::string::npos) << table;
  EXPECT_NE(table.find("1/mean time"), std::string::npos) << table;
  EXPECT_EQ(table.find("trials/s"), std::string::npos) << table;
  EXPECT_NE(table.find(" 1.0000 "), std::string::npos) << table;  // 0.99996 rounds up (not 0.9999)
  EXPECT_NE(table.find(" 1.235 "), std::string::npos) << table;   // 1.2346 ms → 1.235 (not 1.234)
  EXPECT_NE(table.find(" 810.0"), std::string::npos) << table;    // 1 / 1.2346 ms = 809.98 /s
}

// Kills: columns padded by bytes (a planner name with a multi-byte character, rmp-8², once put
// its row a column off) or to a fixed width a long name runs over.
TEST(Summary, TableColumnsLineUpByDisplayWidth) {
  std::vector<nlohmann::json> trials;
  for (const std::string name : {"p", "rmp-8\u00b2", "a-planner-name-of-38-characters-long-x"}) {
    nlohmann::json t = trial("success", 0.9, 0.01, 10.0, 0.001);
    t["planner"] = name;
    trials.push_back(t);
  }
  const std::string table = formatSummaryTable(summarizeTrials(trials));
  std::istringstream in(table);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  ASSERT_EQ(lines.size(), 4u) << table;
  // The last column (1/mean time) is right-aligned: every line ends at the same display column, and
  // the column "stuck" ends where its header does.
  for (const auto& line : lines) {
    EXPECT_EQ(displayWidth(line), displayWidth(lines[0])) << table;
    const size_t smooth = line.find(line == lines[0] ? "median smooth" : "0.9000");
    ASSERT_NE(smooth, std::string::npos) << line;
    const size_t end = smooth + (line == lines[0] ? 13 : 6);
    EXPECT_EQ(displayWidth(line.substr(0, end)),
              displayWidth(lines[0].substr(0, lines[0].find("median smooth") + 13)))
        << table;
  }
}
