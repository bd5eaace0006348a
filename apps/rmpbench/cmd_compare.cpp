// rmpbench compare BASE OUT: did OUT get significantly worse than BASE (success rate, median
// smoothness, median planning time per planner × sweep point × obstacle count)? Exit codes: 0
// nothing significantly worse; 1 something is, or OUT is incomplete or lacks cells of BASE
// (unless --allow-incomplete), or a gated metric could be tested in no cell (no per-trial
// values: leave it out of --gate), or gated success cannot show a drop in any cell at its size
// (result inconclusive: a gate that cannot fail does not pass); 2 bad input. Tests and fields:
// docs/formats.md. The positionals are named BASE and OUT as docs/formats.md and the report's
// fields ("base", "out") call them; OUT is the run to check, read like BASE (compare writes
// nothing).
#include <cstdio>
#include <filesystem>
#include <memory>
#include <sstream>

#include <sys/stat.h>
#include <unistd.h>

#include "cli_checks.h"
#include "commands.h"
#include "rmpbench/core/error.h"
#include "rmpbench/regress/compare.h"

namespace rmpbench::cli {

namespace {

/// The summary.json that `loadRun` reads for `path` (a run folder's, or the file itself); "" if
/// there is none (loadRun then says what is missing).
std::filesystem::path summaryOf(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path p = fs::is_directory(path, ec) ? fs::path(path) / "summary.json" : fs::path(path);
  return fs::exists(p, ec) ? p : fs::path();
}

/// A run compared with itself (one folder twice, as A and ./A/, through a link, or a folder and
/// its summary.json) shows no difference whatever changed: refused, naming both arguments
/// (docs/formats.md "rmpbench compare").
void checkTwoRuns(const std::string& base, const std::string& out) {
  const std::filesystem::path b = summaryOf(base), o = summaryOf(out);
  std::error_code ec;
  if (b.empty() || o.empty() || !std::filesystem::equivalent(b, o, ec)) return;
  throw UsageError("compare: BASE " + base + " and OUT " + out +
                   " are the same run (a run compared with itself shows no difference; give OUT "
                   "the run to check against BASE)");
}

}  // namespace

void addCompareCommand(CLI::App& sub, Action& action) {
  struct Args {
    std::string base, out, gate = "success,smoothness";  // time: same quiet machine only
    bool json = false, markdown = false, allow_different = false, allow_incomplete = false;
    double alpha = 0.05;
  };
  auto a = std::make_shared<Args>();
  sub.add_option("BASE", a->base,
                 "the baseline run: an output folder of rmpbench run, or its summary.json")
      ->required();
  sub.add_option("OUT", a->out,
                 "the run to check against BASE, same forms (read, not written; another run than "
                 "BASE)")
      ->required();
  auto* json = sub.add_flag("--json", a->json, "print the report as JSON");
  sub.add_flag("--markdown", a->markdown, "print a Markdown table (a pull-request comment)")
      ->excludes(json);
  sub.add_option("--alpha", a->alpha, "family-wise error rate of the gated tests (Holm)")
      ->check(cli::numberIn(cli::openInterval(0, 1)))
      ->capture_default_str();
  sub.add_option("--gate", a->gate,
                 "metrics whose significant worsening fails (exit 1), and which must be "
                 "testable: comma list of success, smoothness, time")
      ->capture_default_str();
  sub.add_flag("--allow-different", a->allow_different,
               "compare runs of different resolved experiments (a warning, not an error)");
  sub.add_flag("--allow-incomplete", a->allow_incomplete,
               "judge only the cells OUT has: an incomplete OUT and cells of BASE missing from OUT "
               "are warnings (by default they fail, exit 1)");
  sub.footer(
      "Success: McNemar's exact test where the trials pair by world, else Fisher's exact test; "
      "smoothness, planning time: the Wilcoxon signed-rank test on the worlds successful in both "
      "runs where the trials pair, else Mann-Whitney U on successful trials; one-sided, "
      "Holm-corrected over the gated tests "
      "(docs/formats.md).\nExit codes: 0 nothing gated got significantly worse; 1 something did, "
      "OUT is incomplete or misses cells of BASE, a gated metric could be tested in no cell, or no "
      "cell is large enough to show a significant drop in gated success (inconclusive); 2 bad "
      "input or different experiments.");
  action = [a]() {
    CompareOptions opt;
    opt.alpha = a->alpha;
    opt.allow_different = a->allow_different;
    opt.allow_incomplete = a->allow_incomplete;
    opt.gate.clear();
    std::stringstream ss(a->gate);
    for (std::string item; std::getline(ss, item, ',');)
      if (!item.empty()) opt.gate.insert(item);
    if (opt.gate.empty())  // an empty gate would pass every comparison
      throw UsageError("--gate: name at least one metric (success, smoothness, time), got '" +
                       a->gate + "'");
    checkTwoRuns(a->base, a->out);
    const RunData base = loadRun(a->base), out = loadRun(a->out);
    const nlohmann::json report = compareRuns(base, out, opt);
    // The report (table, Markdown or JSON) holds the warnings too: where stdout and stderr are
    // one file (a terminal, `> f 2>&1`) they are written once, in the report (a JSON report also
    // stays parseable).
    struct stat so {
    }, se{};
    const bool one_stream = ::fstat(STDOUT_FILENO, &so) == 0 && ::fstat(STDERR_FILENO, &se) == 0 &&
                            so.st_dev == se.st_dev && so.st_ino == se.st_ino;
    if (!one_stream)
      for (const auto& w : report["warnings"])
        std::fprintf(stderr, "rmpbench: warning: %s\n", w.get<std::string>().c_str());
    if (a->json)
      std::printf("%s\n", report.dump(2).c_str());
    else if (a->markdown)
      std::printf("%s", formatCompareMarkdown(report).c_str());
    else
      std::printf("%s", formatCompareTable(report).c_str());
    std::fflush(stdout);
    return report["result"] == "pass" ? 0 : 1;
  };
}

}  // namespace rmpbench::cli
