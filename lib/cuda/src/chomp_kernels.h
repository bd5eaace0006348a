#pragma once
/// Internal: CHOMP trials on the device (chomp_kernels.cu), one block per trial.
#include <cuda_runtime_api.h>

#include <cstddef>

#include "rmpbench/map/field_view.h"
#include "rmpbench/planners/chomp_core.h"

namespace rmpbench::cuda_detail {

/// One trial: settings, end points, its map and where its buffers start (in doubles, or in
/// entries for the iteration times).
struct ChompTrialDev {
  chomp::core::Params p;
  double start_m[3] = {0, 0, 0}, goal_m[3] = {0, 0, 0};
  int map = 0;
  long long workspace_offset = 0;  ///< into the global workspace (unused with shared memory)
  long long waypoint_offset = 0;   ///< into the output waypoints (3n doubles)
  long long times_offset = 0;      ///< into the per-update times
  int times_cap = 0;               ///< per-update times kept
};

/// One trial's result.
struct ChompOutDev {
  int iterations = 0;
  int stop_reason = 0;  ///< chomp::StopReason
  chomp::ChompCost initial_cost, final_cost;
  unsigned long long total_ns = 0, iterations_ns = 0;
};

constexpr int kChompBlock = 256;

/// Workspace of one trial, in doubles: 17 n (waypoints, step, per-waypoint scalars, gradients,
/// cost terms, banded factor) plus the packed n×n triangle for the dense solver.
inline long long chompWorkspaceDoubles(const chomp::core::Params& p) {
  const long long n = p.n;
  return 17 * n + (p.solver == chomp::Solver::Dense ? n * (n + 1) / 2 : 0);
}
/// Static shared memory of the kernel (bytes), for the dynamic-size decision.
size_t chompStaticSharedBytes();
/// Allows `bytes` of dynamic shared memory per block (above 48 KiB needs the opt-in).
void chompAllowSharedBytes(size_t bytes);

/// Runs every trial (block b = trial b). With shared_bytes > 0 each block's workspace is
/// dynamic shared memory of that size; else trial t's is global_workspace + its offset.
void launchChomp(const ChompTrialDev* trials, int num_trials, const FieldView* fields,
                 double* global_workspace, size_t shared_bytes, double* waypoints, ChompOutDev* out,
                 unsigned* iteration_ns, cudaStream_t stream);

}  // namespace rmpbench::cuda_detail
