#pragma once
/// `rmpbench export`: a finished run in other tools' formats (docs/formats.md, "rmpbench
/// export"): OMPL's benchmark log (one experiment per obstacle count, read by
/// ompl_benchmark_statistics.py and Planner Arena) and a gzip-compressed CSV table of the trials.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "rmpbench/regress/run_data.h"

namespace rmpbench {

/// The OMPL planner name of a planner at a sweep point: the name itself outside sweeps (null or
/// empty point), else "name[KEY=value,...]" with the planner's own keys without their "name."
/// prefix ("rmp-ray[eta_rep=44,map.voxel_size=0.2]").
std::string omplPlannerName(const std::string& planner, const nlohmann::json& point);
/// The OMPL benchmark log of the trials at one obstacle count; each planner × sweep point is a
/// planner of the log.
std::string omplLog(const RunData& run, int obstacles);
/// Obstacle counts of the run's trials, ascending.
std::vector<int> obstacleCounts(const RunData& run);
/// File name of the log of one obstacle count: `path` itself when the run has a single count,
/// else "<stem>-o<N><ext>" next to it (run.log -> run-o50.log).
std::string omplLogPath(const std::string& path, int obstacles, bool several);
/// Writes the OMPL logs (atomically); returns the files written.
std::vector<std::string> writeOmplLogs(const RunData& run, const std::string& path);

/// The trials as CSV: a header row, then one row per trial (column list in docs/formats.md; a
/// `point` column, the sweep point's JSON text, when any trial has one).
std::string trialsCsv(const RunData& run);
/// Writes trialsCsv, gzip-compressed when `path` ends in ".gz", atomically.
void writeTrialsCsv(const RunData& run, const std::string& path);

}  // namespace rmpbench
