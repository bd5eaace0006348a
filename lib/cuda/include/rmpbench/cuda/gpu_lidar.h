#pragma once
/// LiDAR scans and the beam policy on the GPU (docs/method.md §7.4): the same beam.h and
/// flat_raycast.h source as the CPU scan, one thread per beam; the beam policy summed on the
/// device by the shared accumulator (accumulateRay), only (ΣA, ΣAf) come back. Buffers are
/// allocated at construction (none per scan or evaluation). No CUDA headers (PIMPL).
#include <memory>
#include <vector>

#include "rmpbench/cuda/gpu.h"
#include "rmpbench/lidar/sensor.h"
#include "rmpbench/policy/rmp_math.h"
#include "rmpbench/sim/lidar_source.h"
#include "rmpbench/sim/sim_settings.h"
#include "rmpbench/sim/trial.h"

namespace rmpbench {

class GpuLidar final : public LidarScanner {
 public:
  /// The model's beam table and the flattened world are uploaded once; `max_pairs` sizes the
  /// buffers of evaluatePairs (0 = the model's beam count). InputError for a world the ray cast
  /// cannot take.
  GpuLidar(const LidarModel& model, const flat::FlatWorld& world, uint64_t seed, GpuStream& stream,
           int max_pairs = 0);
  ~GpuLidar() override;
  GpuLidar(const GpuLidar&) = delete;  ///< NOTE: owns device and pinned buffers
  GpuLidar& operator=(const GpuLidar&) = delete;

  /// Replaces the world (a moving world's snapshot; may allocate when it grows).
  void setWorld(const flat::FlatWorld& world);
  /// A scan on the device, copied back: ranges[i] as simulateScan (−1: no return). Blocking.
  void scan(double t_s, const double x_m[3], const double v_mps[3], uint64_t scan,
            float* ranges) override;
  /// Simulates a scan on the device from (x_m, v_mps) and sums the beam policy of its returned
  /// beams at velocity vel_mps (pairs as beamPair, scale 1, or 1/beams when the policy
  /// normalizes by rays). Blocking; only the sum is read back.
  RmpSum scanAndEvaluate(const double x_m[3], const double v_mps[3], uint64_t scan,
                         const PolicyParams& policy, Vec3f vel_mps);
  /// Uploads a range image (one float per beam in model order, −1: no return, as a real sensor
  /// delivers it: the beam directions stay on the device) and sums the beam policy of its returns
  /// seen from (x_m, v_mps) at velocity vel_mps. From rangeStaging() (pinned) the upload is
  /// fastest; any host pointer works. Blocking.
  RmpSum evaluateRanges(const float* ranges, const double x_m[3], const double v_mps[3],
                        const PolicyParams& policy, Vec3f vel_mps);
  /// A pinned host buffer of beams() floats for evaluateRanges.
  float* rangeStaging();
  /// Uploads n host pairs and sums their beam policy at vel_mps on the device (the single query
  /// of a real sensor's scan, upload included). n <= max_pairs. Blocking.
  RmpSum evaluatePairs(const Vec3f* dir_W, const float* distance_m, int n,
                       const PolicyParams& policy, Vec3f vel_mps, float scale = 1.f);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// One closed-loop trial of a LiDAR batch (runLidarTrialsGpu).
struct GpuLidarTrialSpec {
  Eigen::Vector3d start_m{1, 1, 1};
  Eigen::Vector3d goal_m{9, 9, 9};
  int world = 0;      ///< index into the batch's worlds
  uint64_t seed = 0;  ///< the trial's noise stream (PlanningContext::seed, as CpuLidarScanner)
};

/// Options of a LiDAR trial batch.
struct GpuLidarBatchOptions {
  int check_every_steps = 64;  ///< control steps between host completion checks
  /// Time between scans (s); 0 = the sensor's 1/rate_hz (LidarPlannerOptions).
  double observation_period_s = 0;
  /// Sampling step (m) of the segment test of CSG worlds with intersection or difference.
  double collision_sample_m = 0.005;
};

/// Whole closed-loop trials of the LiDAR planner on the device (docs/method.md §7.4), the same
/// source lines as the CPU planner (LidarScanSource + ObstacleReactivePolicy + simulateReactive):
/// per control step, for every running trial, the scan (when the sensor clock says so, from the
/// analytic world at the scan's time: one flattened snapshot per scan of the shared schedule for a
/// world with moving primitives, uploaded before the loop), the beam policy of the held scan
/// (latency honoured), the attractor and combination, the vehicle step (closed_loop.h) and the
/// judging of the step's segment (static part exact, each moving primitive moving linearly over
/// the step). No allocation or transfer in the step loop; the host polls a mapped counter every
/// check_every_steps steps. Results in spec order: outcome, path_m, steps, planning_time_s (the
/// trial's policy and integration sections in %globaltimer nanoseconds summed over the blocks
/// that ran them; scans excluded, as on the CPU), stats: timers {policy, integrate, collision,
/// scan}, beams, scans, scans_seen, device, batch_time_s, batch_trials, gpu_launches,
/// needs_host_check (a dynamic or non-union world: the runner's re-judging decides). Trials are
/// run in sub-batches that fit the device's memory. ResourceError without a GPU; InputError for
/// a world the ray cast cannot take or a latency of more than kLidarMaxSlots − 2 scan periods
/// (lidar_trial.h).
std::vector<PlanResult> runLidarTrialsGpu(const std::vector<const World*>& worlds,
                                          const std::vector<GpuLidarTrialSpec>& specs,
                                          const LidarModel& model, const PolicyParams& policy,
                                          const SimSettings& sim,
                                          const GpuLidarBatchOptions& options = {});

}  // namespace rmpbench
