#pragma once
/// Experiment files: which worlds (generated or from files), which map, which simulation settings
/// and which planners (each with declared parameters). Parsed strictly (errors name the path).
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "rmpbench/core/params.h"
#include "rmpbench/map/voxel_map.h"
#include "rmpbench/sim/sim_settings.h"
#include "rmpbench/worlds/generator.h"

namespace rmpbench {

class PlannerRegistry;

/// One planner of an experiment: a unique display name, a registered type, validated parameters.
struct PlannerConfig {
  std::string name;
  std::string type;
  ParamValues params;
};

/// Most worlds one experiment may list (our choice: bounds memory before anything runs;
/// docs/formats.md).
constexpr size_t kMaxWorlds = 1000000;

/// One world of an experiment: generated (obstacles, seed) or loaded from a file.
struct WorldSpec {
  std::string id;         ///< "o100-s7" or the file path as written; part of every trial key
  int obstacles = 0;      ///< generated: obstacle count; file: primitive count of its geometry
  uint64_t seed = 0;      ///< generated: world seed; file: index in the list
  std::string file;       ///< empty for generated worlds
  std::string file_hash;  ///< file: FNV-1a of its bytes (part of the resolved experiment)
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
  std::vector<PlannerConfig> planners;
  nlohmann::json document;  ///< the experiment file as read
  /// The planner types the planners were parsed against (never null after parsing).
  const PlannerRegistry* registry = nullptr;
};

/// Parses an experiment document. Relative world files are resolved against `base_dir` and read
/// (primitive count, content hash): a missing file is an InputError naming it. Planner types come
/// from `registry` (the built-in registry when null).
ExperimentConfig parseExperiment(const nlohmann::json& doc, const std::string& source,
                                 const std::string& base_dir = ".",
                                 const PlannerRegistry* registry = nullptr);
ExperimentConfig loadExperiment(const std::string& path, const PlannerRegistry* registry = nullptr);

/// The world of a spec (generated deterministically, or loaded); InputError naming the world if
/// start or goal lies outside the arena or inside an obstacle.
World materializeWorld(const ExperimentConfig& config, const WorldSpec& spec);

/// The experiment as it will run: every world, map, sim and planner value resolved (no file
/// cosmetics such as "description"); canonical (sorted keys), so equal experiments dump equal.
nlohmann::json resolvedExperiment(const ExperimentConfig& config);
/// Canonical hash of a resolved experiment: 16 hex digits of FNV-1a 64 over its compact dump.
std::string experimentHash(const nlohmann::json& resolved);
/// Why a run stored with `stored` cannot be resumed as `now` ("" if it can): the first few
/// differing fields ("planners[rmp-8].rays: stored 64, now 4096"). Removing planners is allowed.
std::string resumeIncompatibility(const nlohmann::json& stored, const nlohmann::json& now);

}  // namespace rmpbench
