#pragma once
/// CHOMP on the GPU, batched over trials (docs/method.md §6.5): one block per trial runs the whole
/// optimization (initialization, every update, the stop rules) in one launch, with the arithmetic
/// of rmpbench/planners/chomp_core.h — the source lines the CPU optimizer runs — in double
/// precision. The banded solve is a Thomas sweep per axis (one thread each), the dense one a
/// right-looking Cholesky of the n×n metric by the whole block every update; a trial's workspace
/// lives in shared memory when it fits (n = 198 dense: 184 KiB), else in global memory. No CUDA
/// headers (PIMPL).
#include <Eigen/Core>
#include <vector>

#include "rmpbench/planners/chomp_core.h"

namespace rmpbench {

struct VoxelMap;

/// One optimization of a batch: its settings (n, weights, objective, solver, lookup, fd_step_m
/// resolved, robot_radius_m set) and end points, on maps[map] of runChompGpu.
struct GpuChompTrial {
  chomp::core::Params params;
  Eigen::Vector3d start_m{1, 1, 1};
  Eigen::Vector3d goal_m{9, 9, 9};
  int map = 0;
};

/// Its result, as ChompOptimizer::optimize reports it.
struct GpuChompResult {
  Eigen::Matrix3Xd waypoints_m;  ///< 3 × n, the final trajectory (start and goal excluded)
  int iterations = 0;            ///< updates applied
  chomp::StopReason stop_reason = chomp::StopReason::MaxIterations;
  chomp::ChompCost initial_cost, final_cost;
  /// The block's own device time (%globaltimer, initialization to the last update): the
  /// trial's planning time, wall time on a device shared by the batch (docs/method.md §5.5).
  double device_time_s = 0;
  double iteration_time_total_s = 0;   ///< sum over the updates
  double iteration_time_median_s = 0;  ///< median over the first kGpuChompTimedIterations
};

/// Per-update times kept per trial for the median (the total counts every update).
constexpr int kGpuChompTimedIterations = 4096;

/// Facts of one batch.
struct GpuChompBatchInfo {
  double batch_time_s = 0;  ///< the kernel's wall time (CUDA events), uploads excluded
  int trials = 0;
  bool shared_workspace = false;  ///< workspaces in shared memory (else global)
  size_t workspace_bytes = 0;     ///< per trial (the largest n of the batch)
  int threads_per_block = 0;
};

/// Runs every trial on the device, results in order. The ESDF of each map is uploaded once.
/// ResourceError without a GPU or when the workspaces do not fit the device; InputError for bad
/// settings (n < 1, fd_step_m <= 0 with objective reference, a map index out of range).
std::vector<GpuChompResult> runChompGpu(const std::vector<const VoxelMap*>& maps,
                                        const std::vector<GpuChompTrial>& trials,
                                        GpuChompBatchInfo* info = nullptr);

}  // namespace rmpbench
