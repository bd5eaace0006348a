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
#include "rmpbench/core/counted.h"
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

std::string omplPlannerName(const std::string& planner, const nlohmann::json& point) {
  if (!point.is_object() || point.empty()) return planner;
  const std::string own = planner + ".";
  std::string s;
  for (const auto& [k, v] : point.items())
    s += (s.empty() ? "" : ",") + (k.rfind(own, 0) == 0 ? k.substr(own.size()) : k) + "=" +
         paramText(v);
  return planner + "[" + s + "]";
}

std::string omplLog(const RunData& run, int obstacles) {
  const nlohmann::json& s = run.summary;
  const nlohmann::json build = s.value("build", nlohmann::json::object());
  const nlohmann::json resolved = s.value("resolved", nlohmann::json::object());
  const nlohmann::json world = resolved.value("world", nlohmann::json::object());
  // Trials of this obstacle count per planner and sweep point (null outside sweeps), by seed
  // then world id: each point of a sweep is a planner configuration of its own.
  using Config = std::pair<std::string, nlohmann::json>;
  std::map<Config, std::vector<const nlohmann::json*>> by_config;
  bool voxel_swept = false;
  for (const auto& t : run.trials)
    if (t["obstacles"].get<int>() == obstacles) {
      const nlohmann::json point = t.contains("point") ? t["point"] : nlohmann::json();
      voxel_swept = voxel_swept || (point.is_object() && point.contains("map.voxel_size"));
      by_config[{t["planner"].get<std::string>(), point}].push_back(&t);
    }
  for (auto& [config, v] : by_config) {
    (void)config;
    std::sort(v.begin(), v.end(), [](const nlohmann::json* a, const nlohmann::json* b) {
      const long sa = a->value("seed", 0L), sb = b->value("seed", 0L);
      if (sa != sb) return sa < sb;
      return (*a)["world"].get<std::string>() < (*b)["world"].get<std::string>();
    });
  }
  // Planners in the experiment's order (then by name), points in JSON order; each with its
  // resolved parameters, the point's own values on top and its map/sim values after them.
  std::vector<std::string> order;
  std::map<std::string, nlohmann::json> declared;
  if (s.contains("planners") && s["planners"].is_array())
    for (const auto& p : s["planners"])
      if (p.is_object() && p.contains("name") && p["name"].is_string()) {
        order.push_back(p["name"].get<std::string>());
        declared[order.back()] = p;
      }
  auto rank = [&](const std::string& p) {
    return static_cast<size_t>(std::find(order.begin(), order.end(), p) - order.begin());
  };
  std::vector<Config> configs;
  for (const auto& [config, v] : by_config) {
    (void)v;
    configs.push_back(config);
  }
  std::stable_sort(configs.begin(), configs.end(), [&](const Config& a, const Config& b) {
    if (rank(a.first) != rank(b.first)) return rank(a.first) < rank(b.first);
    return a < b;
  });
  struct Planner {
    std::string name;
    nlohmann::json type, params, extra;  // extra: the point's map/sim keys
    const std::vector<const nlohmann::json*>* trials;
  };
  std::vector<Planner> planners;
  for (const auto& config : configs) {
    const auto d = declared.find(config.first);
    Planner pl{omplPlannerName(config.first, config.second), nlohmann::json(),
               nlohmann::json::object(), nlohmann::json::object(), &by_config[config]};
    if (d != declared.end()) {
      if (d->second.contains("type")) pl.type = d->second["type"];
      if (d->second.contains("params") && d->second["params"].is_object())
        pl.params = d->second["params"];
    }
    if (config.second.is_object())
      for (const auto& [k, v] : config.second.items()) {
        const std::string own = config.first + ".";
        if (k.rfind(own, 0) == 0)
          pl.params[k.substr(own.size())] = v;
        else
          pl.extra[k] = v;
      }
    planners.push_back(std::move(pl));
  }
  double total = 0, time_limit = 0;
  size_t runs = 0;
  long first_seed = -1;
  for (const auto& [config, v] : by_config) {
    (void)config;
    runs = std::max(runs, v.size());
    for (const auto* t : v) {
      if (t->contains("planning_time_s") && (*t)["planning_time_s"].is_number())
        total += (*t)["planning_time_s"].get<double>();
      const long seed = t->value("seed", 0L);
      if (first_seed < 0 || seed < first_seed) first_seed = seed;
    }
  }
  for (const auto& p : planners)
    if (p.params.contains("time_limit_s") && p.params["time_limit_s"].is_number())
      time_limit = std::max(time_limit, p.params["time_limit_s"].get<double>());
  std::ostringstream o;
  o << "rmpbench version " << noSpaces(build.value("version", "unknown")) << "\n";
  o << "Experiment " << noSpaces(resolved.value("name", std::string("experiment"))) << "-o"
    << obstacles << "\n";
  const nlohmann::json map = resolved.value("map", nlohmann::json::object());
  // A swept voxel size is a property of each planner configuration instead.
  const bool voxel = map.contains("voxel_size") && !voxel_swept;
  o << (voxel ? 2 : 1) << " experiment properties\n";
  o << "obstacles INTEGER = " << obstacles << "\n";
  if (voxel) o << "voxel_size REAL = " << num(map["voxel_size"]) << "\n";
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
      {"worlds", "one run = one world: " + counted(runs, "world") + " (seeds) at " +
                     counted(obstacles, "obstacle")}};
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
  for (const auto& p : planners) {
    o << p.name << "\n";
    std::vector<std::string> props;
    if (!p.type.is_null()) props.push_back("type = " + paramText(p.type));
    for (const auto& [k, v] : p.params.items()) props.push_back(k + " = " + paramText(v));
    for (const auto& [k, v] : p.extra.items()) props.push_back(k + " = " + paramText(v));
    o << props.size() << " common properties\n";
    for (const auto& line : props) o << line << "\n";
    o << cols.size() << " properties for each run\n";
    for (const auto& c : cols) o << c.name << "\n";
    const auto& trials = *p.trials;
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
