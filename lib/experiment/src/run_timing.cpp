// Wall time per stage of a run: the `timing` block of summary.json (docs/formats.md) and its
// one-line rendering at the end of `rmpbench run`.
#include <algorithm>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "rmpbench/core/counted.h"
#include "rmpbench/core/json_check.h"
#include "rmpbench/core/system.h"
#include "run_parts.h"

namespace rmpbench::run {

namespace {

const char* const kStageKeys[RunTiming::kStages] = {"worlds_s", "maps_s", "gpu_batches_s",
                                                    "judging_s", "output_s"};

int64_t toNs(double s) { return static_cast<int64_t>(std::llround(s * 1e9)); }

}  // namespace

RunTiming::RunTiming(size_t planners)
    : planners_(planners), planner_ns_(std::make_unique<std::atomic<int64_t>[]>(planners)) {
  for (auto& s : ns_) s.store(0);
  for (size_t i = 0; i < planners; ++i) planner_ns_[i].store(0);
}

void RunTiming::add(Stage stage, double seconds) {
  ns_[stage].fetch_add(toNs(seconds), std::memory_order_relaxed);
}

void RunTiming::addPlanner(size_t planner, double seconds) {
  if (planner < planners_) planner_ns_[planner].fetch_add(toNs(seconds), std::memory_order_relaxed);
}

double RunTiming::seconds(Stage stage) const { return 1e-9 * static_cast<double>(ns_[stage]); }

nlohmann::json RunTiming::json(const ExperimentConfig& cfg, double wall_s, int threads) const {
  nlohmann::json j = {{"wall_s", wall_s}, {"threads", threads}};
  for (int s = 0; s < kStages; ++s) j[kStageKeys[s]] = seconds(static_cast<Stage>(s));
  // By planner type (every type of the experiment, 0 when all its trials ran in batches).
  std::map<std::string, int64_t> by_type;
  for (size_t i = 0; i < planners_ && i < cfg.planners.size(); ++i)
    by_type[cfg.planners[i].type] += planner_ns_[i].load();
  nlohmann::json types = nlohmann::json::object();
  for (const auto& [type, ns] : by_type) types[type] = 1e-9 * static_cast<double>(ns);
  j["cpu_planners_s"] = types;
  return j;
}

nlohmann::json storedSummary(const std::string& out_dir) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(out_dir + "/summary.json", ec)) return nullptr;
  std::ifstream in(out_dir + "/summary.json", std::ios::binary);
  if (!in) return nullptr;
  std::ostringstream text;
  text << in.rdbuf();
  nlohmann::json s;
  if (!tryParseJson(text.str(), s) || !s.is_object()) return nullptr;
  return s;
}

std::vector<std::string> summaryBuilds(const nlohmann::json& summary) {
  std::vector<std::string> builds;
  if (!summary.is_object()) return builds;
  if (summary.contains("builds") && summary["builds"].is_array()) {
    for (const auto& b : summary["builds"])
      if (b.is_string()) builds.push_back(b.get<std::string>());
  } else if (summary.contains("build") && summary["build"].is_object() &&
             summary["build"].contains("version") && summary["build"]["version"].is_string()) {
    builds.push_back(summary["build"]["version"].get<std::string>());
  }
  return builds;
}

nlohmann::json earlierTiming(const std::string& out_dir, const std::string& hash) {
  const nlohmann::json s = storedSummary(out_dir);
  if (s.is_null()) return nullptr;
  const auto stored = s.find("experiment_hash");
  if (stored == s.end() || !stored->is_string() || stored->get<std::string>() != hash)
    return nullptr;
  const auto it = s.find("timing");
  if (it == s.end() || !it->is_object() || !it->contains("wall_s") || !(*it)["wall_s"].is_number())
    return nullptr;
  return *it;
}

nlohmann::json accumulatedTiming(const nlohmann::json& earlier, const nlohmann::json& now) {
  if (!earlier.is_object()) return now;
  nlohmann::json out = now;
  const auto number = [&earlier](const char* key) {
    const auto it = earlier.find(key);
    return it != earlier.end() && it->is_number() ? it->get<double>() : 0.0;
  };
  out["wall_s"] = now.value("wall_s", 0.0) + number("wall_s");
  for (const char* key : kStageKeys) out[key] = now.value(key, 0.0) + number(key);
  const auto types = earlier.find("cpu_planners_s");
  if (types != earlier.end() && types->is_object())
    for (const auto& [type, s] : types->items())
      if (s.is_number())
        out["cpu_planners_s"][type] = out["cpu_planners_s"].value(type, 0.0) + s.get<double>();
  const auto count = [&earlier](const char* key, int64_t absent) {
    const auto it = earlier.find(key);
    return it != earlier.end() && it->is_number_integer() ? it->get<int64_t>() : absent;
  };
  out["trials_run"] = now.value("trials_run", int64_t{0}) + count("trials_run", 0);
  out["threads"] = std::max(now.value("threads", int64_t{0}), count("threads", 0));
  // A block of before this field times one invocation.
  out["invocations"] = now.value("invocations", int64_t{1}) + count("invocations", 1);
  return out;
}

RunTiming::Clock::Clock(RunTiming* t, Stage s) : timing_(t), stage_(s), t0_(monotonicSeconds()) {}

RunTiming::Clock::~Clock() {
  if (timing_ != nullptr) timing_->add(stage_, monotonicSeconds() - t0_);
}

}  // namespace rmpbench::run

namespace rmpbench {

std::string formatRunTiming(const nlohmann::json& timing) {
  if (!timing.is_object() || !timing.contains("wall_s")) return "";
  const auto num = [&](const char* key) {
    return timing.contains(key) && timing[key].is_number() ? timing[key].get<double>() : 0.0;
  };
  // Summed over the invocations of a resumed run (accumulatedTiming).
  const int64_t invocations = timing.value("invocations", int64_t{1});
  const std::string over =
      invocations > 1 ? " in " + std::to_string(invocations) + " invocations (--resume)" : "";
  char buf[320];
  std::snprintf(buf, sizeof buf,
                "timing: wall %.2f s on %s for %s run%s; thread-seconds: worlds "
                "%.2f, maps %.2f, GPU batches %.2f, CPU planners",
                num("wall_s"), counted(timing.value("threads", 0), "thread").c_str(),
                counted(timing.value("trials_run", int64_t{0}), "trial").c_str(), over.c_str(),
                num("worlds_s"), num("maps_s"), num("gpu_batches_s"));
  std::string line = buf;
  const auto& types = timing.value("cpu_planners_s", nlohmann::json::object());
  double cpu = 0;
  std::string parts;
  for (const auto& [type, s] : types.items()) {
    cpu += s.get<double>();
    std::snprintf(buf, sizeof buf, "%s%s %.2f", parts.empty() ? "" : ", ", type.c_str(),
                  s.get<double>());
    parts += buf;
  }
  std::snprintf(buf, sizeof buf, " %.2f (%s), judging %.2f, output %.2f\n", cpu, parts.c_str(),
                num("judging_s"), num("output_s"));
  return line + buf;
}

}  // namespace rmpbench
