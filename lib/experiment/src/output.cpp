// The output directory: a fresh run, --force (start over) or --resume (same resolved experiment
// and build only, unless --allow-other-build; unreadable lines and errored trials are redone,
// lines of another experiment dropped).
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "rmpbench/core/atomic_file.h"
#include "rmpbench/core/counted.h"
#include "rmpbench/core/error.h"
#include "rmpbench/core/json_check.h"
#include "rmpbench/core/system.h"
#include "rmpbench/sim/trial.h"
#include "run_parts.h"

namespace rmpbench {

namespace {

/// One of the outcome names the runner writes (outcomeName; docs/formats.md "outcome").
bool isOutcomeName(const nlohmann::json& v) {
  if (!v.is_string()) return false;
  for (Outcome o : {Outcome::Success, Outcome::Collision, Outcome::Stuck, Outcome::Timeout,
                    Outcome::NoSolution, Outcome::Error})
    if (v.get<std::string>() == outcomeName(o)) return true;
  return false;
}

}  // namespace

/// A line is a record only if it has every field that --resume, merge and the summary read, with
/// its type, and an outcome the runner writes, `success` true exactly for "success" (docs/
/// formats.md, trials.jsonl); otherwise it counts as unreadable and its trial is redone (an
/// edited "outcome": "banana" once landed in the summary's outcome counts).
bool isTrialRecord(const nlohmann::json& j) {
  const auto is = [&j](const char* key, bool (nlohmann::json::*test)() const) {
    const auto it = j.find(key);
    return it != j.end() && ((*it).*test)();
  };
  using J = nlohmann::json;
  if (!j.is_object() || !is("planner", &J::is_string) || !is("world", &J::is_string) ||
      !is("outcome", &J::is_string) || !is("obstacles", &J::is_number_integer) ||
      !is("success", &J::is_boolean))
    return false;
  if (j.contains("experiment_hash") && !j["experiment_hash"].is_string()) return false;
  if (!isOutcomeName(j["outcome"]) || j["success"].get<bool>() != (j["outcome"] == "success"))
    return false;
  // Optional fields the summary and merge read: of their type where present.
  const auto optional = [&j](const char* key, bool (nlohmann::json::*test)() const) {
    const auto it = j.find(key);
    return it == j.end() || it->is_null() || ((*it).*test)();
  };
  if (!optional("stuck", &J::is_boolean) || !optional("point", &J::is_object) ||
      !optional("stats", &J::is_object) || !optional("steps", &J::is_number_integer))
    return false;
  if (j.contains("stats") && j["stats"].is_object())
    for (const char* key : {"batch_time_s", "batch_trials"})
      if (j["stats"].contains(key) && !j["stats"][key].is_number()) return false;
  if (j["outcome"] == "error") return true;
  if (!is("planning_time_s", &J::is_number) || !is("time_per_step_s", &J::is_number)) return false;
  return !j["success"].get<bool>() ||
         (is("smoothness", &J::is_number) && is("path_length_m", &J::is_number));
}

TrialFile readTrialFile(const std::string& path) {
  TrialFile out;
  std::ifstream in(path);
  std::string line;
  for (size_t n = 1; std::getline(in, line); ++n) {
    if (line.empty()) continue;
    nlohmann::json j;  // strict: a repeated key or deep nesting makes the line unreadable too
    if (!tryParseJson(line, j) || !isTrialRecord(j)) {
      out.bad_lines.push_back(n);
      continue;
    }
    out.records.push_back(std::move(j));
  }
  return out;
}

std::vector<nlohmann::json> readTrials(const std::string& path) {
  return readTrialFile(path).records;
}

const std::vector<std::string>& runRecordFiles() {
  static const std::vector<std::string> names = {"experiment.json", "summary.json", "trials.jsonl",
                                                 "trials.jsonl.gz"};
  return names;
}

namespace run {

namespace {

std::string lineList(const std::vector<size_t>& lines) {
  std::string s;
  for (size_t i = 0; i < lines.size() && i < 10; ++i)
    s += (i ? ", " : "") + std::to_string(lines[i]);
  return lines.size() > 10 ? s + ", ..." : s;
}

/// The stored experiment of OUTDIR, checked against the one to run.
std::string storedHash(const std::string& out_dir, const RunOptions& opt,
                       const nlohmann::json& resolved) {
  const std::string path = out_dir + "/experiment.json";
  if (!std::filesystem::exists(path))
    throw InputError(path + ": missing, so --resume cannot tell which experiment " + out_dir +
                     " holds (use --force to start over)");
  const nlohmann::json stored = readJsonFile(path);
  if (!stored.is_object() || stored.value("format_version", 0) != kFormatVersion ||
      !stored.contains("resolved") || !stored.contains("experiment_hash"))
    throw InputError(path + ": not an experiment record of this version (format_version " +
                     std::to_string(kFormatVersion) + "); use --force to start over");
  const std::string stored_shard = stored.value("shard", std::string("1/1"));
  const std::string shard = std::to_string(opt.shard) + "/" + std::to_string(opt.shards);
  if (stored_shard != shard) {
    const auto what = [](const std::string& s) {  // 1/1: a run of every trial, no shard
      return s == "1/1" ? std::string("an unsharded run") : "shard " + s;
    };
    throw UsageError("--resume: " + out_dir + " holds " + what(stored_shard) + ", not " +
                     what(shard) + " (resume each shard into its own directory)");
  }
  const std::string why = resumeIncompatibility(stored["resolved"], resolved);
  if (!why.empty())
    throw UsageError("--resume: " + out_dir + " holds a different experiment (" + why +
                     "); run it into another directory, or use --force to start over");
  return stored["experiment_hash"].get<std::string>();
}

/// The builds that wrote the trials of OUTDIR, oldest first: summary.json's `builds` (a run
/// resumed across builds), else its `build.version`, else (no summary yet: the first segment was
/// killed) experiment.json's `build_version`; empty where none is recorded (a run of an older
/// build killed before its summary).
std::vector<std::string> storedBuilds(const std::string& out_dir, const nlohmann::json& stored) {
  std::vector<std::string> builds = summaryBuilds(storedSummary(out_dir));
  if (builds.empty() && stored.contains("build_version") && stored["build_version"].is_string())
    builds.push_back(stored["build_version"].get<std::string>());
  return builds;
}

}  // namespace

OutputPlan planOutput(const ExperimentConfig& cfg, const RunOptions& opt,
                      const nlohmann::json& resolved) {
  (void)cfg;
  if (opt.resume && opt.force)
    throw UsageError("--resume and --force exclude each other (continue a run, or start over)");
  OutputPlan plan;
  plan.trials_path = opt.out_dir + "/trials.jsonl";
  plan.hash = experimentHash(resolved);
  if (opt.resume && !std::filesystem::exists(plan.trials_path)) {
    std::error_code ec;
    plan.nothing_to_resume =
        std::filesystem::exists(opt.out_dir, ec) ? "no trials.jsonl" : "no such folder";
  }
  // Trials kept only gzipped (a committed run): a run beside them would leave the folder holding
  // two runs' trials (readers take trials.jsonl, plot_results.py the .gz where it is alone), and
  // a resume, which reads trials.jsonl, would run every trial again. --force removes them.
  if (!opt.force && std::filesystem::exists(opt.out_dir + "/trials.jsonl.gz") &&
      !std::filesystem::exists(plan.trials_path))
    throw InputError(opt.out_dir +
                     " holds trials.jsonl.gz: gunzip it to continue, or use --force to plan "
                     "again");
  if (!std::filesystem::exists(plan.trials_path) || opt.force) return plan;
  if (!opt.resume)
    throw InputError(plan.trials_path +
                     ": exists (use --resume to continue it or --force to start over)");
  plan.hash = storedHash(opt.out_dir, opt, resolved);
  plan.write_experiment = false;
  // Trials of another build are not this build's results (merge refuses to join them; docs/
  // formats.md "Output folder"): refused unless --allow-other-build, which lists every build.
  plan.builds = storedBuilds(opt.out_dir, readJsonFile(opt.out_dir + "/experiment.json"));
  for (const auto& b : plan.builds)
    if (b != buildVersion() && !opt.allow_other_build)
      throw InputError(opt.out_dir + ": run by build " + nlohmann::json(b).dump() +
                       ", this build is " + nlohmann::json(buildVersion()).dump() +
                       " (runs of different builds do not resume; --allow-other-build continues "
                       "it and lists both builds in summary.json)");
  if (std::find(plan.builds.begin(), plan.builds.end(), buildVersion()) == plan.builds.end()) {
    if (!plan.builds.empty())
      plan.notes.push_back("trials of build " + nlohmann::json(plan.builds.back()).dump() +
                           " continued by build " + nlohmann::json(buildVersion()).dump() +
                           " (--allow-other-build; summary.json lists both in \"builds\")");
    plan.builds.push_back(buildVersion());
  }
  const TrialFile file = readTrialFile(plan.trials_path);
  if (!file.bad_lines.empty()) {
    const bool one = file.bad_lines.size() == 1;
    plan.notes.push_back(
        counted(file.bad_lines.size(), "unreadable line") + " in " + plan.trials_path +
        (one ? " (line " : " (lines ") + lineList(file.bad_lines) +
        (one ? "): dropped, its trial is redone" : "): dropped, their trials are redone"));
  }
  size_t errored = 0, foreign = 0;
  for (const auto& r : file.records) {
    const std::string key = recordKey(r);
    if (r.value("experiment_hash", std::string()) != plan.hash) {
      ++foreign;
    } else if (r["outcome"] == "error") {
      ++errored;
    } else if (plan.done.insert(key).second) {
      plan.kept.push_back(r);
    }
  }
  if (errored > 0) plan.notes.push_back(counted(errored, "errored trial") + " redone");
  if (foreign > 0)
    plan.notes.push_back(counted(foreign, "line") + " of another experiment (hash) dropped (" +
                         (foreign == 1 ? "not a trial" : "not trials") + " of this one)");
  return plan;
}

void createOutput(const ExperimentConfig& cfg, const RunOptions& opt, const OutputPlan& plan,
                  const nlohmann::json& resolved) {
  makeDirectories(opt.out_dir);
  // --force: no record file of the run it replaces stays (a trials.jsonl.gz once stayed beside
  // the new trials.jsonl, the folder holding two experiments' trials); trials.jsonl and
  // experiment.json are written anew below.
  if (opt.force)
    for (const std::string& name : runRecordFiles())
      if (name != "trials.jsonl" && name != "experiment.json")
        std::filesystem::remove(opt.out_dir + "/" + name);
  // The file as kept: dropped lines go now, so appends never follow a cut-off line.
  std::string text;
  for (const auto& r : plan.kept) text += r.dump() + "\n";
  writeFileAtomic(plan.trials_path, text);
  if (plan.write_experiment) {
    nlohmann::json stored = {{"format_version", kFormatVersion},
                             {"experiment_hash", plan.hash},
                             {"resolved", resolved},
                             {"document", cfg.document},
                             {"build_version", buildVersion()}};
    // For `rmpbench merge`, which parses the document again: which shard this directory holds,
    // and where relative world files are (only when the experiment reads world files).
    if (opt.shards > 1)
      stored["shard"] = std::to_string(opt.shard) + "/" + std::to_string(opt.shards);
    bool files = false;
    for (const auto& w : cfg.worlds) files = files || !w.file.empty();
    if (files)
      stored["base_dir"] = std::filesystem::absolute(cfg.base_dir).lexically_normal().string();
    writeFileAtomic(opt.out_dir + "/experiment.json", stored.dump(2) + "\n");
  }
}

}  // namespace run
}  // namespace rmpbench
