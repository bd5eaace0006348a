// Parameter sweeps (docs/formats.md "sweep", docs/architecture.md): the "sweep" block becomes a
// list of points, and the points become derived planner configs (one per point, same name) and
// copies of the worlds with a map/sim variant, at parse time; the runner only asks runsOn().
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>

#include "rmpbench/core/error.h"
#include "rmpbench/core/param_archive.h"
#include "rmpbench/experiment/experiment.h"
#include "rmpbench/planners/planner.h"
#include "rmpbench/worlds/rng.h"

namespace rmpbench {

namespace {

constexpr long long kMaxPoints = 100000;

/// A swept key, split into its section (planner name, "map" or "sim") and parameter.
struct Key {
  std::string dotted, section, param;
  const ParamDecl* decl = nullptr;
  bool env = false;  ///< map. or sim.
};

/// Six significant digits: sampled values read the same in every result file and plot label.
double round6(double x) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.6g", x);
  return std::strtod(buf, nullptr);
}

struct Dim {  // one sampled dimension: a numeric range or a list of values
  double min = 0, max = 0;
  bool log = false;
  nlohmann::json values;  // non-null: pick one of these
};

nlohmann::json valueAt(const Key& k, const Dim& d, double u) {
  if (!d.values.is_null()) {
    const size_t n = d.values.size();
    return d.values[std::min(n - 1, static_cast<size_t>(u * static_cast<double>(n)))];
  }
  const double x = d.log ? std::exp(std::log(d.min) + u * (std::log(d.max) - std::log(d.min)))
                         : d.min + u * (d.max - d.min);
  if (k.decl->type == ParamType::Int)
    return static_cast<long long>(std::llround(std::clamp(x, d.min, d.max)));
  return std::clamp(round6(x), d.min, d.max);
}

}  // namespace

std::vector<ParamSection> sweepSections(const ExperimentConfig& cfg,
                                        std::vector<ParamSchema>& storage) {
  storage.clear();
  storage.reserve(2);
  storage.push_back(schemaOf(cfg.map));
  ParamSchema sim;
  declareSimParams(sim);
  storage.push_back(std::move(sim));
  std::vector<ParamSection> sections;
  std::set<std::string> seen;
  for (const auto& p : cfg.planners)
    if (seen.insert(p.name).second) sections.push_back({p.name, &cfg.registry->get(p.type).schema});
  sections.push_back({"map", &storage[0]});
  sections.push_back({"sim", &storage[1]});
  return sections;
}

void expandSweep(const JsonIn& sweep, const nlohmann::json& map_doc, const nlohmann::json& sim_doc,
                 ExperimentConfig& cfg) {
  std::vector<ParamSchema> storage;
  const std::vector<ParamSection> sections = sweepSections(cfg, storage);
  const ParamSchema& map_schema = storage[0];
  const ParamSchema& sim_schema = storage[1];
  if (!sweep.value().is_object())
    sweep.fail("expected an object of swept parameters (a grid) or a sample");
  if (sweep.value().empty())
    sweep.fail("is empty: name at least one key (\"sim.dt_s\": [0.01, 0.02]) or a \"sample\"");
  const bool sampled = sweep.has("sample");
  std::map<std::string, PlannerConfig> declared;  // by name, as parsed
  for (const auto& p : cfg.planners) declared.emplace(p.name, p);

  auto lookup = [&](const JsonIn& where, const std::string& dotted) {
    Key k;
    k.dotted = dotted;
    try {
      const ParamRef ref = findParam(sections, dotted);
      k.section = ref.section;
      k.decl = ref.decl;
    } catch (const InputError& e) {
      std::string why = e.what();  // "<dotted>: unknown ...": where.fail names the key already
      if (why.rfind(dotted + ": ", 0) == 0) why.erase(0, dotted.size() + 2);
      where.fail("unknown sweep key: " + why);
    }
    k.param = k.decl->name;
    k.env = k.section == "map" || k.section == "sim";
    return k;
  };
  // Applies {key: value} on top of the declared values; the schema checks type and range, and
  // its errors read "sweep.<section>.<param>: ...".
  auto applyPlanner = [&](const std::string& name, const nlohmann::json& overrides) {
    const PlannerConfig& base = declared.at(name);
    nlohmann::json given = base.params.given();
    for (const auto& [k, v] : overrides.items()) given[k] = v;
    const PlannerType& type = cfg.registry->get(base.type);
    ParamValues values = type.schema.parse(JsonIn(given, "sweep." + name));
    if (type.check)  // rules across fields, as the planner's own block (experiment.cpp)
      if (const auto c = type.check(values))
        throw InputError("sweep." + name + "." + c->param + ": " + c->value + " " + c->rule);
    return values;
  };
  auto applyBlock = [&](const ParamSchema& schema, const nlohmann::json& doc,
                        const std::string& section, const nlohmann::json& overrides) {
    nlohmann::json given = doc.is_object() ? doc : nlohmann::json::object();
    for (const auto& [k, v] : overrides.items()) given[k] = v;
    return schema.parse(JsonIn(given, "sweep." + section));
  };
  auto checkOne = [&](const Key& k, const nlohmann::json& value) {
    const nlohmann::json one = {{k.param, value}};
    if (k.section == "map")
      (void)applyBlock(map_schema, map_doc, "map", one);
    else if (k.section == "sim")
      (void)applyBlock(sim_schema, sim_doc, "sim", one);
    else
      (void)applyPlanner(k.section, one);
  };

  std::vector<Key> keys;
  std::vector<nlohmann::json> points;  // {dotted: value}
  nlohmann::json spec = sweep.value();
  std::string mode = "grid";
  if (!sampled) {
    // A grid: every combination, keys in sorted order, the last key varying fastest.
    std::vector<std::vector<nlohmann::json>> lists;
    for (const auto& [dotted, v] : sweep.value().items()) {
      const JsonIn list = sweep.at(dotted.c_str());
      keys.push_back(lookup(list, dotted));
      if (!v.is_array()) list.fail("expected a list of values (a grid) or a \"sample\" block");
      if (v.empty()) list.fail("empty list of values");
      std::vector<nlohmann::json> vals;
      for (size_t i = 0; i < v.size(); ++i) {
        checkOne(keys.back(), v[i]);
        for (const auto& u : vals)
          if (u == v[i]) list.at(i).fail("duplicate value " + v[i].dump());
        vals.push_back(v[i]);
      }
      lists.push_back(std::move(vals));
    }
    long long total = 1;
    for (const auto& l : lists) {
      total *= static_cast<long long>(l.size());
      if (total > kMaxPoints)
        sweep.fail("grid of more than " + std::to_string(kMaxPoints) + " points");
    }
    for (long long i = 0; i < total; ++i) {
      nlohmann::json p = nlohmann::json::object();
      long long rest = i;
      for (size_t d = lists.size(); d-- > 0;) {
        const long long n = static_cast<long long>(lists[d].size());
        p[keys[d].dotted] = lists[d][static_cast<size_t>(rest % n)];
        rest /= n;
      }
      points.push_back(std::move(p));
    }
  } else {
    sweep.requireObject({"sample", "count", "seed", "params"});
    mode = sweep.at("sample").string();
    if (mode != "random" && mode != "latin_hypercube")
      sweep.at("sample").fail("expected random|latin_hypercube, got '" + mode + "'");
    const long long count = sweep.at("count").integer(1, kMaxPoints);
    const uint64_t seed =
        sweep.has("seed") ? static_cast<uint64_t>(sweep.at("seed").integer(0, 1LL << 53)) : 0;
    spec["seed"] = seed;
    const JsonIn params = sweep.at("params");
    if (!params.value().is_object() || params.value().empty())
      params.fail("expected an object of sampled parameters");
    std::vector<Dim> dims;
    for (const auto& [dotted, v] : params.value().items()) {
      const JsonIn r = params.at(dotted.c_str());
      keys.push_back(lookup(r, dotted));
      const Key& k = keys.back();
      Dim d;
      if (r.value().is_object() && r.has("values")) {
        r.requireObject({"values"});
        const JsonIn vals = r.at("values");
        if (vals.arraySize() == 0) vals.fail("empty list of values");
        for (size_t i = 0; i < vals.arraySize(); ++i) {
          checkOne(k, vals.value()[i]);
          for (size_t j = 0; j < i; ++j)  // a repeat would weight the draw, unseen
            if (vals.value()[j] == vals.value()[i])
              vals.at(i).fail("duplicate value " + vals.value()[i].dump());
        }
        d.values = vals.value();
      } else {
        r.requireObject({"min", "max", "log"});
        if (k.decl->type != ParamType::Int && k.decl->type != ParamType::Double)
          r.fail("a range needs a numeric parameter (use {\"values\": [...]})");
        d.min = r.at("min").number();
        d.max = r.at("max").number();
        d.log = r.has("log") && r.at("log").boolean();
        if (!(d.min <= d.max)) r.fail("min must not exceed max");
        if (d.log && !(d.min > 0)) r.at("min").fail("a log-uniform range needs min > 0");
        checkOne(k, k.decl->type == ParamType::Int ? nlohmann::json(std::llround(d.min))
                                                   : nlohmann::json(d.min));
        checkOne(k, k.decl->type == ParamType::Int ? nlohmann::json(std::llround(d.max))
                                                   : nlohmann::json(d.max));
      }
      dims.push_back(std::move(d));
    }
    // One stream per dimension (seed, dimension index): adding a key leaves the others' values.
    std::vector<std::vector<double>> u(dims.size(), std::vector<double>(count));
    for (size_t d = 0; d < dims.size(); ++d) {
      Rng rng(Rng::derive(seed, d));
      if (mode == "random") {
        for (auto& x : u[d]) x = rng.uniform();
      } else {  // Latin hypercube: one value in each of `count` equal strata, strata shuffled
        std::vector<long long> perm(count);
        for (long long i = 0; i < count; ++i) perm[i] = i;
        for (long long i = count - 1; i > 0; --i)
          std::swap(perm[i], perm[rng.below(static_cast<uint64_t>(i + 1))]);
        for (long long i = 0; i < count; ++i)
          u[d][i] = (static_cast<double>(perm[i]) + rng.uniform()) / static_cast<double>(count);
      }
    }
    std::set<std::string> seen;  // integer rounding can repeat a point: kept once
    for (long long i = 0; i < count; ++i) {
      nlohmann::json p = nlohmann::json::object();
      for (size_t d = 0; d < dims.size(); ++d)
        p[keys[d].dotted] = valueAt(keys[d], dims[d], u[d][i]);
      if (seen.insert(p.dump()).second) points.push_back(std::move(p));
    }
  }

  // Points → map/sim variants (distinct assignments of the env keys) → derived planners, worlds.
  bool any_env = false;
  std::set<std::string> swept_planners;
  for (const auto& k : keys) {
    any_env = any_env || k.env;
    if (!k.env) swept_planners.insert(k.section);
  }
  std::map<std::string, int> env_index;
  for (const auto& values : points) {
    SweepPoint sp;
    sp.values = values;
    if (any_env) {
      nlohmann::json env = nlohmann::json::object(), map_o = nlohmann::json::object(),
                     sim_o = nlohmann::json::object();
      for (const auto& k : keys) {
        if (!k.env) continue;
        env[k.dotted] = values[k.dotted];
        (k.section == "map" ? map_o : sim_o)[k.param] = values[k.dotted];
      }
      auto [it, fresh] = env_index.emplace(env.dump(), static_cast<int>(cfg.envs.size()));
      if (fresh) {
        SweepEnv e;
        e.values = env;
        const ParamValues mv = applyBlock(map_schema, map_doc, "map", map_o);
        e.map = paramsFrom(mv, MapOptions{});
        e.map_values = mv.json();
        const ParamValues sv = applyBlock(sim_schema, sim_doc, "sim", sim_o);
        e.sim = simSettingsFrom(sv);
        e.sim_values = sv.json();
        cfg.envs.push_back(std::move(e));
      }
      sp.env = it->second;
    }
    cfg.points.push_back(std::move(sp));
  }
  std::vector<PlannerConfig> planners;
  for (const auto& base : cfg.planners) {
    if (!swept_planners.count(base.name)) {
      planners.push_back(base);
      continue;
    }
    // One config per distinct value of (its own keys, map/sim keys): another planner's keys
    // do not multiply its trials.
    std::set<std::string> seen;
    for (size_t i = 0; i < cfg.points.size(); ++i) {
      nlohmann::json overrides = nlohmann::json::object(), own = nlohmann::json::object();
      for (const auto& k : keys) {
        if (k.section == base.name) overrides[k.param] = cfg.points[i].values[k.dotted];
        if (k.section == base.name || k.env) own[k.dotted] = cfg.points[i].values[k.dotted];
      }
      if (!seen.insert(own.dump()).second) continue;
      PlannerConfig pc = base;
      pc.params = applyPlanner(base.name, overrides);
      pc.point = static_cast<int>(i);
      pc.point_values = std::move(own);
      pc.declared = base.params.json();
      planners.push_back(std::move(pc));
    }
  }
  cfg.planners = std::move(planners);
  if (any_env) {
    std::vector<WorldSpec> worlds;
    for (size_t e = 0; e < cfg.envs.size(); ++e)
      for (WorldSpec w : cfg.worlds) {
        w.env = static_cast<int>(e);
        worlds.push_back(std::move(w));
      }
    cfg.worlds = std::move(worlds);
  }
  nlohmann::json key_list = nlohmann::json::array();
  for (const auto& k : keys) key_list.push_back(k.dotted);
  nlohmann::json point_list = nlohmann::json::array();
  for (const auto& p : cfg.points) point_list.push_back(p.values);
  cfg.sweep = {{"mode", mode}, {"keys", key_list}, {"spec", spec}, {"points", point_list}};
}

bool runsOn(const ExperimentConfig& cfg, const PlannerConfig& pc, const WorldSpec& spec) {
  if (pc.point < 0 || spec.env < 0) return true;
  return cfg.points[static_cast<size_t>(pc.point)].env == spec.env;
}

nlohmann::json trialPoint(const ExperimentConfig& cfg, const PlannerConfig& pc,
                          const WorldSpec& spec) {
  if (pc.point >= 0) return pc.point_values;
  if (spec.env >= 0) return cfg.envs[static_cast<size_t>(spec.env)].values;
  return nullptr;
}

const MapOptions& mapFor(const ExperimentConfig& cfg, const WorldSpec& spec) {
  return spec.env < 0 ? cfg.map : cfg.envs[static_cast<size_t>(spec.env)].map;
}

const SimSettings& simFor(const ExperimentConfig& cfg, const WorldSpec& spec) {
  return spec.env < 0 ? cfg.sim : cfg.envs[static_cast<size_t>(spec.env)].sim;
}

}  // namespace rmpbench
