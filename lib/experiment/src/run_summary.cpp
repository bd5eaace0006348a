// summary.json of a run: the cells of the experiment's current planners, how the run ended, and
// every resolved parameter, so a reader of this file alone can rebuild the parameter table.
#include "rmpbench/core/system.h"
#include "run_parts.h"

#ifdef RMPBENCH_WITH_CUDA
#include "rmpbench/cuda/gpu.h"
#endif

namespace rmpbench::run {

nlohmann::json runSummary(const ExperimentConfig& cfg, const Preflight& pre,
                          const std::vector<nlohmann::json>& records, const std::string& hash,
                          bool interrupted) {
  // Records of planners no longer in the experiment (a resume with a planner removed) stay in
  // trials.jsonl but never enter the summary.
  std::set<std::string> keys, names;
  for (const auto& p : cfg.planners) names.insert(p.name);
  std::vector<nlohmann::json> current;
  size_t errors = 0;
  for (const auto& r : records) {
    if (!names.count(r["planner"].get<std::string>())) continue;
    if (!keys.insert(trialKey(r["planner"].get<std::string>(), r["world"].get<std::string>()))
             .second)
      continue;
    errors += r["outcome"] == "error" ? 1 : 0;
    current.push_back(r);
  }
  const size_t total = cfg.worlds.size() * cfg.planners.size();
  nlohmann::json summary = summarizeTrials(current);
  std::vector<std::string> order;
  for (const auto& p : cfg.planners) order.push_back(p.name);
  summary["format_version"] = kFormatVersion;
  summary["experiment_hash"] = hash;
  summary["planner_order"] = order;
  summary["trials_total"] = total;
  summary["trials_saved"] = current.size();
  summary["errors"] = errors;
  // A stop request that came after the last trial interrupted nothing (exit 0, not 130).
  summary["interrupted"] = interrupted && current.size() < total;
  summary["complete"] = current.size() == total;
  summary["experiment"] = cfg.document;
  summary["resolved"] = pre.resolved;
  summary["sim"] = cfg.sim_values;
  summary["map"] = pre.resolved["map"];
  nlohmann::json planners = nlohmann::json::array();
  for (const auto& p : cfg.planners)
    planners.push_back({{"name", p.name}, {"type", p.type}, {"params", p.params.json()}});
  summary["planners"] = planners;
  summary["build"] = {{"version", buildVersion()},
                      {"host", hostName()},
                      {"date", utcNowIso8601()},
                      {"threads", pre.threads},
                      {"device", pre.use_gpu ? "gpu" : "cpu"}};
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
