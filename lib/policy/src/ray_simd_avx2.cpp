// The AVX2 build of the ray kernels (ray_kernels.h): eight lanes per vector, hardware gathers
// and lane permutes. Only the kernels (RMPB_SIMD_FN), V8's functions and evaluateAvx2 carry the
// AVX2 target; everything else, the shared headers included first among it, stays baseline
// x86-64, and the kernels run only after cpuHasAvx2().
#include "ray_simd.h"
#include "simd_v8.h"

#define RMPB_SIMD_FN RMPB_AVX2_FN
#include "ray_kernels.h"

namespace rmpbench::detail {

RMPB_AVX2_FN int evaluateAvx2(const RayJob& job, RmpSum* sum) { return evaluateRays<V8>(job, sum); }

bool cpuHasAvx2() {
  static const bool has = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("popcnt");
  return has;
}

RMPB_AVX2_FN void sumPairsAvx2(const RayJob& job, const float* d, RmpSum* sum) {
  sumPairs<V8>(job, d, job.n, sum);
}

}  // namespace rmpbench::detail
