// chomp on the GPU: the contexts of a batch (over however many worlds) become one launch of
// runChompGpu, one block per trial, with the options the CPU planner would use for each (fd_step_m
// 0 = the map's voxel size, the trial's robot radius). Each result is turned into the PlanResult
// the CPU planner builds (chompPlanResult), plus the batch's figures; the runner judges every
// path afterwards, as for CPU trials (docs/method.md §5.3, §6.5).
#include "chomp/chomp_gpu.h"

#include <map>

#include "chomp/chomp_optimizer.h"
#include "chomp/chomp_planner.h"
#include "rmpbench/core/error.h"
#include "rmpbench/cuda/gpu_chomp.h"
#include "rmpbench/map/voxel_map.h"

namespace rmpbench {

namespace {

class ChompGpuBatch final : public BatchPlanner {
 public:
  explicit ChompGpuBatch(const ParamValues& v) : options_(chomp::chompOptionsFrom(v)) {
    chomp::ChompOptimizer check(chomp::resolvedOptions(options_, 0.2, 0.0));  // validates
  }

  std::vector<PlanResult> planBatch(const std::vector<const PlanningContext*>& ctxs) override {
    if (ctxs.empty()) return {};
    std::vector<const VoxelMap*> maps;
    std::map<const VoxelMap*, int> index;
    std::vector<GpuChompTrial> trials;
    for (const PlanningContext* ctx : ctxs) {
      RMPB_CHECK(ctx != nullptr && ctx->map != nullptr);
      auto it = index.find(ctx->map);
      if (it == index.end()) {
        it = index.emplace(ctx->map, static_cast<int>(maps.size())).first;
        maps.push_back(ctx->map);
      }
      GpuChompTrial t;
      t.params = chomp::coreParams(
          chomp::resolvedOptions(options_, ctx->map->grid.voxel_size_m, ctx->sim.robot_radius_m));
      t.start_m = ctx->start_m;
      t.goal_m = ctx->goal_m;
      t.map = it->second;
      trials.push_back(t);
    }
    GpuChompBatchInfo info;
    const std::vector<GpuChompResult> gpu = runChompGpu(maps, trials, &info);
    std::vector<PlanResult> results;
    results.reserve(gpu.size());
    for (size_t i = 0; i < gpu.size(); ++i) {
      const GpuChompResult& g = gpu[i];
      chomp::ChompSummary s;
      s.iterations = g.iterations;
      s.stop_reason = g.stop_reason;
      s.initial_cost = g.initial_cost;
      s.final_cost = g.final_cost;
      s.wall_time_s = g.device_time_s;
      s.iteration_time_median_s = g.iteration_time_median_s;
      s.iteration_time_total_s = g.iteration_time_total_s;
      s.solver = options_.solver;
      PlanResult r = chomp::chompPlanResult(*ctxs[i], g.waypoints_m, s);
      r.stats["device"] = "gpu";
      r.stats["batch_time_s"] = info.batch_time_s;
      r.stats["batch_trials"] = info.trials;
      r.stats["gpu_workspace"] = info.shared_workspace ? "shared" : "global";
      results.push_back(std::move(r));
    }
    return results;
  }

 private:
  chomp::ChompOptions options_;
};

}  // namespace

std::unique_ptr<BatchPlanner> makeChompGpuBatch(const ParamValues& values, Device device) {
  if (device != Device::Gpu) return nullptr;
  return std::make_unique<ChompGpuBatch>(values);
}

}  // namespace rmpbench
