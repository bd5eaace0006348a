#pragma once
#include <string>
#include <utility>

#include "rmpbench/core/error.h"
/// Random world generators (docs/method.md §2). `reference`: the paper protocol (spheres/boxes,
/// union). `csg`: the same plus random intersection/difference nodes. A world is a pure function of
/// (config, seed).
#include <cstdint>
#include <string>

#include "rmpbench/worlds/world.h"

namespace rmpbench {

struct GeneratorConfig {
  std::string kind = "reference";  ///< "reference" | "csg"
  int obstacles = 50;              ///< number of accepted obstacles (>= 0)
  uint64_t seed = 0;
  Aabb bounds{Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(10.4, 10.4, 10.4)};
  double wall_thickness_m = 0.2;  ///< 0 = no walls
  Eigen::Vector3d start_m{1, 1, 1};
  Eigen::Vector3d goal_m{9, 9, 9};
  double p_sphere = 0.5;  ///< probability an obstacle is a sphere
  double sphere_radius_mean_m = 1.0, sphere_radius_std_m = 0.2;
  double box_side_mean_m = 2.0, box_side_std_m = 0.2;
  double min_size_m = 0.05;  ///< draws below this are redrawn
  double keepout_m = 1.0;    ///< reject obstacles whose surface is this close to start/goal
  double p_csg = 0.3;        ///< csg only: probability an obstacle becomes a CSG node
  // Moving obstacles (docs/method.md §2.8) [ours]. Drawn after the static layout from their own
  // stream (Rng::derive(seed, kMovingStream)): the geometry is the static world of the same
  // seed, and moving_fraction = 0 gives it exactly.
  double moving_fraction = 0.0;  ///< fraction of the primitive obstacles that move (rounded)
  std::string moving_motion = "back-and-forth";  ///< "back-and-forth" | "linear"
  double moving_speed_min_mps = 0.2;             ///< speeds uniform in [min, max]
  double moving_speed_max_mps = 1.0;
  double moving_range_m = 2.0;  ///< back-and-forth: length of the track (random direction)
};

/// Rng::derive index of the moving-obstacle stream.
constexpr uint64_t kMovingStream = 0x6d6f76696e67ULL;

/// A generator setting that cannot work: an InputError "generator: FIELD: DETAIL", with the
/// field (GeneratorConfig's name) and the detail (values and bound) apart, so that an experiment
/// names its JSON path ("e.json: world.keepout_m: ...") and `rmpbench world` its option.
class GeneratorError : public InputError {
 public:
  GeneratorError(std::string field, std::string detail)
      : InputError("generator: " + field + ": " + detail),
        field_(std::move(field)),
        detail_(std::move(detail)) {}
  const std::string& field() const { return field_; }
  const std::string& detail() const { return detail_; }

 private:
  std::string field_, detail_;
};

/// The checks generateWorld makes before drawing (GeneratorError naming the field): for readers
/// of a config that check it as they read it, before any world is generated.
void checkGeneratorConfig(const GeneratorConfig& config);
/// Validates the config (GeneratorError naming the field) and generates the world; a config
/// whose obstacles cannot all be placed is a GeneratorError on keepout_m.
World generateWorld(const GeneratorConfig& config);
/// Statistics of a generation run (for tests and reports).
struct GeneratorStats {
  int spheres = 0, boxes = 0, csg_nodes = 0, rejected = 0;
  int moving = 0;  ///< primitives given a motion
};
World generateWorld(const GeneratorConfig& config, GeneratorStats* stats);

}  // namespace rmpbench
