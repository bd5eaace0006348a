// The trials of a run as one CSV table, gzip-compressed (export.h; columns in docs/formats.md).
#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "rmpbench/core/atomic_file.h"
#include "rmpbench/core/error.h"
#include "rmpbench/regress/export.h"

namespace rmpbench {

namespace {

const char* const kColumns[] = {"planner",
                                "type",
                                "world",
                                "obstacles",
                                "seed",
                                "outcome",
                                "success",
                                "planner_outcome",
                                "steps",
                                "smoothness",
                                "path_length_m",
                                "straight_line_m",
                                "min_clearance_m",
                                "final_goal_distance_m",
                                "planning_time_s",
                                "time_per_step_s",
                                "sim_time_s",
                                "checker",
                                "device",
                                "error",
                                "experiment_hash"};

std::string quote(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string cell(const nlohmann::json& v) {
  if (v.is_null()) return "";
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  if (v.is_string()) return quote(v.get<std::string>());
  if (v.is_number_integer()) return std::to_string(v.get<long long>());
  if (v.is_number()) {
    const double d = v.get<double>();
    if (std::isnan(d)) return "nan";
    if (std::isinf(d)) return d > 0 ? "inf" : "-inf";
    return v.dump();  // shortest text that reads back as the same double
  }
  return quote(v.dump());  // an array or object: its JSON text
}

/// stats.<key> for scalar stats, stats.timers.<name> for each timer.
void flatStats(const nlohmann::json& t, std::map<std::string, nlohmann::json>& out) {
  if (!t.contains("stats") || !t["stats"].is_object()) return;
  for (const auto& [k, v] : t["stats"].items()) {
    if (k == "timers" && v.is_object()) {
      for (const auto& [name, x] : v.items()) out["stats.timers." + name] = x;
    } else {
      out["stats." + k] = v;
    }
  }
}

}  // namespace

std::string trialsCsv(const RunData& run) {
  // Rows in the experiment's planner order, then point, obstacles, seed, world: independent of the
  // order in which threads finished.
  std::vector<std::string> order;
  if (run.summary.contains("planner_order") && run.summary["planner_order"].is_array())
    for (const auto& p : run.summary["planner_order"])
      if (p.is_string()) order.push_back(p);
  auto rank = [&](const std::string& p) {
    return static_cast<size_t>(std::find(order.begin(), order.end(), p) - order.begin());
  };
  std::vector<const nlohmann::json*> rows;
  for (const auto& t : run.trials) rows.push_back(&t);
  auto pointOf = [](const nlohmann::json& t) {
    return t.contains("point") ? t["point"] : nlohmann::json();
  };
  bool points = false;  // a sweep: a `point` column after `obstacles`
  for (const auto& t : run.trials) points = points || t.contains("point");
  std::sort(rows.begin(), rows.end(), [&](const nlohmann::json* a, const nlohmann::json* b) {
    const std::string pa = (*a)["planner"], pb = (*b)["planner"];
    if (rank(pa) != rank(pb)) return rank(pa) < rank(pb);
    if (pa != pb) return pa < pb;
    const nlohmann::json qa = pointOf(*a), qb = pointOf(*b);
    if (qa != qb) return qa < qb;
    const int oa = (*a)["obstacles"], ob = (*b)["obstacles"];
    if (oa != ob) return oa < ob;
    const long sa = a->value("seed", 0L), sb = b->value("seed", 0L);
    if (sa != sb) return sa < sb;
    return (*a)["world"].get<std::string>() < (*b)["world"].get<std::string>();
  });
  std::set<std::string> stat_cols;
  std::vector<std::map<std::string, nlohmann::json>> stats(rows.size());
  for (size_t i = 0; i < rows.size(); ++i) {
    flatStats(*rows[i], stats[i]);
    for (const auto& [k, v] : stats[i]) {
      (void)v;
      stat_cols.insert(k);
    }
  }
  std::string out;
  for (const char* c : kColumns) {
    out += std::string(out.empty() ? "" : ",") + c;
    if (points && std::string(c) == "obstacles") out += ",point";
  }
  for (const auto& c : stat_cols) out += "," + quote(c);
  out += "\n";
  for (size_t i = 0; i < rows.size(); ++i) {
    const nlohmann::json& t = *rows[i];
    bool first = true;
    for (const char* c : kColumns) {
      out += (first ? "" : ",") + cell(t.contains(c) ? t[c] : nlohmann::json());
      first = false;
      if (points && std::string(c) == "obstacles") out += "," + cell(pointOf(t));
    }
    for (const auto& c : stat_cols) {
      const auto it = stats[i].find(c);
      out += "," + (it == stats[i].end() ? std::string() : cell(it->second));
    }
    out += "\n";
  }
  return out;
}

void writeTrialsCsv(const RunData& run, const std::string& path) {
  const std::string csv = trialsCsv(run);
  const bool gz = path.size() >= 3 && path.compare(path.size() - 3, 3, ".gz") == 0;
  writeFileAtomic(path, gz ? gzipCompress(csv) : csv);
}

}  // namespace rmpbench
