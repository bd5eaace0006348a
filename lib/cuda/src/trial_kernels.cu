// Whole reactive trials on the device: one block per trial; per step the block traces the
// trial's rays, reduces (ΣA, ΣAf), and thread 0 combines with the attractor (shared
// combineWithAttractor: 3×3 pinv in double), integrates, checks the step segment against the
// true world and the goal/stuck/timeout conditions. No host round trip per step.
#include "cuda_util.h"
#include "kernels.h"
#include "reduce.cuh"
#include "rmpbench/policy/ray_policy.h"

namespace rmpbench::cuda_detail {
namespace {

__global__ void trialInitKernel(const TrialSpecDev* specs, int n, TrialStateDev* states,
                                double* paths, int stride) {
  const int t = blockIdx.x * blockDim.x + threadIdx.x;
  if (t >= n) return;
  TrialStateDev s{};
  for (int a = 0; a < 3; ++a) {
    s.x[a] = specs[t].start_m[a];
    s.v[a] = 0;
    s.a_prev[a] = 0;
  }
  const double dx = s.x[0] - specs[t].goal_m[0], dy = s.x[1] - specs[t].goal_m[1],
               dz = s.x[2] - specs[t].goal_m[2];
  s.best_goal_dist_m = sqrt(addRn(addRn(mulRn(dx, dx), mulRn(dy, dy)), mulRn(dz, dz)));
  s.window_start_best_m = s.best_goal_dist_m;
  s.window_start_step = 0;
  s.step = 0;
  s.path_len = 1;
  s.status = kRunning;
  s.approx_collision = 0;
  states[t] = s;
  double* p = paths + static_cast<long long>(t) * stride * 3;
  for (int a = 0; a < 3; ++a) p[a] = s.x[a];
}

__global__ void __launch_bounds__(kTrialBlock)
    trialStepKernel(const TrialSpecDev* __restrict__ specs,
                    const TrialWorldDev* __restrict__ worlds, TrialStateDev* states, double* paths,
                    int stride, const int* order, const Vec3f* __restrict__ dirs, SimDev sim,
                    int steps, unsigned* done) {
  const int t = order[blockIdx.x];
  __shared__ TrialStateDev st;
  __shared__ double red[kTrialBlock / 32][kSumWidth];
  if (threadIdx.x == 0) st = states[t];
  __syncthreads();
  if (st.status != kRunning) return;
  const TrialSpecDev& spec = specs[t];
  const PolicyParams p = spec.policy;
  const RaycastParams rp = spec.raycast;
  const TrialWorldDev w = worlds[spec.world];
  const int n = spec.num_rays;
  double* path = paths + static_cast<long long>(t) * stride * 3;
  const Vec3f goal_f{static_cast<float>(spec.goal_m[0]), static_cast<float>(spec.goal_m[1]),
                     static_cast<float>(spec.goal_m[2])};
  for (int s = 0; s < steps; ++s) {
    const Vec3f x{static_cast<float>(st.x[0]), static_cast<float>(st.x[1]),
                  static_cast<float>(st.x[2])};
    const Vec3f v{static_cast<float>(st.v[0]), static_cast<float>(st.v[1]),
                  static_cast<float>(st.v[2])};
    double acc[kSumWidth] = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
    for (int i = threadIdx.x; i < n; i += kTrialBlock) {
      const Vec3f dir = dirs[i];
      const float d = sphereTrace(w.esdf, rp, x, dir);
      if (d >= 0.f && d < p.radius_m) {  // as RayPolicyCpu::evaluate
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
      // As simulateReactive, operation by operation (no FMA contraction).
      double xn[3], vn[3];
      const double half_dt = sim.dt_s * 0.5;
      bool finite = true;
      for (int k = 0; k < 3; ++k) {
        if (sim.trapezoidal) {
          vn[k] = addRn(st.v[k], mulRn(half_dt, addRn(st.a_prev[k], a[k])));
          xn[k] = addRn(st.x[k], mulRn(half_dt, addRn(st.v[k], vn[k])));
        } else {
          vn[k] = addRn(st.v[k], mulRn(sim.dt_s, a[k]));
          xn[k] = addRn(st.x[k], mulRn(sim.dt_s, vn[k]));
        }
        finite = finite && isfinite(xn[k]) && isfinite(vn[k]);
      }
      st.step += 1;
      if (!finite) {
        st.status = kNonFinite;
      } else {
        for (int k = 0; k < 3; ++k) path[st.path_len * 3 + k] = xn[k];
        st.path_len += 1;
        const bool hit = segmentCollides(w.world, st.x, xn, sim.robot_radius_m, sim.sample_m);
        if (!w.world.union_only) st.approx_collision = 1;
        if (hit) {
          st.status = kCollision;
        } else {
          for (int k = 0; k < 3; ++k) {
            st.x[k] = xn[k];
            st.v[k] = vn[k];
            st.a_prev[k] = a[k];
          }
          const double gx = xn[0] - spec.goal_m[0], gy = xn[1] - spec.goal_m[1],
                       gz = xn[2] - spec.goal_m[2];
          const double gd = sqrt(addRn(addRn(mulRn(gx, gx), mulRn(gy, gy)), mulRn(gz, gz)));
          if (gd <= sim.goal_tolerance_m) {
            st.status = kSuccess;
          } else {
            if (gd < st.best_goal_dist_m) st.best_goal_dist_m = gd;
            if (st.step - st.window_start_step >= sim.stuck_window_steps) {
              if (st.window_start_best_m - st.best_goal_dist_m < sim.stuck_progress_m) {
                st.status = kStuck;
              } else {
                st.window_start_step = st.step;
                st.window_start_best_m = st.best_goal_dist_m;
              }
            }
            if (st.status == kRunning && st.step >= sim.max_steps) st.status = kTimeout;
          }
        }
      }
    }
    __syncthreads();
    if (st.status != kRunning) break;
  }
  if (threadIdx.x == 0) {
    states[t] = st;
    if (st.status != kRunning) atomicAdd(done, 1u);
  }
}

}  // namespace

void launchTrialInit(const TrialSpecDev* specs, int num_trials, TrialStateDev* states,
                     double* paths, int path_stride, cudaStream_t stream) {
  trialInitKernel<<<(num_trials + 127) / 128, 128, 0, stream>>>(specs, num_trials, states, paths,
                                                                path_stride);
  RMPB_CHECK_LAUNCH("trialInitKernel");
}

void launchTrialSteps(const TrialSpecDev* specs, const TrialWorldDev* worlds, TrialStateDev* states,
                      double* paths, int path_stride, const int* order, int num_trials,
                      const Vec3f* dirs, SimDev sim, int steps, unsigned* done,
                      cudaStream_t stream) {
  trialStepKernel<<<num_trials, kTrialBlock, 0, stream>>>(specs, worlds, states, paths, path_stride,
                                                          order, dirs, sim, steps, done);
  RMPB_CHECK_LAUNCH("trialStepKernel");
}

}  // namespace rmpbench::cuda_detail
