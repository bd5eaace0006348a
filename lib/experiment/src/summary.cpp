#include <algorithm>
#include <cstdio>
#include <cstring>
#include <map>
#include <sstream>
#include <tuple>

#include "rmpbench/core/text_table.h"
#include "rmpbench/experiment/runner.h"
#include "rmpbench/experiment/stats.h"

namespace rmpbench {

namespace {
nlohmann::json quantiles(const std::vector<double>& v) {
  if (v.empty()) return {{"median", nullptr}, {"p10", nullptr}, {"p90", nullptr}, {"n", 0}};
  return {{"median", percentile(v, 0.5)},
          {"p10", percentile(v, 0.1)},
          {"p90", percentile(v, 0.9)},
          {"n", v.size()}};
}
}  // namespace

nlohmann::json summarizeTrials(const std::vector<nlohmann::json>& trials) {
  struct Cell {
    int n = 0, ok = 0, stuck = 0, batched = 0;
    std::map<std::string, int> outcomes;
    std::vector<double> smooth_ok, time_all, time_ok, length_ok, step_time, amortized;
    std::map<std::string, std::vector<double>> timers;  // stats.timers.<name>, seconds
  };
  // Cells per planner x sweep point (null outside sweeps; JSON order: numbers numerically) x
  // obstacle count.
  std::map<std::tuple<std::string, nlohmann::json, int>, Cell> cells;
  for (const auto& t : trials) {
    Cell& c = cells[{t["planner"].get<std::string>(), t.value("point", nlohmann::json()),
                     t["obstacles"].get<int>()}];
    ++c.n;
    const bool ok = t["success"].get<bool>();
    c.ok += ok ? 1 : 0;
    ++c.outcomes[t["outcome"].get<std::string>()];
    if (t["outcome"] == "error") continue;  // counted (a failed trial), but has no figures
    c.time_all.push_back(t["planning_time_s"].get<double>());
    c.step_time.push_back(t["time_per_step_s"].get<double>());
    c.stuck += t.value("stuck", false) ? 1 : 0;
    // Batch-amortized time: the wall time of the batch the trial ran in over its size (GPU
    // batches, stats.batch_time_s / stats.batch_trials); a trial run alone is its own batch.
    const auto st = t.find("stats");
    if (st != t.end() && st->is_object() && st->contains("batch_time_s") &&
        st->contains("batch_trials") && (*st)["batch_trials"].get<double>() > 0) {
      c.amortized.push_back((*st)["batch_time_s"].get<double>() /
                            (*st)["batch_trials"].get<double>());
      ++c.batched;
    } else {
      c.amortized.push_back(t["planning_time_s"].get<double>());
    }
    if (ok) {
      c.smooth_ok.push_back(t["smoothness"].get<double>());
      c.time_ok.push_back(t["planning_time_s"].get<double>());
      c.length_ok.push_back(t["path_length_m"].get<double>());
    }
    const auto stats = t.find("stats");
    if (stats != t.end() && stats->is_object() && stats->contains("timers") &&
        (*stats)["timers"].is_object())
      for (const auto& [name, v] : (*stats)["timers"].items())
        if (v.is_number()) c.timers[name].push_back(v.get<double>());
  }
  nlohmann::json out;
  out["cells"] = nlohmann::json::array();
  for (const auto& [key, c] : cells) {
    const auto ci = wilson95(c.ok, c.n);
    nlohmann::json timers = nlohmann::json::object();
    for (const auto& [name, v] : c.timers) timers[name] = quantiles(v);
    double amortized_sum = 0;
    for (double a : c.amortized) amortized_sum += a;
    const nlohmann::json throughput =
        amortized_sum > 0 ? nlohmann::json(c.amortized.size() / amortized_sum) : nlohmann::json();
    out["cells"].push_back({{"planner", std::get<0>(key)},
                            {"obstacles", std::get<2>(key)},
                            {"trials", c.n},
                            {"successes", c.ok},
                            {"success_rate", c.n ? static_cast<double>(c.ok) / c.n : 0.0},
                            {"ci95", {ci.first, ci.second}},
                            {"outcomes", c.outcomes},
                            {"smoothness", quantiles(c.smooth_ok)},
                            {"planning_time_s", quantiles(c.time_all)},
                            {"planning_time_success_s", quantiles(c.time_ok)},
                            {"latency_s", quantiles(c.time_all)},
                            {"amortized_time_s", quantiles(c.amortized)},
                            {"throughput_trials_per_s", throughput},
                            {"batched_trials", c.batched},
                            {"stuck_labelled", c.stuck},
                            {"time_per_step_s", quantiles(c.step_time)},
                            {"path_length_m", quantiles(c.length_ok)},
                            {"timers_s", timers}});
    if (!std::get<1>(key).is_null()) out["cells"].back()["point"] = std::get<1>(key);
  }
  out["trials"] = trials.size();
  return out;
}

std::string formatSummaryTable(const nlohmann::json& summary) {
  std::vector<std::string> order;
  if (summary.contains("planner_order"))
    order = summary["planner_order"].get<std::vector<std::string>>();
  auto rank = [&](const std::string& name) {
    auto it = std::find(order.begin(), order.end(), name);
    return it == order.end() ? order.size() : static_cast<size_t>(it - order.begin());
  };
  std::vector<nlohmann::json> cells(summary["cells"].begin(), summary["cells"].end());
  std::stable_sort(cells.begin(), cells.end(), [&](const auto& a, const auto& b) {
    const auto ra = rank(a["planner"]), rb = rank(b["planner"]);
    if (ra != rb) return ra < rb;
    if (a["planner"] != b["planner"]) return a["planner"] < b["planner"];
    const nlohmann::json pa = a.value("point", nlohmann::json()),
                         pb = b.value("point", nlohmann::json());
    if (pa != pb) return pa < pb;
    return a["obstacles"] < b["obstacles"];
  });
  // Sweeps: a last column with the cell's point ("rmp-ray.eta_rep=44 map.voxel_size=0.1").
  bool points = false;
  for (const auto& c : cells) points = points || c.contains("point");
  auto pointText = [](const nlohmann::json& c) {
    std::string s;
    if (c.contains("point"))
      for (const auto& [k, v] : c["point"].items())
        s += (s.empty() ? "" : " ") + k + "=" + (v.is_string() ? v.get<std::string>() : v.dump());
    return s.empty() ? std::string("-") : s;
  };
  // Medians, rounded (%.*f rounds to nearest); "-" where a cell has no value.
  auto fixed = [](const nlohmann::json& v, double scale, int digits) {
    if (!v.is_number()) return std::string("-");
    char b[64];
    std::snprintf(b, sizeof(b), "%.*f", digits, scale * v.get<double>());
    return std::string(b);
  };
  // Columns (docs/formats.md "The run table"), aligned by display width (text_table.h): a long
  // planner name or one with a multi-byte character (rmp-8²) once shifted the rest of its row.
  std::vector<std::vector<std::string>> rows = {
      {"planner", "obst", "trials", "success", "ci95", "outcomes (col/stuck/time/none/err)",
       "stuck", "median smooth", "median lat_ms (all)", "1/mean time"}};
  if (points) rows[0].push_back("point");
  const std::vector<bool> left = {true,  false, false, false, false, true,
                                  false, false, false, false, true};
  for (const auto& c : cells) {
    auto count = [&](const char* k) {
      return c["outcomes"].contains(k) ? c["outcomes"][k].get<int>() : 0;
    };
    const nlohmann::json none;
    const auto& sm = c["smoothness"]["median"];
    const auto& lat = c.contains("latency_s") ? c["latency_s"]["median"] : none;
    const auto& tput = c.contains("throughput_trials_per_s") ? c["throughput_trials_per_s"] : none;
    char outcomes[64], rate[32], ci[48];
    std::snprintf(outcomes, sizeof(outcomes), "%d/%d/%d/%d/%d", count("collision"), count("stuck"),
                  count("timeout"), count("no_solution"), count("error"));
    std::snprintf(rate, sizeof(rate), "%.1f%%", 100 * c["success_rate"].get<double>());
    std::snprintf(ci, sizeof(ci), "[%5.1f,%5.1f]%%", 100 * c["ci95"][0].get<double>(),
                  100 * c["ci95"][1].get<double>());
    rows.push_back({c["planner"].get<std::string>(), std::to_string(c["obstacles"].get<int>()),
                    std::to_string(c["trials"].get<int>()), rate, ci, outcomes,
                    std::to_string(c.value("stuck_labelled", 0)), fixed(sm, 1, 4),
                    fixed(lat, 1e3, 3), fixed(tput, 1, 1)});
    if (points) rows.back().push_back(pointText(c));
  }
  const std::vector<size_t> widths = columnWidths(rows);
  std::ostringstream ss;
  for (const auto& row : rows) {
    std::string line;
    for (size_t i = 0; i < row.size(); ++i)
      line +=
          (i ? " " : "") + (left[i] ? padded(row[i], widths[i]) : paddedLeft(row[i], widths[i]));
    while (!line.empty() && line.back() == ' ') line.pop_back();
    ss << line << "\n";
  }
  return ss.str();
}

}  // namespace rmpbench
