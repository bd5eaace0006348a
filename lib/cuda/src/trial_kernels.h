#pragma once
/// Internal: whole reactive trials on the device (trial_kernels.cu). A trial's loop state is the
/// host's (closed_loop.h LoopState), advanced by the same loopIntegrate / loopJudge source lines.
#include <cuda_runtime_api.h>

#include "rmpbench/map/field_view.h"
#include "rmpbench/policy/observation.h"
#include "rmpbench/policy/raycast.h"
#include "rmpbench/policy/rmp_math.h"
#include "rmpbench/sim/closed_loop.h"
#include "rmpbench/worlds/flat_world.h"

namespace rmpbench::cuda_detail {

using namespace ::rmpbench::flat;  // NOLINT(google-build-using-namespace)

/// A world of a trial batch: its ESDF on the device and its flattened geometry.
struct TrialWorldDev {
  FieldView esdf;
  FlatWorldView world;
  const unsigned short* esdf_half = nullptr;  ///< the ESDF as half bits (fast_half trials only)
};

/// One trial: the ray planner's settings and its start and goal.
struct TrialSpecDev {
  PolicyParams policy;
  RaycastParams raycast;
  int num_rays = 0;
  int world = 0;
  float scale = 1.f;                ///< weight of each ray's pair (1/N when normalizing)
  double observation_period_s = 0;  ///< ObservationClock period (0 = every step)
  int math = 0;                     ///< GpuMathKind: 0 exact, 1 fast, 2 fast on esdf_half
  double start_m[3] = {0, 0, 0}, goal_m[3] = {0, 0, 0};
};

/// One trial's state on the device.
struct TrialStateDev {
  LoopState loop;          ///< the closed loop, as simulateReactive's
  ObservationClock clock;  ///< when the rays are traced from a new origin
  Vec3f x_obs_m;           ///< origin of the held observation
  int observations;        ///< observations taken
  int path_len;            ///< points written (start included)
  int approx_collision;    ///< 1 if the collision test was sampled (not exact)
  /// %globaltimer nanoseconds of this trial's own sections (the block's thread 0 reads the timer
  /// around them): observation + obstacle sum + combination, integration, judging.
  unsigned long long policy_ns, integrate_ns, collision_ns;
};

constexpr int kTrialBlock = 256;

/// Initializes states (at rest at start, path[0] = start).
void launchTrialInit(const TrialSpecDev* specs, int num_trials, const SimSettings& sim,
                     TrialStateDev* states, double* paths, int path_stride, cudaStream_t stream);
/// Advances every running trial by up to `steps` steps; increments *done for each trial that
/// finishes. Block b runs trial order[b]. `collision_sample_m`: sampling step of the approximate
/// segment test of worlds that are not unions of primitives.
void launchTrialSteps(const TrialSpecDev* specs, const TrialWorldDev* worlds, TrialStateDev* states,
                      double* paths, int path_stride, const int* order, int num_trials,
                      const Vec3f* dirs, const SimSettings& sim, double collision_sample_m,
                      int steps, unsigned* done, cudaStream_t stream);

}  // namespace rmpbench::cuda_detail
