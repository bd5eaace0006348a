// CHOMP on the device, one block per trial (docs/method.md §6.5): the block runs the whole
// optimization of rmpbench/planners/chomp_core.h as ChompOptimizer::optimize does on the host —
// initialization, cost and gradient, the A⁻¹ solve, the step, the stop rules — with the same
// source lines for every per-waypoint term. Per-waypoint work is spread over the threads; every
// sum over waypoints is done by thread 0 in waypoint order, so it rounds as the host's loop.
//
// RMPB_CHOMP_HOST_EMULATION (tests/cuda/test_chomp_emulated.cpp only): the same kernel source
// compiled as host C++ with one std::thread per CUDA thread and a barrier for __syncthreads, so
// its phases and barriers are checked without a GPU; the launchers are left out.
#include "chomp_kernels.h"
#ifndef RMPB_CHOMP_HOST_EMULATION
#include "cuda_util.h"
#endif

namespace rmpbench::cuda_detail {
namespace {

using chomp::ChompCost;
using chomp::core::Params;

__device__ __forceinline__ unsigned long long chompTimerNs() {
#ifdef RMPB_CHOMP_HOST_EMULATION
  return emulation::timerNs();
#else
  unsigned long long t;
  asm volatile("mov.u64 %0, %%globaltimer;" : "=l"(t));
  return t;
#endif
}

/// A trial's buffers, carved from its workspace (chompWorkspaceDoubles).
struct Work {
  double* xi;        ///< 3n waypoints
  double* step;      ///< 3n: ∇U, then A⁻¹∇U
  double* scal;      ///< n: D (ours) or the potential c (reference)
  double* vec;       ///< 3n: ∇D (ours) or the potential gradient (reference)
  double* cu;        ///< 3n: c·q̂̇ (gradient exact)
  double* t_smooth;  ///< n cost terms
  double* t_obs;     ///< n cost terms
  double* inv_diag;  ///< n: banded factor
  double* sub;       ///< n: banded factor
  double* tri;       ///< n(n+1)/2: dense factor (solver dense)
};

__device__ Work carve(double* ws, int n) {
  Work w;
  w.xi = ws;
  w.step = w.xi + 3 * n;
  w.scal = w.step + 3 * n;
  w.vec = w.scal + n;
  w.cu = w.vec + 3 * n;
  w.t_smooth = w.cu + 3 * n;
  w.t_obs = w.t_smooth + n;
  w.inv_diag = w.t_obs + n;
  w.sub = w.inv_diag + n;
  w.tri = w.sub + n;
  return w;
}

/// Cost of w.xi (and ∇U into grad unless null) into *cost (shared); every thread calls it.
/// As ChompOptimizer::evaluate / evaluateReference.
__device__ void evaluateBlock(const Params& P, const chomp::core::EsdfDistance& dist,
                              const double* start, const double* goal, const Work& w, double* grad,
                              double* c_start, ChompCost* cost) {
  const int n = P.n, tid = threadIdx.x, nt = blockDim.x;
  const double* xi = w.xi;
  if (P.objective == chomp::Objective::Reference) {
    for (int i = tid; i < n; i += nt) {
      const double* q = xi + 3 * i;
      w.scal[i] = chomp::core::referencePotential(P, dist, q);
      if (grad) chomp::core::referencePotentialGradient(P, dist, q, w.vec + 3 * i);
    }
    if (tid == 0) *c_start = chomp::core::referencePotential(P, dist, start);
    __syncthreads();
    const double zero[3] = {0, 0, 0};
    for (int i = tid; i < n; i += nt) {
      const double* prev = i == 0 ? start : xi + 3 * (i - 1);
      const double* next = i == n - 1 ? goal : xi + 3 * (i + 1);
      const chomp::core::Terms t = chomp::core::referenceWaypoint(
          P, prev, xi + 3 * i, next, w.scal[i], i == 0 ? *c_start : w.scal[i - 1],
          grad ? w.vec + 3 * i : zero, grad ? grad + 3 * i : nullptr);
      w.t_smooth[i] = t.smooth;
      w.t_obs[i] = t.obstacle;
    }
  } else {
    for (int i = tid; i < n; i += nt) {
      const double* q = xi + 3 * i;
      const double* prev = i == 0 ? start : xi + 3 * (i - 1);
      const double* next = i == n - 1 ? goal : xi + 3 * (i + 1);
      const double d = dist.valueAndGradient(q, w.vec + 3 * i) - P.robot_radius_m;
      const chomp::core::Terms t = chomp::core::oursWaypoint(
          P, prev, q, next, d, w.vec + 3 * i, grad ? grad + 3 * i : nullptr, w.cu + 3 * i);
      w.t_smooth[i] = t.smooth;
      w.t_obs[i] = t.obstacle;
    }
    if (grad && P.gradient == chomp::GradientKind::Exact) {
      __syncthreads();
      for (int i = tid; i < n; i += nt)
        chomp::core::exactCorrection(P, i > 0 ? w.cu + 3 * (i - 1) : nullptr,
                                     i < n - 1 ? w.cu + 3 * (i + 1) : nullptr, grad + 3 * i);
    }
  }
  __syncthreads();
  if (tid == 0) {
    chomp::core::CostSum sum;
    for (int i = 0; i < n; ++i) sum.add(chomp::core::Terms{w.t_smooth[i], w.t_obs[i]});
    *cost = sum.finish(P, xi + 3 * (n - 1), goal);
  }
  __syncthreads();
}

/// w.step ← A⁻¹ w.step (every thread calls it).
__device__ void solveBlock(const Params& P, const Work& w) {
  const int n = P.n, tid = threadIdx.x, nt = blockDim.x;
  if (P.solver == chomp::Solver::Banded) {
    // One thread per axis: the Thomas sweeps of the host's TridiagonalCholesky, same rounding.
    if (tid < 3) chomp::core::bandedSolveAxis(n, w.inv_diag, w.sub, w.step, tid);
    __syncthreads();
    return;
  }
  // The authors' cost profile: the dense n×n metric factored again every update.
  chomp::core::denseLoadSecondDifference(w.tri, n, tid, nt);
  __syncthreads();
  for (int k = 0; k < n; ++k) {
    chomp::core::denseFactorColumn(w.tri, n, k, tid, nt);
    __syncthreads();
    chomp::core::denseFactorTrailing(w.tri, n, k, tid, nt);
    __syncthreads();
  }
  double held[3] = {0, 0, 0};
  for (int j = 0; j <= n; ++j) {
    chomp::core::denseForwardColumn(w.tri, n, j, w.step, held, tid, nt);
    __syncthreads();
  }
  for (int j = n - 1; j >= -1; --j) {
    chomp::core::denseBackwardColumn(w.tri, n, j, w.step, held, tid, nt);
    __syncthreads();
  }
}

__global__ void __launch_bounds__(kChompBlock)
    chompKernel(const ChompTrialDev* __restrict__ trials, const FieldView* __restrict__ fields,
                double* global_ws, int use_shared, double* waypoints, ChompOutDev* out,
                unsigned* iteration_ns) {
#ifdef RMPB_CHOMP_HOST_EMULATION
  double* dyn = emulation::dynamicShared();
#else
  extern __shared__ double dyn[];
#endif
  __shared__ ChompCost s_cost;
  __shared__ double s_scale, s_previous, s_c_start;
  __shared__ int s_time_up, s_reference_stops, s_done;
  const ChompTrialDev& tr = trials[blockIdx.x];
  const Params P = tr.p;
  const int n = P.n, tid = threadIdx.x, nt = blockDim.x;
  const Work w = carve(use_shared ? dyn : global_ws + tr.workspace_offset, n);
  const chomp::core::EsdfDistance dist{fields[tr.map], P.lookup};
  const unsigned long long limit_ns =
      P.time_limit_s >= 1e9 ? ~0ULL : static_cast<unsigned long long>(P.time_limit_s * 1e9);
  unsigned long long t0 = 0, iterations_ns = 0;
  if (tid == 0) t0 = chompTimerNs();
  for (int i = tid; i < n; i += nt)
    chomp::core::initialWaypoint(P.init, i, n, tr.start_m, tr.goal_m, w.xi + 3 * i);
  if (tid == 0 && P.solver == chomp::Solver::Banded)
    chomp::core::secondDifferenceFactor(n, w.inv_diag, w.sub);
  __syncthreads();
  evaluateBlock(P, dist, tr.start_m, tr.goal_m, w, w.step, &s_c_start, &s_cost);

  ChompOutDev result;
  chomp::core::ReferenceStop reference_stop;
  if (tid == 0) {
    result.initial_cost = s_cost;
    result.stop_reason = static_cast<int>(chomp::StopReason::MaxIterations);
    reference_stop.tolerance = P.tolerance;
    reference_stop.checked_cost = s_cost.total;
  }
  for (int it = 1; it <= P.max_iterations; ++it) {
    unsigned long long ti0 = 0;
    if (tid == 0) {
      ti0 = chompTimerNs();
      s_time_up = ti0 - t0 >= limit_ns;
    }
    __syncthreads();
    if (s_time_up) {
      if (tid == 0) result.stop_reason = static_cast<int>(chomp::StopReason::TimeLimit);
      break;
    }
    // Covariant step: δ = (1/η) A⁻¹ ∇U, η = λ √it.
    solveBlock(P, w);
    if (tid == 0) s_scale = chomp::core::stepScale(P, it, w.step, n);
    __syncthreads();
    for (int e = tid; e < 3 * n; e += nt) w.xi[e] -= s_scale * w.step[e];
    if (tid == 0) {
      result.iterations = it;
      s_previous = s_cost.total;
      // The authors test the cost before this update, once it is applied (0-based it − 1).
      s_reference_stops =
          P.stop_rule == chomp::StopRule::Reference && reference_stop.stopAfter(it - 1, s_previous);
    }
    __syncthreads();
    evaluateBlock(P, dist, tr.start_m, tr.goal_m, w, s_reference_stops ? nullptr : w.step,
                  &s_c_start, &s_cost);
    if (tid == 0) {
      const bool relative_stops = P.stop_rule == chomp::StopRule::Relative &&
                                  chomp::core::relativeStops(s_previous, s_cost.total, P.tolerance);
      s_done = s_reference_stops || relative_stops;
      if (s_done) result.stop_reason = static_cast<int>(chomp::StopReason::Converged);
      const unsigned long long dt = chompTimerNs() - ti0;
      iterations_ns += dt;
      if (it - 1 < tr.times_cap)
        iteration_ns[tr.times_offset + it - 1] =
            dt > 0xffffffffULL ? 0xffffffffu : static_cast<unsigned>(dt);
    }
    __syncthreads();
    if (s_done) break;
  }
  double* out_xi = waypoints + tr.waypoint_offset;
  for (int e = tid; e < 3 * n; e += nt) out_xi[e] = w.xi[e];
  if (tid == 0) {
    result.final_cost = s_cost;
    result.iterations_ns = iterations_ns;
    result.total_ns = chompTimerNs() - t0;
    out[blockIdx.x] = result;
  }
}

}  // namespace

#ifndef RMPB_CHOMP_HOST_EMULATION

size_t chompStaticSharedBytes() {
  cudaFuncAttributes a{};
  CUDA_CHECK(cudaFuncGetAttributes(&a, chompKernel));
  return a.sharedSizeBytes;
}

void chompAllowSharedBytes(size_t bytes) {
  CUDA_CHECK(cudaFuncSetAttribute(chompKernel, cudaFuncAttributeMaxDynamicSharedMemorySize,
                                  static_cast<int>(bytes)));
}

void launchChomp(const ChompTrialDev* trials, int num_trials, const FieldView* fields,
                 double* global_workspace, size_t shared_bytes, double* waypoints, ChompOutDev* out,
                 unsigned* iteration_ns, cudaStream_t stream) {
  chompKernel<<<num_trials, kChompBlock, shared_bytes, stream>>>(
      trials, fields, global_workspace, shared_bytes > 0 ? 1 : 0, waypoints, out, iteration_ns);
  RMPB_CHECK_LAUNCH("chompKernel");
}
#endif  // RMPB_CHOMP_HOST_EMULATION

}  // namespace rmpbench::cuda_detail
