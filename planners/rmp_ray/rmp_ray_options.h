#pragma once
/// rmp-ray's own parameters, declared once for its CPU planner and its GPU batch (the policy and
/// raycast parameters are declared in presets.h and raycast.h).
#include "rmpbench/core/declare.h"

namespace rmpbench {

/// Arithmetic of the rays on the GPU (docs/method.md, "GPU arithmetic modes"); the CPU planner
/// always computes exactly.
enum class RmpRayGpuMath { Exact, Fast, FastHalf };

struct RmpRayOptions {
  int rays = 1024;
  double observation_period_s = 0.0;
  RmpRayGpuMath gpu_math = RmpRayGpuMath::Exact;
};

template <class V>
void visitParams(V& v, RmpRayOptions& o) {
  v.field("rays", o.rays, Range{1, 1 << 24}, "", "number of Halton rays N (paper: n², n = 4…256)");
  v.field("observation_period_s", o.observation_period_s, Range{0, 1e3}, "s",
          "time between observations (rays traced from the latest observation's origin in "
          "between); 0 = observe every control step");
  v.choice("gpu_math", o.gpu_math,
           {{"exact", RmpRayGpuMath::Exact},
            {"fast", RmpRayGpuMath::Fast},
            {"fast_half", RmpRayGpuMath::FastHalf}},
           "GPU ray arithmetic: exact (the CPU's bits), fast (FMA, hardware exp/log), fast_half "
           "(fast on a half-precision ESDF); ignored on the CPU");
}

}  // namespace rmpbench
