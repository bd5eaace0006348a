#pragma once
/// CPU ray policy (paper eq. 8): N Halton rays sphere-traced through the ESDF, one obstacle RMP
/// per ray, summed. Directions are precomputed; evaluate() does not allocate.
#include <vector>

#include "rmpbench/map/field_view.h"
#include "rmpbench/policy/raycast.h"
#include "rmpbench/policy/rmp_math.h"

namespace rmpbench {

/// Result of one evaluation: the (normalized) obstacle sum and how many rays hit within r.
struct RayPolicyEval {
  RmpSum obstacles;
  int rays_hit = 0;
};

/// Per-ray obstacle contribution of a ray of direction `dir` hitting at distance d (shared with
/// the GPU kernels); `scale` = 1/N when normalizing by ray count. Same value as obstacleRmp with
/// ∇d = −dir, in scalar form: ∇d is a unit vector, so f = f_mag·∇d and g = g_mag·∇d (g_mag ≥ 0),
/// s(g)s(g)ᵀ = (g_mag / h(g_mag))²·dir dirᵀ and A·f = −a·f_mag·dir.
RMPB_HD void accumulateRay(const PolicyParams& p, Vec3f dir, float d_m, Vec3f vel, float scale,
                           RmpSum* sum) {
  const float f_rep = p.eta_rep * expf(-d_m / p.nu_rep_m);
  const float closing = fmaxf(0.f, dot(vel, dir));  // = max(0, −ẋᵀ∇d)
  const float d_pos = fmaxf(d_m, 0.f);
  const float f_damp = p.eta_damp / (d_pos / p.nu_damp_m + p.eps_damp) * closing * closing;
  const float f_mag = f_rep + f_damp;
  const float g = p.metric == MetricKind::Full ? f_mag : f_damp;
  const float q = g / softNormH(g, p.c_obstacle);
  const float a = weightWr(d_m, p.radius_m) * q * q * scale;
  const float ax = a * dir.x, ay = a * dir.y, az = a * dir.z;
  sum->A[0] += ax * dir.x;
  sum->A[1] += ax * dir.y;
  sum->A[2] += ax * dir.z;
  sum->A[3] += ay * dir.y;
  sum->A[4] += ay * dir.z;
  sum->A[5] += az * dir.z;
  sum->Af[0] -= f_mag * ax;
  sum->Af[1] -= f_mag * ay;
  sum->Af[2] -= f_mag * az;
}

/// Instruction set of RayPolicyCpu's tracer. All give bitwise-identical results; Auto takes AVX2
/// when the CPU has it (cpuHasAvx2()), SSE2 otherwise.
enum class CpuSimd { Auto, Sse2, Avx2 };

/// True if this CPU can run the AVX2 tracer.
bool cpuHasAvx2();

class RayPolicyCpu {
 public:
  /// N ≥ 1 rays (InputError otherwise).
  RayPolicyCpu(int num_rays, const PolicyParams& policy, const RaycastParams& raycast);
  int numRays() const { return static_cast<int>(dirs_.size()); }
  const std::vector<Vec3f>& directions() const { return dirs_; }
  /// Sums the obstacle RMPs of all rays at (x, ẋ). No allocation. Runs round-to-nearest with
  /// denormals flushed, whatever the caller's mode (restored on return). CpuSimd::Avx2 on a CPU
  /// without it is a ResourceError.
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

/// ESDF policy (baseline, SPEC §1): one query, d = ESDF(x) in metres (signed), ∇d = normalized
/// ESDF gradient. Returns the obstacle sum (one term; zero outside the radius).
RMPB_HD RmpSum esdfObstacleSum(const FieldView& esdf, const PolicyParams& p, bool trilinear,
                               Vec3f x_m, Vec3f v_mps) {
  RmpSum sum;
  if (!esdf.insideGrid(x_m.x, x_m.y, x_m.z)) return sum;
  const float d =
      trilinear ? esdf.trilinear(x_m.x, x_m.y, x_m.z) : esdf.nearest(x_m.x, x_m.y, x_m.z);
  if (d >= p.radius_m) return sum;
  float g[3];
  esdf.gradient(x_m.x, x_m.y, x_m.z, g);
  const float gn = sqrtf(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
  if (!(gn > 1e-9f)) return sum;
  const Vec3f grad{g[0] / gn, g[1] / gn, g[2] / gn};
  Vec3f f;
  Sym3f A;
  obstacleRmp(p, grad, d, v_mps, &f, &A);
  sum.add(A, f);
  return sum;
}

}  // namespace rmpbench
