// OMPL benchmark log files from a finished run (export.h). The format follows OMPL's
// documentation ("The benchmark logfile format", doc/markdown/benchmark.md) as read by
// ompl_benchmark_statistics.py; the mapping of our fields is in docs/formats.md.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <map>
#include <set>
#include <sstream>

#include "rmpbench/core/atomic_file.h"
#include "rmpbench/core/error.h"
#include "rmpbench/regress/export.h"

namespace rmpbench {

namespace {

const std::vector<std::string> kOutcomes = {"success", "timeout",     "collision",
                                            "stuck",   "no_solution", "error"};

std::string noSpaces(std::string s) {
  for (char& c : s)
    if (c == ' ' || c == '\t' || c == '\n' || c == '\r') c = '_';
  return s.empty() ? "-" : s;
}

std::string num(const nlohmann::json& v) {
  if (v.is_boolean()) return v.get<bool>() ? "1" : "0";
  if (v.is_number_integer()) return std::to_string(v.get<long long>());
  if (v.is_number()) {
    const double d = v.get<double>();
    if (std::isnan(d)) return "nan";
    if (std::isinf(d)) return "inf";
    return v.dump();  // shortest text that reads back as the same double
  }
  return "";  // null or absent: no data
}

nlohmann::json field(const nlohmann::json& t, const char* key) {
  return t.contains(key) ? t[key] : nlohmann::json();
}

std::string paramText(const nlohmann::json& v) {
  if (v.is_string()) return noSpaces(v.get<std::string>());
  if (v.is_boolean()) return v.get<bool>() ? "1" : "0";
  return v.dump();
}

struct Column {
  const char* name;  // OMPL property name with its type
  std::function<std::string(const nlohmann::json&)> value;
};

std::vector<Column> columns() {
  auto ok = [](const nlohmann::json& t) { return t.value("success", false); };
  return {
      {"time REAL", [](const auto& t) { return num(field(t, "planning_time_s")); }},
      {"solved BOOLEAN", [ok](const auto& t) { return ok(t) ? "1" : "0"; }},
      {"outcome ENUM",
       [](const auto& t) {
         const auto it = std::find(kOutcomes.begin(), kOutcomes.end(), t.value("outcome", ""));
         return it == kOutcomes.end() ? std::string() : std::to_string(it - kOutcomes.begin());
       }},
      {"solution length REAL",
       [ok](const auto& t) { return ok(t) ? num(field(t, "path_length_m")) : ""; }},
      {"solution smoothness REAL",
       [ok](const auto& t) { return ok(t) ? num(field(t, "smoothness")) : ""; }},
      {"solution clearance REAL",
       [ok](const auto& t) { return ok(t) ? num(field(t, "min_clearance_m")) : ""; }},
      {"solution difference REAL",
       [](const auto& t) { return num(field(t, "final_goal_distance_m")); }},
      {"steps INTEGER", [](const auto& t) { return num(field(t, "steps")); }},
      {"time per step REAL", [](const auto& t) { return num(field(t, "time_per_step_s")); }},
      {"world seed INTEGER", [](const auto& t) { return num(field(t, "seed")); }},
  };
}

}  // namespace

std::vector<int> obstacleCounts(const RunData& run) {
  std::set<int> s;
  for (const auto& t : run.trials) s.insert(t["obstacles"].get<int>());
  return {s.begin(), s.end()};
}

std::string omplLog(const RunData& run, int obstacles) {
  const nlohmann::json& s = run.summary;
  const nlohmann::json build = s.value("build", nlohmann::json::object());
  const nlohmann::json resolved = s.value("resolved", nlohmann::json::object());
  const nlohmann::json world = resolved.value("world", nlohmann::json::object());
  // Trials of this obstacle count per planner, by seed then world id.
  std::map<std::string, std::vector<const nlohmann::json*>> by_planner;
  for (const auto& t : run.trials)
    if (t["obstacles"].get<int>() == obstacles)
      by_planner[t["planner"].get<std::string>()].push_back(&t);
  for (auto& [name, v] : by_planner) {
    (void)name;
    std::sort(v.begin(), v.end(), [](const nlohmann::json* a, const nlohmann::json* b) {
      const long sa = a->value("seed", 0L), sb = b->value("seed", 0L);
      if (sa != sb) return sa < sb;
      return (*a)["world"].get<std::string>() < (*b)["world"].get<std::string>();
    });
  }
  // Planners in the experiment's order, each with its resolved parameters.
  std::vector<std::pair<std::string, nlohmann::json>> planners;
  if (s.contains("planners") && s["planners"].is_array())
    for (const auto& p : s["planners"])
      if (p.is_object() && p.contains("name") && by_planner.count(p["name"].get<std::string>()))
        planners.push_back({p["name"].get<std::string>(), p});
  for (const auto& [name, v] : by_planner) {
    (void)v;
    if (std::none_of(planners.begin(), planners.end(),
                     [&](const auto& p) { return p.first == name; }))
      planners.push_back({name, nlohmann::json{{"name", name}}});
  }
  double total = 0, time_limit = 0;
  size_t runs = 0;
  long first_seed = -1;
  for (const auto& [name, v] : by_planner) {
    (void)name;
    runs = std::max(runs, v.size());
    for (const auto* t : v) {
      if (t->contains("planning_time_s") && (*t)["planning_time_s"].is_number())
        total += (*t)["planning_time_s"].get<double>();
      const long seed = t->value("seed", 0L);
      if (first_seed < 0 || seed < first_seed) first_seed = seed;
    }
  }
  for (const auto& [name, p] : planners) {
    (void)name;
    if (p.contains("params") && p["params"].contains("time_limit_s") &&
        p["params"]["time_limit_s"].is_number())
      time_limit = std::max(time_limit, p["params"]["time_limit_s"].get<double>());
  }
  std::ostringstream o;
  o << "rmpbench version " << noSpaces(build.value("version", "unknown")) << "\n";
  o << "Experiment " << noSpaces(resolved.value("name", std::string("experiment"))) << "-o"
    << obstacles << "\n";
  const nlohmann::json map = resolved.value("map", nlohmann::json::object());
  o << (map.contains("voxel_size") ? 2 : 1) << " experiment properties\n";
  o << "obstacles INTEGER = " << obstacles << "\n";
  if (map.contains("voxel_size")) o << "voxel_size REAL = " << num(map["voxel_size"]) << "\n";
  o << "Running on " << noSpaces(build.value("host", "unknown")) << "\n";
  o << "Starting at " << build.value("date", "unknown") << "\n";
  // Setup: what the worlds and the simulation were (JSON, one key per line).
  nlohmann::json setup = {
      {"generator",
       world.is_object() ? world.value("generator", nlohmann::json()) : nlohmann::json()},
      {"map", map},
      {"sim", resolved.value("sim", nlohmann::json())},
      {"checker", resolved.value("checker", nlohmann::json())},
      {"experiment_hash", s.value("experiment_hash", std::string())},
      {"worlds", "one run = one world: " + std::to_string(runs) + " worlds (seeds) at " +
                     std::to_string(obstacles) + " obstacles"}};
  o << "<<<|\n" << setup.dump(1) << "\n|>>>\n";
  o << std::max(0L, first_seed) << " is the random seed\n";
  o << num(time_limit) << " seconds per run\n";
  o << "0 MB per run\n";
  o << runs << " runs per planner\n";
  o << num(total) << " seconds spent to collect the data\n";
  o << "1 enum types\n";
  o << "outcome";
  for (const auto& e : kOutcomes) o << "|" << e;
  o << "\n";
  o << planners.size() << " planners\n";
  const std::vector<Column> cols = columns();
  for (const auto& [name, p] : planners) {
    o << name << "\n";
    std::vector<std::string> props;
    if (p.contains("type")) props.push_back("type = " + paramText(p["type"]));
    if (p.contains("params") && p["params"].is_object())
      for (const auto& [k, v] : p["params"].items()) props.push_back(k + " = " + paramText(v));
    o << props.size() << " common properties\n";
    for (const auto& line : props) o << line << "\n";
    o << cols.size() << " properties for each run\n";
    for (const auto& c : cols) o << c.name << "\n";
    const auto& trials = by_planner[name];
    o << trials.size() << " runs\n";
    for (const auto* t : trials) {
      for (const auto& c : cols) o << c.value(*t) << "; ";
      o << "\n";
    }
    o << ".\n";
  }
  return o.str();
}

std::string omplLogPath(const std::string& path, int obstacles, bool several) {
  if (!several) return path;
  const std::filesystem::path p(path);
  return (p.parent_path() /
          (p.stem().string() + "-o" + std::to_string(obstacles) + p.extension().string()))
      .string();
}

std::vector<std::string> writeOmplLogs(const RunData& run, const std::string& path) {
  const std::vector<int> counts = obstacleCounts(run);
  if (counts.empty()) throw InputError(run.path + ": no trials to export");
  std::vector<std::string> files;
  for (int n : counts) {
    files.push_back(omplLogPath(path, n, counts.size() > 1));
    writeFileAtomic(files.back(), omplLog(run, n));
  }
  return files;
}

}  // namespace rmpbench
