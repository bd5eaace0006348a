// runExperiment: preflight, output, trials, summary (each in its own file; run_parts.h), with the
// wall time per stage (summary.json `timing`, run_timing.cpp).
#include "rmpbench/experiment/runner.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <set>

#include "rmpbench/core/atomic_file.h"
#include "rmpbench/core/counted.h"
#include "rmpbench/core/system.h"
#include "run_parts.h"

namespace rmpbench {

namespace {

/// `out` as an absolute, normal folder path ("OUT/" as "OUT").
std::filesystem::path folderPath(const std::string& out, std::error_code& ec) {
  std::filesystem::path p = std::filesystem::absolute(out, ec).lexically_normal();
  return p.has_filename() ? p : p.parent_path();
}

/// The topmost folder of `out` that does not exist yet (what makeDirectories will create); empty
/// if `out` exists.
std::filesystem::path firstMissingFolder(const std::string& out) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::path p = folderPath(out, ec), made;
  if (ec) return {};
  for (; !fs::exists(p, ec) && !ec && p != p.parent_path(); p = p.parent_path()) made = p;
  return made;
}

/// Removes the run's record files of `out` and then the folders from `out` up to `made` (each
/// only if it is empty: nothing that is not the run's goes).
void removeWhatWasMade(const std::string& out, const std::filesystem::path& made) {
  namespace fs = std::filesystem;
  std::error_code ec;
  for (const char* name : {"trials.jsonl", "experiment.json", "summary.json"})
    fs::remove(fs::path(out) / name, ec);
  std::error_code dir_ec;
  for (fs::path p = folderPath(out, dir_ec); !dir_ec; p = p.parent_path()) {
    if (!fs::remove(p, dir_ec) || p == made) break;  // refused for a folder that is not empty
  }
}

}  // namespace

namespace run {

std::string runShape(const ExperimentConfig& cfg) {
  // The planners as declared (a sweep's configs of a planner share its name) and the points the
  // table shows: one row per (planner, sweep point), a world's map/sim variant part of the point.
  std::set<std::string> declared, ids;
  for (const auto& p : cfg.planners) declared.insert(p.name);
  std::vector<const WorldSpec*> variant_of;  // one world copy per map/sim variant (-1: none)
  for (const auto& w : cfg.worlds) {
    ids.insert(w.id);
    const size_t v = static_cast<size_t>(w.env + 1);
    if (variant_of.size() <= v) variant_of.resize(v + 1, nullptr);
    if (variant_of[v] == nullptr) variant_of[v] = &w;
  }
  std::set<std::string> rows;
  for (const auto& p : cfg.planners)
    for (const WorldSpec* w : variant_of)
      if (w != nullptr && runsOn(cfg, p, *w))
        rows.insert(p.name + "|" + trialPoint(cfg, p, *w).dump());
  std::string out = counted(declared.size(), "planner");
  if (rows.size() != declared.size())
    out += " (" + std::to_string(rows.size()) + " with sweep points)";
  out += " on " + counted(ids.size(), "world");
  if (ids.size() != cfg.worlds.size()) {
    bool map = false, sim = false;
    for (const auto& k : cfg.sweep["keys"]) {
      map = map || k.get<std::string>().rfind("map.", 0) == 0;
      sim = sim || k.get<std::string>().rfind("sim.", 0) == 0;
    }
    out += " (" + std::to_string(cfg.worlds.size()) + " with " +
           (map && sim ? "map/sim"
            : map      ? "map"
                       : "sim") +
           " variants)";
  }
  return out;
}

}  // namespace run

nlohmann::json runExperiment(const ExperimentConfig& cfg, const RunOptions& opt) {
  const double t0 = monotonicSeconds();
  run::RunTiming timing(cfg.planners.size());
  // Nothing is written until every world, planner and the output directory have been checked.
  run::Preflight pre = run::preflight(cfg, opt, &timing);
  const run::OutputPlan plan = run::planOutput(cfg, opt, pre.resolved);
  // Settings without effect (docs/formats.md "Warnings"), once every check passed: an error stays
  // the one line on stderr. Printed with --quiet and --check too.
  for (const auto& w : cfg.warnings) std::fprintf(stderr, "rmpbench: warning: %s\n", w.c_str());
  for (const auto& w : pre.warnings) std::fprintf(stderr, "rmpbench: warning: %s\n", w.c_str());
  if (!pre.use_gpu && opt.batch_trials != RunOptions{}.batch_trials &&
      std::none_of(pre.batches.begin(), pre.batches.end(),
                   [](const auto& b) { return b != nullptr; }))
    std::fprintf(stderr,
                 "rmpbench: warning: --batch-trials %d has no effect: every trial runs on the CPU, "
                 "where no planner of this experiment batches\n",
                 opt.batch_trials);
  const auto stopped = [&opt] { return opt.stop != nullptr && opt.stop->load(); };
  // A stop before any trial finished writes nothing (docs/formats.md): stopped before the output
  // is made, nothing is touched; stopped later, a run that made OUT (it did not exist) removes
  // what it made. An OUT that existed (resumed, forced or just given) keeps what the run wrote.
  const std::vector<run::PlannedTrial> planned = run::plannedTrials(cfg, pre.shard, pre.shards);
  size_t todo = 0;
  for (const auto& t : planned) todo += plan.done.count(t.key) ? 0 : 1;
  // At most one worker per trial left (a resume of one trial runs on one thread, and says so).
  pre.threads =
      std::max(1, std::min(pre.threads, static_cast<int>(std::min<size_t>(todo, 1 << 20))));
  const nlohmann::json nothing_written = {{"interrupted", true},
                                          {"nothing_written", true},
                                          {"trials_saved", 0},
                                          {"trials_total", planned.size()}};
  if (stopped() && todo > 0) return nothing_written;  // (with none left it is no interruption)
  const std::filesystem::path made = firstMissingFolder(opt.out_dir);
  // A resume continues the timing of the invocations before it (read before anything is written).
  const nlohmann::json earlier_timing =
      opt.resume && plan.nothing_to_resume.empty() && !opt.check_only
          ? run::earlierTiming(opt.out_dir, plan.hash)
          : nlohmann::json();
  if (opt.check_only) {
    nlohmann::json checked = {{"checked", true},
                              {"trials_total", planned.size()},
                              {"trials_todo", todo},
                              {"trials_done", planned.size() - todo}};
    // What a --resume would find and do (the notes a run prints), for the command to say.
    if (opt.resume) {
      checked["resume_notes"] = plan.notes;
      checked["nothing_to_resume"] = plan.nothing_to_resume;
    }
    return checked;
  }
  {
    const run::RunTiming::Clock clock(&timing, run::RunTiming::kOutput);
    run::createOutput(cfg, opt, plan, pre.resolved);
  }

  // Resume notes (dropped or redone lines) are warnings: printed even with --quiet.
  for (const auto& note : plan.notes) std::fprintf(stderr, "[run] resume: %s\n", note.c_str());
  if (!plan.nothing_to_resume.empty())  // a note, not an error: a preempted job may not have begun
    std::fprintf(
        stderr, "rmpbench: note: --resume: %s holds no run (%s); running %s\n", opt.out_dir.c_str(),
        plan.nothing_to_resume.c_str(),
        (todo == 1 ? std::string("its 1 trial") : "all " + counted(todo, "trial")).c_str());
  if (!pre.gpu_note.empty()) std::fprintf(stderr, "rmpbench: note: %s\n", pre.gpu_note.c_str());
  if (opt.progress) {
    std::fprintf(stderr, "[run] %s: %s to run (%zu done) of %s, %s%s\n", cfg.name.c_str(),
                 counted(todo, "trial").c_str(), plan.done.size(), run::runShape(cfg).c_str(),
                 counted(pre.threads, "thread").c_str(),
                 pre.use_gpu ? ", batch planners on the GPU" : "");
  }

  run::Recorder recorder(plan.trials_path, plan.hash, plan.kept, todo, opt.progress);
  run::runTrials(cfg, pre, plan.done, opt, recorder, &timing);
  {
    const run::RunTiming::Clock clock(&timing, run::RunTiming::kOutput);
    recorder.sync();  // every trial line on disk before the summary that counts it
  }

  const bool interrupted = stopped();
  if (interrupted && todo > 0 && recorder.added() == 0 && plan.kept.empty() && !made.empty()) {
    removeWhatWasMade(opt.out_dir, made);
    return nothing_written;
  }
  nlohmann::json summary;
  {
    const run::RunTiming::Clock clock(&timing, run::RunTiming::kOutput);
    summary = run::runSummary(cfg, pre, recorder.records(), plan.hash, interrupted);
    if (plan.builds.size() > 1) summary["builds"] = plan.builds;  // resumed across builds
  }
  // Everything up to here; writing summary.json itself is the one part not counted.
  nlohmann::json now = timing.json(cfg, monotonicSeconds() - t0, pre.threads);
  now["trials_run"] = recorder.added();
  now["invocations"] = 1;
  // After --resume: summed with the invocations before (a resume that ran nothing keeps their
  // trials and times; docs/formats.md).
  summary["timing"] = run::accumulatedTiming(earlier_timing, now);
  writeFileAtomic(opt.out_dir + "/summary.json", summary.dump(2) + "\n");
  return summary;
}

}  // namespace rmpbench
