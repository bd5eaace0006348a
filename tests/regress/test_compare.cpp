// rmpbench compare on made-up runs: verdicts, the Holm family, different experiments, summary-only
// runs, gating.
#include <gtest/gtest.h>

#include <cmath>

#include "rmpbench/core/error.h"
#include "rmpbench/regress/compare.h"

using namespace rmpbench;

namespace {

/// A run of one planner at one obstacle count: `ok` successes of `n` trials; trial i has
/// smoothness smooth0 + 0.001·(i mod 5) and planning time time0 + 0.0001·(i mod 5), so runs of
/// equal parameters have equal distributions whatever their success counts.
RunData makeRun(const std::string& path, int n, int ok, double smooth0, double time0,
                bool trials = true, const std::string& hash = "h1") {
  RunData r;
  r.path = path;
  r.summary = {{"format_version", 1},
               {"experiment_hash", hash},
               {"resolved", {{"name", "t"}, {"map", {{"voxel_size", hash == "h1" ? 0.2 : 0.1}}}}},
               {"planner_order", {"p"}},
               {"trials", n},
               {"build", {{"version", "v"}, {"device", "cpu"}}}};
  std::vector<double> sm, tm;
  for (int i = 0; i < n; ++i) {
    const bool success = i < ok;
    nlohmann::json t = {{"planner", "p"},
                        {"world", "o50-s" + std::to_string(i)},
                        {"obstacles", 50},
                        {"seed", i},
                        {"experiment_hash", hash},
                        {"success", success},
                        {"outcome", success ? "success" : "collision"},
                        {"smoothness", smooth0 + 0.001 * (i % 5)},
                        {"planning_time_s", time0 + 0.0001 * (i % 5)}};
    if (success) sm.push_back(smooth0 + 0.001 * (i % 5));
    tm.push_back(time0 + 0.0001 * (i % 5));
    r.trials.push_back(t);
  }
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    if (v.empty()) return nlohmann::json();
    const size_t m = v.size() / 2;
    return nlohmann::json(v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]));
  };
  r.summary["cells"] = {{{"planner", "p"},
                         {"obstacles", 50},
                         {"trials", n},
                         {"successes", ok},
                         {"smoothness", {{"median", median(sm)}, {"n", sm.size()}}},
                         {"planning_time_s", {{"median", median(tm)}, {"n", tm.size()}}}}};
  r.has_trials = trials;
  if (!trials) r.trials.clear();
  return r;
}

/// The run with its trials on other worlds than makeRun's ("o50-u<i>"), so that its trials do
/// not pair with another run's by world (success is then tested with Fisher's exact test).
RunData onOtherWorlds(RunData r) {
  for (auto& t : r.trials) t["world"] = "o50-u" + std::to_string(t["seed"].get<int>());
  return r;
}

/// A sweep of planner p over two points {"p.k": 1} and {"p.k": 2}: per point a makeRun (n
/// trials, ok[i] successes; point 2's values shifted by `shift2`), cells and trials carrying
/// their point.
RunData makeSweepRun(const std::string& path, int n, int ok1, int ok2, double shift2 = 0) {
  RunData r = makeRun(path, n, ok1, 0.95, 0.01);
  r.summary["cells"][0]["point"] = {{"p.k", 1}};
  for (auto& t : r.trials) t["point"] = {{"p.k", 1}};
  const RunData second = makeRun(path, n, ok2, 0.95 - shift2, 0.01 + shift2);
  nlohmann::json c = second.summary["cells"][0];
  c["point"] = {{"p.k", 2}};
  r.summary["cells"].push_back(c);
  for (auto t : second.trials) {
    t["point"] = {{"p.k", 2}};
    r.trials.push_back(t);
  }
  r.summary["trials"] = 2 * n;
  return r;
}

}  // namespace

TEST(Compare, SweepCellsAreMatchedPerPoint) {
  const RunData a = makeSweepRun("a", 20, 15, 15), b = makeSweepRun("b", 20, 15, 15);
  const nlohmann::json r = compareRuns(a, b, {});
  EXPECT_EQ(r["result"], "pass");
  ASSERT_EQ(r["cells"].size(), 2u);
  EXPECT_EQ(r["cells"][0]["point"], (nlohmann::json{{"p.k", 1}}));
  EXPECT_EQ(r["cells"][1]["point"], (nlohmann::json{{"p.k", 2}}));
  // Per-trial values are split by point: 20 per cell, not 40 (of which the 15 worlds
  // successful in both runs are tested for time and smoothness).
  EXPECT_EQ(r["cells"][0]["success"]["discordant"]["base_only"], 0);
  EXPECT_EQ(r["cells"][0]["planning_time_s"]["base"]["n"], 15);
  EXPECT_EQ(r["cells"][1]["smoothness"]["out"]["n"], 15);
  EXPECT_EQ(r["family_size"], 6);
  EXPECT_NE(formatCompareTable(r).find("point"), std::string::npos);
  EXPECT_NE(formatCompareTable(r).find("p.k=2"), std::string::npos);
  EXPECT_NE(formatCompareMarkdown(r).find("| planner | point | obstacles |"), std::string::npos);
  EXPECT_NE(formatCompareMarkdown(r).find("| p | `p.k=1` | 50 |"), std::string::npos);
  // Without a sweep there is no point column.
  const nlohmann::json plain =
      compareRuns(makeRun("a", 20, 15, 0.95, 0.01), makeRun("b", 20, 15, 0.95, 0.01), {});
  EXPECT_FALSE(plain["cells"][0].contains("point"));
  EXPECT_EQ(formatCompareTable(plain).find("point"), std::string::npos);
  EXPECT_EQ(formatCompareMarkdown(plain).find("point"), std::string::npos);
}

TEST(Compare, SweepRegressionIsFlaggedAtItsPointOnly) {
  // Point 2 drops from 20/20 to 10/20 successes (p = 2.18e-4 before Holm, as in
  // SuccessDropFailsWithFisherAndHolm); point 1 is unchanged.
  const RunData a = makeSweepRun("a", 20, 20, 20), b = makeSweepRun("b", 20, 20, 10);
  const nlohmann::json r = compareRuns(a, b, {});
  EXPECT_EQ(r["result"], "fail");
  EXPECT_EQ(r["regressions"], 1);
  ASSERT_EQ(r["cells"].size(), 2u);
  EXPECT_EQ(r["cells"][0]["success"]["verdict"], "same");
  EXPECT_EQ(r["cells"][1]["point"], (nlohmann::json{{"p.k", 2}}));
  EXPECT_EQ(r["cells"][1]["success"]["verdict"], "worse");
  // A point in one run only is listed, with its point, and not compared.
  RunData c = makeSweepRun("c", 20, 20, 20);
  c.summary["cells"][1]["point"]["p.k"] = 3;
  const nlohmann::json r2 = compareRuns(a, c, {});
  EXPECT_EQ(r2["cells"].size(), 1u);
  ASSERT_EQ(r2["only_in_base"].size(), 1u);
  EXPECT_EQ(r2["only_in_base"][0]["point"], (nlohmann::json{{"p.k", 2}}));
  EXPECT_EQ(r2["only_in_out"][0]["point"], (nlohmann::json{{"p.k", 3}}));
  EXPECT_NE(formatCompareTable(r2).find("only_in_out: p at 50 obstacles, point p.k=3"),
            std::string::npos);
}

TEST(Compare, IdenticalRunsPass) {
  const RunData a = makeRun("a", 20, 15, 0.95, 0.01), b = makeRun("b", 20, 15, 0.95, 0.01);
  const nlohmann::json r = compareRuns(a, b, {});
  EXPECT_EQ(r["result"], "pass");
  EXPECT_EQ(r["regressions"], 0);
  EXPECT_EQ(r["family_size"], 3);
  const auto& c = r["cells"][0];
  EXPECT_EQ(c["success"]["verdict"], "same");
  EXPECT_DOUBLE_EQ(c["success"]["difference"].get<double>(), 0);
  EXPECT_EQ(c["smoothness"]["verdict"], "same");
  EXPECT_EQ(c["planning_time_s"]["verdict"], "same");
  // The 15 worlds successful in both, paired: every difference zero, dropped, so no evidence
  // either way (p = 1; once the U test of independent samples, U = n²/2).
  EXPECT_EQ(c["planning_time_s"]["test"], "wilcoxon");
  EXPECT_EQ(c["planning_time_s"]["n_zero"], 15);
  EXPECT_EQ(c["planning_time_s"]["n_nonzero"], 0);
  EXPECT_EQ(c["planning_time_s"]["p_worse"], 1);
  EXPECT_EQ(c["planning_time_s"]["p_better"], 1);
  EXPECT_FALSE(c["planning_time_s"].contains("u"));
  EXPECT_FALSE(formatCompareTable(r).empty());
  EXPECT_NE(formatCompareMarkdown(r).find("no significant regression"), std::string::npos);
}

TEST(Compare, SuccessDropFailsWithFisherAndHolm) {
  // 20/20 -> 10/20: out's successes A >= 20 + 30 - 40 = 10, so the one-sided p is
  // P(A = 10) = C(30,10) C(10,10) / C(40,20) = 30045015 / 137846528820 (by hand; scipy's
  // fisher_exact([[10, 10], [20, 0]], 'less') = 0.000217959895379); Holm over the 3 tests
  // multiplies the smallest p by 3. OUT's trials on other worlds: not paired, so Fisher.
  const RunData a = makeRun("a", 20, 20, 0.95, 0.01),
                b = onOtherWorlds(makeRun("b", 20, 10, 0.95, 0.01));
  const nlohmann::json r = compareRuns(a, b, {});
  const auto& s = r["cells"][0]["success"];
  EXPECT_NEAR(s["p_worse"].get<double>(), 30045015.0 / 137846528820.0, 1e-15);
  EXPECT_NEAR(s["p_worse_holm"].get<double>(), 3 * 30045015.0 / 137846528820.0, 1e-15);
  EXPECT_EQ(s["verdict"], "worse");
  EXPECT_DOUBLE_EQ(s["difference"].get<double>(), -0.5);
  EXPECT_EQ(r["result"], "fail");
  EXPECT_EQ(r["regressions"], 1);
  EXPECT_NE(formatCompareTable(r).find("WORSE: success"), std::string::npos);
  // The other direction is "better", and never fails.
  const nlohmann::json back = compareRuns(b, a, {});
  EXPECT_EQ(back["cells"][0]["success"]["verdict"], "better");
  EXPECT_EQ(back["result"], "pass");
  // Each verdict shows the test and p of its own direction (once "better: success" with only
  // the p of "out worse", 1.0000, in its row): 3 x 30045015 / 137846528820 = 0.000654.
  EXPECT_NE(formatCompareTable(r).find("WORSE: success (Fisher p = 0.0007)"), std::string::npos)
      << formatCompareTable(r);
  EXPECT_NE(formatCompareMarkdown(r).find("**WORSE: success (Fisher p = 0.0007)**"),
            std::string::npos)
      << formatCompareMarkdown(r);
  EXPECT_NE(formatCompareMarkdown(back).find("better: success (Fisher p = 0.0007)"),
            std::string::npos)
      << formatCompareMarkdown(back);
  EXPECT_NE(formatCompareTable(back).find("better: success (Fisher p = 0.0007)"),
            std::string::npos);
}

TEST(Compare, SmallDropIsNotSignificant) {
  // 20/20 -> 18/20: Fisher one-sided p = 0.2436 (scipy: fisher_exact([[18, 2], [20, 0]], 'less')).
  const nlohmann::json r = compareRuns(makeRun("a", 20, 20, 0.95, 0.01),
                                       onOtherWorlds(makeRun("b", 20, 18, 0.95, 0.01)), {});
  EXPECT_EQ(r["cells"][0]["success"]["test"], "fisher");
  EXPECT_NEAR(r["cells"][0]["success"]["p_worse"].get<double>(), 0.243589743590, 1e-9);
  EXPECT_EQ(r["result"], "pass");
}

TEST(Compare, SlowerAndRougherAreWorse) {
  // Out's time above base's on each of the 30 worlds (paired: W+ = 1 + ... + 30 = 465, every
  // difference positive), smoothness below on each (W+ = 0).
  const RunData a = makeRun("a", 30, 30, 0.99, 0.010), b = makeRun("b", 30, 30, 0.90, 0.020);
  const nlohmann::json r = compareRuns(a, b, {});
  const auto& c = r["cells"][0];
  EXPECT_EQ(c["planning_time_s"]["verdict"], "worse");
  EXPECT_EQ(c["planning_time_s"]["test"], "wilcoxon");
  EXPECT_DOUBLE_EQ(c["planning_time_s"]["w_plus"].get<double>(), 465);
  EXPECT_EQ(c["smoothness"]["verdict"], "worse");
  EXPECT_DOUBLE_EQ(c["smoothness"]["w_plus"].get<double>(), 0);
  EXPECT_EQ(r["regressions"], 2);
  // Not gating on time: only smoothness fails.
  CompareOptions opt;
  opt.gate = {"success", "smoothness"};
  const nlohmann::json g = compareRuns(a, b, opt);
  EXPECT_EQ(g["regressions"], 1);
  EXPECT_EQ(g["cells"][0]["planning_time_s"]["gated"], false);
  EXPECT_EQ(g["cells"][0]["planning_time_s"]["verdict"], "worse");  // still reported
  EXPECT_NE(formatCompareTable(g).find("time (Wilcoxon p = "), std::string::npos)
      << formatCompareTable(g);
  EXPECT_NE(formatCompareTable(g).find(", not gated)"), std::string::npos) << formatCompareTable(g);
  // Faster and smoother: "better", each with its Wilcoxon p.
  const std::string back = formatCompareMarkdown(compareRuns(b, a, opt));
  EXPECT_NE(back.find("better: smoothness (Wilcoxon p = "), std::string::npos) << back;
  EXPECT_NE(back.find("time (Wilcoxon p = "), std::string::npos) << back;
  // On worlds that do not pair: Mann-Whitney U (U = 900 of OUT's times: each above every one
  // of BASE's), and the verdict names it.
  const nlohmann::json u = compareRuns(a, onOtherWorlds(b), opt);
  EXPECT_EQ(u["cells"][0]["planning_time_s"]["test"], "mann-whitney");
  EXPECT_DOUBLE_EQ(u["cells"][0]["planning_time_s"]["u"].get<double>(), 900);
  EXPECT_DOUBLE_EQ(u["cells"][0]["smoothness"]["u"].get<double>(), 0);
  EXPECT_NE(formatCompareTable(u).find("time (Mann-Whitney p = "), std::string::npos)
      << formatCompareTable(u);
}

TEST(Compare, DifferentExperimentsAreAnErrorUnlessAllowed) {
  const RunData a = makeRun("a", 10, 5, 0.95, 0.01, true, "h1");
  const RunData b = makeRun("b", 10, 5, 0.95, 0.01, true, "h2");
  try {
    compareRuns(a, b, {});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("different experiments"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("map.voxel_size: base 0.2, out 0.1"), std::string::npos)
        << e.what();
  }
  CompareOptions opt;
  opt.allow_different = true;
  const nlohmann::json r = compareRuns(a, b, opt);
  ASSERT_FALSE(r["warnings"].empty());
  EXPECT_NE(r["warnings"][0].get<std::string>().find("different experiments"), std::string::npos);
  EXPECT_EQ(r["same_experiment"], false);
}

TEST(Compare, SummaryOnlyRunsTestSuccessButNotRanks) {
  const RunData a = makeRun("a", 20, 20, 0.99, 0.01, false);
  const RunData b = makeRun("b", 20, 10, 0.90, 0.02, false);
  const nlohmann::json r = compareRuns(a, b, {});
  const auto& c = r["cells"][0];
  EXPECT_EQ(c["success"]["verdict"], "worse");
  EXPECT_EQ(c["smoothness"]["verdict"], "untested");
  EXPECT_NEAR(c["smoothness"]["base"]["median"].get<double>(), 0.992, 1e-12);  // 4 × each of 0..4
  EXPECT_EQ(r["family_size"], 1);
  bool warned = false;
  for (const auto& w : r["warnings"])
    warned |= w.get<std::string>().find("per-trial values missing") != std::string::npos;
  EXPECT_TRUE(warned);
}

TEST(Compare, BadOptionsAndNoCommonCell) {
  const RunData a = makeRun("a", 10, 5, 0.95, 0.01);
  CompareOptions opt;
  opt.gate = {"speed"};
  EXPECT_THROW(compareRuns(a, a, opt), InputError);
  opt = {};
  opt.alpha = 1.5;
  EXPECT_THROW(compareRuns(a, a, opt), InputError);
  RunData b = makeRun("b", 10, 5, 0.95, 0.01);
  b.summary["cells"][0]["obstacles"] = 60;
  EXPECT_THROW(compareRuns(a, b, {}), InputError);
  // Two cells of one planner × point × obstacle count are refused.
  RunData twice = makeRun("twice", 10, 5, 0.95, 0.01);
  twice.summary["cells"].push_back(twice.summary["cells"][0]);
  EXPECT_THROW(compareRuns(a, twice, {}), InputError);
}

TEST(Compare, IncompleteOutFailsUnlessAllowed) {
  // OUT stopped early (a CI run that died): equal rates, nothing worse, still a failure.
  const RunData a = makeRun("a", 40, 30, 0.95, 0.01);
  RunData b = makeRun("b", 40, 30, 0.95, 0.01);
  b.summary["complete"] = false;
  b.summary["trials_saved"] = 40;
  b.summary["trials_total"] = 320;
  const nlohmann::json r = compareRuns(a, b, {});
  EXPECT_EQ(r["regressions"], 0);
  EXPECT_EQ(r["result"], "fail");
  ASSERT_EQ(r["coverage_failures"].size(), 1u);
  EXPECT_EQ(r["coverage_failures"][0], "OUT b: incomplete run (40 of 320 trials)");
  const std::string table = formatCompareTable(r);
  EXPECT_NE(table.find("result: FAIL (OUT b: incomplete run (40 of 320 trials); pass "
                       "--allow-incomplete"),
            std::string::npos)
      << table;
  EXPECT_NE(formatCompareMarkdown(r).find("OUT does not cover BASE"), std::string::npos);
  CompareOptions allow;
  allow.allow_incomplete = true;
  const nlohmann::json ra = compareRuns(a, b, allow);
  EXPECT_EQ(ra["result"], "pass");
  EXPECT_TRUE(ra["coverage_failures"].empty());
  EXPECT_EQ(ra["warnings"][0], "b: incomplete run (40 of 320 trials)");
  // An incomplete BASE is a warning only: OUT covers all it has.
  const nlohmann::json rb = compareRuns(b, a, {});
  EXPECT_EQ(rb["result"], "pass");
  EXPECT_EQ(rb["warnings"][0], "b: incomplete run (40 of 320 trials)");
}

TEST(Compare, BaseCellsMissingFromOutFailUnlessAllowed) {
  const RunData a = makeSweepRun("a", 20, 15, 15);
  RunData b = makeSweepRun("b", 20, 15, 15);
  b.summary["cells"].erase(1);  // point 2 missing from OUT
  const nlohmann::json r = compareRuns(a, b, {});
  EXPECT_EQ(r["regressions"], 0);
  EXPECT_EQ(r["result"], "fail");
  ASSERT_EQ(r["coverage_failures"].size(), 1u);
  EXPECT_EQ(r["coverage_failures"][0], "1 cell of BASE missing from OUT (listed in only_in_base)");
  CompareOptions allow;
  allow.allow_incomplete = true;
  const nlohmann::json ra = compareRuns(a, b, allow);
  EXPECT_EQ(ra["result"], "pass");
  EXPECT_EQ(ra["warnings"][0], "1 cell only in BASE (not compared)");
  // Cells only in OUT are no failure.
  EXPECT_EQ(compareRuns(b, a, {})["result"], "pass");
}

namespace {

/// makeRun with the successful worlds chosen: trial i succeeds where ok[i] is 'S' (else it
/// collides); times and smoothness as makeRun's, a failed trial's time `fail_time` when > 0.
RunData patternRun(const std::string& path, const std::string& ok, double time0 = 0.01,
                   double fail_time = 0) {
  RunData r = makeRun(path, static_cast<int>(ok.size()), 0, 0.95, time0);
  long k = 0;
  for (size_t i = 0; i < ok.size(); ++i) {
    auto& t = r.trials[i];
    const bool s = ok[i] == 'S';
    t["success"] = s;
    t["outcome"] = s ? "success" : "collision";
    if (!s && fail_time > 0) t["planning_time_s"] = fail_time;
    k += s ? 1 : 0;
  }
  r.summary["cells"][0]["successes"] = k;
  return r;
}

bool hasWarning(const nlohmann::json& r, const std::string& text) {
  for (const auto& w : r["warnings"])
    if (w.get<std::string>().find(text) != std::string::npos) return true;
  return false;
}

}  // namespace

TEST(Compare, PairedWorldsUseMcNemar) {
  // BASE and OUT on the same 20 worlds: 12 -> 6 successes, OUT's a subset of BASE's. Discordant
  // worlds: 6 successful in BASE only, 0 in OUT only: McNemar p = P(X >= 6 | n = 6) = 2^-6
  // (hand; scipy.stats.binomtest(6, 6, 0.5, alternative='greater') = 0.015625), where Fisher's
  // test on the same counts, unpaired, gives 0.0555 (scipy fisher_exact([[6, 14], [12, 8]],
  // 'less')).
  const RunData a = patternRun("a", "SSSSSSSSSSSSFFFFFFFF"),
                b = patternRun("b", "SSSSSSFFFFFFFFFFFFFF");
  CompareOptions opt;
  opt.gate = {"success"};
  const nlohmann::json r = compareRuns(a, b, opt);
  const auto& s = r["cells"][0]["success"];
  EXPECT_EQ(s["test"], "mcnemar");
  EXPECT_EQ(s["paired"], true);
  EXPECT_EQ(s["discordant"]["base_only"], 6);
  EXPECT_EQ(s["discordant"]["out_only"], 0);
  EXPECT_DOUBLE_EQ(s["p_worse"].get<double>(), 1.0 / 64);
  EXPECT_DOUBLE_EQ(s["p_worse_holm"].get<double>(), 1.0 / 64);  // the gated family: 1 test
  EXPECT_DOUBLE_EQ(s["p_two_sided"].get<double>(), 2.0 / 64);
  EXPECT_EQ(s["verdict"], "worse");
  EXPECT_EQ(r["paired_cells"], 1);
  const std::string table = formatCompareTable(r);
  EXPECT_NE(table.find("WORSE: success (McNemar p = 0.0156)"), std::string::npos) << table;
  EXPECT_NE(table.find("McNemar's exact test on the worlds' pairs (1 cell)"), std::string::npos)
      << table;
  // The same counts on worlds that do not pair: Fisher, and the output says why.
  const nlohmann::json u = compareRuns(a, onOtherWorlds(b), opt);
  EXPECT_EQ(u["cells"][0]["success"]["test"], "fisher");
  EXPECT_EQ(u["cells"][0]["success"]["unpaired_reason"], "the runs' worlds differ");
  EXPECT_NEAR(u["cells"][0]["success"]["p_worse"].get<double>(), 0.0554847685137379, 1e-9);
  EXPECT_EQ(u["cells"][0]["success"]["verdict"], "same");
  EXPECT_NE(formatCompareTable(u).find("Fisher's exact test, not paired (1 cell: the runs' "
                                       "worlds differ)"),
            std::string::npos)
      << formatCompareTable(u);
  // Records that are not the summary's (a success edited in the summary): not paired either.
  RunData edited = b;
  edited.summary["cells"][0]["successes"] = 7;
  const nlohmann::json er = compareRuns(a, edited, opt);
  EXPECT_EQ(er["cells"][0]["success"]["unpaired_reason"],
            "OUT's trial records differ from its summary");
  // ... and a warning names the cell and both counts (a user's edited trials.jsonl once changed
  // nothing shown, with no word of it but the tests: line's count).
  EXPECT_TRUE(hasWarning(er, "the records of 1 cell differ from its summary (")) << er["warnings"];
  EXPECT_TRUE(hasWarning(er,
                         ": 6 of 20 successful in the records, 7 in the summary): their "
                         "success rates shown and tested are the summary's"))
      << er["warnings"];
  EXPECT_FALSE(hasWarning(r, "differ from its summary")) << r["warnings"];
  // Summary only: Fisher.
  RunData summary_only = b;
  summary_only.has_trials = false;
  summary_only.trials.clear();
  EXPECT_EQ(compareRuns(a, summary_only, opt)["cells"][0]["success"]["unpaired_reason"],
            "summary only");
  // Discordant both ways, 3 and 3: no evidence (P(X >= 3 | n = 6) = 42/64).
  const nlohmann::json even = compareRuns(patternRun("a", "SSSSSSSSSSSSSSSFFFFF"),
                                          patternRun("b", "FFFSSSSSSSSSSSSSSSFF"), opt);
  EXPECT_DOUBLE_EQ(even["cells"][0]["success"]["p_worse"].get<double>(), 42.0 / 64);
  EXPECT_EQ(even["cells"][0]["success"]["verdict"], "same");
}

TEST(Compare, HolmFamilyIsTheGatedTests) {
  // 8 worlds successful in BASE only, 1 in OUT only: McNemar p_worse = P(X >= 8 | n = 9) =
  // 10/512 = 0.01953 (scipy binomtest(8, 9, 0.5, alternative='greater')). Gated success and
  // smoothness: Holm over 2 tests, 0.039 < 0.05, worse; with time in the same family (3 tests,
  // as once with every test) 0.0586, not significant. Time not gated: its own family of 1.
  const RunData a = patternRun("a", "SSSSSSSSSSSSSSSSSSFF"),
                b = patternRun("b", "SSSSSSSSSSFFFFFFFFSF");
  CompareOptions opt;
  opt.gate = {"success", "smoothness"};
  const nlohmann::json r = compareRuns(a, b, opt);
  EXPECT_EQ(r["family_size"], 2);
  EXPECT_EQ(r["ungated_family_size"], 1);
  const auto& s = r["cells"][0]["success"];
  EXPECT_NEAR(s["p_worse"].get<double>(), 10.0 / 512, 1e-12);
  EXPECT_NEAR(s["p_worse_holm"].get<double>(), 2 * 10.0 / 512, 1e-12);
  EXPECT_EQ(s["verdict"], "worse");
  EXPECT_EQ(r["result"], "fail");
  const auto& t = r["cells"][0]["planning_time_s"];
  EXPECT_DOUBLE_EQ(t["p_worse_holm"].get<double>(), t["p_worse"].get<double>());
  EXPECT_NE(formatCompareTable(r).find("Holm over the 2 gated tests (the 1 not gated: Holm among "
                                       "themselves, marked not gated)"),
            std::string::npos)
      << formatCompareTable(r);
  // Every metric gated: one family of 3, and the drop is not significant.
  const nlohmann::json all = compareRuns(a, b, {});
  EXPECT_EQ(all["family_size"], 3);
  EXPECT_EQ(all["ungated_family_size"], 0);
  EXPECT_NEAR(all["cells"][0]["success"]["p_worse_holm"].get<double>(), 3 * 10.0 / 512, 1e-12);
  EXPECT_EQ(all["cells"][0]["success"]["verdict"], "same");
}

TEST(Compare, TimeIsTestedOnWorldsSuccessfulInBoth) {
  // A planner that now collides at once on 15 of 20 worlds (OUT's failed trials take 1 ms, its
  // successes as long as BASE's): once "better: time" over every non-error trial. Now time is
  // tested on the 5 worlds successful in both (equal values: same), and success is worse.
  const RunData a = patternRun("a", "SSSSSSSSSSSSSSSSSSSS");
  const RunData b = patternRun("b", "SSSSSFFFFFFFFFFFFFFF", 0.01, 0.001);
  CompareOptions opt;
  opt.gate = {"success", "smoothness"};
  const nlohmann::json r = compareRuns(a, b, opt);
  const auto& c = r["cells"][0];
  EXPECT_EQ(c["success"]["verdict"], "worse");
  EXPECT_EQ(c["planning_time_s"]["out"]["n"], 5);
  EXPECT_EQ(c["planning_time_s"]["values"], "successful in both runs (paired by world)");
  EXPECT_EQ(c["planning_time_s"]["verdict"], "same");
  EXPECT_EQ(formatCompareTable(r).find("better"), std::string::npos) << formatCompareTable(r);
  // Faster on each of those 5 worlds too (by 5.0, 4.8, 4.6, 4.4, 4.2 ms: no tie, W+ = 0, the
  // exact signed-rank p = 2^-5): the test says better, the verdict is withheld while success
  // is worse.
  RunData fast = patternRun("b", "SSSSSFFFFFFFFFFFFFFF", 0.005, 0.001);
  for (int i = 0; i < 5; ++i)
    fast.trials[i]["planning_time_s"] =
        a.trials[i]["planning_time_s"].get<double>() - 0.005 + 0.0002 * i;
  const nlohmann::json f = compareRuns(a, fast, opt);
  const auto& ft = f["cells"][0]["planning_time_s"];
  EXPECT_EQ(ft["exact"], true);
  EXPECT_DOUBLE_EQ(ft["p_better"].get<double>(), 1.0 / 32);
  EXPECT_EQ(ft["verdict"], "withheld");
  EXPECT_EQ(f["better"], 0);
  EXPECT_EQ(formatCompareTable(f).find("better"), std::string::npos) << formatCompareTable(f);
  EXPECT_EQ(formatCompareMarkdown(f).find("better:"), std::string::npos);
  // Without the success drop the same times are "better".
  const nlohmann::json g = compareRuns(patternRun("a", "SSSSSFFFFFFFFFFFFFFF"), fast, opt);
  EXPECT_EQ(g["cells"][0]["planning_time_s"]["verdict"], "better");
  // The verdict says what the paired test saw: the median of the 5 differences above, -4.6 ms.
  EXPECT_NE(formatCompareTable(g).find("better: time (Wilcoxon p = 0.0312, median paired "
                                       "difference -4.6 ms, not gated)"),
            std::string::npos)
      << formatCompareTable(g);
  // Not paired: each run's successful trials.
  const nlohmann::json u = compareRuns(a, onOtherWorlds(b), opt);
  EXPECT_EQ(u["cells"][0]["planning_time_s"]["out"]["n"], 5);
  EXPECT_EQ(u["cells"][0]["planning_time_s"]["base"]["n"], 20);
  EXPECT_EQ(u["cells"][0]["planning_time_s"]["values"], "successful trials");
  EXPECT_EQ(u["cells"][0]["planning_time_s"]["test"], "mann-whitney");
}

TEST(Compare, PairedCellsUseWilcoxonSignedRank) {
  // 12 worlds whose times spread from 10 to 120 ms, OUT 2 % slower on each. Paired by world:
  // every difference OUT - BASE positive and no two equal (0.2 ms · (i + 1)), W+ = 1 + ... + 12
  // = 78, exact p_worse = P(W+ >= 78) = 2^-12 (the one sign assignment of 4096 with all signs
  // +). Once tested as independent samples by Mann-Whitney U, the spread hid the shift: U = 78
  // of 144 pairs, p far above 0.05 (OUT's time i beats BASE's 0..i: Σ (i + 1) = 78).
  auto spread = [](RunData r, double factor) {
    for (int i = 0; i < 12; ++i) r.trials[i]["planning_time_s"] = 0.01 * (i + 1) * factor;
    return r;
  };
  const RunData a = spread(patternRun("a", "SSSSSSSSSSSS"), 1.0),
                b = spread(patternRun("b", "SSSSSSSSSSSS"), 1.02);
  CompareOptions opt;
  opt.gate = {"time"};
  const nlohmann::json r = compareRuns(a, b, opt);
  const auto& t = r["cells"][0]["planning_time_s"];
  EXPECT_EQ(t["test"], "wilcoxon");
  EXPECT_EQ(t["exact"], true);
  EXPECT_DOUBLE_EQ(t["w_plus"].get<double>(), 78);
  EXPECT_EQ(t["n_nonzero"], 12);
  EXPECT_EQ(t["n_zero"], 0);
  EXPECT_DOUBLE_EQ(t["p_worse"].get<double>(), 1.0 / 4096);
  EXPECT_DOUBLE_EQ(t["p_better"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(t["p_worse_holm"].get<double>(), 1.0 / 4096);  // the gated family: 1 test
  EXPECT_EQ(t["verdict"], "worse");
  EXPECT_EQ(r["result"], "fail");
  EXPECT_FALSE(t.contains("u"));
  // Smoothness equal on every world: 12 zero differences dropped, no evidence (p = 1).
  const auto& sm = r["cells"][0]["smoothness"];
  EXPECT_EQ(sm["test"], "wilcoxon");
  EXPECT_EQ(sm["n_zero"], 12);
  EXPECT_EQ(sm["p_worse"], 1);
  EXPECT_EQ(sm["verdict"], "same");
  ASSERT_TRUE(r["tests"].contains("planning_time_s_paired"));
  EXPECT_NE(r["tests"]["planning_time_s_paired"].get<std::string>().find("Wilcoxon signed-rank"),
            std::string::npos);
  const std::string table = formatCompareTable(r);
  // Differences 0.2, 0.4, ..., 2.4 ms: their median (1.2 + 1.4) / 2 = +1.3 ms.
  EXPECT_DOUBLE_EQ(t["median_difference"].get<double>(), 0.0013);
  EXPECT_NE(table.find("WORSE: time (Wilcoxon p = 0.0002, median paired difference +1.3 ms)"),
            std::string::npos)
      << table;
  EXPECT_NE(table.find("smoothness and planning time: Wilcoxon signed-rank test on the "
                       "differences of the worlds successful in both runs (1 cell); all "
                       "one-sided"),
            std::string::npos)
      << table;
  EXPECT_NE(formatCompareMarkdown(r).find(
                "**WORSE: time (Wilcoxon p = 0.0002, median paired difference +1.3 ms)**"),
            std::string::npos);
  // The same values on worlds that do not pair: independent samples, Mann-Whitney U (U = 78,
  // not significant), and the output says so.
  const nlohmann::json u = compareRuns(a, onOtherWorlds(b), opt);
  const auto& ut = u["cells"][0]["planning_time_s"];
  EXPECT_EQ(ut["test"], "mann-whitney");
  EXPECT_DOUBLE_EQ(ut["u"].get<double>(), 78);
  // Normal approximation (sizes 12 and 12): mean 72, variance 144 · 25 / 12 = 300, p_worse =
  // Φ(−(78 − 72 − 0.5)/√300) = 0.3754 (Python's math.erfc).
  EXPECT_NEAR(ut["p_worse"].get<double>(), 0.3754159420445585, 1e-12);
  EXPECT_EQ(ut["verdict"], "same");
  EXPECT_FALSE(ut.contains("w_plus"));
  EXPECT_NE(formatCompareTable(u).find("smoothness and planning time: Mann-Whitney U on "
                                       "successful trials, not paired (1 cell: the runs' worlds "
                                       "differ)"),
            std::string::npos)
      << formatCompareTable(u);
  // Summary only: no rank test, and the tests line says so.
  RunData summary_only = b;
  summary_only.has_trials = false;
  summary_only.trials.clear();
  opt.gate = {"success"};
  const nlohmann::json so = compareRuns(a, summary_only, opt);
  EXPECT_FALSE(so["cells"][0]["planning_time_s"].contains("test"));
  EXPECT_NE(formatCompareTable(so).find("smoothness and planning time: untested (1 cell: summary "
                                        "only)"),
            std::string::npos)
      << formatCompareTable(so);
}

TEST(Compare, GatedMetricWithoutPerTrialValuesFails) {
  // OUT's trials.jsonl empty or unreadable (one 100 MB line of "a"): once every metric but
  // success silently "-", and "result: pass".
  const RunData a = makeRun("a", 20, 15, 0.95, 0.01);
  RunData b = makeRun("b", 20, 15, 0.95, 0.01);
  b.trials.clear();
  b.trials_path = "b/trials.jsonl";
  b.bad_lines = {1};
  CompareOptions opt;
  opt.gate = {"success", "smoothness"};
  const nlohmann::json r = compareRuns(a, b, opt);
  EXPECT_EQ(r["result"], "fail");
  EXPECT_EQ(r["regressions"], 0);
  ASSERT_EQ(r["untested_gates"].size(), 1u);
  EXPECT_EQ(r["untested_gates"][0]["metric"], "smoothness");
  EXPECT_TRUE(hasWarning(r, "b/trials.jsonl: 1 unreadable line skipped (the first: line 1)"))
      << r["warnings"].dump();
  EXPECT_TRUE(hasWarning(r, "b/trials.jsonl holds 0 of the 20 trials its summary counts"))
      << r["warnings"].dump();
  EXPECT_TRUE(hasWarning(r, "gated smoothness untested in 1 of 1 cell (no trial records in OUT)"))
      << r["warnings"].dump();
  EXPECT_FALSE(hasWarning(r, "gated time"));  // not gated
  const std::string table = formatCompareTable(r);
  EXPECT_NE(table.find("result: FAIL (gated smoothness untested in every cell (no trial records "
                       "in OUT); leave it out of --gate to judge without it)"),
            std::string::npos)
      << table;
  EXPECT_NE(formatCompareMarkdown(r).find("fail, a gated metric is untested"), std::string::npos);
  // The gate without smoothness judges success alone: pass, the warnings stay.
  opt.gate = {"success"};
  const nlohmann::json s = compareRuns(a, b, opt);
  EXPECT_EQ(s["result"], "pass");
  EXPECT_TRUE(hasWarning(s, "holds 0 of the 20 trials"));
  // Summary-only runs: smoothness untested everywhere, a failure while it is gated.
  const nlohmann::json so = compareRuns(makeRun("a", 20, 15, 0.95, 0.01, false),
                                        makeRun("b", 20, 15, 0.95, 0.01, false), {});
  EXPECT_EQ(so["result"], "fail");
  EXPECT_EQ(so["untested_gates"].size(), 2u);  // smoothness and time (the default gates all)
  // Untested in some cells only: a warning, no failure.
  RunData sw = makeSweepRun("b", 20, 15, 15);
  sw.trials.resize(20);  // point 2's records missing
  const nlohmann::json part = compareRuns(makeSweepRun("a", 20, 15, 15), sw,
                                          CompareOptions{0.05, {"success", "smoothness"}});
  EXPECT_EQ(part["result"], "pass");
  EXPECT_TRUE(
      hasWarning(part, "gated smoothness untested in 1 of 2 cells (no trial records in OUT)"))
      << part["warnings"].dump();
}

// A gate that cannot fail says so (once "result: pass" with exit 0 when every success of 3
// worlds per cell was lost): McNemar's smallest p at n paired worlds is 2^-n, 2^-3 = 0.125, not
// below Holm's smallest threshold alpha / m = 0.05 / 1; a drop is significant from 5 worlds
// (2^-5 = 0.031 < 0.05 < 2^-4). docs/formats.md "rmpbench compare".
TEST(Compare, CellsTooSmallToFailAreInconclusive) {
  CompareOptions gate_success;
  gate_success.gate = {"success"};
  const nlohmann::json r =
      compareRuns(makeRun("a", 3, 3, 0.95, 0.01), makeRun("b", 3, 0, 0.95, 0.01), gate_success);
  EXPECT_EQ(r["cells"][0]["success"]["test"], "mcnemar");
  EXPECT_EQ(r["cells"][0]["success"]["verdict"], "same");
  EXPECT_EQ(r["regressions"], 0);
  EXPECT_EQ(r["result"], "inconclusive");
  ASSERT_TRUE(r.contains("underpowered")) << r.dump(2);
  const auto& u = r["underpowered"];
  EXPECT_EQ(u["all"], true);
  EXPECT_EQ(u["of"], 1);
  EXPECT_DOUBLE_EQ(u["threshold"].get<double>(), 0.05);
  EXPECT_DOUBLE_EQ(u["min_p_worse"].get<double>(), 0.125);
  ASSERT_EQ(u["cells"].size(), 1u);
  EXPECT_EQ(u["cells"][0]["planner"], "p");
  EXPECT_DOUBLE_EQ(r["cells"][0]["success"]["min_p_worse"].get<double>(), 0.125);
  EXPECT_TRUE(hasWarning(r,
                         "success: 1 of 1 cell is too small to show a significant drop (3 worlds "
                         "each: p at 50 obstacles); a drop is significant from 5 worlds at alpha "
                         "0.05 with Holm over 1 test"))
      << r["warnings"].dump();
  EXPECT_NE(formatCompareTable(r).find("result: inconclusive (no cell large enough to detect a "
                                       "drop)"),
            std::string::npos)
      << formatCompareTable(r);
  EXPECT_NE(formatCompareMarkdown(r).find("inconclusive"), std::string::npos);
  // Not paired (Fisher): BASE 3/3, OUT 0/3 gives 1 / C(6, 3) = 0.05, not below alpha 0.04 (0.05
  // itself would sit on the boundary); 4 trials per run give 1 / C(8, 4) = 0.014.
  gate_success.alpha = 0.04;
  const nlohmann::json f = compareRuns(makeRun("a", 3, 3, 0.95, 0.01),
                                       onOtherWorlds(makeRun("b", 3, 0, 0.95, 0.01)), gate_success);
  EXPECT_EQ(f["cells"][0]["success"]["test"], "fisher");
  EXPECT_EQ(f["result"], "inconclusive");
  EXPECT_NEAR(f["underpowered"]["min_p_worse"].get<double>(), 0.05, 1e-12);
  EXPECT_TRUE(hasWarning(f,
                         "(3 trials per run, not paired: p at 50 obstacles); a drop is "
                         "significant from 4 trials per run (not paired) at alpha 0.04"))
      << f["warnings"].dump();
}

TEST(Compare, CellsLargeEnoughToFailGiveNoPowerWarning) {
  // 20 paired worlds: 2^-20, far below 0.05 / 3 (success, smoothness, time gated).
  const nlohmann::json r =
      compareRuns(makeRun("a", 20, 15, 0.95, 0.01), makeRun("b", 20, 15, 0.95, 0.01), {});
  EXPECT_EQ(r["result"], "pass");
  EXPECT_FALSE(r.contains("underpowered"));
  EXPECT_FALSE(hasWarning(r, "too small")) << r["warnings"].dump();
  EXPECT_DOUBLE_EQ(r["cells"][0]["success"]["min_p_worse"].get<double>(), std::ldexp(1.0, -20));
  // Success not gated: nothing to warn about, whatever the size.
  CompareOptions smooth;
  smooth.gate = {"smoothness"};
  const nlohmann::json s =
      compareRuns(makeRun("a", 3, 3, 0.95, 0.01), makeRun("b", 3, 3, 0.95, 0.01), smooth);
  EXPECT_FALSE(s.contains("underpowered"));
  EXPECT_EQ(s["result"], "pass");
}

// Some cells too small, others large enough: the warning names the small ones, the gate still
// judges (pass, exit 0 when nothing is worse; not inconclusive).
TEST(Compare, SomeCellsTooSmallWarnButPass) {
  auto twoCells = [](const std::string& path, int ok_small) {
    RunData r = makeRun(path, 20, 20, 0.95, 0.01);
    const RunData small = makeRun(path, 3, ok_small, 0.95, 0.01);
    nlohmann::json c = small.summary["cells"][0];
    c["obstacles"] = 150;
    r.summary["cells"].push_back(c);
    for (auto t : small.trials) {
      t["obstacles"] = 150;
      t["world"] = "o150-s" + std::to_string(t["seed"].get<int>());
      r.trials.push_back(t);
    }
    r.summary["trials"] = 23;
    return r;
  };
  CompareOptions gate_success;
  gate_success.gate = {"success"};
  const nlohmann::json r = compareRuns(twoCells("a", 3), twoCells("b", 0), gate_success);
  EXPECT_EQ(r["result"], "pass");
  ASSERT_TRUE(r.contains("underpowered")) << r.dump(2);
  EXPECT_EQ(r["underpowered"]["all"], false);
  EXPECT_EQ(r["underpowered"]["of"], 2);
  ASSERT_EQ(r["underpowered"]["cells"].size(), 1u);
  EXPECT_EQ(r["underpowered"]["cells"][0]["obstacles"], 150);
  EXPECT_DOUBLE_EQ(r["underpowered"]["threshold"].get<double>(), 0.025);
  EXPECT_TRUE(hasWarning(r,
                         "success: 1 of 2 cells is too small to show a significant drop (3 "
                         "worlds each: p at 150 obstacles); a drop is significant from 6 "
                         "worlds at alpha 0.05 with Holm over 2 tests"))
      << r["warnings"].dump();
  EXPECT_NE(formatCompareTable(r).find("result: pass"), std::string::npos);
}
