// rmpbench compare (compare.h): cells matched by planner, sweep point and obstacle count, three
// tests each, one Holm family, a verdict per test.
#include "rmpbench/regress/compare.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <tuple>

#include "rmpbench/core/counted.h"
#include "rmpbench/core/error.h"
#include "rmpbench/experiment/stats.h"
#include "rmpbench/regress/hypothesis.h"

namespace rmpbench {

namespace {

/// planner, sweep point (null outside sweeps), obstacles.
using Key = std::tuple<std::string, nlohmann::json, int>;

nlohmann::json pointOf(const nlohmann::json& j) {
  const auto it = j.find("point");
  return it == j.end() ? nlohmann::json() : *it;
}

nlohmann::json keyJson(const Key& k) {
  nlohmann::json j = {{"planner", std::get<0>(k)}, {"obstacles", std::get<2>(k)}};
  if (!std::get<1>(k).is_null()) j["point"] = std::get<1>(k);
  return j;
}

std::string shortDump(const nlohmann::json& j) {
  std::string s = j.dump();
  return s.size() > 50 ? s.substr(0, 47) + "..." : s;
}

void diff(const nlohmann::json& a, const nlohmann::json& b, const std::string& path,
          std::vector<std::string>& out, size_t limit) {
  if (out.size() >= limit || a == b) return;
  auto sub = [&](const std::string& k) { return path.empty() ? k : path + "." + k; };
  if (a.is_object() && b.is_object()) {
    for (const auto& [k, v] : a.items()) {
      if (out.size() >= limit) return;
      if (!b.contains(k))
        out.push_back(sub(k) + ": only in base");
      else
        diff(v, b[k], sub(k), out, limit);
    }
    for (const auto& [k, v] : b.items()) {
      (void)v;
      if (!a.contains(k) && out.size() < limit) out.push_back(sub(k) + ": only in out");
    }
    return;
  }
  if (a.is_array() && b.is_array() && a.size() == b.size()) {
    for (size_t i = 0; i < a.size() && out.size() < limit; ++i)
      diff(a[i], b[i], path + "[" + std::to_string(i) + "]", out, limit);
    return;
  }
  if (a.is_array() && b.is_array()) {
    out.push_back(path + ": " + std::to_string(a.size()) + " entries in base, " +
                  std::to_string(b.size()) + " in out");
    return;
  }
  out.push_back(path + ": base " + shortDump(a) + ", out " + shortDump(b));
}

struct Values {
  std::vector<double> smooth, time;  // successful trials' smoothness; non-error trials' time
};

std::map<Key, Values> perTrialValues(const RunData& run) {
  std::map<Key, Values> out;
  for (const auto& t : run.trials) {
    Values& v = out[{t["planner"].get<std::string>(), pointOf(t), t["obstacles"].get<int>()}];
    if (t["outcome"] == "error") continue;
    if (t.contains("planning_time_s") && t["planning_time_s"].is_number())
      v.time.push_back(t["planning_time_s"].get<double>());
    if (t.value("success", false) && t.contains("smoothness") && t["smoothness"].is_number())
      v.smooth.push_back(t["smoothness"].get<double>());
  }
  return out;
}

nlohmann::json summaryMedian(const nlohmann::json& cell, const char* key) {
  if (!cell.contains(key) || !cell[key].is_object()) return nullptr;
  const auto& q = cell[key];
  return {{"median", q.value("median", nlohmann::json())}, {"n", q.value("n", 0)}};
}

nlohmann::json sampleMedian(const std::vector<double>& v) {
  return {{"median", v.empty() ? nlohmann::json() : nlohmann::json(percentile(v, 0.5))},
          {"n", v.size()}};
}

nlohmann::json difference(const nlohmann::json& a, const nlohmann::json& b) {
  if (!a.is_object() || !b.is_object() || !a["median"].is_number() || !b["median"].is_number())
    return nullptr;
  return b["median"].get<double>() - a["median"].get<double>();
}

/// One test awaiting the Holm step: where its verdict goes.
struct Pending {
  nlohmann::json* test;
  double p_worse, p_better;
};

const char* kSuccessTest =
    "Fisher's exact test on the 2x2 table of successes and failures, one-sided for each "
    "direction (p_worse: OUT's success rate lower)";
const char* kRankTest =
    "Mann-Whitney U rank test on the per-trial values (exact permutation distribution without "
    "ties and with a sample of <= 8, else the normal approximation with tie and continuity "
    "correction), one-sided for each direction";

}  // namespace

std::vector<std::string> resolvedDifferences(const nlohmann::json& base, const nlohmann::json& out,
                                             size_t limit) {
  std::vector<std::string> d;
  diff(base, out, "", d, limit);
  return d;
}

nlohmann::json compareRuns(const RunData& base, const RunData& out, const CompareOptions& opt) {
  if (!(opt.alpha > 0 && opt.alpha < 1)) throw UsageError("--alpha: must be in (0, 1)");
  for (const auto& g : opt.gate)
    if (g != "success" && g != "smoothness" && g != "time")
      throw UsageError("--gate: unknown metric '" + g + "' (success, smoothness, time)");
  nlohmann::json report;
  report["format_version"] = 1;
  auto side = [](const RunData& r) {
    const auto& s = r.summary;
    nlohmann::json j = {{"path", r.path},
                        {"experiment_hash", s["experiment_hash"]},
                        {"per_trial_values", r.has_trials},
                        {"trials", s.value("trials", 0)}};
    if (s.contains("build") && s["build"].is_object()) {
      j["version"] = s["build"].value("version", "");
      j["device"] = s["build"].value("device", "");
    }
    if (s.contains("resolved") && s["resolved"].contains("name"))
      j["experiment"] = s["resolved"]["name"];
    return j;
  };
  report["base"] = side(base);
  report["out"] = side(out);
  nlohmann::json warnings = nlohmann::json::array();
  const bool same = base.summary["experiment_hash"] == out.summary["experiment_hash"];
  report["same_experiment"] = same;
  report["differences"] = nlohmann::json::array();
  if (!same) {
    const auto d = resolvedDifferences(base.summary["resolved"], out.summary["resolved"]);
    report["differences"] = d;
    std::string msg;
    for (const auto& s : d) msg += (msg.empty() ? "" : "; ") + s;
    if (msg.empty()) msg = "experiment hashes differ";
    if (!opt.allow_different)
      throw InputError("BASE " + base.path + " and OUT " + out.path +
                       " are runs of different experiments (" + msg +
                       "); pass --allow-different to compare them anyway");
    warnings.push_back("different experiments: " + msg);
  }
  if (report["base"].value("device", "") != report["out"].value("device", ""))
    warnings.push_back("runs on different devices (base " + report["base"].value("device", "?") +
                       ", out " + report["out"].value("device", "?") +
                       "): planning times are not comparable");
  // What OUT leaves out of BASE: an incomplete OUT or BASE cells missing from OUT fail the
  // comparison unless allowed (a run that died early must not pass a gate); BASE incomplete is a
  // warning.
  nlohmann::json coverage = nlohmann::json::array();
  for (const auto* r : {&base, &out})
    if (!r->summary.value("complete", true)) {
      const std::string what = "incomplete run (" +
                               std::to_string(r->summary.value("trials_saved", 0)) + " of " +
                               counted(r->summary.value("trials_total", 0), "trial") + ")";
      if (r == &out && !opt.allow_incomplete)
        coverage.push_back("OUT " + r->path + ": " + what);
      else
        warnings.push_back(r->path + ": " + what);
    }

  std::map<Key, const nlohmann::json*> bcells, ocells;
  // Cells are matched by planner, sweep point (absent outside sweeps) and obstacle count; a
  // summary with two cells of one key is refused rather than compared wrongly.
  for (const auto& [run, cells] : {std::pair{&base, &bcells}, std::pair{&out, &ocells}})
    for (const auto& c : run->summary["cells"])
      if (!cells->emplace(Key{c["planner"], pointOf(c), c["obstacles"]}, &c).second)
        throw InputError(run->path + ": several cells for planner '" +
                         c["planner"].get<std::string>() + "' at " +
                         std::to_string(c["obstacles"].get<int>()) + " obstacles" +
                         (c.contains("point") ? " and point " + c["point"].dump() : "") +
                         " (compare matches cells by planner, sweep point and obstacle count)");
  const auto bvals = perTrialValues(base), ovals = perTrialValues(out);
  const bool ranks = base.has_trials && out.has_trials;

  // Cells in the planner order of OUT's experiment, then obstacles.
  std::vector<std::string> order;
  if (out.summary.contains("planner_order") && out.summary["planner_order"].is_array())
    for (const auto& p : out.summary["planner_order"])
      if (p.is_string()) order.push_back(p);
  auto rank = [&](const std::string& p) {
    const auto it = std::find(order.begin(), order.end(), p);
    return static_cast<size_t>(it - order.begin());
  };
  std::vector<Key> keys;
  nlohmann::json only_base = nlohmann::json::array(), only_out = nlohmann::json::array();
  for (const auto& [k, c] : ocells) {
    (void)c;
    if (bcells.count(k))
      keys.push_back(k);
    else
      only_out.push_back(keyJson(k));
  }
  for (const auto& [k, c] : bcells) {
    (void)c;
    if (!ocells.count(k)) only_base.push_back(keyJson(k));
  }
  if (keys.empty())
    throw InputError("BASE and OUT have no planner × point × obstacle cell in common");
  // Planner order, then planner name, point (JSON order: numbers numerically), obstacles.
  std::stable_sort(keys.begin(), keys.end(), [&](const Key& a, const Key& b) {
    const size_t ra = rank(std::get<0>(a)), rb = rank(std::get<0>(b));
    if (ra != rb) return ra < rb;
    return a < b;
  });
  if (!only_base.empty()) {
    const std::string what = counted(only_base.size(), "cell") + " only in BASE (not compared)";
    if (opt.allow_incomplete)
      warnings.push_back(what);
    else
      coverage.push_back(counted(only_base.size(), "cell") +
                         " of BASE missing from OUT (listed in only_in_base)");
  }
  if (!only_out.empty())
    warnings.push_back(counted(only_out.size(), "cell") + " only in OUT (not compared)");

  nlohmann::json cells = nlohmann::json::array();
  for (const Key& k : keys) {
    const nlohmann::json &bc = *bcells[k], &oc = *ocells[k];
    nlohmann::json cell = keyJson(k);
    const long b_n = bc["trials"], b_k = bc["successes"], o_n = oc["trials"], o_k = oc["successes"];
    auto rate = [](long kk, long n) {
      const auto ci = wilson95(static_cast<int>(kk), static_cast<int>(n));
      return nlohmann::json{{"trials", n},
                            {"successes", kk},
                            {"rate", n ? static_cast<double>(kk) / n : 0.0},
                            {"ci95", {ci.first, ci.second}}};
    };
    nlohmann::json s = {{"base", rate(b_k, b_n)}, {"out", rate(o_k, o_n)}};
    s["difference"] = s["out"]["rate"].get<double>() - s["base"]["rate"].get<double>();
    if (b_n > 0 && o_n > 0) {
      // Rows: OUT, BASE; columns: successes, failures. less = OUT's share lower.
      const FisherResult f = fisherExact(o_k, o_n - o_k, b_k, b_n - b_k);
      s["p_worse"] = f.less;
      s["p_better"] = f.greater;
      s["p_two_sided"] = f.two_sided;
    }
    cell["success"] = s;
    auto rankMetric = [&](const char* summary_key, const std::vector<double>* bv,
                          const std::vector<double>* ov, bool higher_is_worse) {
      nlohmann::json m;
      if (ranks) {
        m["base"] = sampleMedian(*bv);
        m["out"] = sampleMedian(*ov);
      } else {
        m["base"] = summaryMedian(bc, summary_key);
        m["out"] = summaryMedian(oc, summary_key);
      }
      m["difference"] = difference(m["base"], m["out"]);
      if (ranks && !bv->empty() && !ov->empty()) {
        const MannWhitneyResult r = mannWhitneyU(*ov, *bv);
        m["u"] = r.u;
        m["exact"] = r.exact;
        m["p_worse"] = higher_is_worse ? r.greater : r.less;
        m["p_better"] = higher_is_worse ? r.less : r.greater;
        m["p_two_sided"] = r.two_sided;
      }
      return m;
    };
    static const std::vector<double> kEmpty;
    const auto bi = bvals.find(k), oi = ovals.find(k);
    const Values* bvv = bi == bvals.end() ? nullptr : &bi->second;
    const Values* ovv = oi == ovals.end() ? nullptr : &oi->second;
    cell["smoothness"] = rankMetric("smoothness", bvv ? &bvv->smooth : &kEmpty,
                                    ovv ? &ovv->smooth : &kEmpty, /*higher_is_worse=*/false);
    cell["planning_time_s"] = rankMetric("planning_time_s", bvv ? &bvv->time : &kEmpty,
                                         ovv ? &ovv->time : &kEmpty, /*higher_is_worse=*/true);
    cells.push_back(cell);
  }

  // One Holm family over every test performed (all metrics, all cells), for each direction.
  const std::pair<const char*, const char*> metrics[] = {
      {"success", "success"}, {"smoothness", "smoothness"}, {"planning_time_s", "time"}};
  std::vector<Pending> pending;
  for (auto& cell : cells)
    for (const auto& [key, gate_name] : metrics) {
      (void)gate_name;
      nlohmann::json& t = cell[key];
      if (t.contains("p_worse")) pending.push_back({&t, t["p_worse"], t["p_better"]});
    }
  std::vector<double> pw, pb;
  for (const auto& p : pending) {
    pw.push_back(p.p_worse);
    pb.push_back(p.p_better);
  }
  const auto hw = holmAdjust(pw), hb = holmAdjust(pb);
  for (size_t i = 0; i < pending.size(); ++i) {
    (*pending[i].test)["p_worse_holm"] = hw[i];
    (*pending[i].test)["p_better_holm"] = hb[i];
  }
  size_t regressions = 0, worse = 0, better = 0;
  for (auto& cell : cells)
    for (const auto& [key, gate_name] : metrics) {
      nlohmann::json& t = cell[key];
      const bool gated = opt.gate.count(gate_name) > 0;
      t["gated"] = gated;
      if (!t.contains("p_worse_holm")) {
        t["verdict"] = "untested";
        continue;
      }
      if (t["p_worse_holm"].get<double>() < opt.alpha) {
        t["verdict"] = "worse";
        ++worse;
        regressions += gated ? 1 : 0;
      } else if (t["p_better_holm"].get<double>() < opt.alpha) {
        t["verdict"] = "better";
        ++better;
      } else {
        t["verdict"] = "same";
      }
    }
  if (!ranks)
    warnings.push_back("per-trial values missing in " +
                       std::string(base.has_trials  ? "OUT"
                                   : out.has_trials ? "BASE"
                                                    : "BASE and OUT") +
                       ": smoothness and planning time show the summaries' medians, untested");

  report["alpha"] = opt.alpha;
  report["correction"] = "holm";
  report["family_size"] = pending.size();
  report["gate"] = opt.gate;
  report["tests"] = {
      {"success", kSuccessTest},
      {"smoothness", std::string(kRankTest) + " (successful trials; p_worse: OUT's values lower)"},
      {"planning_time_s",
       std::string(kRankTest) + " (non-error trials; p_worse: OUT's values higher)"},
      {"correction",
       "Holm step-down over every test of this comparison (all metrics and "
       "cells), separately for each direction; a test is worse or better when "
       "its adjusted p < alpha"}};
  report["cells"] = cells;
  report["only_in_base"] = only_base;
  report["only_in_out"] = only_out;
  report["warnings"] = warnings;
  report["worse"] = worse;
  report["better"] = better;
  report["regressions"] = regressions;
  report["allow_incomplete"] = opt.allow_incomplete;
  report["coverage_failures"] = coverage;
  report["result"] = regressions == 0 && coverage.empty() ? "pass" : "fail";
  return report;
}

namespace {

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), f, v);
  return buf;
}

std::string pText(const nlohmann::json& t) {
  if (!t.contains("p_worse_holm")) return "-";
  const double p = t["p_worse_holm"];
  return p < 1e-4 ? fmt("%.1e", p) : fmt("%.4f", p);
}

std::string medianText(const nlohmann::json& side, double scale, const char* f) {
  if (!side.is_object() || !side["median"].is_number()) return "-";
  return fmt(f, scale * side["median"].get<double>());
}

std::string rateText(const nlohmann::json& s) {
  return std::to_string(s["successes"].get<long>()) + "/" + std::to_string(s["trials"].get<long>());
}

/// The test and Holm-adjusted p that support a verdict, in its own direction: "Fisher p =
/// 0.0007" for a better success rate (the p column holds the p of "out worse" only).
std::string supportText(const nlohmann::json& t, const char* key, const std::string& verdict) {
  const char* field = verdict == "worse" ? "p_worse_holm" : "p_better_holm";
  if (!t.contains(field)) return "";
  const double p = t[field];
  return std::string(std::string(key) == "success" ? "Fisher" : "Mann-Whitney") +
         " p = " + (p < 1e-4 ? fmt("%.1e", p) : fmt("%.4f", p));
}

std::string verdictText(const nlohmann::json& cell, bool markdown) {
  std::string worse, better;
  for (const auto& [key, name] : std::vector<std::pair<const char*, const char*>>{
           {"success", "success"}, {"smoothness", "smoothness"}, {"planning_time_s", "time"}}) {
    const auto& t = cell[key];
    const std::string v = t.value("verdict", "");
    if (v != "worse" && v != "better") continue;
    std::string notes = supportText(t, key, v);
    if (v == "worse" && !t.value("gated", true))
      notes += (notes.empty() ? "" : ", ") + std::string("not gated");
    const std::string label = std::string(name) + (notes.empty() ? "" : " (" + notes + ")");
    if (v == "worse") worse += (worse.empty() ? "" : ", ") + label;
    if (v == "better") better += (better.empty() ? "" : ", ") + label;
  }
  std::string s;
  if (!worse.empty()) s = (markdown ? "**WORSE: " : "WORSE: ") + worse + (markdown ? "**" : "");
  if (!better.empty()) s += (s.empty() ? "" : "; ") + std::string("better: ") + better;
  return s.empty() ? "ok" : s;
}

std::string header(const nlohmann::json& r) {
  auto side = [](const nlohmann::json& s) {
    return s.value("path", "") + " (" + s.value("version", "?") + ", " +
           counted(s.value("trials", 0), "trial") +
           (s.value("per_trial_values", false) ? "" : ", summary only") + ")";
  };
  std::string h = "BASE " + side(r["base"]) + "\nOUT  " + side(r["out"]) + "\n";
  h += "tests: success rate: Fisher's exact, one-sided; smoothness (successful trials) and "
       "planning time: Mann-Whitney U, one-sided; Holm over " +
       std::to_string(r["family_size"].get<size_t>()) + " tests at alpha " +
       fmt("%g", r["alpha"].get<double>()) +
       "; p = Holm-adjusted p of \"OUT worse\"; each verdict gives the test and Holm-adjusted p "
       "of its own direction\n";
  return h;
}

bool anyPoint(const nlohmann::json& cells) {
  for (const auto& c : cells)
    if (c.contains("point")) return true;
  return false;
}

/// "rmp-ray.eta_rep=44 map.voxel_size=0.2", or "-" for a cell outside a sweep.
std::string cellPointText(const nlohmann::json& c) {
  const std::string t = c.contains("point") ? sweepPointText(c["point"]) : std::string();
  return t.empty() ? "-" : t;
}

/// "OUT o: incomplete run (5 of 320 trials); 13 cell(s) of BASE missing from OUT", or "".
std::string coverageText(const nlohmann::json& r) {
  std::string s;
  for (const auto& c : r.value("coverage_failures", nlohmann::json::array()))
    s += (s.empty() ? "" : "; ") + c.get<std::string>();
  return s;
}

std::string resultLine(const nlohmann::json& r) {
  const size_t n = r["regressions"];
  const std::string cov = coverageText(r);
  std::string reasons;
  if (n > 0) reasons = counted(n, "test") + " significantly worse";
  if (!cov.empty())
    reasons += (reasons.empty() ? "" : "; ") + cov +
               "; pass --allow-incomplete to judge only the cells OUT has";
  return reasons.empty() ? "result: pass (nothing significantly worse)"
                         : "result: FAIL (" + reasons + ")";
}

}  // namespace

std::string formatCompareTable(const nlohmann::json& r) {
  std::string s = header(r);
  for (const auto& w : r["warnings"]) s += "warning: " + w.get<std::string>() + "\n";
  const bool points = anyPoint(r["cells"]);
  char buf[512];
  std::snprintf(buf, sizeof(buf), "%-18s %5s %9s %9s %7s %8s  %15s %8s  %17s %8s  %s", "planner",
                "obst", "succ base", "succ out", "diff pp", "p", "smooth base/out", "p",
                "time ms base/out", "p", "verdict");
  // Sweeps: a last column with the cell's point, as in the summary table.
  s += std::string(buf) + (points ? "  point" : "") + "\n";
  for (const auto& c : r["cells"]) {
    const auto &su = c["success"], &sm = c["smoothness"], &tm = c["planning_time_s"];
    const std::string smooth =
        medianText(sm["base"], 1, "%.4f") + "/" + medianText(sm["out"], 1, "%.4f");
    const std::string time =
        medianText(tm["base"], 1e3, "%.3g") + "/" + medianText(tm["out"], 1e3, "%.3g");
    std::snprintf(buf, sizeof(buf), "%-18s %5d %9s %9s %+7.1f %8s  %15s %8s  %17s %8s  %s",
                  c["planner"].get<std::string>().c_str(), c["obstacles"].get<int>(),
                  rateText(su["base"]).c_str(), rateText(su["out"]).c_str(),
                  100 * su["difference"].get<double>(), pText(su).c_str(), smooth.c_str(),
                  pText(sm).c_str(), time.c_str(), pText(tm).c_str(),
                  verdictText(c, false).c_str());
    s += std::string(buf) + (points ? "  " + cellPointText(c) : "") + "\n";
  }
  for (const char* k : {"only_in_base", "only_in_out"})
    for (const auto& c : r[k])
      s += std::string(k) + ": " + c["planner"].get<std::string>() + " at " +
           std::to_string(c["obstacles"].get<int>()) + " obstacles" +
           (c.contains("point") ? ", point " + cellPointText(c) : "") + "\n";
  return s + resultLine(r) + "\n";
}

std::string formatCompareMarkdown(const nlohmann::json& r) {
  const size_t n = r["regressions"];
  const std::string cov = coverageText(r);
  std::string s = n > 0 ? "### rmpbench compare: " + counted(n, "significant regression") + "\n\n"
                  : cov.empty() ? "### rmpbench compare: no significant regression\n\n"
                                : "### rmpbench compare: fail, OUT does not cover BASE\n\n";
  if (!cov.empty())
    s += "> **FAIL: OUT does not cover BASE:** " + cov +
         " (pass `--allow-incomplete` to judge only the cells OUT has)\n\n";
  auto side = [](const nlohmann::json& x) {
    return "`" + x.value("path", "") + "` (" + x.value("version", "?") + ", " +
           counted(x.value("trials", 0), "trial") +
           (x.value("per_trial_values", false) ? "" : ", summary only") + ")";
  };
  s += "Base " + side(r["base"]) + " · out " + side(r["out"]) + "\n\n";
  for (const auto& w : r["warnings"]) s += "> **Warning:** " + w.get<std::string>() + "\n\n";
  const bool points = anyPoint(r["cells"]);
  s += std::string("| planner | ") + (points ? "point | " : "") +
       "obstacles | success base | success out | Δ (pp) | p | smoothness base → out | "
       "p | time (ms) base → out | p | verdict |\n";
  s += std::string("|---|") + (points ? "---|" : "") +
       "---:|---:|---:|---:|---:|---:|---:|---:|---:|---|\n";
  for (const auto& c : r["cells"]) {
    const auto &su = c["success"], &sm = c["smoothness"], &tm = c["planning_time_s"];
    auto pct = [](const nlohmann::json& x) {
      return fmt("%.1f", 100 * x["rate"].get<double>()) + " % [" +
             fmt("%.0f", 100 * x["ci95"][0].get<double>()) + ", " +
             fmt("%.0f", 100 * x["ci95"][1].get<double>()) + "]";
    };
    s += "| " + c["planner"].get<std::string>() + " | " +
         (points ? "`" + cellPointText(c) + "` | " : "") +
         std::to_string(c["obstacles"].get<int>()) + " | " + rateText(su["base"]) + " = " +
         pct(su["base"]) + " | " + rateText(su["out"]) + " = " + pct(su["out"]) + " | " +
         fmt("%+.1f", 100 * su["difference"].get<double>()) + " | " + pText(su) + " | " +
         medianText(sm["base"], 1, "%.4f") + " → " + medianText(sm["out"], 1, "%.4f") + " | " +
         pText(sm) + " | " + medianText(tm["base"], 1e3, "%.3g") + " → " +
         medianText(tm["out"], 1e3, "%.3g") + " | " + pText(tm) + " | " + verdictText(c, true) +
         " |\n";
  }
  s += "\nSuccess rate: Fisher's exact test, one-sided; smoothness (successful trials) and "
       "planning time: Mann-Whitney U, one-sided; p = Holm-adjusted p of \"out worse\" over " +
       std::to_string(r["family_size"].get<size_t>()) +
       " tests; α = " + fmt("%g", r["alpha"].get<double>()) +
       ". Each verdict gives the test and Holm-adjusted p of its own direction (for \"better\", "
       "the p of \"out better\"). Interval: Wilson 95 %.\n";
  return s;
}

}  // namespace rmpbench
