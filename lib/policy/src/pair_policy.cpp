#include "rmpbench/policy/pair_policy.h"

#include "fp_mode.h"
#include "ray_simd.h"

namespace rmpbench {

namespace {

__attribute__((noinline)) void sumInFixedMode(const detail::RayJob& job, const float* d,
                                              RmpSum* sum) {
  if (detail::cpuHasAvx2()) {
    detail::sumPairsAvx2(job, d, sum);
  } else {
    detail::sumPairsSse2(job, d, sum);
  }
}

}  // namespace

void accumulatePairsSimd(const PolicyParams& p, const float* ux, const float* uy, const float* uz,
                         const float* d_m, int n, Vec3f vel_mps, float scale, RmpSum* sum) {
  if (n <= 0) return;
  detail::RayJob job{};
  job.ux = ux;
  job.uy = uy;
  job.uz = uz;
  job.n = n;
  job.policy = p;
  job.vel_mps = vel_mps;
  job.scale = scale;
  const detail::FixedFpMode fp_mode;  // the ray kernels' rounding whatever the caller set
  sumInFixedMode(job, d_m, sum);
}

}  // namespace rmpbench
