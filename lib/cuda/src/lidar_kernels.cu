// LiDAR kernels: scans (one thread per beam, beam.h + flat_raycast.h, the CPU scan's source) and
// the beam policy (observation.h's accumulateRay), block sums reduced by a second kernel.
#include "cuda_util.h"
#include "kernels.h"
#include "lidar_kernels.h"
#include "reduce.cuh"
#include "rmpbench/policy/observation.h"

namespace rmpbench::cuda_detail {

namespace {

using State = LidarState;

__global__ void scanKernel(lidar::BeamSetup s, flat::FlatWorldView w, const double* dirs, State st,
                           unsigned long long scan, int n, float* ranges) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i >= n) return;
  ranges[i] = lidar::simulateBeam(s, w, dirs + 3 * i, st.x, st.v, scan, i);
}

__device__ void storeBlockSum(const RmpSum& sum, double* partials) {
  __shared__ double red[kLidarBlock / 32][kSumWidth];
  double v[kSumWidth];
  for (int k = 0; k < 6; ++k) v[k] = sum.A[k];
  for (int k = 0; k < 3; ++k) v[6 + k] = sum.Af[k];
  for (int k = 9; k < kSumWidth; ++k) v[k] = 0.0;
  blockReduce<kLidarBlock>(v, red);
  if (threadIdx.x == 0)
    for (int k = 0; k < kSumWidth; ++k) partials[blockIdx.x * kSumWidth + k] = v[k];
}

__global__ void scanEvalKernel(lidar::BeamSetup s, flat::FlatWorldView w, const double* dirs,
                               State st, unsigned long long scan, int n, PolicyParams p, Vec3f vel,
                               float scale, double* partials) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  RmpSum sum;
  if (i < n) {
    const float r = lidar::simulateBeam(s, w, dirs + 3 * i, st.x, st.v, scan, i);
    if (r >= 0.f) {
      Vec3f dir;
      float d;
      lidar::beamPair(s, i, dirs + 3 * i, r, st.x, st.v, &dir, &d);
      accumulateRay(p, dir, d, vel, scale, &sum);
    }
  }
  storeBlockSum(sum, partials);
}

__global__ void pairsEvalKernel(const Vec3f* dirs, const float* dist, int n, PolicyParams p,
                                Vec3f vel, float scale, double* partials) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  RmpSum sum;
  if (i < n) accumulateRay(p, dirs[i], dist[i], vel, scale, &sum);
  storeBlockSum(sum, partials);
}

__global__ void rangesEvalKernel(lidar::BeamSetup s, const double* dirs, const float* ranges,
                                 State st, int n, PolicyParams p, Vec3f vel, float scale,
                                 double* partials) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  RmpSum sum;
  if (i < n) {
    const float r = ranges[i];
    if (r >= 0.f) {
      Vec3f dir;
      float d;
      lidar::beamPair(s, i, dirs + 3 * i, r, st.x, st.v, &dir, &d);
      accumulateRay(p, dir, d, vel, scale, &sum);
    }
  }
  storeBlockSum(sum, partials);
}

/// One block sums `blocks` partial sums into out[kSumWidth] (fixed order: deterministic).
__global__ void finalSumKernel(const double* partials, int blocks, double* out) {
  __shared__ double red[kLidarBlock / 32][kSumWidth];
  double v[kSumWidth];
  for (int k = 0; k < kSumWidth; ++k) v[k] = 0.0;
  for (int b = threadIdx.x; b < blocks; b += blockDim.x)
    for (int k = 0; k < kSumWidth; ++k) v[k] += partials[b * kSumWidth + k];
  blockReduce<kLidarBlock>(v, red);
  if (threadIdx.x == 0)
    for (int k = 0; k < kSumWidth; ++k) out[k] = v[k];
}

}  // namespace

void launchLidarScan(const lidar::BeamSetup& s, const flat::FlatWorldView& w, const double* dirs,
                     const LidarState& st, uint64_t scan, int n, float* ranges,
                     cudaStream_t stream) {
  scanKernel<<<lidarBlocks(n), kLidarBlock, 0, stream>>>(s, w, dirs, st, scan, n, ranges);
  RMPB_CHECK_LAUNCH("scanKernel");
}

void launchLidarScanEval(const lidar::BeamSetup& s, const flat::FlatWorldView& w,
                         const double* dirs, const LidarState& st, uint64_t scan, int n,
                         const PolicyParams& p, Vec3f vel, float scale, double* partials,
                         cudaStream_t stream) {
  scanEvalKernel<<<lidarBlocks(n), kLidarBlock, 0, stream>>>(s, w, dirs, st, scan, n, p, vel, scale,
                                                             partials);
  RMPB_CHECK_LAUNCH("scanEvalKernel");
}

void launchLidarPairsEval(const Vec3f* dirs, const float* dist, int n, const PolicyParams& p,
                          Vec3f vel, float scale, double* partials, cudaStream_t stream) {
  pairsEvalKernel<<<lidarBlocks(n), kLidarBlock, 0, stream>>>(dirs, dist, n, p, vel, scale,
                                                              partials);
  RMPB_CHECK_LAUNCH("pairsEvalKernel");
}

void launchLidarRangesEval(const lidar::BeamSetup& s, const double* dirs, const float* ranges,
                           const LidarState& st, int n, const PolicyParams& p, Vec3f vel,
                           float scale, double* partials, cudaStream_t stream) {
  rangesEvalKernel<<<lidarBlocks(n), kLidarBlock, 0, stream>>>(s, dirs, ranges, st, n, p, vel,
                                                               scale, partials);
  RMPB_CHECK_LAUNCH("rangesEvalKernel");
}

void launchLidarFinalSum(const double* partials, int blocks, double* out, cudaStream_t stream) {
  finalSumKernel<<<1, kLidarBlock, 0, stream>>>(partials, blocks, out);
  RMPB_CHECK_LAUNCH("finalSumKernel");
}

}  // namespace rmpbench::cuda_detail
