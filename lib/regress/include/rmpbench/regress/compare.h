#pragma once
/// `rmpbench compare BASE OUT`: per planner × sweep point × obstacle count, success rate
/// (McNemar's exact test where the trials pair by world, else Fisher's exact test), median
/// smoothness and median planning time (where paired, the Wilcoxon signed-rank test on the
/// worlds successful in both runs, else Mann-Whitney U on successful trials), one-sided tests for
/// "OUT is worse" and "better", Holm-corrected over the gated tests (and apart over the others)
/// (docs/formats.md, "rmpbench compare").
#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "rmpbench/regress/run_data.h"

namespace rmpbench {

struct CompareOptions {
  double alpha = 0.05;  ///< family-wise error rate of the Holm-corrected family
  /// Metrics whose "significantly worse" fails the comparison: success, smoothness, time.
  std::set<std::string> gate = {"success", "smoothness", "time"};
  /// Compare runs of different resolved experiments (a warning instead of an InputError).
  bool allow_different = false;
  /// An incomplete OUT, or BASE cells missing from OUT, as warnings instead of a failure.
  bool allow_incomplete = false;
};

/// The comparison report (JSON; fields in docs/formats.md). Its "regressions" counts the gated
/// tests that got significantly worse, "coverage_failures" what OUT leaves out of BASE (an
/// incomplete OUT, BASE cells missing from OUT; empty when allow_incomplete), "untested_gates"
/// the gated metrics tested in no cell (no per-trial values); "result" is "pass" (none of the
/// three) or "fail". Throws InputError when the
/// runs are of different experiments (unless allowed) or share no cell.
nlohmann::json compareRuns(const RunData& base, const RunData& out, const CompareOptions& opt);

/// Differences between two resolved experiments, as "path: base A, out B" (at most `limit`).
std::vector<std::string> resolvedDifferences(const nlohmann::json& base, const nlohmann::json& out,
                                             size_t limit = 8);

/// A fixed-width table for people.
std::string formatCompareTable(const nlohmann::json& report);
/// A Markdown table for a pull-request comment.
std::string formatCompareMarkdown(const nlohmann::json& report);

}  // namespace rmpbench
