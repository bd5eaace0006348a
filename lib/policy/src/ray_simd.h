#pragma once
/// Internal to rmpb_policy: the vectorized evaluation behind RayPolicyCpu::evaluate, in an SSE2
/// and an AVX2 build of one implementation (ray_kernels.h) and an AVX-512 build that replays their
/// schedule (ray_simd_avx512.cpp). All give bitwise-identical results.
#include "rmpbench/policy/rmp_math.h"
#include "rmpbench/policy/vec3.h"

namespace rmpbench::detail {

/// Up to this many voxels the tracer forms voxel indices in float (exact below 2^24); above, in
/// int32 lanes (exact below 2^31: kMaxSimdVoxels). Both give the same index, so the same bits.
constexpr long long kMaxFloatIndexVoxels = 1 << 24;
constexpr long long kMaxSimdVoxels = 1LL << 31;  ///< larger grids take the scalar reference
constexpr int kSoaPadding = 64;  ///< zeros after the n directions: refills read past the end

/// One evaluation: the traced rays (grid units as GridRay) and their RMP terms.
struct RayJob {
  const float *ux, *uy, *uz;  ///< n unit directions by component, each kSoaPadding zeros after
  int n;                      ///< ray count
  const float* data;          ///< ESDF (metres), C order, nx·ny·nz ≤ kMaxSimdVoxels values
  int nx, ny, nz;             ///< voxels per axis
  float ox, oy, oz;           ///< ray origin in grid units
  float inv_voxel_size;       ///< voxels per metre
  float origin_m[3];          ///< the field's origin (trilinear lookups go back to metres)
  float voxel_size_m;         ///< the field's voxel size
  bool trilinear;             ///< FieldView::trilinearG lookups instead of the voxel's value
  float surface_eps_m, min_step_m, max_length_m;
  int max_steps;        ///< ≥ 2 (the caller handles max_steps ≤ 1)
  float t0_m;           ///< every ray's parameter after the shared first step
  PolicyParams policy;  ///< its radius_m bounds the hits
  Vec3f vel_mps;        ///< ẋ
  float scale;          ///< 1/N or 1
};

/// Traces all rays and adds the RMP terms of the hits to *sum; returns the number of hits. Call
/// under FixedFpMode (fp_mode.h).
int evaluateSse2(const RayJob& job, RmpSum* sum);
/// The same with AVX2; call only when cpuHasAvx2().
int evaluateAvx2(const RayJob& job, RmpSum* sum);
/// The same with AVX-512 (ray_simd_avx512.cpp: the schedule in zmm lanes, or, for long rays,
/// traced apart from the schedule, which is then replayed; the same bits); call only when
/// cpuHasAvx512().
int evaluateAvx512(const RayJob& job, RmpSum* sum);
/// Which of evaluateAvx512's two loops runs: by ray length (Auto, the default), or one of them
/// for every job (tests: both must give the SSE2 bits). Process-wide.
enum class Avx512Schedule { Auto, Fused, Replay };
void setAvx512Schedule(Avx512Schedule s);
/// The RMP terms of job.n pairs (directions job.ux/uy/uz, distances d; only job.policy, vel_mps,
/// scale are read) added to *sum. Under FixedFpMode.
void sumPairsSse2(const RayJob& job, const float* d, RmpSum* sum);
void sumPairsAvx2(const RayJob& job, const float* d, RmpSum* sum);
/// True if this CPU runs evaluateAvx2 (AVX2 and POPCNT).
bool cpuHasAvx2();
/// True if this CPU runs evaluateAvx512 (AVX-512F, AVX2, FMA, POPCNT, BMI1/2).
bool cpuHasAvx512();

}  // namespace rmpbench::detail
