#include "rmpbench/experiment/experiment.h"

#include <filesystem>
#include <set>

#include "rmpbench/core/error.h"
#include "rmpbench/core/json_check.h"
#include "rmpbench/core/param_archive.h"
#include "rmpbench/planners/planner.h"
#include "rmpbench/worlds/world_io.h"

namespace rmpbench {

namespace {

std::vector<long long> intList(const JsonIn& j, long long min, long long max) {
  std::vector<long long> out;
  if (j.value().is_array()) {
    if (j.arraySize() == 0) j.fail("must not be empty");
    for (size_t i = 0; i < j.arraySize(); ++i) out.push_back(j.at(i).integer(min, max));
  } else {
    out.push_back(j.integer(min, max));
  }
  return out;
}

void parseWorlds(const JsonIn& w, const std::string& base_dir, ExperimentConfig& cfg) {
  if (w.has("files")) {
    w.requireObject({"files"});
    const JsonIn files = w.at("files");
    if (files.arraySize() == 0) files.fail("must not be empty");
    for (size_t i = 0; i < files.arraySize(); ++i) {
      std::string f = files.at(i).string();
      if (!f.empty() && f[0] != '/') f = (std::filesystem::path(base_dir) / f).string();
      WorldSpec spec;
      spec.id = files.at(i).string();
      spec.file = f;
      spec.seed = i;
      cfg.worlds.push_back(spec);
    }
    return;
  }
  w.requireObject({"generator", "obstacles", "seeds", "keepout_m", "wall_thickness_m", "p_csg"});
  GeneratorConfig& g = cfg.generator;
  if (w.has("generator")) {
    g.kind = w.at("generator").string();
    if (g.kind != "reference" && g.kind != "csg")
      w.at("generator").fail("unknown generator '" + g.kind + "' (expected reference|csg)");
  }
  if (w.has("keepout_m")) g.keepout_m = w.at("keepout_m").nonNegative();
  if (w.has("wall_thickness_m")) g.wall_thickness_m = w.at("wall_thickness_m").nonNegative();
  if (w.has("p_csg")) g.p_csg = w.at("p_csg").nonNegative();
  const auto counts = intList(w.at("obstacles"), 0, 100000);
  std::vector<long long> seeds;
  const JsonIn s = w.at("seeds");
  if (s.value().is_object()) {
    s.requireObject({"first", "count"});
    const long long first = s.at("first").integer(0, (1LL << 53));
    const long long count = s.at("count").integer(1, 1000000);
    for (long long k = 0; k < count; ++k) seeds.push_back(first + k);
  } else {
    seeds = intList(s, 0, (1LL << 53));
  }
  for (long long n : counts)
    for (long long seed : seeds) {
      WorldSpec spec;
      spec.obstacles = static_cast<int>(n);
      spec.seed = static_cast<uint64_t>(seed);
      spec.id = "o" + std::to_string(n) + "-s" + std::to_string(seed);
      cfg.worlds.push_back(spec);
    }
}

}  // namespace

ExperimentConfig parseExperiment(const nlohmann::json& doc, const std::string& source,
                                 const std::string& base_dir) {
  ExperimentConfig cfg;
  cfg.document = doc;
  try {
    const JsonIn root(doc, "");
    root.requireObject({"name", "description", "world", "map", "sim", "planners", "checker"});
    if (root.has("name")) cfg.name = root.at("name").string();
    if (root.has("description")) (void)root.at("description").string();
    parseWorlds(root.at("world"), base_dir, cfg);
    const nlohmann::json empty = nlohmann::json::object();
    const ParamSchema map_schema = schemaOf(cfg.map);  // the "map" block (voxel_map.h)
    const ParamValues map =
        map_schema.parse(root.has("map") ? root.at("map") : JsonIn(empty, "map"));
    cfg.map = paramsFrom(map, cfg.map);
    cfg.map_values = map.json();
    ParamSchema sim_schema;
    declareSimParams(sim_schema);
    const ParamValues sim =
        root.has("sim") ? sim_schema.parse(root.at("sim")) : sim_schema.parse(JsonIn(empty, "sim"));
    cfg.sim = simSettingsFrom(sim);
    cfg.sim_values = sim.json();
    if (root.has("checker")) {
      cfg.checker = root.at("checker").string();
      if (cfg.checker != "auto" && cfg.checker != "analytic" && cfg.checker != "fcl")
        root.at("checker").fail("expected auto|analytic|fcl");
    }
    const JsonIn planners = root.at("planners");
    if (planners.arraySize() == 0) planners.fail("must list at least one planner");
    std::set<std::string> names;
    for (size_t i = 0; i < planners.arraySize(); ++i) {
      const JsonIn p = planners.at(i);
      PlannerConfig pc;
      pc.type = p.at("type").string();
      const PlannerType* type = nullptr;
      try {
        type = &PlannerRegistry::instance().get(pc.type);
      } catch (const InputError& e) {
        p.at("type").fail(e.what());
      }
      pc.name = p.has("name") ? p.at("name").string() : pc.type;
      if (!names.insert(pc.name).second) p.fail("duplicate planner name '" + pc.name + "'");
      pc.params = type->schema.parse(p, {"name", "type"});
      cfg.planners.push_back(std::move(pc));
    }
  } catch (const InputError& e) {
    throw InputError(source + ": " + e.what());
  }
  return cfg;
}

ExperimentConfig loadExperiment(const std::string& path) {
  const auto dir = std::filesystem::path(path).parent_path().string();
  return parseExperiment(readJsonFile(path), path, dir.empty() ? "." : dir);
}

World materializeWorld(const ExperimentConfig& cfg, const WorldSpec& spec) {
  World world;
  std::string label;
  if (!spec.file.empty()) {
    world = loadWorld(spec.file);
    label = spec.file;
  } else {
    GeneratorConfig g = cfg.generator;
    g.obstacles = spec.obstacles;
    g.seed = spec.seed;
    world = generateWorld(g);
    label = "world " + spec.id;
  }
  const double rho = cfg.sim.robot_radius_m;
  if (world.signedDistance(world.start_m) <= rho)
    throw InputError(label + ": start (" + std::to_string(world.start_m.x()) + ", " +
                     std::to_string(world.start_m.y()) + ", " + std::to_string(world.start_m.z()) +
                     ") is inside an obstacle");
  if (world.signedDistance(world.goal_m) <= rho)
    throw InputError(label + ": goal (" + std::to_string(world.goal_m.x()) + ", " +
                     std::to_string(world.goal_m.y()) + ", " + std::to_string(world.goal_m.z()) +
                     ") is inside an obstacle");
  return world;
}

}  // namespace rmpbench
