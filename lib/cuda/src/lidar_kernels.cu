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

// ---- Closed-loop trial batches --------------------------------------------------------------

__device__ __forceinline__ unsigned long long lidarTimerNs() {
  unsigned long long t;
  asm volatile("mov.u64 %0, %%globaltimer;" : "=l"(t));
  return t;
}

__global__ void lidarTrialInitKernel(LidarTrialConfig b, const LidarTrialSpecDev* specs, int n,
                                     LidarTrialState* states, double* paths, int stride) {
  const int t = blockIdx.x * blockDim.x + threadIdx.x;
  if (t >= n) return;
  LidarTrialState& s = states[t];
  lidarTrialStart(b, specs[t].start_m, specs[t].goal_m, s);
  double* p = paths + static_cast<long long>(t) * stride * 3;
  for (int a = 0; a < 3; ++a) p[a] = s.loop.x_m[a];
}

/// The scan of each trial whose sensor is due this step: one thread per beam, blockIdx.y = trial.
__global__ void lidarTrialScanKernel(LidarTrialConfig b, const LidarTrialSpecDev* specs,
                                     const LidarTrialWorldDev* worlds, LidarTrialState* states,
                                     float* ranges) {
  const int t = blockIdx.y;
  LidarTrialState& st = states[t];
  if (st.loop.status != kLoopRunning || st.scan_buf < 0) return;  // uniform over the block
  const unsigned long long t0 = threadIdx.x == 0 ? lidarTimerNs() : 0;
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i < b.beams) {
    lidar::BeamSetup setup = b.setup;
    setup.seed = specs[t].seed;
    const flat::FlatWorldView view = lidarScanView(worlds[specs[t].world].scan, st.scan_index);
    const int buf = st.scan_buf;
    ranges[(static_cast<long long>(t) * (b.slots + 1) + buf) * b.beams + i] =
        lidar::simulateBeam(setup, view, b.dirs + 3 * i, st.buf_x[buf], st.buf_v[buf],
                            static_cast<unsigned long long>(st.scan_index), i);
  }
  __syncthreads();
  if (threadIdx.x == 0) atomicAdd(&st.scan_ns, lidarTimerNs() - t0);
}

/// The beam policy of each running trial's held scan at its current velocity: partial sums per
/// block (blockIdx.y = trial), as LidarScanSource::obstacleSum.
__global__ void lidarTrialEvalKernel(LidarTrialConfig b, int blocks_per_trial,
                                     LidarTrialState* states, const float* ranges,
                                     double* partials) {
  const int t = blockIdx.y;
  LidarTrialState& st = states[t];
  if (st.loop.status != kLoopRunning || st.held_buf < 0) return;  // uniform over the block
  const unsigned long long t0 = threadIdx.x == 0 ? lidarTimerNs() : 0;
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  RmpSum sum;
  if (i < b.beams)
    lidarHeldBeam(b, st, i,
                  ranges[(static_cast<long long>(t) * (b.slots + 1) + st.held_buf) * b.beams + i],
                  &sum);
  storeBlockSum(sum, partials + static_cast<long long>(t) * blocks_per_trial * kSumWidth);
  if (threadIdx.x == 0) atomicAdd(&st.policy_ns, lidarTimerNs() - t0);
}

/// Per trial (one thread): the held scan's sum (its blocks in order), the command, the vehicle
/// step, the judging, then the next step's sensor bookkeeping.
__global__ void lidarTrialStepKernel(LidarTrialConfig b, int blocks_per_trial,
                                     const LidarTrialSpecDev* specs,
                                     const LidarTrialWorldDev* worlds, LidarTrialState* states,
                                     const double* partials, double* paths, int stride, int n,
                                     unsigned* done) {
  const int t = blockIdx.x * blockDim.x + threadIdx.x;
  if (t >= n) return;
  LidarTrialState& s = states[t];
  if (s.loop.status != kLoopRunning) return;
  const LidarTrialSpecDev& spec = specs[t];
  const LidarJudgeWorld& w = worlds[spec.world].judge;
  const unsigned long long t0 = lidarTimerNs();
  RmpSum obs;
  if (s.held_buf >= 0) {
    const double* part = partials + static_cast<long long>(t) * blocks_per_trial * kSumWidth;
    for (int blk = 0; blk < blocks_per_trial; ++blk) {
      for (int k = 0; k < 6; ++k) obs.A[k] += part[blk * kSumWidth + k];
      for (int k = 0; k < 3; ++k) obs.Af[k] += part[blk * kSumWidth + 6 + k];
    }
  }
  double a[3];
  lidarCommand(b, spec.goal_m, obs, s, a);
  const unsigned long long t1 = lidarTimerNs();
  const LoopProposal prop = loopIntegrate(b.sim, s.loop, a);
  const unsigned long long t2 = lidarTimerNs();
  bool hit = false;
  if (prop.finite) {
    double* path = paths + static_cast<long long>(t) * stride * 3;
    for (int k = 0; k < 3; ++k) path[s.path_len * 3 + k] = prop.x_m[k];
    s.path_len += 1;
    hit = lidarStepCollides(w, s.loop.step, s.loop.x_m, prop.x_m, b.sim.robot_radius_m,
                            b.collision_sample_m);
    if (!w.judge.union_only) s.approx_collision = 1;
  }
  loopJudge(b.sim, spec.goal_m, prop, hit, &s.loop);
  const unsigned long long t3 = lidarTimerNs();
  s.policy_ns += t1 - t0;
  s.integrate_ns += t2 - t1;
  s.collision_ns += t3 - t2;
  if (s.loop.status == kLoopRunning)
    lidarSensorPrep(b, s);
  else
    atomicAdd(done, 1u);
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

void launchLidarTrialInit(const LidarTrialConfig& b, const LidarTrialSpecDev* specs, int n,
                          LidarTrialState* states, double* paths, int path_stride,
                          cudaStream_t stream) {
  lidarTrialInitKernel<<<(n + 127) / 128, 128, 0, stream>>>(b, specs, n, states, paths,
                                                            path_stride);
  RMPB_CHECK_LAUNCH("lidarTrialInitKernel");
}

void launchLidarTrialStep(const LidarTrialConfig& b, const LidarTrialSpecDev* specs,
                          const LidarTrialWorldDev* worlds, LidarTrialState* states, float* ranges,
                          double* partials, double* paths, int path_stride, int n, unsigned* done,
                          cudaStream_t stream) {
  const int bpt = lidarBlocks(b.beams);
  const dim3 grid(bpt, n);
  lidarTrialScanKernel<<<grid, kLidarBlock, 0, stream>>>(b, specs, worlds, states, ranges);
  RMPB_CHECK_LAUNCH("lidarTrialScanKernel");
  lidarTrialEvalKernel<<<grid, kLidarBlock, 0, stream>>>(b, bpt, states, ranges, partials);
  RMPB_CHECK_LAUNCH("lidarTrialEvalKernel");
  lidarTrialStepKernel<<<(n + 127) / 128, 128, 0, stream>>>(b, bpt, specs, worlds, states, partials,
                                                            paths, path_stride, n, done);
  RMPB_CHECK_LAUNCH("lidarTrialStepKernel");
}

}  // namespace rmpbench::cuda_detail
