#pragma once
/// Whole reactive trials on the GPU (SPEC §5): per step the ray policy, combineWithAttractor
/// (3×3 pinv in double), integration per SimSettings and the collision check of the step segment
/// against the true world, all on the device; the host only polls for completion every
/// `check_every_steps` steps. No CUDA headers (PIMPL).
#include <Eigen/Core>
#include <vector>

#include "rmpbench/policy/raycast.h"
#include "rmpbench/policy/rmp_math.h"
#include "rmpbench/sim/sim_settings.h"
#include "rmpbench/sim/trial.h"

namespace rmpbench {

class World;
struct VoxelMap;
class GpuMap;

/// One trial of a batch: a ray planner's settings and its start/goal.
struct GpuTrialSpec {
  int num_rays = 1024;    ///< N >= 1
  PolicyParams policy;    ///< preset with overrides
  RaycastParams raycast;  ///< max length = policy radius, voxel-scaled epsilons
  Eigen::Vector3d start_m{1, 1, 1};
  Eigen::Vector3d goal_m{9, 9, 9};
  int world = 0;  ///< index into the worlds of runTrialsGpuMulti (else 0)
};

/// Options of a GPU trial batch.
struct GpuTrialOptions {
  int check_every_steps = 64;  ///< steps per launch between host completion checks
  /// Sampling step of the approximate segment test used for CSG worlds with intersection or
  /// difference (their trials get stats["needs_host_check"] = true).
  double collision_sample_m = 0.005;
};

/// A world with its map, for multi-world batches. Both must outlive the call.
struct GpuTrialWorld {
  const World* world = nullptr;
  const VoxelMap* map = nullptr;    ///< host map: its ESDF is uploaded (unless gpu_map is set)
  const GpuMap* gpu_map = nullptr;  ///< device map to use directly (takes precedence)
};

/// Runs all trials on the device (same world/map). Each PlanResult: outcome, full path_m (start
/// first), steps, planning_time_s = batch device time / number of trials (stats record the batch
/// time and the attribution), stats["needs_host_check"] for CSG worlds. ResourceError if no GPU.
std::vector<PlanResult> runTrialsGpu(const World& world, const VoxelMap& map,
                                     const std::vector<GpuTrialSpec>& specs, const SimSettings& sim,
                                     const GpuTrialOptions& options = {});

/// The same over several worlds in one launch (spec.world indexes `worlds`).
std::vector<PlanResult> runTrialsGpuMulti(const std::vector<GpuTrialWorld>& worlds,
                                          const std::vector<GpuTrialSpec>& specs,
                                          const SimSettings& sim,
                                          const GpuTrialOptions& options = {});

}  // namespace rmpbench
