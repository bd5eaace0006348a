#pragma once
/// The LiDAR planner's batch capability: whole closed-loop trials on the GPU (lib/cuda
/// runLidarTrialsGpu, docs/method.md §7.4), one batch over however many worlds the contexts span.
/// Built only with CUDA.
#include <functional>
#include <memory>

#include "rmpbench/planners/planner.h"

namespace rmpbench {

#ifdef RMPBENCH_WITH_CUDA
/// A GPU batch planner for lidar values; nullptr for any device but Device::Gpu, and for a
/// latency the device cannot hold (more than kLidarMaxSlots − 2 scan periods): its trials run on
/// CPU threads.
std::unique_ptr<BatchPlanner> makeLidarGpuBatch(const ParamValues& values, Device device);
#endif

/// The lidar PlannerType::make_batch: the GPU factory with CUDA, none without.
inline std::function<std::unique_ptr<BatchPlanner>(const ParamValues&, Device)>
lidarBatchFactory() {
#ifdef RMPBENCH_WITH_CUDA
  return makeLidarGpuBatch;
#else
  return nullptr;
#endif
}

}  // namespace rmpbench
