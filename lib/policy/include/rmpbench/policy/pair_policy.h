#pragma once
/// The obstacle sum of many observation pairs on the CPU in SIMD lanes (docs/method.md §7.3): the
/// float operations of accumulateRay (observation.h) except e^x and ln(1 + x), which are the ray
/// kernels' lane versions (the map ray policy's phase 2), with the double sums in four slots. Same
/// bits with SSE2 and AVX2; within float rounding of accumulateObservation.
#include "rmpbench/policy/rmp_math.h"

namespace rmpbench {

/// Adds the RMPs of n pairs (unit directions by component ux/uy/uz, distances d_m), weighted by
/// `scale`, at velocity vel_mps to *sum. No allocation.
void accumulatePairsSimd(const PolicyParams& p, const float* ux, const float* uy, const float* uz,
                         const float* d_m, int n, Vec3f vel_mps, float scale, RmpSum* sum);

}  // namespace rmpbench
