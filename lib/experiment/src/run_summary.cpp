// summary.json of a run: the cells of the experiment's current planners, how the run ended, and
// every resolved parameter, so a reader of this file alone can rebuild the parameter table.
#include <algorithm>
#include <cstdlib>

#include "rmpbench/core/system.h"
#include "run_parts.h"

#ifdef RMPBENCH_WITH_CUDA
#include "rmpbench/cuda/gpu.h"
#endif

namespace rmpbench::run {

nlohmann::json runSummary(const ExperimentConfig& cfg, const Preflight& pre,
                          const std::vector<nlohmann::json>& records, const std::string& hash,
                          bool interrupted) {
  // Only trials the experiment (the shard) plans count, each once: records of planners no longer
  // in the experiment (a resume with a planner removed) stay in trials.jsonl but never enter.
  std::set<std::string> keys, planned;
  for (const auto& t : plannedTrials(cfg, pre.shard, pre.shards)) planned.insert(t.key);
  std::vector<nlohmann::json> current;
  size_t errors = 0;
  for (const auto& r : records) {
    const std::string key = recordKey(r);
    if (!planned.count(key) || !keys.insert(key).second) continue;
    errors += r["outcome"] == "error" ? 1 : 0;
    current.push_back(r);
  }
  const size_t total = planned.size();
  nlohmann::json summary = summarizeTrials(current);
  std::vector<std::string> order;
  for (const auto& p : cfg.planners)  // a sweep's derived configs share their planner's name
    if (std::find(order.begin(), order.end(), p.name) == order.end()) order.push_back(p.name);
  summary["format_version"] = kFormatVersion;
  summary["experiment_hash"] = hash;
  summary["planner_order"] = order;
  summary["trials_total"] = total;
  summary["trials_saved"] = current.size();
  summary["errors"] = errors;
  // A stop request that came after the last trial interrupted nothing (exit 0, not 130).
  summary["interrupted"] = interrupted && current.size() < total;
  summary["complete"] = current.size() == total;
  if (pre.shards > 1)
    summary["shard"] = std::to_string(pre.shard) + "/" + std::to_string(pre.shards);
  summary["experiment"] = cfg.document;
  summary["resolved"] = pre.resolved;
  summary["sim"] = cfg.sim_values;
  summary["map"] = pre.resolved["map"];
  nlohmann::json planners = nlohmann::json::array();
  for (const auto& p : cfg.planners)
    if (p.point <= 0)  // a swept planner once, with its declared parameters
      planners.push_back({{"name", p.name},
                          {"type", p.type},
                          {"params", p.point < 0 ? p.params.json() : p.declared}});
  summary["planners"] = planners;
  summary["build"] = {{"version", buildVersion()},
                      {"host", hostName()},
                      {"date", utcNowIso8601()},
                      {"threads", pre.threads},
                      {"device", pre.use_gpu ? "gpu" : "cpu"}};
  // What the host was doing: planning time is wall clock, so a loaded host inflates every latency
  // (the report prints both beside its timing claim; docs/formats.md).
  summary["build"]["hardware_threads"] = hardwareThreads();
  if (double la[3]; getloadavg(la, 3) == 3)
    summary["build"]["load_average"] = {la[0], la[1], la[2]};
#ifdef RMPBENCH_WITH_CUDA
  if (pre.use_gpu) {
    const GpuInfo info = gpuInfo();
    summary["build"]["gpu"] = {{"name", info.name},
                               {"driver", info.nvidia_driver},
                               {"cuda_driver_api", info.driver_version}};
  }
#endif
  return summary;
}

}  // namespace rmpbench::run
