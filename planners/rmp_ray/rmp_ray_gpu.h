#pragma once
/// rmp-ray's batch capability: whole trials on the GPU trial engine (lib/cuda), one launch per
/// batch of contexts over however many worlds they span. Built only with CUDA.
#include <functional>
#include <memory>

#include "rmpbench/planners/planner.h"

namespace rmpbench {

#ifdef RMPBENCH_WITH_CUDA
/// A GPU batch planner for rmp-ray values; nullptr for any device but Device::Gpu.
std::unique_ptr<BatchPlanner> makeRmpRayGpuBatch(const ParamValues& values, Device device);
#endif

/// rmp-ray's PlannerType::make_batch: the GPU factory with CUDA, none without.
inline std::function<std::unique_ptr<BatchPlanner>(const ParamValues&, Device)>
rmpRayBatchFactory() {
#ifdef RMPBENCH_WITH_CUDA
  return makeRmpRayGpuBatch;
#else
  return nullptr;
#endif
}

}  // namespace rmpbench
