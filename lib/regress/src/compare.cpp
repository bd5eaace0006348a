// rmpbench compare (compare.h): cells matched by planner, sweep point and obstacle count, three
// tests each (paired by world where the trials pair: McNemar, Wilcoxon signed-rank), a Holm
// family of the gated tests and one of the others, a verdict per test.
#include "rmpbench/regress/compare.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <tuple>

#include "rmpbench/core/counted.h"
#include "rmpbench/core/error.h"
#include "rmpbench/experiment/stats.h"
#include "rmpbench/regress/hypothesis.h"
#include "success_power.h"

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

/// A run's trial records of one cell, by world (loadRun keeps one per planner, world and point).
struct CellRecords {
  std::map<std::string, const nlohmann::json*> by_world;
  long successes = 0;
};

std::map<Key, CellRecords> recordsByCell(const RunData& run) {
  std::map<Key, CellRecords> out;
  for (const auto& t : run.trials) {
    CellRecords& c = out[{t["planner"].get<std::string>(), pointOf(t), t["obstacles"].get<int>()}];
    c.by_world[t["world"].get<std::string>()] = &t;
    c.successes += t.value("success", false) ? 1 : 0;
  }
  return out;
}

/// A successful trial's value of `key`, or null (not a number, or not a successful trial).
const nlohmann::json* successValue(const nlohmann::json& t, const char* key) {
  if (!t.value("success", false) || t.value("outcome", "") == "error") return nullptr;
  const auto it = t.find(key);
  return it != t.end() && it->is_number() ? &*it : nullptr;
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
    "direction (p_worse: OUT's success rate lower), where the trials do not pair by world";
const char* kPairedSuccessTest =
    "McNemar's exact test: the exact binomial test (p = 1/2) on the discordant worlds (success "
    "in one run only), one-sided for each direction (p_worse: more worlds succeed in BASE only "
    "than in OUT only) and two-sided, where every trial of the cell pairs with one of the other "
    "run by world";
const char* kRankTest =
    "Mann-Whitney U rank test on each run's successful trials' values, as independent samples "
    "(exact permutation distribution without ties and with a sample of <= 8, else the normal "
    "approximation with tie and continuity correction), one-sided for each direction, where the "
    "trials do not pair by world";
const char* kSignedRankTest =
    "Wilcoxon signed-rank test on the differences OUT - BASE of the worlds successful in both "
    "runs (zero differences dropped; exact distribution of W+ over the sign assignments when at "
    "most 50 differences remain, none tied and none was zero, else the normal approximation "
    "with tie and continuity correction), one-sided for each direction, where every trial of "
    "the cell pairs with one of the other run by world";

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
  const auto brec = recordsByCell(base), orec = recordsByCell(out);
  const bool ranks = base.has_trials && out.has_trials;
  for (const RunData* r : {&base, &out})
    if (!r->bad_lines.empty()) warnings.push_back(unreadableLinesNote(*r));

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

  // Per cell: success (McNemar where the trials pair by world, else Fisher), smoothness and
  // planning time (where paired, the Wilcoxon signed-rank test on the worlds successful in both
  // runs, else Mann-Whitney U on each run's successful trials).
  static const CellRecords kNoRecords;
  auto recordsOf = [](const std::map<Key, CellRecords>& m, const Key& k) -> const CellRecords& {
    const auto it = m.find(k);
    return it == m.end() ? kNoRecords : it->second;
  };
  // Records against the summaries' counts of the compared cells: a trials file cut short, empty
  // or unreadable leaves the rank tests fewer values (or none) without changing the summary.
  for (const auto& [run, rec] : {std::pair{&base, &brec}, std::pair{&out, &orec}}) {
    if (!run->has_trials) continue;
    const auto& cells_of = run == &base ? bcells : ocells;
    long held = 0, counted_trials = 0;
    for (const Key& k : keys) {
      held += static_cast<long>(recordsOf(*rec, k).by_world.size());
      counted_trials += (*cells_of.at(k))["trials"].get<long>();
    }
    if (held < counted_trials)
      warnings.push_back(run->trials_path + " holds " + std::to_string(held) + " of the " +
                         counted(counted_trials, "trial") +
                         " its summary counts in the compared cells: smoothness and planning "
                         "time are tested on the trials it holds");
  }
  nlohmann::json cells = nlohmann::json::array();
  size_t paired_cells = 0;
  std::map<std::string, size_t> unpaired_reasons;
  // Cells whose records disagree with their summary's success count, per run (BASE, OUT): their
  // success test falls back to the summary's counts, named in one warning per run.
  std::vector<std::string> disagree[2];
  for (const Key& k : keys) {
    const nlohmann::json &bc = *bcells[k], &oc = *ocells[k];
    const CellRecords &br = recordsOf(brec, k), &orr = recordsOf(orec, k);
    nlohmann::json cell = keyJson(k);
    const long b_n = bc["trials"], b_k = bc["successes"], o_n = oc["trials"], o_k = oc["successes"];
    auto rate = [](long kk, long n) {
      const auto ci = wilson95(static_cast<int>(kk), static_cast<int>(n));
      return nlohmann::json{{"trials", n},
                            {"successes", kk},
                            {"rate", n ? static_cast<double>(kk) / n : 0.0},
                            {"ci95", {ci.first, ci.second}}};
    };
    // Paired when every trial of the cell in either run has one of the other run on its world,
    // and the records are the ones the summaries count (so the test is on the rates shown).
    std::string unpaired;
    if (!ranks)
      unpaired = "summary only";
    else if (static_cast<long>(br.by_world.size()) != b_n || br.successes != b_k)
      unpaired = "BASE's trial records differ from its summary";
    else if (static_cast<long>(orr.by_world.size()) != o_n || orr.successes != o_k)
      unpaired = "OUT's trial records differ from its summary";
    else if (b_n != o_n ||
             !std::equal(br.by_world.begin(), br.by_world.end(), orr.by_world.begin(),
                         [](const auto& x, const auto& y) { return x.first == y.first; }))
      unpaired = "the runs' worlds differ";
    if (ranks)
      for (int r = 0; r < 2; ++r) {
        const CellRecords& rec = r == 0 ? br : orr;
        const long n = r == 0 ? b_n : o_n, kk = r == 0 ? b_k : o_k;
        // (Records missing from a cell are warned of above, with the file's count.)
        if (static_cast<long>(rec.by_world.size()) == n && rec.successes != kk)
          disagree[r].push_back(cellText(cell) + ": " + std::to_string(rec.successes) + " of " +
                                std::to_string(n) + " successful in the records, " +
                                std::to_string(kk) + " in the summary");
      }
    const bool paired = unpaired.empty();
    nlohmann::json s = {{"base", rate(b_k, b_n)}, {"out", rate(o_k, o_n)}};
    s["difference"] = s["out"]["rate"].get<double>() - s["base"]["rate"].get<double>();
    s["paired"] = paired;
    if (paired) {
      ++paired_cells;
      long base_only = 0, out_only = 0;
      for (const auto& [world, bt] : br.by_world) {
        const bool bs = bt->value("success", false);
        const bool os = orr.by_world.at(world)->value("success", false);
        base_only += bs && !os ? 1 : 0;
        out_only += os && !bs ? 1 : 0;
      }
      s["test"] = "mcnemar";
      s["discordant"] = {{"base_only", base_only}, {"out_only", out_only}};
      const BinomialResult m = binomialHalf(base_only, base_only + out_only);
      s["p_worse"] = m.greater;
      s["p_better"] = m.less;
      s["p_two_sided"] = m.two_sided;
    } else {
      ++unpaired_reasons[unpaired];
      s["test"] = "fisher";
      s["unpaired_reason"] = unpaired;
      if (b_n > 0 && o_n > 0) {
        // Rows: OUT, BASE; columns: successes, failures. less = OUT's share lower.
        const FisherResult f = fisherExact(o_k, o_n - o_k, b_k, b_n - b_k);
        s["p_worse"] = f.less;
        s["p_better"] = f.greater;
        s["p_two_sided"] = f.two_sided;
      } else {
        s["untested_reason"] = "no trials in " + std::string(b_n > 0 ? "OUT" : "BASE");
      }
    }
    cell["success"] = s;
    // The rank tests' samples: successful trials' values; where paired, those of the worlds
    // successful in both runs (a planner that now fails on hard worlds is not "faster"), tested
    // as pairs (Wilcoxon signed-rank), else as independent samples (Mann-Whitney U).
    auto rankMetric = [&](const char* key, const char* summary_key, bool higher_is_worse) {
      nlohmann::json m;
      std::vector<double> bv, ov;
      if (paired) {
        for (const auto& [world, bt] : br.by_world) {
          const nlohmann::json *x = successValue(*bt, key),
                               *y = successValue(*orr.by_world.at(world), key);
          if (!x || !y) continue;
          bv.push_back(x->get<double>());
          ov.push_back(y->get<double>());
        }
      } else if (ranks) {
        for (const auto& [rec, v] : {std::pair{&br, &bv}, std::pair{&orr, &ov}})
          for (const auto& [world, t] : rec->by_world) {
            (void)world;
            if (const nlohmann::json* x = successValue(*t, key)) v->push_back(x->get<double>());
          }
      }
      if (ranks) {
        m["base"] = sampleMedian(bv);
        m["out"] = sampleMedian(ov);
        m["values"] = paired ? "successful in both runs (paired by world)" : "successful trials";
      } else {
        m["base"] = summaryMedian(bc, summary_key);
        m["out"] = summaryMedian(oc, summary_key);
        m["values"] = "summaries' medians of successful trials";
      }
      m["difference"] = difference(m["base"], m["out"]);
      if (ranks) m["test"] = paired ? "wilcoxon" : "mann-whitney";
      if (paired && !bv.empty()) {
        // d = OUT - BASE per world: "greater" is OUT's values higher.
        const WilcoxonResult r = wilcoxonSignedRank(ov, bv);
        m["w_plus"] = r.w_plus;
        m["n_nonzero"] = r.n_nonzero;
        m["n_zero"] = r.n_zero;
        m["exact"] = r.exact;
        m["p_worse"] = higher_is_worse ? r.greater : r.less;
        m["p_better"] = higher_is_worse ? r.less : r.greater;
        m["p_two_sided"] = r.two_sided;
        // What the paired test sees, beside the medians of each run (which can order the other
        // way: the median of the differences is not the difference of the medians).
        std::vector<double> d(ov.size());
        for (size_t i = 0; i < ov.size(); ++i) d[i] = ov[i] - bv[i];
        m["median_difference"] = percentile(d, 0.5);
      } else if (!paired && !bv.empty() && !ov.empty()) {
        const MannWhitneyResult r = mannWhitneyU(ov, bv);
        m["u"] = r.u;
        m["exact"] = r.exact;
        m["p_worse"] = higher_is_worse ? r.greater : r.less;
        m["p_better"] = higher_is_worse ? r.less : r.greater;
        m["p_two_sided"] = r.two_sided;
      } else if (!ranks) {
        m["untested_reason"] = "summary only";
      } else if (br.by_world.empty() || orr.by_world.empty()) {
        m["untested_reason"] =
            "no trial records in " + std::string(br.by_world.empty() ? "BASE" : "OUT");
      } else {
        m["untested_reason"] = paired       ? "no world successful in both runs"
                               : bv.empty() ? "no successful trial in BASE"
                                            : "no successful trial in OUT";
      }
      return m;
    };
    cell["smoothness"] = rankMetric("smoothness", "smoothness", /*higher_is_worse=*/false);
    cell["planning_time_s"] =
        rankMetric("planning_time_s", "planning_time_success_s", /*higher_is_worse=*/true);
    cells.push_back(cell);
  }

  // Two Holm families, each for each direction: the gated tests (they decide the exit code) and
  // the tests not gated (shown, corrected among themselves), so that ungated metrics do not
  // weaken the gate (docs/formats.md).
  const std::pair<const char*, const char*> metrics[] = {
      {"success", "success"}, {"smoothness", "smoothness"}, {"planning_time_s", "time"}};
  std::vector<Pending> pending[2];  // [0] gated, [1] not gated
  for (auto& cell : cells)
    for (const auto& [key, gate_name] : metrics) {
      nlohmann::json& t = cell[key];
      const bool gated = opt.gate.count(gate_name) > 0;
      t["gated"] = gated;
      if (t.contains("p_worse"))
        pending[gated ? 0 : 1].push_back({&t, t["p_worse"], t["p_better"]});
    }
  for (const auto& family : pending) {
    std::vector<double> pw, pb;
    for (const auto& p : family) {
      pw.push_back(p.p_worse);
      pb.push_back(p.p_better);
    }
    const auto hw = holmAdjust(pw), hb = holmAdjust(pb);
    for (size_t i = 0; i < family.size(); ++i) {
      (*family[i].test)["p_worse_holm"] = hw[i];
      (*family[i].test)["p_better_holm"] = hb[i];
    }
  }
  // Power of the gated success tests (docs/formats.md "Too small to fail"): the smallest
  // p_worse each cell's test could give at its size, against Holm's smallest threshold.
  const nlohmann::json underpowered =
      opt.gate.count("success") ? successPower(cells, opt.alpha, pending[0].size(), warnings)
                                : nlohmann::json();
  size_t regressions = 0, worse = 0, better = 0;
  // Per gated metric: the cells it went untested in, by reason.
  std::map<std::string, std::map<std::string, size_t>> untested;
  for (auto& cell : cells) {
    for (const auto& [key, gate_name] : metrics) {
      nlohmann::json& t = cell[key];
      const bool gated = t["gated"].get<bool>();
      if (!t.contains("p_worse_holm")) {
        t["verdict"] = "untested";
        if (gated) ++untested[gate_name][t.value("untested_reason", "untested")];
        continue;
      }
      if (t["p_worse_holm"].get<double>() < opt.alpha) {
        t["verdict"] = "worse";
        ++worse;
        regressions += gated ? 1 : 0;
      } else if (t["p_better_holm"].get<double>() < opt.alpha) {
        t["verdict"] = "better";
      } else {
        t["verdict"] = "same";
      }
    }
    // No "better" for a cell whose success rate got significantly worse: a planner that now
    // fails early is not an improvement in time or smoothness.
    const bool success_worse = cell["success"]["verdict"] == "worse";
    for (const auto& [key, gate_name] : metrics) {
      (void)gate_name;
      nlohmann::json& t = cell[key];
      if (t["verdict"] != "better") continue;
      if (success_worse) {
        t["verdict"] = "withheld";
        t["withheld_because"] = "success significantly worse in this cell";
      } else {
        ++better;
      }
    }
  }
  if (!ranks)
    warnings.push_back("per-trial values missing in " +
                       std::string(base.has_trials  ? "OUT"
                                   : out.has_trials ? "BASE"
                                                    : "BASE and OUT") +
                       ": smoothness and planning time show the summaries' medians, untested");
  // A gated metric untested in some cells is a warning; untested in every cell, the gate could
  // not judge it at all: a failure (--gate without it judges the others).
  nlohmann::json untested_gates = nlohmann::json::array();
  for (const auto& [key, gate_name] : metrics) {
    (void)key;
    const auto it = untested.find(gate_name);
    if (it == untested.end()) continue;
    size_t n = 0;
    std::string why;
    for (const auto& [reason, count] : it->second) {
      n += count;
      why += (why.empty() ? "" : ", ") + reason +
             (it->second.size() > 1 ? ": " + std::to_string(count) : std::string());
    }
    warnings.push_back("gated " + std::string(gate_name) + " untested in " + std::to_string(n) +
                       " of " + counted(cells.size(), "cell") + " (" + why + ")");
    if (n == cells.size()) untested_gates.push_back({{"metric", gate_name}, {"reason", why}});
  }

  report["alpha"] = opt.alpha;
  report["correction"] = "holm";
  report["family_size"] = pending[0].size();
  report["ungated_family_size"] = pending[1].size();
  report["paired_cells"] = paired_cells;
  nlohmann::json unpaired_json = nlohmann::json::object();
  for (int r = 0; r < 2; ++r) {
    if (disagree[r].empty()) continue;
    std::string list;
    for (size_t i = 0; i < disagree[r].size() && i < 3; ++i)
      list += (i ? "; " : "") + disagree[r][i];
    warnings.push_back((r == 0 ? base : out).trials_path + ": the records of " +
                       counted(disagree[r].size(), "cell") + " differ from its summary (" + list +
                       (disagree[r].size() > 3 ? "; ..." : "") +
                       "): their success rates shown and tested are the summary's (Fisher's test, "
                       "not paired); an edited trials.jsonl, or a summary of another run?");
  }
  for (const auto& [reason, n] : unpaired_reasons) unpaired_json[reason] = n;
  report["unpaired_cells"] = unpaired_json;
  report["gate"] = opt.gate;
  report["tests"] = {
      {"success_paired", kPairedSuccessTest},
      {"success", kSuccessTest},
      {"smoothness_paired", std::string(kSignedRankTest) + " (p_worse: OUT's values lower)"},
      {"smoothness", std::string(kRankTest) + " (p_worse: OUT's values lower)"},
      {"planning_time_s_paired", std::string(kSignedRankTest) + " (p_worse: OUT's values higher)"},
      {"planning_time_s", std::string(kRankTest) + " (p_worse: OUT's values higher)"},
      {"correction",
       "Holm step-down over the gated tests of this comparison (all cells), and apart over the "
       "tests not gated, separately for each direction; a test is worse or better when its "
       "adjusted p < alpha; no better verdict in a cell whose success is worse (withheld)"}};
  report["cells"] = cells;
  report["only_in_base"] = only_base;
  report["only_in_out"] = only_out;
  report["warnings"] = warnings;
  report["worse"] = worse;
  report["better"] = better;
  report["regressions"] = regressions;
  report["allow_incomplete"] = opt.allow_incomplete;
  report["coverage_failures"] = coverage;
  report["untested_gates"] = untested_gates;
  if (!underpowered.is_null()) report["underpowered"] = underpowered;
  report["result"] = regressions > 0 || !coverage.empty() || !untested_gates.empty() ? "fail"
                     : !underpowered.is_null() && underpowered["all"].get<bool>() ? "inconclusive"
                                                                                  : "pass";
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
std::string supportText(const nlohmann::json& t, const std::string& verdict) {
  const char* field = verdict == "worse" ? "p_worse_holm" : "p_better_holm";
  if (!t.contains(field)) return "";
  const double p = t[field];
  const std::string name = t.value("test", "");
  const std::string test = name == "mcnemar"    ? "McNemar"
                           : name == "fisher"   ? "Fisher"
                           : name == "wilcoxon" ? "Wilcoxon"
                                                : "Mann-Whitney";
  return test + " p = " + (p < 1e-4 ? fmt("%.1e", p) : fmt("%.4f", p));
}

std::string verdictText(const nlohmann::json& cell, bool markdown) {
  std::string worse, better;
  for (const auto& [key, name] : std::vector<std::pair<const char*, const char*>>{
           {"success", "success"}, {"smoothness", "smoothness"}, {"planning_time_s", "time"}}) {
    const auto& t = cell[key];
    const std::string v = t.value("verdict", "");
    if (v != "worse" && v != "better") continue;
    std::string notes = supportText(t, v);
    if (t.contains("median_difference") && t["median_difference"].is_number()) {
      const double d = t["median_difference"];
      notes += ", median paired difference " +
               (std::string(key) == "planning_time_s" ? fmt("%+.3g ms", 1e3 * d) : fmt("%+.3g", d));
    }
    if (!t.value("gated", true)) notes += (notes.empty() ? "" : ", ") + std::string("not gated");
    const std::string label = std::string(name) + (notes.empty() ? "" : " (" + notes + ")");
    if (v == "worse") worse += (worse.empty() ? "" : ", ") + label;
    if (v == "better") better += (better.empty() ? "" : ", ") + label;
  }
  std::string s;
  if (!worse.empty()) s = (markdown ? "**WORSE: " : "WORSE: ") + worse + (markdown ? "**" : "");
  if (!better.empty()) s += (s.empty() ? "" : "; ") + std::string("better: ") + better;
  return s.empty() ? "ok" : s;
}

/// What was tested, in words, for the table's header and the Markdown footer: the tests per
/// cell (where paired McNemar and Wilcoxon signed-rank, otherwise Fisher and Mann-Whitney U,
/// with why) and the two Holm families.
std::string testsText(const nlohmann::json& r) {
  const size_t paired = r.value("paired_cells", size_t(0));
  // Unpaired cells by reason: "2 cells: a: 1, b: 1" (the counts only for several reasons).
  // Those with per-trial values (all but "summary only") get the U test, the others none.
  const nlohmann::json reasons =
      r.contains("unpaired_cells") ? r["unpaired_cells"] : nlohmann::json::object();
  auto listed = [&](bool ranked, size_t& total) {
    std::vector<std::pair<std::string, size_t>> items;
    for (const auto& [reason, n] : reasons.items())
      if (!ranked || reason != "summary only") items.push_back({reason, n.get<size_t>()});
    std::string text;
    total = 0;
    for (const auto& [reason, n] : items) {
      total += n;
      text += (text.empty() ? "" : ", ") + reason +
              (items.size() > 1 ? ": " + std::to_string(n) : std::string());
    }
    return counted(total, "cell") + ": " + text;
  };
  size_t n_unpaired = 0, n_ranked = 0;
  const std::string unpaired = listed(false, n_unpaired), ranked = listed(true, n_ranked);
  const size_t n_summary = n_unpaired - n_ranked;
  std::string success, ranks;
  if (paired > 0) {
    success = "McNemar's exact test on the worlds' pairs (" + counted(paired, "cell") + ")";
    ranks = "Wilcoxon signed-rank test on the differences of the worlds successful in both runs (" +
            counted(paired, "cell") + ")";
  }
  if (n_unpaired > 0)
    success += (success.empty() ? "" : "; ") + std::string("Fisher's exact test, not paired (") +
               unpaired + ")";
  if (n_ranked > 0)
    ranks += (ranks.empty() ? "" : "; ") +
             std::string("Mann-Whitney U on successful trials, not paired (") + ranked + ")";
  if (n_summary > 0)
    ranks += (ranks.empty() ? "" : "; ") + std::string("untested (") + counted(n_summary, "cell") +
             ": summary only)";
  const size_t gated = r["family_size"], ungated = r.value("ungated_family_size", size_t(0));
  return "success rate: " + success + "; smoothness and planning time: " + ranks +
         "; all one-sided; Holm over the " + counted(gated, "gated test") +
         (ungated > 0 ? " (the " + std::to_string(ungated) +
                            " not gated: Holm among themselves, marked not gated)"
                      : std::string()) +
         " at alpha " + fmt("%g", r["alpha"].get<double>());
}

std::string header(const nlohmann::json& r) {
  auto side = [](const nlohmann::json& s) {
    return s.value("path", "") + " (" + s.value("version", "?") + ", " +
           counted(s.value("trials", 0), "trial") +
           (s.value("per_trial_values", false) ? "" : ", summary only") + ")";
  };
  std::string h = "BASE " + side(r["base"]) + "\nOUT  " + side(r["out"]) + "\n";
  h += "tests: " + testsText(r) +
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

/// "gated smoothness untested in every cell (no trial records in OUT); name the gate without
/// it (--gate) to judge the others", or "".
std::string untestedText(const nlohmann::json& r) {
  std::string s;
  for (const auto& u : r.value("untested_gates", nlohmann::json::array()))
    s += (s.empty() ? "" : "; ") + std::string("gated ") + u["metric"].get<std::string>() +
         " untested in every cell (" + u["reason"].get<std::string>() + ")";
  return s.empty() ? s : s + "; leave it out of --gate to judge without it";
}

std::string resultLine(const nlohmann::json& r) {
  const size_t n = r["regressions"];
  const std::string cov = coverageText(r), untested = untestedText(r);
  std::string reasons;
  if (n > 0) reasons = counted(n, "test") + " significantly worse";
  if (!cov.empty())
    reasons += (reasons.empty() ? "" : "; ") + cov +
               "; pass --allow-incomplete to judge only the cells OUT has";
  if (!untested.empty()) reasons += (reasons.empty() ? "" : "; ") + untested;
  if (!reasons.empty()) return "result: FAIL (" + reasons + ")";
  return r["result"] == "inconclusive" ? "result: inconclusive (no cell large enough to detect a "
                                         "drop)"
                                       : "result: pass (nothing significantly worse)";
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
  const std::string cov = coverageText(r), untested = untestedText(r);
  std::string s = n > 0 ? "### rmpbench compare: " + counted(n, "significant regression") + "\n\n"
                  : !cov.empty()      ? "### rmpbench compare: fail, OUT does not cover BASE\n\n"
                  : !untested.empty() ? "### rmpbench compare: fail, a gated metric is untested\n\n"
                  : r["result"] == "inconclusive"
                      ? "### rmpbench compare: inconclusive, no cell large enough to detect a "
                        "drop\n\n"
                      : "### rmpbench compare: no significant regression\n\n";
  if (!cov.empty())
    s += "> **FAIL: OUT does not cover BASE:** " + cov +
         " (pass `--allow-incomplete` to judge only the cells OUT has)\n\n";
  if (!untested.empty()) s += "> **FAIL:** " + untested + "\n\n";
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
  s += "\nTests: " + testsText(r) +
       ". p = Holm-adjusted p of \"out worse\". Each verdict gives the test and Holm-adjusted p "
       "of its own direction (for \"better\", the p of \"out better\"). Interval: Wilson 95 %.\n";
  return s;
}

}  // namespace rmpbench
