// rmp-ray on the GPU: contexts are grouped by world (one device map per world) and run as one
// multi-world batch of whole trials (docs/method.md §5). The runner judges every path afterwards.
#include "rmp_ray/rmp_ray_gpu.h"
#include "rmp_ray/rmp_ray_options.h"

#include <map>
#include <utility>

#include "rmpbench/core/error.h"
#include "rmpbench/core/param_archive.h"
#include "rmpbench/cuda/gpu_trials.h"
#include "rmpbench/map/voxel_map.h"
#include "rmpbench/policy/presets.h"

namespace rmpbench {

namespace {

class RmpRayGpuBatch final : public BatchPlanner {
 public:
  explicit RmpRayGpuBatch(const ParamValues& v)
      : values_(v), policy_(policyParamsFrom(v)), options_(paramsFrom<RmpRayOptions>(v)) {}

  std::vector<PlanResult> planBatch(const std::vector<const PlanningContext*>& ctxs) override {
    if (ctxs.empty()) return {};
    std::vector<GpuTrialWorld> worlds;
    std::map<std::pair<const World*, const VoxelMap*>, int> index;
    std::vector<GpuTrialSpec> specs;
    for (const PlanningContext* ctx : ctxs) {
      RMPB_CHECK(ctx != nullptr && ctx->world != nullptr && ctx->map != nullptr);
      const auto key = std::make_pair(ctx->world, ctx->map);
      auto it = index.find(key);
      if (it == index.end()) {
        it = index.emplace(key, static_cast<int>(worlds.size())).first;
        worlds.push_back({ctx->world, ctx->map, nullptr});
      }
      GpuTrialSpec spec;
      spec.num_rays = options_.rays;
      spec.policy = policy_;
      spec.raycast = raycastParamsFrom(values_, policy_, ctx->map->grid.voxel_size_m);
      spec.start_m = ctx->start_m;
      spec.goal_m = ctx->goal_m;
      spec.world = it->second;
      spec.observation_period_s = options_.observation_period_s;
      spec.math = options_.gpu_math == RmpRayGpuMath::Fast       ? GpuMath::Fast
                  : options_.gpu_math == RmpRayGpuMath::FastHalf ? GpuMath::FastHalf
                                                                 : GpuMath::Exact;
      specs.push_back(spec);
    }
    // NOTE: one launch shares one SimSettings; the runner gives every context of a batch the
    // experiment's settings.
    std::vector<PlanResult> results = runTrialsGpuMulti(worlds, specs, ctxs.front()->sim);
    for (auto& r : results) r.stats["rays"] = options_.rays;
    return results;
  }

 private:
  ParamValues values_;
  PolicyParams policy_;
  RmpRayOptions options_;
};

}  // namespace

std::unique_ptr<BatchPlanner> makeRmpRayGpuBatch(const ParamValues& values, Device device) {
  if (device != Device::Gpu) return nullptr;
  return std::make_unique<RmpRayGpuBatch>(values);
}

}  // namespace rmpbench
