// The resolved form of an experiment, its canonical hash (of its identity form: a grid's value
// order is no part of it), and what makes a stored run not resumable with an edited experiment.
#include <algorithm>
#include <cstdio>
#include <map>

#include "rmpbench/core/counted.h"
#include "rmpbench/core/fnv.h"
#include "rmpbench/experiment/experiment.h"
#include "rmpbench/worlds/world_io.h"

namespace rmpbench {

namespace {

std::string shortDump(const nlohmann::json& j) {
  std::string s = j.dump();
  return s.size() > 60 ? s.substr(0, 57) + "..." : s;
}

/// Differences between two JSON values, as "path: stored A, now B", at most `limit`.
void diff(const nlohmann::json& a, const nlohmann::json& b, const std::string& path,
          std::vector<std::string>& out, size_t limit) {
  if (out.size() >= limit || a == b) return;
  if (a.is_object() && b.is_object()) {
    for (const auto& [k, v] : a.items()) {
      const std::string p = path.empty() ? k : path + "." + k;
      if (!b.contains(k))
        out.push_back(p + ": stored " + shortDump(v) + ", now absent");
      else
        diff(v, b[k], p, out, limit);
      if (out.size() >= limit) return;
    }
    for (const auto& [k, v] : b.items())
      if (!a.contains(k) && out.size() < limit)
        out.push_back((path.empty() ? k : path + "." + k) + ": absent when stored, now " +
                      shortDump(v));
    return;
  }
  if (a.is_array() && b.is_array()) {
    if (a.size() != b.size()) {
      out.push_back(path + ": " + counted(a.size(), "entry", "entries") + " stored, " +
                    std::to_string(b.size()) + " now");
      return;
    }
    for (size_t i = 0; i < a.size() && out.size() < limit; ++i)
      diff(a[i], b[i], path + "[" + std::to_string(i) + "]", out, limit);
    return;
  }
  out.push_back(path + ": stored " + shortDump(a) + ", now " + shortDump(b));
}

/// The resolved experiment as its identity (the hash, --resume's comparison): a grid's value
/// lists and its points sorted (JSON order, numbers numerically), so a grid axis written in
/// another order is the same experiment. Safe because nothing of a trial depends on a point's
/// place in the grid: a record names its point by its values (`point`, the trial key), its seed
/// does not depend on the point, and the summary's cells are sorted by point. A sample keeps its
/// `values` in order (the order decides which value each draw takes). A grid whose lists are
/// sorted already is unchanged, so its hash is the one it always had (docs/formats.md "sweep").
nlohmann::json identityForm(const nlohmann::json& resolved) {
  if (!resolved.is_object() || !resolved.contains("sweep") || !resolved["sweep"].is_object() ||
      resolved["sweep"].value("mode", nlohmann::json()) != "grid")
    return resolved;
  nlohmann::json out = resolved;
  nlohmann::json& sweep = out["sweep"];
  if (sweep.contains("spec") && sweep["spec"].is_object())
    for (auto& [key, values] : sweep["spec"].items())
      if (values.is_array()) std::sort(values.begin(), values.end());
  if (sweep.contains("points") && sweep["points"].is_array())
    std::sort(sweep["points"].begin(), sweep["points"].end());
  return out;
}

}  // namespace

nlohmann::json resolvedExperiment(const ExperimentConfig& cfg) {
  nlohmann::json worlds = nlohmann::json::array();
  bool generated = false;
  for (const auto& w : cfg.worlds) {
    if (w.env > 0) continue;  // a sweep's copies of the worlds: the sweep points list them
    if (w.file.empty()) {
      worlds.push_back(w.id);
      generated = true;
    } else {
      worlds.push_back({{"file", w.id}, {"hash", w.file_hash}, {"obstacles", w.obstacles}});
    }
  }
  nlohmann::json world = {{"worlds", worlds}};
  if (generated) {
    const GeneratorConfig& g = cfg.generator;
    world["generator"] = {{"kind", g.kind},
                          {"keepout_m", g.keepout_m},
                          {"wall_thickness_m", g.wall_thickness_m},
                          {"p_csg", g.p_csg}};
    if (g.moving_fraction > 0.0) world["generator"]["moving"] = movingGeneratorToJson(g);
  }
  nlohmann::json planners = nlohmann::json::object();  // keyed by name: diffs name the planner
  for (const auto& p : cfg.planners)  // a sweep's derived configs: the parameters as declared
    planners[p.name] = {{"type", p.type}, {"params", p.point < 0 ? p.params.json() : p.declared}};
  nlohmann::json out = {{"format_version", 1},   {"name", cfg.name},       {"world", world},
                        {"map", cfg.map_values},  // every declared map parameter, by its name
                        {"sim", cfg.sim_values}, {"checker", cfg.checker}, {"planners", planners}};
  if (cfg.keep_paths) out["output"] = {{"paths", true}};  // only when on: hashes stay as they were
  if (!cfg.sweep.is_null())
    out["sweep"] = cfg.sweep;  // absent without a sweep: same hash as before
  return out;
}

std::string experimentHash(const nlohmann::json& resolved) {
  return fnv1aHex(identityForm(resolved).dump());  // nlohmann::json sorts object keys
}

std::string resumeIncompatibility(const nlohmann::json& stored, const nlohmann::json& now) {
  constexpr size_t kLimit = 6;
  std::vector<std::string> out;
  nlohmann::json a = identityForm(stored), b = identityForm(now);
  const nlohmann::json pa = a.value("planners", nlohmann::json::object());
  const nlohmann::json pb = b.value("planners", nlohmann::json::object());
  a.erase("planners");
  b.erase("planners");
  diff(a, b, "", out, kLimit);
  // Planners: one removed is fine (its records stay out of the summary); added or changed is not.
  for (const auto& [name, p] : pb.items()) {
    if (out.size() >= kLimit) break;
    if (!pa.contains(name))
      out.push_back("planner '" + name + "' added");
    else
      diff(pa[name], p, "planners[" + name + "]", out, kLimit);
  }
  std::string msg;
  for (const auto& d : out) msg += (msg.empty() ? "" : "; ") + d;
  return msg;
}

}  // namespace rmpbench
