#pragma once
/// chomp's batch capability: many CHOMP trials at once on the GPU, one block per trial
/// (lib/cuda gpu_chomp.h, docs/method.md §6.5). Built only with CUDA.
#include <functional>
#include <memory>

#include "rmpbench/planners/planner.h"

namespace rmpbench {

#ifdef RMPBENCH_WITH_CUDA
/// A GPU batch planner for chomp values; nullptr for any device but Device::Gpu.
std::unique_ptr<BatchPlanner> makeChompGpuBatch(const ParamValues& values, Device device);
#endif

/// chomp's PlannerType::make_batch: the GPU factory with CUDA, none without.
inline std::function<std::unique_ptr<BatchPlanner>(const ParamValues&, Device)>
chompBatchFactory() {
#ifdef RMPBENCH_WITH_CUDA
  return makeChompGpuBatch;
#else
  return nullptr;
#endif
}

}  // namespace rmpbench
