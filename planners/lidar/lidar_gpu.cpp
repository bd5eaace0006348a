// lidar on the GPU: the contexts' worlds are uploaded once per batch and every trial runs on the
// device (docs/method.md §7.4). The runner judges every path afterwards, as for rmp-ray.
#include "lidar/lidar_gpu.h"

#include <cmath>
#include <map>

#include "lidar/lidar_planner.h"
#include "rmpbench/core/error.h"
#include "rmpbench/core/param_archive.h"
#include "rmpbench/cuda/gpu_lidar.h"
#include "rmpbench/lidar/sensor.h"
#include "rmpbench/policy/presets.h"
#include "rmpbench/sim/lidar_trial.h"

namespace rmpbench {

namespace {

class LidarGpuBatch final : public BatchPlanner {
 public:
  explicit LidarGpuBatch(const ParamValues& v)
      : policy_(policyParamsFrom(v)),
        model_(lidarSensorParamsFrom(v)),
        options_(paramsFrom<LidarPlannerOptions>(v)) {}

  std::vector<PlanResult> planBatch(const std::vector<const PlanningContext*>& ctxs) override {
    if (ctxs.empty()) return {};
    std::vector<const World*> worlds;
    std::map<const World*, int> index;
    std::vector<GpuLidarTrialSpec> specs;
    for (const PlanningContext* ctx : ctxs) {
      RMPB_CHECK(ctx != nullptr && ctx->world != nullptr);
      auto it = index.find(ctx->world);
      if (it == index.end()) {
        it = index.emplace(ctx->world, static_cast<int>(worlds.size())).first;
        worlds.push_back(ctx->world);
      }
      GpuLidarTrialSpec spec;
      spec.start_m = ctx->start_m;
      spec.goal_m = ctx->goal_m;
      spec.world = it->second;
      spec.seed = ctx->seed;
      specs.push_back(spec);
    }
    GpuLidarBatchOptions opt;
    opt.observation_period_s = options_.observation_period_s;
    // NOTE: one batch shares one SimSettings; the runner batches per sim variant.
    return runLidarTrialsGpu(worlds, specs, model_, policy_, ctxs.front()->sim, opt);
  }

 private:
  PolicyParams policy_;
  LidarModel model_;
  LidarPlannerOptions options_;
};

}  // namespace

std::unique_ptr<BatchPlanner> makeLidarGpuBatch(const ParamValues& values, Device device) {
  if (device != Device::Gpu) return nullptr;
  // A latency beyond the device's pending-scan slots: this planner's trials run on CPU threads.
  const LidarModel model(lidarSensorParamsFrom(values));
  const LidarPlannerOptions o = paramsFrom<LidarPlannerOptions>(values);
  const double period = o.observation_period_s > 0 ? o.observation_period_s : model.periodSeconds();
  if (std::ceil(model.params().latency_s / period) + 2 > kLidarMaxSlots) return nullptr;
  return std::make_unique<LidarGpuBatch>(values);
}

}  // namespace rmpbench
