#pragma once
/// Runs an experiment: every planner on every world, in parallel over worlds (planners that can
/// batch on the GPU run as device batches), streaming one JSON line per trial to
/// OUTDIR/trials.jsonl (flushed as it finishes) and writing OUTDIR/summary.json atomically at the
/// end. Every world is checked before the first trial; a trial that throws is recorded with
/// outcome "error"; a stop request (SIGINT) finishes the trials in flight and writes the summary
/// of what is done; --resume continues a run of the same resolved experiment only.
#include <atomic>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "rmpbench/experiment/experiment.h"

namespace rmpbench {

struct RunOptions {
  std::string out_dir;
  int threads = 0;      ///< 0 = all hardware threads
  bool resume = false;  ///< keep finished trials of OUTDIR/trials.jsonl and run the rest
  bool force = false;   ///< start over in an OUTDIR that holds trials
  /// --resume of an OUTDIR whose trials another build wrote: continue it (summary.json then lists
  /// every build in `builds`) instead of refusing.
  bool allow_other_build = false;
  std::string device = "cpu";  ///< cpu | gpu | auto
  bool progress = true;        ///< progress line on stderr
  int shard = 1;          ///< --shard K/N: run the K-th of N disjoint parts of the trials (1-based)
  int shards = 1;         ///< N; 1 = every trial
  int limit_trials = -1;  ///< stop after this many new trials (testing interruption); -1 = all
  /// Batch planners: at most this many worlds per chunk, so at most this many trials per planner
  /// in one batch launch (docs/architecture.md "Scheduling"; our choice: 1024, above 7 trials per
  /// SM of an H100). Also bounded by the chunk's map memory.
  int batch_trials = 1024;
  /// --check: everything a run checks before its first trial (experiment, worlds, maps, planners,
  /// OUT and --resume), then return without writing anything; the summary returned is
  /// {"checked": true, "trials_total", "trials_todo"}.
  bool check_only = false;
  /// Set (e.g. by a signal handler) to stop taking new trials; null = never.
  const std::atomic<bool>* stop = nullptr;
};

/// The record files of a run folder (docs/formats.md "Output folder of rmpbench run"): what `run`
/// and `merge` write there (experiment.json, summary.json, trials.jsonl) and the gzipped trials
/// a committed run keeps (trials.jsonl.gz), which readers take where trials.jsonl is gone. A
/// `--force` run or merge removes those it does not write anew: none of an earlier run is left.
const std::vector<std::string>& runRecordFiles();

/// Runs the experiment; returns the summary document (also written to OUTDIR/summary.json). Its
/// "trials_total", "trials_saved", "errors" and "interrupted" tell the caller how it ended.
nlohmann::json runExperiment(const ExperimentConfig& config, const RunOptions& options);
/// Summary of trial records (cells per planner × obstacle count), deterministic order.
nlohmann::json summarizeTrials(const std::vector<nlohmann::json>& trials);
/// Human-readable table of a summary.
std::string formatSummaryTable(const nlohmann::json& summary);
/// One line (with its newline) of a summary's `timing` block; empty if there is none.
std::string formatRunTiming(const nlohmann::json& timing);

/// Whether a parsed trials.jsonl line is a trial record: every field resume, merge, the summary,
/// compare and export read, of its type, an outcome the runner writes and `success` true exactly
/// for "success" (docs/formats.md, trials.jsonl). Lines that are not count as unreadable.
bool isTrialRecord(const nlohmann::json& j);

/// A trials.jsonl as read: the records, and the 1-based numbers of lines that are not records
/// (cut off by a kill, or corrupted).
struct TrialFile {
  std::vector<nlohmann::json> records;
  std::vector<size_t> bad_lines;
};
TrialFile readTrialFile(const std::string& path);
/// The records of a trials.jsonl (bad lines skipped).
std::vector<nlohmann::json> readTrials(const std::string& path);

}  // namespace rmpbench
