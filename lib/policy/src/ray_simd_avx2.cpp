// The AVX2 build of the ray kernels (ray_kernels.h): eight lanes per vector, hardware gathers
// and lane permutes. Only the functions below carry the AVX2 target, so nothing from the shared
// headers (included first) is compiled for AVX2 and the library stays baseline x86-64.
#include <math.h>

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

}  // namespace rmpbench::detail
