// The SSE2 build of the ray kernels (ray_kernels.h): four lanes per vector, any x86-64.
#include "ray_simd.h"
#include "simd_v4.h"

#define RMPB_SIMD_FN
#include "ray_kernels.h"

namespace rmpbench::detail {

int evaluateSse2(const RayJob& job, RmpSum* sum) { return evaluateRays<V4>(job, sum); }

void sumPairsSse2(const RayJob& job, const float* d, RmpSum* sum) {
  sumPairs<V4>(job, d, job.n, sum);
}

}  // namespace rmpbench::detail
