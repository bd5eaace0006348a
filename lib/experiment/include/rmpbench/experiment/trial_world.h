#pragma once
/// What every trial of one world shares: the true world, its voxel map and its collision judge,
/// built once by one helper for every planner of that world, CPU and GPU alike; and the runner's
/// one verdict on a returned path.
#include <memory>

#include "rmpbench/map/voxel_map.h"
#include "rmpbench/sim/collision.h"
#include "rmpbench/sim/trial.h"
#include "rmpbench/worlds/world.h"

namespace rmpbench {

struct ExperimentConfig;

/// A world with its map and checker. Not copyable or movable: contexts point into it.
struct TrialWorld {
  World world;
  VoxelMap map;
  std::unique_ptr<CollisionChecker> checker;

  TrialWorld() = default;
  TrialWorld(const TrialWorld&) = delete;
  TrialWorld& operator=(const TrialWorld&) = delete;
  /// The planning context of a trial on this world (world, map and checker never null).
  PlanningContext context(const SimSettings& sim, uint64_t seed) const;
};

/// Builds map (single-threaded: the runner parallelizes over worlds) and checker of `world`.
std::unique_ptr<TrialWorld> buildTrialWorld(World world, const MapOptions& map,
                                            const std::string& checker);
/// The same with the experiment's map options and checker.
std::unique_ptr<TrialWorld> buildTrialWorld(World world, const ExperimentConfig& config);

/// The runner's verdict on a planner's result, judged once for every planner: a path that
/// collides anywhere (per the world's checker) is Collision; a claimed Success whose path does
/// not start at the start or end within goal_tolerance_m of the goal is NoSolution; otherwise
/// the planner's own outcome.
Outcome judgeTrial(const TrialWorld& tw, const SimSettings& sim, const PlanResult& result);

}  // namespace rmpbench
