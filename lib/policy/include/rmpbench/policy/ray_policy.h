#pragma once
/// CPU ray policy (paper eq. 8): N Halton rays sphere-traced through the ESDF, one obstacle RMP
/// per ray, summed. Directions are precomputed; evaluate() does not allocate.
#include <vector>

#include "rmpbench/map/field_view.h"
#include "rmpbench/policy/observation.h"
#include "rmpbench/policy/raycast.h"
#include "rmpbench/policy/rmp_math.h"

namespace rmpbench {

/// Result of one evaluation: the (normalized) obstacle sum and how many rays hit within r.
struct RayPolicyEval {
  RmpSum obstacles;
  int rays_hit = 0;
};

/// Instruction set of RayPolicyCpu's tracer. All give bitwise-identical results; Auto takes
/// AVX-512 when the CPU has it (cpuHasAvx512()), else AVX2 (cpuHasAvx2()), else SSE2.
enum class CpuSimd { Auto, Sse2, Avx2, Avx512 };

/// True if this CPU can run the AVX2 tracer.
bool cpuHasAvx2();
/// True if this CPU can run the AVX-512 tracer (AVX-512F with AVX2, FMA, POPCNT, BMI1/2).
bool cpuHasAvx512();

class RayPolicyCpu {
 public:
  /// N ≥ 1 rays (InputError otherwise).
  RayPolicyCpu(int num_rays, const PolicyParams& policy, const RaycastParams& raycast);
  int numRays() const { return static_cast<int>(dirs_.size()); }
  const std::vector<Vec3f>& directions() const { return dirs_; }
  /// Sums the obstacle RMPs of all rays at (x, ẋ). No allocation. Runs round-to-nearest with
  /// denormals flushed, whatever the caller's mode (restored on return). CpuSimd::Avx2 or Avx512
  /// on a CPU without it is a ResourceError.
  RayPolicyEval evaluate(const FieldView& esdf, Vec3f x_m, Vec3f v_mps,
                         CpuSimd simd = CpuSimd::Auto) const;
  /// Per-ray hit distances (negative = no hit within r), for tests and figures.
  void hitDistances(const FieldView& esdf, Vec3f x_m, std::vector<float>& out) const;
  const PolicyParams& policy() const { return policy_; }
  const RaycastParams& raycast() const { return raycast_; }

 private:
  RayPolicyEval evaluateInFixedMode(const FieldView& esdf, Vec3f x_m, Vec3f v_mps,
                                    CpuSimd simd) const;
  std::vector<Vec3f> dirs_;
  std::vector<float> dirs_soa_;  // x, y, z blocks of dirs_soa_stride_ floats (n + zero padding)
  int dirs_soa_stride_ = 0;
  PolicyParams policy_;
  RaycastParams raycast_;
};

}  // namespace rmpbench
