#pragma once
/// Internal: launchers of the LiDAR kernels (lidar_kernels.cu) for GpuLidar (gpu_lidar.cpp).
#include <cuda_runtime_api.h>

#include <cstdint>

#include "rmpbench/lidar/beam.h"
#include "rmpbench/policy/rmp_math.h"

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

}  // namespace rmpbench::cuda_detail
