#pragma once
/// `rmpbench export`: a finished run in other tools' formats (docs/formats.md, "rmpbench
/// export"): OMPL's benchmark log (one experiment per obstacle count, read by
/// ompl_benchmark_statistics.py and Planner Arena) and a gzip-compressed CSV table of the trials.
#include <string>
#include <vector>

#include "rmpbench/regress/run_data.h"

namespace rmpbench {

/// The OMPL benchmark log of the trials at one obstacle count.
std::string omplLog(const RunData& run, int obstacles);
/// Obstacle counts of the run's trials, ascending.
std::vector<int> obstacleCounts(const RunData& run);
/// File name of the log of one obstacle count: `path` itself when the run has a single count,
/// else "<stem>-o<N><ext>" next to it (run.log -> run-o50.log).
std::string omplLogPath(const std::string& path, int obstacles, bool several);
/// Writes the OMPL logs (atomically); returns the files written.
std::vector<std::string> writeOmplLogs(const RunData& run, const std::string& path);

/// The trials as CSV: a header row, then one row per trial (column list in docs/formats.md).
std::string trialsCsv(const RunData& run);
/// Writes trialsCsv, gzip-compressed when `path` ends in ".gz", atomically.
void writeTrialsCsv(const RunData& run, const std::string& path);

}  // namespace rmpbench
