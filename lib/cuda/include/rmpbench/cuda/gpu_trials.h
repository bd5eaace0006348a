#pragma once
/// Whole reactive trials of the ray planner on the GPU (docs/method.md §5): per step the
/// observation clock, the ray policy from the held observation's origin, combineWithAttractor
/// (3×3 pinv in double), then the closed-loop step of rmpbench/sim/closed_loop.h — the same
/// source lines as simulateReactive on the host (integration per SimSettings, goal / stuck /
/// timeout bookkeeping) — and the collision check of the step's segment against the true world,
/// all on the device; the host only polls for completion every `check_every_steps` steps. No CUDA
/// headers (PIMPL).
#include <Eigen/Core>
#include <vector>

#include "rmpbench/cuda/gpu_math.h"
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
  /// Time between observations (s; ObservationClock): in between, the rays are traced from the
  /// latest observation's origin, as FieldRaySource does. 0 = observe every step.
  double observation_period_s = 0;
  /// Arithmetic of the rays (docs/method.md "GPU arithmetic modes"); trilinear lookup and grids
  /// of ≥ 2³¹ voxels run Exact whatever is set.
  GpuMath math = GpuMath::Exact;
};

/// Options of a GPU trial batch.
struct GpuTrialOptions {
  int check_every_steps = 64;  ///< steps per launch between host completion checks
  /// Sampling step (m) of the approximate segment test used for CSG worlds with intersection or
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
/// first), steps, and
/// - planning_time_s: this trial's own device time, the %globaltimer nanoseconds its block spent
///   in its policy (observation, ray tracing and reduction, combination) and integration
///   sections, as on the host (docs/method.md §5); blocks share the GPU, so it is wall time on a
///   shared device, not a cost in isolation;
/// - stats["timers"] = {"policy", "integrate", "collision"} (s), "collision" being the judging
///   (segment check, goal and stuck tests), excluded from planning_time_s;
/// - stats["batch_time_s"] (wall time of the whole batch on the device, CUDA events) and
///   stats["batch_trials"] (trials in the batch): a figure of the batch, never divided among its
///   trials;
/// - stats["device"] = "gpu", stats["gpu_launches"], stats["needs_host_check"] for CSG worlds.
/// ResourceError if no GPU; InputError if a world has moving obstacles (World::isDynamic: the
/// device judges static worlds only, docs/method.md §5.3).
std::vector<PlanResult> runTrialsGpu(const World& world, const VoxelMap& map,
                                     const std::vector<GpuTrialSpec>& specs, const SimSettings& sim,
                                     const GpuTrialOptions& options = {});

/// The same over several worlds in one launch (spec.world indexes `worlds`).
std::vector<PlanResult> runTrialsGpuMulti(const std::vector<GpuTrialWorld>& worlds,
                                          const std::vector<GpuTrialSpec>& specs,
                                          const SimSettings& sim,
                                          const GpuTrialOptions& options = {});

}  // namespace rmpbench
