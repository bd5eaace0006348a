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

__device__ __forceinline__ Vec3f lidarVec3f(const double v[3]) {
  return Vec3f{static_cast<float>(v[0]), static_cast<float>(v[1]), static_cast<float>(v[2])};
}

/// LidarScanSource::observe at the trial's current step (lib/sim/lidar_source.h), line by line:
/// the velocity estimate, the sensor clock, the pending slot of a due scan (a free one, else the
/// oldest), then the newest arrived scan becomes the held one and older ones are released. The
/// ranges of the due scan are written by the scan kernel of this step into `scan_buf`, a buffer
/// neither pending nor held.
__device__ void sensorPrep(const LidarBatchDev& b, LidarTrialStateDev& s) {
  const double t = loopTime(b.sim, s.loop.step);
  // The policy hands the source its position as floats (ObstacleReactivePolicy).
  const double xd[3] = {static_cast<double>(static_cast<float>(s.loop.x_m[0])),
                        static_cast<double>(static_cast<float>(s.loop.x_m[1])),
                        static_cast<double>(static_cast<float>(s.loop.x_m[2]))};
  double v[3] = {0, 0, 0};
  if (s.have_prev && t > s.prev_t)
    for (int k = 0; k < 3; ++k) v[k] = (xd[k] - s.prev_x[k]) / (t - s.prev_t);
  s.prev_t = t;
  for (int k = 0; k < 3; ++k) s.prev_x[k] = xd[k];
  s.have_prev = 1;
  s.scan_buf = -1;
  if (s.clock.due(t)) {
    int slot = 0;
    for (int i = 0; i < b.slots; ++i) {
      if (!s.p_used[i]) {
        slot = i;
        break;
      }
      if (s.p_t[i] < s.p_t[slot]) slot = i;
    }
    int buf = -1;
    if (s.p_used[slot]) {
      buf = s.p_buf[slot];  // an undelivered scan is overwritten, as on the host
    } else {
      for (int c = 0; c <= b.slots && buf < 0; ++c) {
        bool taken = c == s.held_buf;
        for (int i = 0; i < b.slots; ++i) taken = taken || (s.p_used[i] && s.p_buf[i] == c);
        if (!taken) buf = c;
      }
    }
    s.scan_buf = buf;
    s.p_used[slot] = 1;
    s.p_t[slot] = t;
    s.p_buf[slot] = buf;
    s.scan_index = s.scans++;
    for (int k = 0; k < 3; ++k) {
      s.buf_x[buf][k] = xd[k];
      s.buf_v[buf][k] = v[k];
    }
  }
  int ready = -1;
  for (int i = 0; i < b.slots; ++i)
    if (s.p_used[i] && s.p_t[i] + b.latency_s <= t + 1e-9 && (ready < 0 || s.p_t[i] > s.p_t[ready]))
      ready = i;
  if (ready >= 0) {
    s.held_buf = s.p_buf[ready];
    s.delivered += 1;
    const double t_ready = s.p_t[ready];
    for (int i = 0; i < b.slots; ++i)
      if (s.p_used[i] && s.p_t[i] <= t_ready) s.p_used[i] = 0;
  }
}

__global__ void lidarTrialInitKernel(LidarBatchDev b, const LidarTrialSpecDev* specs, int n,
                                     LidarTrialStateDev* states, double* paths, int stride) {
  const int t = blockIdx.x * blockDim.x + threadIdx.x;
  if (t >= n) return;
  LidarTrialStateDev& s = states[t];
  loopStart(b.sim, specs[t].start_m, specs[t].goal_m, &s.loop);
  s.clock = ObservationClock{};
  s.clock.period_s = b.period_s;
  for (int i = 0; i < kLidarMaxSlots; ++i) {
    s.p_used[i] = 0;
    s.p_t[i] = 0;
    s.p_buf[i] = 0;
  }
  s.held_buf = -1;
  s.scan_buf = -1;
  s.scan_index = 0;
  s.scans = s.delivered = 0;
  s.have_prev = 0;
  s.prev_t = 0;
  s.path_len = 1;
  s.approx_collision = 0;
  s.scan_ns = s.policy_ns = s.integrate_ns = s.collision_ns = 0;
  double* p = paths + static_cast<long long>(t) * stride * 3;
  for (int a = 0; a < 3; ++a) p[a] = s.loop.x_m[a];
  if (s.loop.status == kLoopRunning) sensorPrep(b, s);
}

/// The scan of each trial whose sensor is due this step: one thread per beam, blockIdx.y = trial.
__global__ void lidarTrialScanKernel(LidarBatchDev b, const LidarTrialSpecDev* specs,
                                     const LidarTrialWorldDev* worlds, LidarTrialStateDev* states,
                                     float* ranges) {
  const int t = blockIdx.y;
  LidarTrialStateDev& st = states[t];
  if (st.loop.status != kLoopRunning || st.scan_buf < 0) return;  // uniform over the block
  const unsigned long long t0 = threadIdx.x == 0 ? lidarTimerNs() : 0;
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i < b.beams) {
    lidar::BeamSetup setup = b.setup;
    setup.seed = specs[t].seed;
    const LidarTrialWorldDev& w = worlds[specs[t].world];
    flat::FlatWorldView view = w.scan_base;
    const int snap = w.snapshots > 1 ? min(st.scan_index, w.snapshots - 1) : 0;
    view.nodes =
        w.scan_nodes ? w.scan_nodes + static_cast<long long>(snap) * view.num_nodes : nullptr;
    view.prims =
        w.scan_prims ? w.scan_prims + static_cast<long long>(snap) * view.num_prims : nullptr;
    const int buf = st.scan_buf;
    ranges[(static_cast<long long>(t) * (b.slots + 1) + buf) * b.beams + i] =
        lidar::simulateBeam(setup, view, b.dirs + 3 * i, st.buf_x[buf], st.buf_v[buf],
                            static_cast<unsigned long long>(st.scan_index), i);
  }
  __syncthreads();
  if (threadIdx.x == 0) atomicAdd(&st.scan_ns, lidarTimerNs() - t0);
}

/// The beam policy of each running trial's held scan at its current velocity: partial sums per
/// block (blockIdx.y = trial), as LidarScanSource::obstacleSum over the pairs of beamPair.
__global__ void lidarTrialEvalKernel(LidarBatchDev b, LidarTrialStateDev* states,
                                     const float* ranges, double* partials) {
  const int t = blockIdx.y;
  LidarTrialStateDev& st = states[t];
  if (st.loop.status != kLoopRunning || st.held_buf < 0) return;  // uniform over the block
  const unsigned long long t0 = threadIdx.x == 0 ? lidarTimerNs() : 0;
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  const int buf = st.held_buf;
  RmpSum sum;
  if (i < b.beams) {
    const float r = ranges[(static_cast<long long>(t) * (b.slots + 1) + buf) * b.beams + i];
    if (r >= 0.f) {
      Vec3f dir;
      float d;
      lidar::beamPair(b.setup, i, b.dirs + 3 * i, r, st.buf_x[buf], st.buf_v[buf], &dir, &d);
      accumulateRay(b.policy, dir, d, lidarVec3f(st.loop.v_mps), b.scale, &sum);
    }
  }
  storeBlockSum(sum, partials + static_cast<long long>(t) * b.blocks_per_trial * kSumWidth);
  if (threadIdx.x == 0) atomicAdd(&st.policy_ns, lidarTimerNs() - t0);
}

/// Per trial (one thread): the held scan's sum (blocks in order), the attractor and the
/// combination, the vehicle step, the judging of the step against the static part and the moving
/// primitives (robot and primitive both linear over the step), then the next step's sensor
/// bookkeeping.
__global__ void lidarTrialStepKernel(LidarBatchDev b, const LidarTrialSpecDev* specs,
                                     const LidarTrialWorldDev* worlds, LidarTrialStateDev* states,
                                     const double* partials, double* paths, int stride, int n,
                                     unsigned* done) {
  const int t = blockIdx.x * blockDim.x + threadIdx.x;
  if (t >= n) return;
  LidarTrialStateDev& s = states[t];
  if (s.loop.status != kLoopRunning) return;
  const LidarTrialSpecDev& spec = specs[t];
  const LidarTrialWorldDev& w = worlds[spec.world];
  const unsigned long long t0 = lidarTimerNs();
  RmpSum obs;
  if (s.held_buf >= 0) {
    const double* part = partials + static_cast<long long>(t) * b.blocks_per_trial * kSumWidth;
    for (int blk = 0; blk < b.blocks_per_trial; ++blk) {
      for (int k = 0; k < 6; ++k) obs.A[k] += part[blk * kSumWidth + k];
      for (int k = 0; k < 3; ++k) obs.Af[k] += part[blk * kSumWidth + 6 + k];
    }
  }
  const Vec3f x = lidarVec3f(s.loop.x_m), v = lidarVec3f(s.loop.v_mps);
  const Vec3f fa = attractorForce(b.policy, x, lidarVec3f(spec.goal_m), v);
  double a[3];
  combineWithAttractor(obs, fa, b.policy.zero_threshold, a);
  const unsigned long long t1 = lidarTimerNs();
  const LoopProposal prop = loopIntegrate(b.sim, s.loop, a);
  const unsigned long long t2 = lidarTimerNs();
  bool hit = false;
  if (prop.finite) {
    double* path = paths + static_cast<long long>(t) * stride * 3;
    for (int k = 0; k < 3; ++k) path[s.path_len * 3 + k] = prop.x_m[k];
    s.path_len += 1;
    const double rho = b.sim.robot_radius_m;
    hit = flat::segmentCollides(w.judge, s.loop.x_m, prop.x_m, rho, b.collision_sample_m);
    if (!w.judge.union_only) s.approx_collision = 1;
    const int k0 = s.loop.step;
    for (int m = 0; m < w.num_moving && !hit; ++m) {
      const double* o0 = w.moving_offsets + (static_cast<long long>(k0) * w.num_moving + m) * 3;
      const double* o1 = o0 + 3 * w.num_moving;
      const double pa[3] = {s.loop.x_m[0] - o0[0], s.loop.x_m[1] - o0[1], s.loop.x_m[2] - o0[2]};
      const double pb[3] = {prop.x_m[0] - o1[0], prop.x_m[1] - o1[1], prop.x_m[2] - o1[2]};
      hit = flat::segmentHitsPrim(w.moving[m], pa, pb, rho);
    }
  }
  loopJudge(b.sim, spec.goal_m, prop, hit, &s.loop);
  const unsigned long long t3 = lidarTimerNs();
  s.policy_ns += t1 - t0;
  s.integrate_ns += t2 - t1;
  s.collision_ns += t3 - t2;
  if (s.loop.status == kLoopRunning)
    sensorPrep(b, s);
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

void launchLidarTrialInit(const LidarBatchDev& b, const LidarTrialSpecDev* specs, int n,
                          LidarTrialStateDev* states, double* paths, int path_stride,
                          cudaStream_t stream) {
  lidarTrialInitKernel<<<(n + 127) / 128, 128, 0, stream>>>(b, specs, n, states, paths,
                                                            path_stride);
  RMPB_CHECK_LAUNCH("lidarTrialInitKernel");
}

void launchLidarTrialStep(const LidarBatchDev& b, const LidarTrialSpecDev* specs,
                          const LidarTrialWorldDev* worlds, LidarTrialStateDev* states,
                          float* ranges, double* partials, double* paths, int path_stride, int n,
                          unsigned* done, cudaStream_t stream) {
  const dim3 grid(b.blocks_per_trial, n);
  lidarTrialScanKernel<<<grid, kLidarBlock, 0, stream>>>(b, specs, worlds, states, ranges);
  RMPB_CHECK_LAUNCH("lidarTrialScanKernel");
  lidarTrialEvalKernel<<<grid, kLidarBlock, 0, stream>>>(b, states, ranges, partials);
  RMPB_CHECK_LAUNCH("lidarTrialEvalKernel");
  lidarTrialStepKernel<<<(n + 127) / 128, 128, 0, stream>>>(b, specs, worlds, states, partials,
                                                            paths, path_stride, n, done);
  RMPB_CHECK_LAUNCH("lidarTrialStepKernel");
}

}  // namespace rmpbench::cuda_detail
