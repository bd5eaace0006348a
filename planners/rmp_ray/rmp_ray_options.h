#pragma once
/// rmp-ray's own parameters, declared once for its CPU planner and its GPU batch (the policy and
/// raycast parameters are declared in presets.h and raycast.h).
#include "rmpbench/core/declare.h"

namespace rmpbench {

struct RmpRayOptions {
  int rays = 1024;
  double observation_period_s = 0.0;
};

template <class V>
void visitParams(V& v, RmpRayOptions& o) {
  v.field("rays", o.rays, Range{1, 1 << 24}, "", "number of Halton rays N (paper: n², n = 4…256)");
  v.field("observation_period_s", o.observation_period_s, Range{0, 1e3}, "s",
          "time between observations (rays traced from the latest observation's origin in "
          "between); 0 = observe every control step");
}

}  // namespace rmpbench
