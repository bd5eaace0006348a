#pragma once
/// World files (JSON, docs/method.md §2, docs/formats.md): strict reading (unknown keys, wrong
/// types, non-finite numbers, non-positive sizes, inverted bounds, a `format_version` other than
/// 1 are InputErrors naming the JSON path) and writing (with `"format_version": 1`).
#include <nlohmann/json.hpp>
#include <string>

#include "rmpbench/worlds/world.h"

namespace rmpbench {

class JsonIn;
struct GeneratorConfig;

/// The `moving` object of generated worlds in experiment files (docs/formats.md): fraction,
/// motion, speed_min_mps, speed_max_mps, range_m into `config` (InputError naming the field).
void movingGeneratorFromJson(const JsonIn& in, GeneratorConfig& config);
/// Its resolved form (every field), for experiment.json.
nlohmann::json movingGeneratorToJson(const GeneratorConfig& config);
/// Deepest CSG nesting a world file may have: the geometry root is level 1 (our choice: generated
/// worlds use at most 3; recursion over the tree stays shallow; docs/formats.md).
constexpr int kMaxCsgDepth = 64;

/// Parses a world document; `source` (a file name) prefixes error messages.
World worldFromJson(const nlohmann::json& doc, const std::string& source = "world");
/// Canonical JSON of a world (stable key order and number formatting: byte-identical output),
/// with `"format_version": 1`.
nlohmann::json worldToJson(const World& world);
World loadWorld(const std::string& path);
/// InputError unless start and goal lie in the free interior with more than `robot_radius_m`
/// clearance at t = 0 (what every command that plans a trial in a world requires;
/// docs/architecture.md "Errors"): "LABEL: start: (x, y, z) m is outside the arena (..) .. (..) m",
/// "... is inside an obstacle", or, clear of every obstacle but not by the radius, "... is within
/// RADIUS_NAME r m of an obstacle (clearance c m)". Numbers as %g (pointText). `radius_first`
/// (an experiment, where RADIUS_NAME is a field: "sim.robot_radius_m"): the field leads, as in
/// every experiment error, "RADIUS_NAME: LABEL: start: (x, y, z) m is within r m of an obstacle
/// (clearance c m)".
void checkEndpoints(const World& world, double robot_radius_m, const std::string& label,
                    const std::string& radius_name = "the robot radius", bool radius_first = false);
/// "(x, y, z) m", each coordinate as %g: the one form of a point in the world's messages.
std::string pointText(const Eigen::Vector3d& p);
/// Writes atomically (temp file + rename), 2-space indented, trailing newline.
void saveWorld(const std::string& path, const World& world);

}  // namespace rmpbench
