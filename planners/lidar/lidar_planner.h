#pragma once
/// The LiDAR planner (docs/method.md §7): one obstacle RMP per returned beam of a simulated scan,
/// no map, the goal attractor, control every sim step from the latest scan. Internal to
/// planners/ (its tests and the `rmpbench lidar` command use the registry).
#include "rmpbench/core/declare.h"

namespace rmpbench {

struct LidarPlannerOptions {
  double observation_period_s = 0.0;
};

template <class V>
void visitParams(V& v, LidarPlannerOptions& o) {
  v.field("observation_period_s", o.observation_period_s, Range{0, 1e3}, "s",
          "time between scans; 0 = the sensor's 1/rate_hz");
}

}  // namespace rmpbench
