// rmpbench merge: shards and resumed runs of one experiment into one run directory. The stored
// experiment document is parsed again (same hash, or refused), its planned trials are looked up
// in the inputs' records, and the summary comes from the runner's own runSummary, so a merged
// summary and an unsharded one are built by the same code from the same records.
#include "rmpbench/experiment/merge.h"

#include <algorithm>
#include <filesystem>
#include <map>

#include "rmpbench/core/atomic_file.h"
#include "rmpbench/core/counted.h"
#include "rmpbench/core/error.h"
#include "rmpbench/core/json_check.h"
#include "rmpbench/experiment/runner.h"
#include "run_parts.h"

namespace rmpbench {

namespace {

struct Input {
  std::string dir;
  nlohmann::json experiment, summary;
  /// summary.json `builds` (a run resumed across builds with --allow-other-build), else
  /// [build.version].
  nlohmann::json builds;
};

Input readInput(const std::string& dir) {
  Input in;
  in.dir = dir;
  const std::string exp = dir + "/experiment.json", sum = dir + "/summary.json";
  if (!std::filesystem::is_directory(dir)) throw InputError(dir + ": not a run directory");
  if (!std::filesystem::exists(exp))
    throw InputError(exp + ": missing (not an output directory of rmpbench run)");
  if (!std::filesystem::exists(sum))
    throw InputError(sum + ": missing (the run did not finish; --resume it first)");
  in.experiment = readJsonFile(exp);
  in.summary = readJsonFile(sum);
  if (!in.experiment.is_object() || !in.experiment.contains("experiment_hash") ||
      !in.experiment["experiment_hash"].is_string() || !in.experiment.contains("document"))
    throw InputError(exp + ": not an experiment record of this version");
  if (!in.summary.is_object() || !in.summary.contains("build") ||
      !in.summary["build"].is_object() || !in.summary["build"].contains("version"))
    throw InputError(sum + ": has no build.version");
  in.builds = run::summaryBuilds(in.summary);
  return in;
}

/// The fields a deterministic rerun reproduces (docs/method.md: same commit and seeds, same
/// trials): two records of one trial that differ here are not the same trial.
bool sameTrial(const nlohmann::json& a, const nlohmann::json& b) {
  for (const char* k : {"outcome", "steps", "success", "path_length_m"})
    if (a.value(k, nlohmann::json()) != b.value(k, nlohmann::json())) return false;
  return true;
}

std::string firstFew(const std::vector<std::string>& v) {
  std::string s;
  for (size_t i = 0; i < v.size() && i < 3; ++i) s += (i ? ", " : "") + v[i];
  return v.size() > 3 ? s + ", ..." : s;
}

}  // namespace

MergeResult mergeRuns(const MergeOptions& opt) {
  if (opt.inputs.empty()) throw InputError("merge: no input directories");
  if (opt.out_dir.empty()) throw InputError("merge: -o/--out is required");
  std::vector<Input> inputs;
  const auto out_abs = std::filesystem::weakly_canonical(opt.out_dir);
  for (size_t i = 0; i < opt.inputs.size(); ++i) {
    const std::string& d = opt.inputs[i];
    if (std::filesystem::exists(d) && std::filesystem::weakly_canonical(d) == out_abs)
      throw UsageError("--out " + opt.out_dir + " is the input run " + d +
                       " (merge into a new directory)");
    // One directory twice (A A, A ./A/, a symlink to A): every trial of it a duplicate.
    for (size_t j = 0; j < i; ++j) {
      std::error_code ec;
      if (std::filesystem::equivalent(d, opt.inputs[j], ec))
        throw InputError(d +
                         (d == opt.inputs[j]
                              ? ": given twice as an input"
                              : ": the same directory as the input " + opt.inputs[j]) +
                         " (give each run directory once)");
    }
    inputs.push_back(readInput(d));
  }
  const Input& first = inputs.front();
  const std::string hash = first.experiment["experiment_hash"].get<std::string>();
  const nlohmann::json version = first.summary["build"]["version"];
  for (const auto& in : inputs) {
    if (in.experiment["experiment_hash"] != hash)
      throw InputError(in.dir + ": holds experiment " +
                       in.experiment["experiment_hash"].get<std::string>() + ", " + first.dir +
                       " holds " + hash + " (only shards of one experiment merge)");
    if (opt.allow_other_build) continue;
    if (in.summary["build"]["version"] != version)
      throw InputError(
          in.dir + ": run by build " + in.summary["build"]["version"].dump() + ", " + first.dir +
          " by " + version.dump() +
          " (shards of different builds do not merge; --allow-other-build joins them)");
    if (in.builds != first.builds)  // a resume across builds (--allow-other-build) in one of them
      throw InputError(
          in.dir + ": run by builds " + in.builds.dump() + ", " + first.dir + " by " +
          first.builds.dump() +
          " (shards of different builds do not merge; --allow-other-build joins them)");
  }
  // Every build that wrote a merged trial, in the order the inputs first name them.
  nlohmann::json builds = nlohmann::json::array();
  for (const auto& in : inputs)
    for (const auto& b : in.builds)
      if (std::find(builds.begin(), builds.end(), b) == builds.end()) builds.push_back(b);
  const std::string out_trials = opt.out_dir + "/trials.jsonl";
  // A run kept gzipped in OUT (a committed one) is a run there too: the merged trials.jsonl beside
  // it would leave OUT holding two runs' trials. --force replaces it (removed below).
  for (const std::string& name : {std::string("trials.jsonl"), std::string("trials.jsonl.gz")})
    if (std::filesystem::exists(opt.out_dir + "/" + name) && !opt.force)
      throw InputError(opt.out_dir + "/" + name + ": exists (use --force to replace it)");

  // The experiment, parsed again from the stored document: it must still resolve to the hash.
  const std::string base_dir = first.experiment.value("base_dir", std::string("."));
  const ExperimentConfig cfg =
      parseExperiment(first.experiment["document"], first.dir + "/experiment.json", base_dir);
  run::Preflight pre;
  pre.resolved = resolvedExperiment(cfg);
  if (experimentHash(pre.resolved) != hash)
    throw InputError(first.dir + "/experiment.json: its document now resolves to experiment " +
                     experimentHash(pre.resolved) + ", not " + hash +
                     " (a world file changed, or another build)");
  pre.threads = first.summary["build"].value("threads", 1);

  MergeResult result;
  const std::vector<run::PlannedTrial> planned = run::plannedTrials(cfg);
  std::map<std::string, size_t> index;  // key -> position in `planned`
  for (size_t i = 0; i < planned.size(); ++i) index.emplace(planned[i].key, i);
  std::vector<nlohmann::json> found(planned.size());
  std::vector<std::string> conflicts;
  size_t foreign = 0, unplanned = 0;
  for (const auto& in : inputs) {
    const TrialFile file = readTrialFile(in.dir + "/trials.jsonl");
    if (!file.bad_lines.empty())
      result.notes.push_back(in.dir + "/trials.jsonl: " +
                             counted(file.bad_lines.size(), "unreadable line") + " skipped");
    for (const auto& r : file.records) {
      if (r.value("experiment_hash", std::string()) != hash) {
        ++foreign;
        continue;
      }
      const std::string key = run::recordKey(r);
      const auto it = index.find(key);
      if (it == index.end()) {
        ++unplanned;
        continue;
      }
      nlohmann::json& slot = found[it->second];
      if (slot.is_null()) {
        slot = r;
        continue;
      }
      ++result.duplicates;
      if (slot["outcome"] == "error") {
        slot = r;  // a later try of a trial that errored
      } else if (r["outcome"] != "error" && !sameTrial(slot, r)) {
        conflicts.push_back(key);
      }
    }
  }
  if (!conflicts.empty())
    throw InputError("merge: " + counted(conflicts.size(), "trial") +
                     (conflicts.size() == 1 ? " differs" : " differ") + " between inputs (" +
                     firstFew(conflicts) + "): not runs of one deterministic experiment");
  if (foreign > 0)
    result.notes.push_back(counted(foreign, "line") + " of another experiment skipped");
  if (unplanned > 0)
    result.notes.push_back(counted(unplanned, "line") +
                           " of trials the experiment no longer has skipped");
  if (result.duplicates > 0)
    result.notes.push_back(counted(result.duplicates, "duplicate trial") +
                           " (in more than one input) kept once");
  std::vector<nlohmann::json> records;
  std::vector<std::string> missing;
  std::string text;
  for (size_t i = 0; i < planned.size(); ++i) {
    if (found[i].is_null()) {
      missing.push_back(planned[i].key);
      continue;
    }
    text += found[i].dump() + "\n";
    records.push_back(std::move(found[i]));
  }
  result.missing = missing.size();
  if (!missing.empty())
    result.notes.push_back(std::to_string(missing.size()) + " of " +
                           counted(planned.size(), "trial") + " missing (" + firstFew(missing) +
                           "): the merged run is incomplete");

  result.summary = run::runSummary(cfg, pre, records, hash, /*interrupted=*/false);
  // The shards' build (version checked equal above unless --allow-other-build: then the first
  // input's), device and GPU, not the merging machine's.
  nlohmann::json& build = result.summary["build"];
  build["version"] = version;
  build["device"] = first.summary["build"].value("device", std::string("cpu"));
  if (first.summary["build"].contains("gpu")) build["gpu"] = first.summary["build"]["gpu"];
  if (builds.size() > 1) result.summary["builds"] = builds;
  nlohmann::json stored = first.experiment;
  stored.erase("shard");
  makeDirectories(opt.out_dir);
  writeFileAtomic(opt.out_dir + "/experiment.json", stored.dump(2) + "\n");
  writeFileAtomic(out_trials, text);
  writeFileAtomic(opt.out_dir + "/summary.json", result.summary.dump(2) + "\n");
  // Every record file of the run replaced is gone or written anew (runRecordFiles()).
  std::filesystem::remove(opt.out_dir + "/trials.jsonl.gz");
  return result;
}

}  // namespace rmpbench
