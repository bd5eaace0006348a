#pragma once
/// Experiment files: which worlds (generated or from files), which map, which simulation settings
/// and which planners (each with declared parameters). Parsed strictly (errors name the path).
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "rmpbench/core/params.h"
#include "rmpbench/map/voxel_map.h"
#include "rmpbench/sim/sim_settings.h"
#include "rmpbench/worlds/generator.h"

namespace rmpbench {

class PlannerRegistry;
class WorldFileCache;
struct LoadedWorldFile;

/// One planner of an experiment: a unique display name, a registered type, validated parameters.
struct PlannerConfig {
  std::string name;
  std::string type;
  ParamValues params;
  /// Sweep: a derived config runs at `point_values` (the point's values of this planner's keys
  /// and of the map/sim keys; points that agree on them share one config), with `params` = the
  /// declared values with those overrides; `point` = the first sweep point (index into
  /// ExperimentConfig::points) it stands for, -1 = the planner as declared.
  int point = -1;
  nlohmann::json point_values;
  nlohmann::json declared;  ///< sweep-derived configs: the declared params (resolved file)
};

/// Most worlds one experiment may list (our choice: bounds memory before anything runs;
/// docs/formats.md).
constexpr size_t kMaxWorlds = 1000000;

/// Fewest voxels a map may have across each axis of the arena (our choice, docs/formats.md): a
/// floor against plainly unusable values, not a quality bar (20 m voxels in the 10.4 m arena once
/// ran every trial into an instant "collision"); the committed experiments' coarsest axis has 6
/// (the office world's 3 m height at 0.5 m), the paper's sizes give 52 to 208.
constexpr int kMinVoxelsAcross = 4;
/// Voxels of `voxel_size_m` across the shortest axis of `world`'s arena (the count a map of it
/// has there, at least 1); the preflight refuses fewer than kMinVoxelsAcross, `map` warns.
double voxelsAcrossArena(const World& world, double voxel_size_m);
/// The largest voxel size, at 6 significant digits, that leaves at least `voxels` voxels across
/// by voxelsAcrossArena's rounding (3.46666 m for 4 in the 10.4 m arena: ceil(10.4 / 3.46666) =
/// 4, while 3.46667 m leaves 3): the bound the preflight's refusal states.
double largestVoxelSize(const World& world, int voxels);

/// One world of an experiment: generated (obstacles, seed) or loaded from a file.
struct WorldSpec {
  std::string id;         ///< "o100-s7" or the file path as written; part of every trial key
  int obstacles = 0;      ///< generated: obstacle count; file: primitive count of its geometry
  uint64_t seed = 0;      ///< generated: world seed; file: index in the list
  std::string file;       ///< empty for generated worlds
  std::string file_hash;  ///< file: FNV-1a of its bytes (part of the resolved experiment)
  /// file: the world as the parse read it (the bytes of file_hash), shared by the spec's sweep
  /// copies: what materializeWorld returns, so the file is not read again (world_files.h).
  std::shared_ptr<const LoadedWorldFile> loaded;
  /// Sweep over map./sim. keys: the map and sim variant (index into ExperimentConfig::envs) this
  /// copy of the world runs with; -1 = the experiment's own map and sim.
  int env = -1;
};

/// One point of a sweep: a value for every swept dotted key (docs/formats.md "sweep").
struct SweepPoint {
  nlohmann::json values;  ///< {"rmp-ray.eta_rep": 44, "map.voxel_size": 0.1}
  int env = -1;           ///< its map/sim variant (ExperimentConfig::envs); -1 if none is swept
};

/// The map and simulation settings of one assignment of the swept map./sim. keys.
struct SweepEnv {
  nlohmann::json values;  ///< the map./sim. keys of the point(s) using it
  MapOptions map;
  nlohmann::json map_values;
  SimSettings sim;
  nlohmann::json sim_values;
};

struct ExperimentConfig {
  std::string name = "experiment";
  GeneratorConfig generator;      ///< base config for generated worlds
  std::vector<WorldSpec> worlds;  ///< every world, in a fixed order
  MapOptions map;
  nlohmann::json map_values;  ///< the "map" parameters, resolved, for result files
  SimSettings sim;
  nlohmann::json sim_values;     ///< the sim parameters as declared, for result files
  std::string checker = "auto";  ///< collision judge: auto | analytic | fcl
  bool keep_paths =
      false;  ///< "output": {"paths": true}: trial records keep the path (path_store.h)
  /// Every planner config that runs: the declared planners, each planner named by a sweep key
  /// expanded into one derived config per sweep point (same name, `point` set).
  std::vector<PlannerConfig> planners;
  nlohmann::json sweep;            ///< resolved sweep (mode, keys, points); null without one
  std::vector<SweepPoint> points;  ///< sweep points in a fixed order; empty without a sweep
  std::vector<SweepEnv> envs;      ///< distinct map/sim variants; empty unless map./sim. swept
  nlohmann::json document;         ///< the experiment file as read
  std::string base_dir = ".";      ///< relative world files are read from here
  /// The experiment file as named: the first part of the errors found after parsing (a world's
  /// start or goal, its map), as of those found while parsing. Not part of the resolved experiment.
  std::string source;
  /// Settings that have no effect, one line each ("e.json: world.p_csg: ..."; docs/formats.md
  /// "Warnings"): runExperiment prints them as "rmpbench: warning: ..." once everything is checked.
  std::vector<std::string> warnings;
  /// The planner types the planners were parsed against (never null after parsing).
  const PlannerRegistry* registry = nullptr;
  /// The world files the parse read (never null after parsing): another parse of the same files
  /// given it reads only those changed since (world_files.h).
  std::shared_ptr<WorldFileCache> world_files;
};

/// Parses an experiment document. Relative world files are resolved against `base_dir` and read,
/// each once (the world, its primitive count, its content hash; kept in WorldSpec::loaded): a
/// missing file is an InputError naming it. Planner types come from `registry` (the built-in
/// registry when null). `world_files` (a new cache when null): the reads of earlier parses, for a
/// caller that parses the same files again (docs/architecture.md "World files").
ExperimentConfig parseExperiment(const nlohmann::json& doc, const std::string& source,
                                 const std::string& base_dir = ".",
                                 const PlannerRegistry* registry = nullptr,
                                 std::shared_ptr<WorldFileCache> world_files = nullptr);
ExperimentConfig loadExperiment(const std::string& path, const PlannerRegistry* registry = nullptr);

/// Whether planner config `pc` runs on world `spec` (a derived config runs on the copies of the
/// worlds with its point's map/sim variant only).
bool runsOn(const ExperimentConfig& config, const PlannerConfig& pc, const WorldSpec& spec);
/// The sweep point of that trial ({dotted key: value}), null outside sweeps. A planner that no
/// sweep key names gets the map/sim keys of its world copy only.
nlohmann::json trialPoint(const ExperimentConfig& config, const PlannerConfig& pc,
                          const WorldSpec& spec);
/// Map options and simulation settings of a world copy (its sweep variant, or the experiment's).
const MapOptions& mapFor(const ExperimentConfig& config, const WorldSpec& spec);
const SimSettings& simFor(const ExperimentConfig& config, const WorldSpec& spec);
/// Every dotted name a sweep may set in this experiment ("<planner name>.<param>", "map.*",
/// "sim.*"), with its declaration.
std::vector<ParamSection> sweepSections(const ExperimentConfig& config,
                                        std::vector<ParamSchema>& storage);
/// Reads the "sweep" block (docs/formats.md) into config.sweep/points/envs and expands
/// config.planners and config.worlds; `map_doc`/`sim_doc` are the experiment's blocks as written.
/// Errors name the sweep key.
void expandSweep(const JsonIn& sweep, const nlohmann::json& map_doc, const nlohmann::json& sim_doc,
                 ExperimentConfig& config);

/// The world of a spec (generated deterministically, or the file's world as the parse read it:
/// the file is not read again); InputError "SOURCE: WORLD: start:
/// ..." (config.source, then "world o50-s0" or the world file) if start or goal lies outside the
/// arena, inside an obstacle or within sim.robot_radius_m of one (checkEndpoints).
World materializeWorld(const ExperimentConfig& config, const WorldSpec& spec);
/// The same world, checked the same way, shared rather than copied: a file world's is the parse's
/// own (WorldSpec::loaded, the one object for every sweep copy of it; the preflight keeps these).
std::shared_ptr<const World> sharedWorld(const ExperimentConfig& config, const WorldSpec& spec);

/// The experiment as it will run: every world, map, sim and planner value resolved (no file
/// cosmetics such as "description"); canonical (sorted keys), so equal experiments dump equal.
nlohmann::json resolvedExperiment(const ExperimentConfig& config);
/// Canonical hash of a resolved experiment: 16 hex digits of FNV-1a 64 over the compact dump of
/// its identity form, where a grid sweep's value lists and points are sorted (the order of a grid
/// axis's values is no part of the experiment; docs/formats.md "sweep").
std::string experimentHash(const nlohmann::json& resolved);
/// Why a run stored with `stored` cannot be resumed as `now` ("" if it can): the first few
/// differing fields of their identity forms ("planners[rmp-8].rays: stored 64, now 4096"; a grid
/// axis reordered is no difference). Removing planners is allowed.
std::string resumeIncompatibility(const nlohmann::json& stored, const nlohmann::json& now);

}  // namespace rmpbench
