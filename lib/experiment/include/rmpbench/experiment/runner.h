#pragma once
/// Runs an experiment: every planner on every world, in parallel over worlds, streaming one JSON
/// line per trial to OUTDIR/trials.jsonl (flushed as it finishes) and writing OUTDIR/summary.json
/// atomically at the end. A killed run loses nothing finished; --resume skips finished trials.
#include <functional>
#include <nlohmann/json.hpp>
#include <string>

#include "rmpbench/experiment/experiment.h"

namespace rmpbench {

struct RunOptions {
  std::string out_dir;
  int threads = 0;             ///< 0 = all hardware threads
  bool resume = false;         ///< keep finished trials of OUTDIR/trials.jsonl and run the rest
  bool force = false;          ///< overwrite an existing OUTDIR/trials.jsonl
  std::string device = "cpu";  ///< cpu | gpu | auto
  bool progress = true;        ///< progress line on stderr
  int limit_trials = -1;       ///< stop after this many new trials (testing interruption); -1 = all
};

/// Runs the experiment; returns the summary document (also written to OUTDIR/summary.json).
nlohmann::json runExperiment(const ExperimentConfig& config, const RunOptions& options);
/// Summary of trial records (cells per planner × obstacle count), deterministic order.
nlohmann::json summarizeTrials(const std::vector<nlohmann::json>& trials);
/// Human-readable table of a summary.
std::string formatSummaryTable(const nlohmann::json& summary);
/// Reads a trials.jsonl, skipping lines that do not parse (a write cut off by a kill).
std::vector<nlohmann::json> readTrials(const std::string& path);

}  // namespace rmpbench
