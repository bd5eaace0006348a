#pragma once
// The parts of runExperiment, one file each: preflight (everything checked before any output),
// output (fresh, --force or --resume), scheduling (CPU workers and device batches), recording
// (one JSON line per trial) and the run summary.
#include <atomic>
#include <functional>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "rmpbench/core/atomic_file.h"
#include "rmpbench/experiment/experiment.h"
#include "rmpbench/experiment/runner.h"
#include "rmpbench/experiment/trial_world.h"
#include "rmpbench/planners/planner.h"

namespace rmpbench::run {

constexpr int kFormatVersion = 1;

/// "planner|world": the identity of a trial in trials.jsonl.
std::string trialKey(const std::string& planner, const std::string& world_id);
/// The identity of trial (planner config, world copy): trialKey plus "|" and the compact JSON of
/// its sweep point when it has one (schedule.cpp).
std::string trialKeyOf(const ExperimentConfig& cfg, const PlannerConfig& pc, const WorldSpec& spec);
/// The same identity read back from a trial record.
std::string recordKey(const nlohmann::json& record);
/// One trial the experiment (or one shard of it) runs.
struct PlannedTrial {
  size_t world = 0, planner = 0;  ///< indices into cfg.worlds, cfg.planners
  std::string key;                ///< trialKeyOf
};
/// Every trial of shard `shard` of `shards` (1-based; 1 of 1 = all), world-major order. A trial
/// belongs to shard 1 + FNV-1a(key) mod shards: independent of order, threads and device.
std::vector<PlannedTrial> plannedTrials(const ExperimentConfig& cfg, int shard = 1, int shards = 1);
/// The trial seed: independent of planner order, thread and device (the same at every sweep
/// point: common random numbers across the points).
uint64_t trialSeed(const PlannerConfig& planner, const WorldSpec& world);

/// Time per stage of a run (summary.json `timing`, docs/formats.md): seconds summed over the
/// threads that ran the stage (thread-safe; run_timing.cpp).
class RunTiming {
 public:
  enum Stage { kWorlds, kMaps, kGpuBatches, kJudging, kOutput, kStages };
  explicit RunTiming(size_t planners);
  void add(Stage stage, double seconds);
  /// Time of the CPU trials of planner `planner` (index into cfg.planners).
  void addPlanner(size_t planner, double seconds);
  double seconds(Stage stage) const;
  /// The `timing` block: wall_s, threads, the stages and cpu_planners_s by planner type.
  nlohmann::json json(const ExperimentConfig& cfg, double wall_s, int threads) const;

  /// Adds the time from construction to destruction to a stage (t null: nothing).
  class Clock {
   public:
    Clock(RunTiming* t, Stage s);
    ~Clock();
    Clock(const Clock&) = delete;
    Clock& operator=(const Clock&) = delete;

   private:
    RunTiming* timing_;
    Stage stage_;
    double t0_;
  };

 private:
  std::atomic<int64_t> ns_[kStages];
  size_t planners_;
  std::unique_ptr<std::atomic<int64_t>[]> planner_ns_;
};

/// OUT/summary.json as an object, or null where it is absent or unreadable (a run killed before
/// its summary, or one cut off while writing it).
nlohmann::json storedSummary(const std::string& out_dir);
/// The builds a run summary names, oldest first: `builds` (a run resumed across builds with
/// --allow-other-build), else [build.version]; empty where it names none.
std::vector<std::string> summaryBuilds(const nlohmann::json& summary);
/// The `timing` block of OUT/summary.json when it is a summary of the experiment `hash` (what a
/// --resume of OUT continues); null otherwise (no summary, unreadable, another experiment, none).
nlohmann::json earlierTiming(const std::string& out_dir, const std::string& hash);
/// `now` (this invocation's block, with trials_run) summed with `earlier` (earlierTiming): every
/// stage, wall_s, cpu_planners_s by type and trials_run added, threads the largest, invocations
/// counted (docs/formats.md, summary.json `timing`).
nlohmann::json accumulatedTiming(const nlohmann::json& earlier, const nlohmann::json& now);

/// Everything checked before the first trial (and before the output directory is touched).
struct Preflight {
  bool use_gpu = false;
  std::string gpu_note;  ///< --device auto without a usable GPU: why every trial runs on the CPU
  int threads = 1;
  int shard = 1, shards = 1;  ///< --shard K/N (1/1: every trial)
  /// Every world of the experiment, start and goal checked (sharedWorld: a file world is the
  /// parse's, not a copy of it).
  std::vector<std::shared_ptr<const World>> worlds;
  std::vector<const PlannerType*> types;               ///< per planner
  std::vector<std::unique_ptr<BatchPlanner>> batches;  ///< per planner; null = CPU trials
  nlohmann::json resolved;                             ///< resolvedExperiment(config)
  /// Settings the device leaves without effect (a swept gpu_math on the CPU), printed after
  /// ExperimentConfig::warnings.
  std::vector<std::string> warnings;
};
/// `timing` (may be null) gets the world stage (materializing and checking every world).
Preflight preflight(const ExperimentConfig& cfg, const RunOptions& opt,
                    RunTiming* timing = nullptr);

/// What the output directory holds and what is left to run. Read-only until createOutput.
struct OutputPlan {
  std::string trials_path;
  std::string hash;                  ///< experiment hash stamped on every trial line
  bool write_experiment = true;      ///< false on resume: experiment.json stays as stored
  std::vector<nlohmann::json> kept;  ///< finished records kept from a previous run
  std::set<std::string> done;        ///< their keys
  std::vector<std::string> notes;    ///< what resume dropped (printed once)
  /// --resume: the builds that wrote OUTDIR's trials and this one, oldest first (more than one
  /// only with --allow-other-build; summary.json `builds`).
  std::vector<std::string> builds;
  /// --resume of an OUT without trials.jsonl (a missing folder too): every trial runs, and the
  /// runner says so (a typo in OUT would otherwise re-run everything silently).
  std::string nothing_to_resume;  ///< why ("no such folder", "no trials.jsonl"); "" otherwise
};
OutputPlan planOutput(const ExperimentConfig& cfg, const RunOptions& opt,
                      const nlohmann::json& resolved);
void createOutput(const ExperimentConfig& cfg, const RunOptions& opt, const OutputPlan& plan,
                  const nlohmann::json& resolved);

/// Progress on stderr: done/total, rate, ETA; redrawn in place on a terminal, else every 10 s.
class Progress {
 public:
  Progress(size_t total, bool enabled);
  void tick();

 private:
  std::mutex mu_;
  size_t total_, done_ = 0;
  bool enabled_, tty_;
  double t0_, last_ = -1e9;
};

/// Appends stamped trial lines to trials.jsonl (thread-safe) and keeps every record.
class Recorder {
 public:
  Recorder(const std::string& trials_path, std::string hash, std::vector<nlohmann::json> kept,
           size_t todo, bool progress);
  void add(nlohmann::json record);
  /// Puts every appended line on disk (fdatasync; appends sync about once a second).
  void sync();
  std::vector<nlohmann::json> records() const;
  size_t added() const;

 private:
  mutable std::mutex mu_;
  std::string hash_;
  std::unique_ptr<LineAppender> out_;
  std::vector<nlohmann::json> records_;
  size_t added_ = 0;
  Progress progress_;
};

/// The record of a judged trial.
nlohmann::json trialRecord(const ExperimentConfig& cfg, const PlannerConfig& pc,
                           const WorldSpec& spec, const TrialWorld& tw, const PlanResult& r,
                           const char* device);
/// The record of a trial that threw: outcome "error" and the message.
nlohmann::json errorRecord(const PlannerConfig& pc, const WorldSpec& spec, const std::string& what,
                           const char* device);

/// Runs every planned trial (of the shard) not in `done`, until finished, stopped (opt.stop) or out
/// of opt.limit_trials.
/// `timing` (may be null) gets the map, planner, batch, judging and recording stages.
void runTrials(const ExperimentConfig& cfg, const Preflight& pre, const std::set<std::string>& done,
               const RunOptions& opt, Recorder& recorder, RunTiming* timing = nullptr);

/// summary.json: cells of the current planners, totals, every resolved parameter, the build.
nlohmann::json runSummary(const ExperimentConfig& cfg, const Preflight& pre,
                          const std::vector<nlohmann::json>& records, const std::string& hash,
                          bool interrupted);

/// What the run header says the trials are of: "2 planners (8 with sweep points) on 3 worlds (6
/// with map variants)" (the planners as declared, the rows of the table: one per planner and
/// sweep point; the worlds as listed, the copies a map/sim sweep runs), "1 planner on 3 worlds".
std::string runShape(const ExperimentConfig& cfg);

/// Runs body(i, thread) for i in [0, n) on `threads` threads; rethrows the first exception.
void parallelFor(size_t n, int threads, const std::function<void(size_t, int)>& body);

}  // namespace rmpbench::run
