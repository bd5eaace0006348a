// Host preparation of LiDAR trial batches (rmpbench/sim/lidar_trial.h, docs/method.md §7.4).
#include "rmpbench/sim/lidar_trial.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "rmpbench/core/error.h"
#include "rmpbench/lidar/sensor.h"
#include "rmpbench/worlds/world.h"

namespace rmpbench {

namespace {

void collectMoving(const CsgNode& n, std::vector<const CsgNode*>& out) {
  if (n.isPrimitive()) {
    if (n.motion) out.push_back(&n);
    return;
  }
  if (n.op == CsgOp::Union)
    for (const CsgNode& c : n.children) collectMoving(c, out);
}

}  // namespace

LidarTrialConfig lidarTrialConfig(const LidarModel& model, const PolicyParams& policy,
                                  const SimSettings& sim, double observation_period_s) {
  LidarTrialConfig b;
  b.setup = model.beamSetup(0);
  b.dirs = model.directions().data();
  b.beams = model.beams();
  b.policy = policy;
  b.scale = policy.normalize_by_rays ? 1.f / static_cast<float>(b.beams) : 1.f;
  b.period_s = observation_period_s > 0 ? observation_period_s : model.periodSeconds();
  b.latency_s = model.params().latency_s;
  b.slots = static_cast<int>(std::ceil(b.latency_s / b.period_s)) + 2;
  if (b.slots > kLidarMaxSlots)
    throw InputError("latency_s: LiDAR trial batches hold at most " +
                     std::to_string(kLidarMaxSlots - 2) + " scan periods of latency (got " +
                     std::to_string(b.latency_s) + " s at " + std::to_string(b.period_s) +
                     " s per scan; run on CPU threads)");
  b.sim = sim;
  return b;
}

std::vector<double> lidarScanTimes(const LidarTrialConfig& b) {
  std::vector<double> times;
  ObservationClock clock;
  clock.period_s = b.period_s;
  for (int k = 0; k < b.sim.max_steps; ++k)
    if (clock.due(loopTime(b.sim, k))) times.push_back(loopTime(b.sim, k));
  return times;
}

LidarScanWorld LidarWorldData::scanView(const flat::FlatNode* nodes,
                                        const flat::FlatNode* prims) const {
  LidarScanWorld w;
  w.base = base.view(nullptr, nullptr);
  w.nodes = base.nodes.empty() ? nullptr : nodes;
  w.prims = base.prims.empty() ? nullptr : prims;
  w.snapshots = snapshots;
  return w;
}

LidarJudgeWorld LidarWorldData::judgeView(const flat::FlatNode* judge_nodes,
                                          const flat::FlatNode* judge_prims,
                                          const flat::FlatNode* moving_ptr,
                                          const double* offsets_ptr) const {
  LidarJudgeWorld w;
  w.judge = judge.view(judge.nodes.empty() ? nullptr : judge_nodes,
                       judge.prims.empty() ? nullptr : judge_prims);
  w.moving = moving.empty() ? nullptr : moving_ptr;
  w.num_moving = static_cast<int>(moving.size());
  w.offsets = offsets.empty() ? nullptr : offsets_ptr;
  return w;
}

LidarWorldData lidarWorldData(const World& world, const std::vector<double>& scan_times,
                              const SimSettings& sim) {
  LidarWorldData d;
  d.dynamic = world.isDynamic();
  d.base = flat::flattenWorld(world);
  checkRaycastable(d.base);
  if (d.dynamic) {
    world.validateMotions();
    d.snapshots = std::max<int>(1, static_cast<int>(scan_times.size()));
    for (int j = 0; j < d.snapshots; ++j) {
      // The snapshot CpuLidarScanner takes at the scan's time.
      const flat::FlatWorld f =
          flat::flattenWorld(world.atTime(scan_times.empty() ? 0.0 : scan_times[j]));
      checkRaycastable(f);
      RMPB_CHECK(f.nodes.size() == d.base.nodes.size() && f.prims.size() == d.base.prims.size());
      d.scan_nodes.insert(d.scan_nodes.end(), f.nodes.begin(), f.nodes.end());
      d.scan_prims.insert(d.scan_prims.end(), f.prims.begin(), f.prims.end());
    }
  } else {
    d.scan_nodes = d.base.nodes;
    d.scan_prims = d.base.prims;
  }
  d.judge = d.dynamic ? flat::flattenWorld(world.staticPart()) : d.base;
  std::vector<const CsgNode*> moving;
  if (d.dynamic) collectMoving(world.geometry, moving);
  for (const CsgNode* m : moving) d.moving.push_back(flat::flatLeaf(*m, false));
  if (!moving.empty()) {
    d.offsets.resize(static_cast<size_t>(sim.max_steps + 1) * moving.size() * 3);
    for (int k = 0; k <= sim.max_steps; ++k)
      for (size_t m = 0; m < moving.size(); ++m) {
        // At the times the host's judging uses (loopTime, closed_loop.h).
        const Eigen::Vector3d o = moving[m]->motion->offset(loopTime(sim, k));
        for (int a = 0; a < 3; ++a)
          d.offsets[(static_cast<size_t>(k) * moving.size() + m) * 3 + a] = o[a];
      }
  }
  return d;
}

}  // namespace rmpbench
