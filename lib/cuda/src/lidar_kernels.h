#pragma once
/// Internal: launchers of the LiDAR kernels (lidar_kernels.cu) for GpuLidar (gpu_lidar.cpp).
#include <cuda_runtime_api.h>

#include <cstdint>

#include "rmpbench/lidar/beam.h"
#include "rmpbench/policy/observation.h"
#include "rmpbench/policy/rmp_math.h"
#include "rmpbench/sim/lidar_trial.h"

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

// ---- Closed-loop LiDAR trial batches (gpu_lidar.cpp runLidarTrialsGpu, docs/method.md §7.4) ----
// The per-trial arithmetic is rmpbench/sim/lidar_trial.h's (RMPB_HD, also run by host tests).

/// A world of a LiDAR batch on the device.
struct LidarTrialWorldDev {
  LidarScanWorld scan;
  LidarJudgeWorld judge;
};

/// One trial of a LiDAR batch.
struct LidarTrialSpecDev {
  int world = 0;
  unsigned long long seed = 0;  ///< the noise stream (BeamSetup::seed)
  double start_m[3] = {0, 0, 0}, goal_m[3] = {0, 0, 0};
};

/// States at rest at their starts (path[0] = start) and the sensor bookkeeping of step 0.
void launchLidarTrialInit(const LidarTrialConfig& b, const LidarTrialSpecDev* specs, int n,
                          LidarTrialState* states, double* paths, int path_stride,
                          cudaStream_t stream);
/// One control step of every running trial: the scan of the trials whose sensor is due, the beam
/// policy of each held scan (partial sums per block), then per trial the combination with the
/// attractor, the vehicle step, the judging and the next step's sensor bookkeeping. Three
/// launches, no host work; *done counts the trials that finish.
/// `blocks_per_trial` = lidarBlocks(b.beams); `ranges`: n·(slots + 1)·beams floats; `partials`:
/// n·blocks_per_trial·kSumWidth doubles.
void launchLidarTrialStep(const LidarTrialConfig& b, const LidarTrialSpecDev* specs,
                          const LidarTrialWorldDev* worlds, LidarTrialState* states, float* ranges,
                          double* partials, double* paths, int path_stride, int n, unsigned* done,
                          cudaStream_t stream);

}  // namespace rmpbench::cuda_detail
