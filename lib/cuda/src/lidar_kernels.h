#pragma once
/// Internal: launchers of the LiDAR kernels (lidar_kernels.cu) for GpuLidar (gpu_lidar.cpp).
#include <cuda_runtime_api.h>

#include <cstdint>

#include "rmpbench/lidar/beam.h"
#include "rmpbench/policy/observation.h"
#include "rmpbench/policy/rmp_math.h"
#include "rmpbench/sim/closed_loop.h"
#include "rmpbench/sim/sim_settings.h"

namespace rmpbench::cuda_detail {

constexpr int kLidarBlock = 256;

/// Body state of one scan.
struct LidarState {
  double x[3], v[3];
};

inline int lidarBlocks(int n) { return n > 0 ? (n + kLidarBlock - 1) / kLidarBlock : 1; }

/// ranges[i] = simulateBeam for every beam i < n.
void launchLidarScan(const lidar::BeamSetup& s, const flat::FlatWorldView& w, const double* dirs,
                     const LidarState& st, uint64_t scan, int n, float* ranges,
                     cudaStream_t stream);
/// Scan + beam policy: lidarBlocks(n) partial sums of kSumWidth doubles into `partials`.
void launchLidarScanEval(const lidar::BeamSetup& s, const flat::FlatWorldView& w,
                         const double* dirs, const LidarState& st, uint64_t scan, int n,
                         const PolicyParams& p, Vec3f vel, float scale, double* partials,
                         cudaStream_t stream);
/// Beam policy of n uploaded pairs: lidarBlocks(n) partial sums into `partials`.
void launchLidarPairsEval(const Vec3f* dirs, const float* dist, int n, const PolicyParams& p,
                          Vec3f vel, float scale, double* partials, cudaStream_t stream);
/// Beam policy of an uploaded range image (−1: no return) seen from st: partial sums as above.
void launchLidarRangesEval(const lidar::BeamSetup& s, const double* dirs, const float* ranges,
                           const LidarState& st, int n, const PolicyParams& p, Vec3f vel,
                           float scale, double* partials, cudaStream_t stream);
/// out[kSumWidth] = the sum of `blocks` partial sums (one block, fixed order).
void launchLidarFinalSum(const double* partials, int blocks, double* out, cudaStream_t stream);

// ---- Closed-loop LiDAR trial batches (gpu_lidar.cpp runLidarTrialsGpu, docs/method.md §7.5) ----

/// Pending scans a trial may hold (the CPU source's ceil(latency / period) + 2 slots).
constexpr int kLidarMaxSlots = 16;

/// A world of a LiDAR batch, on the device: what the scans see (one flattened snapshot per scan
/// of the batch's shared scan schedule when the world moves, else one) and what the steps are
/// judged against (the static part, plus the moving leaves at their written centres with their
/// offsets at every control time k·dt).
struct LidarTrialWorldDev {
  flat::FlatWorldView scan_base;               ///< bounds, flags and counts of every snapshot
  const flat::FlatNode* scan_nodes = nullptr;  ///< [snapshots][scan_base.num_nodes]
  const flat::FlatNode* scan_prims = nullptr;  ///< [snapshots][scan_base.num_prims]
  int snapshots = 1;                           ///< 1: static world (snapshot 0 for every scan)
  flat::FlatWorldView judge;                   ///< walls + static obstacles
  const flat::FlatNode* moving = nullptr;      ///< moving leaves at their written centres
  int num_moving = 0;
  const double* moving_offsets = nullptr;  ///< [(max_steps + 1)][num_moving][3] at t = k·dt
};

/// One trial of a LiDAR batch.
struct LidarTrialSpecDev {
  int world = 0;
  unsigned long long seed = 0;  ///< the noise stream (BeamSetup::seed)
  double start_m[3] = {0, 0, 0}, goal_m[3] = {0, 0, 0};
};

/// What every trial of a batch shares.
struct LidarBatchDev {
  lidar::BeamSetup setup;  ///< seed replaced per trial
  const double* dirs = nullptr;
  int beams = 0;
  int blocks_per_trial = 1;  ///< lidarBlocks(beams)
  PolicyParams policy;
  float scale = 1.f;
  double period_s = 0;   ///< sensor clock (ObservationClock)
  double latency_s = 0;  ///< a scan is seen at the first step at or after its time + latency
  int slots = 2;         ///< pending entries (buffers: slots + 1 per trial)
  SimSettings sim;
  double collision_sample_m = 0.005;
};

/// One trial's state: the closed loop and the CPU LidarScanSource's bookkeeping (pending scans,
/// the held scan, the velocity estimate for sweep motion), with the ranges of each pending or held
/// scan in one of slots + 1 range buffers of the trial.
struct LidarTrialStateDev {
  LoopState loop;
  ObservationClock clock;
  int p_used[kLidarMaxSlots];
  double p_t[kLidarMaxSlots];
  int p_buf[kLidarMaxSlots];
  double buf_x[kLidarMaxSlots + 1][3], buf_v[kLidarMaxSlots + 1][3];
  int held_buf;    ///< buffer of the held scan (−1: none yet)
  int scan_buf;    ///< buffer the scan of this step goes to (−1: no scan this step)
  int scan_index;  ///< its number in the trial's (and the batch's) scan schedule
  int scans, delivered;
  int have_prev;
  double prev_t, prev_x[3];
  int path_len;
  int approx_collision;
  /// %globaltimer nanoseconds of this trial's sections, summed over the blocks that ran them.
  unsigned long long scan_ns, policy_ns, integrate_ns, collision_ns;
};

/// States at rest at their starts (path[0] = start) and the sensor bookkeeping of step 0.
void launchLidarTrialInit(const LidarBatchDev& b, const LidarTrialSpecDev* specs, int n,
                          LidarTrialStateDev* states, double* paths, int path_stride,
                          cudaStream_t stream);
/// One control step of every running trial: the scan of the trials whose sensor is due, the beam
/// policy of each held scan (partial sums per block), then per trial the combination with the
/// attractor, the vehicle step, the judging and the next step's sensor bookkeeping. Three
/// launches, no host work; *done counts the trials that finish.
void launchLidarTrialStep(const LidarBatchDev& b, const LidarTrialSpecDev* specs,
                          const LidarTrialWorldDev* worlds, LidarTrialStateDev* states,
                          float* ranges, double* partials, double* paths, int path_stride, int n,
                          unsigned* done, cudaStream_t stream);

}  // namespace rmpbench::cuda_detail
