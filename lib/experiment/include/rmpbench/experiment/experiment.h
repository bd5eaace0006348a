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

/// One planner of an experiment: a unique display name, a registered type, validated parameters.
struct PlannerConfig {
  std::string name;
  std::string type;
  ParamValues params;
};

/// One world of an experiment: generated (obstacles, seed) or loaded from a file.
struct WorldSpec {
  std::string id;      ///< "o100-s7" or the file path; part of every trial key
  int obstacles = -1;  ///< generated: obstacle count; file: primitive count
  uint64_t seed = 0;   ///< generated: world seed; file: index in the list
  std::string file;    ///< empty for generated worlds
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
};

/// Parses an experiment document. Relative world files are resolved against `base_dir`.
ExperimentConfig parseExperiment(const nlohmann::json& doc, const std::string& source,
                                 const std::string& base_dir = ".");
ExperimentConfig loadExperiment(const std::string& path);

/// The world of a spec (generated deterministically, or loaded); InputError naming the file if
/// start or goal lies inside an obstacle.
World materializeWorld(const ExperimentConfig& config, const WorldSpec& spec);

}  // namespace rmpbench
