#include "rmpbench/experiment/experiment.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <set>
#include <sstream>

#include "rmpbench/core/error.h"
#include "rmpbench/core/json_check.h"
#include "rmpbench/core/param_archive.h"
#include "rmpbench/core/params.h"
#include "rmpbench/core/text.h"
#include "rmpbench/experiment/world_files.h"
#include "rmpbench/planners/planner.h"
#include "rmpbench/worlds/world_io.h"

namespace rmpbench {

namespace {

/// An integer or a list of them; a value listed twice is refused ("world.seeds[1]: duplicate seed
/// 3"): its worlds would run twice under one trial key, and the summary would count them once.
std::vector<long long> intList(const JsonIn& j, long long min, long long max, const char* what) {
  std::vector<long long> out;
  if (j.value().is_array()) {
    if (j.arraySize() == 0) j.fail("must not be empty");
    for (size_t i = 0; i < j.arraySize(); ++i) {
      const long long x = j.at(i).integer(min, max);
      if (std::find(out.begin(), out.end(), x) != out.end())
        j.at(i).fail(std::string("duplicate ") + what + " " + std::to_string(x));
      out.push_back(x);
    }
  } else {
    out.push_back(j.integer(min, max));
  }
  return out;
}

/// The JSON path of a generator field in an experiment (docs/formats.md "world"):
/// "world.keepout_m", "world.moving.speed_max_mps"; a field the file cannot set (the bounds) is
/// "world" itself.
std::string generatorFieldPath(const std::string& field) {
  static const std::pair<const char*, const char*> kPathOf[] = {
      {"kind", "generator"},
      {"obstacles", "obstacles"},
      {"keepout_m", "keepout_m"},
      {"wall_thickness_m", "wall_thickness_m"},
      {"p_csg", "p_csg"},
      {"moving_fraction", "moving.fraction"},
      {"moving_motion", "moving.motion"},
      {"moving_speed_min_mps", "moving.speed_min_mps"},
      {"moving_speed_max_mps", "moving.speed_max_mps"},
      {"moving_range_m", "moving.range_m"}};
  for (const auto& [f, path] : kPathOf)
    if (field == f) return std::string("world.") + path;
  return "world: generator " + field;
}

void parseWorlds(const JsonIn& w, const std::string& base_dir, ExperimentConfig& cfg) {
  if (w.has("files")) {
    w.requireObject({"files"});
    const JsonIn files = w.at("files");
    if (files.arraySize() == 0) files.fail("must not be empty");
    std::vector<std::filesystem::path> seen;  // each file once, by its resolved path
    for (size_t i = 0; i < files.arraySize(); ++i) {
      std::string f = files.at(i).string();
      if (!f.empty() && f[0] != '/') f = (std::filesystem::path(base_dir) / f).string();
      // "w2.json", "./w2.json", "sub/../w2.json" and a link to it are one world: listed twice,
      // it would run twice and be counted once (docs/formats.md "world").
      std::error_code ec;
      std::filesystem::path resolved = std::filesystem::weakly_canonical(f, ec);
      if (ec) resolved = std::filesystem::absolute(f).lexically_normal();
      const auto dup = std::find(seen.begin(), seen.end(), resolved);
      if (dup != seen.end()) {
        const size_t first = static_cast<size_t>(dup - seen.begin());
        files.at(i).fail("duplicate of " + files.at(first).path() + " (" +
                         files.at(first).string() + ")");
      }
      seen.push_back(resolved);
      WorldSpec spec;
      spec.id = files.at(i).string();
      spec.file = f;
      spec.seed = i;
      // Read once (docs/architecture.md "World files"): its primitive count is the trial's
      // obstacle count (so file worlds of different sizes land in different summary cells), its
      // bytes' hash part of the resolved experiment (an edited world file is another experiment),
      // its world the one every trial of it runs in.
      spec.loaded = cfg.world_files->load(files.at(i), f);
      spec.file_hash = spec.loaded->hash;
      spec.obstacles = static_cast<int>(spec.loaded->world.geometry.primitiveCount());
      cfg.worlds.push_back(spec);
    }
    return;
  }
  w.requireObject(
      {"generator", "obstacles", "seeds", "keepout_m", "wall_thickness_m", "p_csg", "moving"});
  GeneratorConfig& g = cfg.generator;
  if (w.has("generator")) {
    g.kind = w.at("generator").string();
    if (g.kind != "reference" && g.kind != "csg")
      w.at("generator")
          .fail("unknown generator '" + g.kind + "' " +
                expectedOneOf(g.kind, {"reference", "csg"}));
  }
  if (w.has("keepout_m")) g.keepout_m = w.at("keepout_m").nonNegative();
  if (w.has("wall_thickness_m")) g.wall_thickness_m = w.at("wall_thickness_m").nonNegative();
  if (w.has("p_csg")) {
    g.p_csg = w.at("p_csg").nonNegative();
    if (g.p_csg > 1) w.at("p_csg").fail("must be in [0, 1], got " + gText(g.p_csg));
  }
  if (w.has("moving")) movingGeneratorFromJson(w.at("moving"), g);  // moving obstacles
  const auto counts = intList(w.at("obstacles"), 0, 100000, "obstacle count");
  std::vector<long long> seeds;
  const JsonIn s = w.at("seeds");
  if (s.value().is_object()) {
    s.requireObject({"first", "count"});
    const long long first = s.at("first").integer(0, (1LL << 53));
    const long long count = s.at("count").integer(1, 1000000);
    for (long long k = 0; k < count; ++k) seeds.push_back(first + k);
  } else {
    seeds = intList(s, 0, (1LL << 53), "seed");
  }
  try {  // the generator's checks as the file is read, named by their path (world.wall_thickness_m)
    checkGeneratorConfig(g);
  } catch (const GeneratorError& e) {
    throw InputError(generatorFieldPath(e.field()) + ": " + e.detail());
  }
  if (counts.size() * seeds.size() > kMaxWorlds)
    w.fail(std::to_string(counts.size() * seeds.size()) + " worlds (obstacle counts x seeds); " +
           "the limit is " + std::to_string(kMaxWorlds));
  for (long long n : counts)
    for (long long seed : seeds) {
      WorldSpec spec;
      spec.obstacles = static_cast<int>(n);
      spec.seed = static_cast<uint64_t>(seed);
      spec.id = "o" + std::to_string(n) + "-s" + std::to_string(seed);
      cfg.worlds.push_back(spec);
    }
}

/// A planner's name labels its results: trial keys ("planner|world"), summary cells, one line of
/// an OMPL log (export --ompl), file names of figures, sweep keys ("<name>.<param>"). So it must
/// not be empty, hold a control character (a newline ends the OMPL line), '/' (a folder in a
/// figure's file name) or '|' (the trial key's separator), begin or end with a space, or be
/// "map" or "sim" (the sweep's sections). docs/formats.md "Planners".
void checkPlannerName(const JsonIn& where, const std::string& name) {
  if (name.empty()) where.fail("must not be empty (leave \"name\" out to use the type)");
  for (unsigned char c : name)
    if (c < 0x20 || c == 0x7f) {
      char code[8];
      std::snprintf(code, sizeof code, "0x%02x", c);
      where.fail(std::string("holds the control character ") + code +
                 " (a name is one line of printable text)");
    }
  if (name.find_first_of("/|") != std::string::npos)
    where.fail("'" + name + "' holds '" + name[name.find_first_of("/|")] +
               "' (names label trial keys and file names: no '/' or '|')");
  if (name.front() == ' ' || name.back() == ' ')
    where.fail("'" + name + "' begins or ends with a space");
  if (name == "map" || name == "sim")
    where.fail("'" + name + "' is reserved (sweep keys " + name + ".* name the " + name +
               " block)");
}

/// Warnings for the sim block's values that cannot act (docs/formats.md "Warnings"): a vehicle
/// field given with the point-mass model, a stuck window longer than the step budget.
/// Whether the resolved sweep (expandSweep's `keys`, grid or sampled alike) varies `key`: a
/// warning about the base value of a swept key would be untrue at some of its points.
bool swept(const ExperimentConfig& cfg, const std::string& key) {
  if (!cfg.sweep.is_object()) return false;
  for (const auto& k : cfg.sweep["keys"])
    if (k == key) return true;
  return false;
}

void noteSimSettingsWithoutEffect(const ParamValues& sim, ExperimentConfig& cfg) {
  const nlohmann::json& given = sim.given();
  if (swept(cfg, "sim.vehicle")) return;  // some points fly the multirotor
  if (cfg.sim.vehicle == Vehicle::PointMass)
    for (const char* key : {"vehicle_tau_s", "vehicle_thrust_min_mps2", "vehicle_thrust_max_mps2",
                            "vehicle_tilt_max_deg", "gravity_mps2"})
      if (given.contains(key))
        cfg.warnings.push_back(cfg.source + ": sim." + key +
                               ": has no effect with sim.vehicle point-mass (the default; only "
                               "multirotor reads it)");
  // Only a window given: the default one (300) over a short budget is the usual quick test.
  if (cfg.sim.stuck_window_steps > cfg.sim.max_steps && given.contains("stuck_window_steps") &&
      !swept(cfg, "sim.max_steps") && !swept(cfg, "sim.stuck_window_steps"))
    cfg.warnings.push_back(
        cfg.source + ": sim.stuck_window_steps: " + std::to_string(cfg.sim.stuck_window_steps) +
        " is more than sim.max_steps " + std::to_string(cfg.sim.max_steps) +
        ": no trial can end stuck or be labelled stuck");
}

/// The simulation settings the trials run with: each map/sim variant's of a sweep, or the
/// experiment's own.
std::vector<const SimSettings*> simVariants(const ExperimentConfig& cfg) {
  std::vector<const SimSettings*> out;
  for (const auto& e : cfg.envs) out.push_back(&e.sim);
  if (out.empty()) out.push_back(&cfg.sim);
  return out;
}

/// The planner names (each once, in experiment order, ", "-joined) whose type steps in simulated
/// time (PlannerType::simulated_time: the reactive planners, flown through the closed loop of
/// docs/method.md §5.2) when `reactive`, or whose type does not (CHOMP, OMPL: paths as planned).
std::string plannerNames(const ExperimentConfig& cfg, bool reactive) {
  std::vector<std::string> names;
  for (const auto& pc : cfg.planners)
    if (cfg.registry->get(pc.type).simulated_time == reactive &&
        std::find(names.begin(), names.end(), pc.name) == names.end())
      names.push_back(pc.name);
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

/// Settings that act on some planners only (docs/method.md §5.1, §5.1a; docs/formats.md
/// "Warnings"): a robot radius > 0, which the reactive planners do not plan with (they plan for
/// a point; the judge, CHOMP and OMPL use it), and the multirotor vehicle, which only the
/// reactive planners fly (CHOMP's and OMPL's paths are judged as planned). One warning each,
/// naming the planners it does not act on; given for the largest swept value too.
void noteSettingsSomePlannersIgnore(ExperimentConfig& cfg) {
  double radius = 0;
  bool multirotor = false;
  for (const SimSettings* sim : simVariants(cfg)) {
    radius = std::max(radius, sim->robot_radius_m);
    multirotor = multirotor || sim->vehicle == Vehicle::Multirotor;
  }
  const std::string point_planners = plannerNames(cfg, true);
  if (radius > 0 && !point_planners.empty()) {
    const bool sw = swept(cfg, "sim.robot_radius_m");
    cfg.warnings.push_back(cfg.source + ": " + (sw ? "sweep." : "") +
                           "sim.robot_radius_m: " + (sw ? "up to " : "") + gText(radius) +
                           " m is not planned for by " + point_planners +
                           ": the reactive planners plan for a point (their paths are judged "
                           "with the radius; CHOMP and OMPL plan with it; docs/method.md §5.1)");
  }
  const std::string path_planners = plannerNames(cfg, false);
  if (multirotor && !path_planners.empty())
    cfg.warnings.push_back(cfg.source + ": " + (swept(cfg, "sim.vehicle") ? "sweep." : "") +
                           "sim.vehicle: multirotor has no effect on " + path_planners +
                           ": only the reactive planners fly the vehicle model (CHOMP's and "
                           "OMPL's paths are judged as planned; docs/method.md §5.1a)");
}

/// Swept keys that cannot change a trial (docs/formats.md "Warnings"), one warning per key: the
/// TSDF truncation (no planner reads the TSDF; only `rmpbench map --tsdf-npy` writes that layer),
/// a multirotor field where no point flies the multirotor. The TSDF truncation given in the map
/// block is warned of too. (`gpu_math` swept on a CPU run: the preflight, which knows the device.)
void noteSweptKeysWithoutEffect(const nlohmann::json& map_doc, ExperimentConfig& cfg) {
  const std::string same = "; its sweep points run the same trials";
  const std::string tsdf =
      ": has no effect: no planner reads the TSDF (only rmpbench map --tsdf-npy writes it)";
  if (swept(cfg, "map.tsdf_truncation_vox"))
    cfg.warnings.push_back(cfg.source + ": sweep.map.tsdf_truncation_vox" + tsdf + same);
  else if (map_doc.is_object() && map_doc.contains("tsdf_truncation_vox"))
    cfg.warnings.push_back(cfg.source + ": map.tsdf_truncation_vox" + tsdf);
  bool multirotor = false;
  for (const SimSettings* sim : simVariants(cfg))
    multirotor = multirotor || sim->vehicle == Vehicle::Multirotor;
  if (!multirotor)
    for (const char* key : {"vehicle_tau_s", "vehicle_thrust_min_mps2", "vehicle_thrust_max_mps2",
                            "vehicle_tilt_max_deg", "gravity_mps2"})
      if (swept(cfg, std::string("sim.") + key))
        cfg.warnings.push_back(cfg.source + ": sweep.sim." + key +
                               ": has no effect with sim.vehicle point-mass (only multirotor "
                               "reads it)" +
                               same);
}

}  // namespace

ExperimentConfig parseExperiment(const nlohmann::json& doc, const std::string& source,
                                 const std::string& base_dir, const PlannerRegistry* registry,
                                 std::shared_ptr<WorldFileCache> world_files) {
  ExperimentConfig cfg;
  cfg.world_files =
      world_files != nullptr ? std::move(world_files) : std::make_shared<WorldFileCache>();
  cfg.document = doc;
  cfg.base_dir = base_dir;
  cfg.source = source;
  cfg.registry = registry != nullptr ? registry : &PlannerRegistry::instance();
  try {
    const JsonIn root(doc, "");
    if (root.has("geometry") && !root.has("planners"))  // the likeliest mix-up: say what it is
      throw InputError(
          "a world file (it has \"geometry\"), not an experiment; name it in an "
          "experiment's \"world\": {\"files\": [...]} (docs/formats.md)");
    root.requireObject({"format_version", "name", "description", "world", "map", "sim", "planners",
                        "checker", "output", "sweep"});
    if (root.has("format_version") && root.at("format_version").integer(0, 1000) != 1)
      root.at("format_version").fail("unsupported (this build reads format_version 1)");
    if (root.has("name")) {
      cfg.name = root.at("name").string();
      if (cfg.name.find_first_not_of(" \t") == std::string::npos)
        root.at("name").fail(
            "must not be empty (it labels progress lines and summaries; leave \"name\" out for "
            "\"experiment\")");
    }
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
        root.at("checker").fail("unknown checker '" + cfg.checker + "' " +
                                expectedOneOf(cfg.checker, {"auto", "analytic", "fcl"}));
    }
    if (root.has("output")) {  // what trial records keep beyond the metrics (path_store.h)
      const JsonIn out = root.at("output");
      out.requireObject({"paths"});
      if (out.has("paths")) cfg.keep_paths = out.at("paths").boolean();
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
        type = &cfg.registry->get(pc.type);
      } catch (const InputError& e) {
        p.at("type").fail(e.what());
      }
      pc.name = p.has("name") ? p.at("name").string() : pc.type;
      if (p.has("name")) checkPlannerName(p.at("name"), pc.name);
      if (!names.insert(pc.name).second)
        (p.has("name") ? p.at("name") : p)
            .fail("duplicate planner name '" + pc.name + "'" +
                  (p.has("name") ? "" : " (the type, as no name is given)") +
                  "; give each planner its own \"name\"");
      pc.params = type->schema.parse(p, {"name", "type"});
      if (type->check)  // rules across fields: "planners[2].min_range_m: 10 m must be < ..."
        if (const auto c = type->check(pc.params))
          JsonIn(p.value(), p.path() + "." + c->param).fail(c->value + " " + c->rule);
      cfg.planners.push_back(std::move(pc));
    }
    if (root.has("sweep"))
      expandSweep(root.at("sweep"), root.has("map") ? root.at("map").value() : empty,
                  root.has("sim") ? root.at("sim").value() : empty, cfg);
    // Settings without effect, once the sweep is known (docs/formats.md "Warnings").
    if (root.at("world").has("p_csg") && cfg.generator.kind != "csg" &&
        !swept(cfg, "world.generator"))  // only csg draws CSG nodes
      cfg.warnings.push_back(source + ": world.p_csg: has no effect with the " +
                             cfg.generator.kind + " generator (only \"generator\": \"csg\" " +
                             "draws CSG nodes)");
    noteSimSettingsWithoutEffect(sim, cfg);
    noteSweptKeysWithoutEffect(root.has("map") ? root.at("map").value() : empty, cfg);
    noteSettingsSomePlannersIgnore(cfg);
  } catch (const InputError& e) {
    throw InputError(source + ": " + e.what());
  }
  return cfg;
}

ExperimentConfig loadExperiment(const std::string& path, const PlannerRegistry* registry) {
  const auto dir = std::filesystem::path(path).parent_path().string();
  return parseExperiment(readJsonFile(path), path, dir.empty() ? "." : dir, registry);
}

double voxelsAcrossArena(const World& world, double voxel_size_m) {
  return std::max(1.0, std::ceil(world.bounds.extent().minCoeff() / voxel_size_m - 1e-9));
}

double largestVoxelSize(const World& world, int voxels) {
  // voxelsAcrossArena >= n exactly below extent / (n - 1): that bound, rounded down to 6
  // significant digits, then stepped down while the rounding of the check itself refuses it.
  const double extent = world.bounds.extent().minCoeff();
  if (voxels <= 1) return std::numeric_limits<double>::infinity();
  const double bound = extent / (voxels - 1);
  const double unit = std::pow(10.0, std::floor(std::log10(bound)) - 5);
  double x = std::floor(bound / unit) * unit;
  while (x > 0 && voxelsAcrossArena(world, x) < voxels) x -= unit;
  return x;
}

std::shared_ptr<const World> sharedWorld(const ExperimentConfig& cfg, const WorldSpec& spec) {
  std::shared_ptr<const World> made;
  std::string label;
  if (!spec.file.empty()) {
    // The world the parse read (no copy); a spec made otherwise (not by parseExperiment) reads
    // its file.
    made = spec.loaded != nullptr ? std::shared_ptr<const World>(spec.loaded, &spec.loaded->world)
                                  : std::make_shared<const World>(loadWorld(spec.file));
    label = spec.file;
  } else {
    GeneratorConfig g = cfg.generator;
    g.obstacles = spec.obstacles;
    g.seed = spec.seed;
    try {
      made = std::make_shared<const World>(generateWorld(g));
    } catch (const GeneratorError& e) {  // "e.json: world.keepout_m: cannot place ..."
      throw InputError((cfg.source.empty() ? "" : cfg.source + ": ") +
                       generatorFieldPath(e.field()) + ": " + e.detail() + " (world " + spec.id +
                       ")");
    }
    label = "world " + spec.id;
  }
  const World& world = *made;
  // "e.json: FIELD: world o10-s0: start: ...": the file, then the field where a sim value is
  // what the world breaks (as every experiment error), else the world.
  const std::string file = cfg.source.empty() ? "" : cfg.source + ": ";
  auto swept = [&](const char* key) {  // "sweep.sim.X" where a sweep sets it for this world copy
    return spec.env >= 0 && cfg.envs[static_cast<size_t>(spec.env)].values.contains(key);
  };
  try {
    checkEndpoints(world, simFor(cfg, spec).robot_radius_m, label,
                   swept("sim.robot_radius_m") ? "sweep.sim.robot_radius_m" : "sim.robot_radius_m",
                   /*radius_first=*/true);
  } catch (const InputError& e) {
    throw InputError(file + e.what());
  }
  // A goal the judge counts as reached at the start (trial_world.cpp: within goal_tolerance_m)
  // would be a success of 0 m: refused, as the preflight's other world checks.
  const double tolerance = simFor(cfg, spec).goal_tolerance_m;
  const double apart = (world.goal_m - world.start_m).norm();
  if (apart <= tolerance + 1e-9) {
    std::ostringstream m;  // %g
    m << file << (swept("sim.goal_tolerance_m") ? "sweep." : "")
      << "sim.goal_tolerance_m: " << label << ": goal: " << pointText(world.goal_m) << " is within "
      << tolerance << " m of the start " << pointText(world.start_m) << " (" << apart
      << " m apart): the trial would succeed without moving";
    throw InputError(m.str());
  }
  return made;
}

World materializeWorld(const ExperimentConfig& cfg, const WorldSpec& spec) {
  return *sharedWorld(cfg, spec);
}

}  // namespace rmpbench
