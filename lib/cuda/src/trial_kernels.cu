// Whole reactive trials on the device: one block per trial. Per step, as simulateReactive on the
// host: the observation clock decides whether the rays start from the current position; the block
// traces the trial's rays from the held observation's origin and reduces (ΣA, ΣAf); thread 0
// combines with the attractor (combineWithAttractor), integrates (loopIntegrate), checks the
// step's segment against the true world and judges it (loopJudge). The loop arithmetic is
// closed_loop.h's, the same source lines as the host's. No host round trip per step.
#include "cuda_util.h"
#include "kernels.h"
#include "ray_math.cuh"
#include "reduce.cuh"
#include "rmpbench/policy/observation.h"
#include "trial_kernels.h"

namespace rmpbench::cuda_detail {
namespace {

/// Nanoseconds of the device's global timer.
__device__ __forceinline__ unsigned long long globalTimerNs() {
  unsigned long long t;
  asm volatile("mov.u64 %0, %%globaltimer;" : "=l"(t));
  return t;
}

__device__ __forceinline__ Vec3f toVec3f(const double v[3]) {
  return Vec3f{static_cast<float>(v[0]), static_cast<float>(v[1]), static_cast<float>(v[2])};
}

/// The fast modes' obstacle sum of one step (ray_math.cuh): the block's rays from x_obs, hits
/// within the radius accumulated in float per thread.
template <class Cell>
__device__ __forceinline__ void fastRaySums(const Cell* cells, const FieldView& esdf,
                                            const PolicyParams& p, const RaycastParams& rp,
                                            const Vec3f* __restrict__ dirs, int n, float scale,
                                            Vec3f x_obs, Vec3f v, double acc[kSumWidth]) {
  const TraceGeom g = traceGeom(esdf, rp);
  float o[3];
  esdf.toGrid(x_obs.x, x_obs.y, x_obs.z, o);
  float t0;
  const bool decided = firstStep<true>(cells, esdf, g, o, &t0) || g.max_steps <= 1;
  const float s = esdf.inv_voxel_size;
  float accf[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};
  for (int i = threadIdx.x; i < n; i += kTrialBlock) {
    const Vec3f dir = dirs[i];
    const float d =
        decided ? t0
                : traceFrom<true>(cells, g,
                                  GridRay{o[0], o[1], o[2], dir.x * s, dir.y * s, dir.z * s}, t0);
    if (d >= 0.f && d < p.radius_m) accumulateRayFast(p, dir, d, v, scale, accf);
  }
  for (int k = 0; k < 9; ++k) acc[k] = accf[k];
}

__global__ void trialInitKernel(const TrialSpecDev* specs, int n, SimSettings sim,
                                TrialStateDev* states, double* paths, int stride) {
  const int t = blockIdx.x * blockDim.x + threadIdx.x;
  if (t >= n) return;
  TrialStateDev s{};
  loopStart(sim, specs[t].start_m, specs[t].goal_m, &s.loop);
  s.clock.period_s = specs[t].observation_period_s;
  s.path_len = 1;
  states[t] = s;
  double* p = paths + static_cast<long long>(t) * stride * 3;
  for (int a = 0; a < 3; ++a) p[a] = s.loop.x_m[a];
}

__global__ void __launch_bounds__(kTrialBlock)
    trialStepKernel(const TrialSpecDev* __restrict__ specs,
                    const TrialWorldDev* __restrict__ worlds, TrialStateDev* states, double* paths,
                    int stride, const int* order, const Vec3f* __restrict__ dirs, SimSettings sim,
                    double collision_sample_m, int steps, unsigned* done) {
  const int t = order[blockIdx.x];
  __shared__ TrialStateDev st;
  __shared__ double red[kTrialBlock / 32][kSumWidth];
  if (threadIdx.x == 0) st = states[t];
  __syncthreads();
  if (st.loop.status != kLoopRunning) return;
  const TrialSpecDev& spec = specs[t];
  const PolicyParams p = spec.policy;
  const RaycastParams rp = spec.raycast;
  const TrialWorldDev w = worlds[spec.world];
  const int n = spec.num_rays;
  double* path = paths + static_cast<long long>(t) * stride * 3;
  const Vec3f goal_f = toVec3f(spec.goal_m);
  for (int s = 0; s < steps; ++s) {
    unsigned long long t_start = 0;
    if (threadIdx.x == 0) {
      t_start = globalTimerNs();
      if (st.clock.due(loopTime(sim, st.loop.step))) {
        st.x_obs_m = toVec3f(st.loop.x_m);
        st.observations += 1;
      }
    }
    __syncthreads();
    const Vec3f x = toVec3f(st.loop.x_m), v = toVec3f(st.loop.v_mps), x_obs = st.x_obs_m;
    // The held observation's pairs are the rays' hits from x_obs (as FieldRaySource).
    double acc[kSumWidth] = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
    if (spec.math == 1) {
      fastRaySums(w.esdf.data, w.esdf, p, rp, dirs, n, spec.scale, x_obs, v, acc);
    } else if (spec.math == 2) {
      fastRaySums(w.esdf_half, w.esdf, p, rp, dirs, n, spec.scale, x_obs, v, acc);
    }
    for (int i = threadIdx.x; i < n && spec.math == 0; i += kTrialBlock) {
      const Vec3f dir = dirs[i];
      const float d = sphereTrace(w.esdf, rp, x_obs, dir);
      if (d >= 0.f && d < p.radius_m) {  // the hit rule of RayPolicyCpu::evaluate
        RmpSum r;
        accumulateRay(p, dir, d, v, spec.scale, &r);
        for (int k = 0; k < 6; ++k) acc[k] += r.A[k];
        for (int k = 0; k < 3; ++k) acc[6 + k] += r.Af[k];
      }
    }
    blockReduce<kTrialBlock>(acc, red);
    if (threadIdx.x == 0) {
      RmpSum obs;
      for (int k = 0; k < 6; ++k) obs.A[k] = acc[k];
      for (int k = 0; k < 3; ++k) obs.Af[k] = acc[6 + k];
      const Vec3f fa = attractorForce(p, x, goal_f, v);
      double a[3];
      combineWithAttractor(obs, fa, p.zero_threshold, a);
      const unsigned long long t_policy = globalTimerNs();
      const LoopProposal prop = loopIntegrate(sim, st.loop, a);
      const unsigned long long t_integrate = globalTimerNs();
      bool hit = false;
      if (prop.finite) {
        for (int k = 0; k < 3; ++k) path[st.path_len * 3 + k] = prop.x_m[k];
        st.path_len += 1;
        hit =
            segmentCollides(w.world, st.loop.x_m, prop.x_m, sim.robot_radius_m, collision_sample_m);
        if (!w.world.union_only) st.approx_collision = 1;
      }
      loopJudge(sim, spec.goal_m, prop, hit, &st.loop);
      const unsigned long long t_judge = globalTimerNs();
      st.policy_ns += t_policy - t_start;
      st.integrate_ns += t_integrate - t_policy;
      st.collision_ns += t_judge - t_integrate;
    }
    __syncthreads();
    if (st.loop.status != kLoopRunning) break;
  }
  if (threadIdx.x == 0) {
    states[t] = st;
    if (st.loop.status != kLoopRunning) atomicAdd(done, 1u);
  }
}

}  // namespace

void launchTrialInit(const TrialSpecDev* specs, int num_trials, const SimSettings& sim,
                     TrialStateDev* states, double* paths, int path_stride, cudaStream_t stream) {
  trialInitKernel<<<(num_trials + 127) / 128, 128, 0, stream>>>(specs, num_trials, sim, states,
                                                                paths, path_stride);
  RMPB_CHECK_LAUNCH("trialInitKernel");
}

void launchTrialSteps(const TrialSpecDev* specs, const TrialWorldDev* worlds, TrialStateDev* states,
                      double* paths, int path_stride, const int* order, int num_trials,
                      const Vec3f* dirs, const SimSettings& sim, double collision_sample_m,
                      int steps, unsigned* done, cudaStream_t stream) {
  trialStepKernel<<<num_trials, kTrialBlock, 0, stream>>>(
      specs, worlds, states, paths, path_stride, order, dirs, sim, collision_sample_m, steps, done);
  RMPB_CHECK_LAUNCH("trialStepKernel");
}

}  // namespace rmpbench::cuda_detail
