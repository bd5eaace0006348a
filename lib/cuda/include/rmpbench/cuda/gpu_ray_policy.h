#pragma once
/// The ray policy (paper eq. 8) on the GPU: N Halton rays sphere-traced through a device ESDF,
/// one obstacle RMP per ray (shared policy headers), reduced on the device; only (ΣA, ΣAf) come
/// back. Buffers are allocated once (no allocation per evaluation). No CUDA headers (PIMPL).
#include <memory>
#include <vector>

#include "rmpbench/cuda/gpu.h"
#include "rmpbench/cuda/gpu_math.h"
#include "rmpbench/map/field_view.h"
#include "rmpbench/policy/ray_policy.h"

namespace rmpbench {

/// How the single-query path is launched.
enum class GpuLaunchMode {
  Plain,  ///< one kernel launch per query, result written straight to mapped pinned memory
  Graph,  ///< the same kernel as a CUDA graph, its state parameters updated per query
  /// A resident grid polls a doorbell in mapped host memory: no launch and no sync call per
  /// query; it leaves after 20 ms without a query and is relaunched by the next. Same bits as
  /// Plain (the same 256-ray chunks, reduced in the same order).
  Persistent,
};

class GpuRayPolicy {
 public:
  /// `esdf` must be a device view (GpuMap::deviceEsdfView) that outlives this object; work goes to
  /// `stream`. num_rays >= 1 (InputError otherwise); max_batch_states sizes the batch buffers.
  GpuRayPolicy(const FieldView& esdf, int num_rays, const PolicyParams& policy,
               const RaycastParams& raycast, GpuStream& stream, int max_batch_states = 4096);
  ~GpuRayPolicy();
  GpuRayPolicy(const GpuRayPolicy&) = delete;  ///< NOTE: owns device/pinned buffers and a graph
  GpuRayPolicy& operator=(const GpuRayPolicy&) = delete;

  int numRays() const;
  /// Changes the ray count (grows the direction table if needed; may allocate).
  void setNumRays(int num_rays);
  void setLaunchMode(GpuLaunchMode mode);
  /// Arithmetic of evaluateBatch / enqueueBatch / hitDistances (default Exact; the single query
  /// evaluate() is always Exact). FastHalf makes
  /// a half copy of the ESDF on first use (allocates; the ESDF must not change afterwards).
  /// Trilinear lookup and grids of ≥ 2³¹ voxels always run Exact.
  void setMath(GpuMath math);
  GpuMath math() const;
  /// Single query at (x, ẋ): launch + reduce + read back, blocking. Same sum as RayPolicyCpu.
  RayPolicyEval evaluate(Vec3f x_m, Vec3f v_mps);
  /// B states (x, ẋ) × N rays in one launch; out[b] is state b's sum. B <= max_batch_states
  /// (InputError otherwise). Blocking.
  void evaluateBatch(const std::vector<Vec3f>& x_m, const std::vector<Vec3f>& v_mps,
                     std::vector<RayPolicyEval>& out);
  /// Batch variant for benchmarks: states already uploaded by uploadBatchStates; enqueues only.
  void uploadBatchStates(const std::vector<Vec3f>& x_m, const std::vector<Vec3f>& v_mps);
  void enqueueBatch(int num_states);
  /// Per-ray hit distances (negative = no hit within r), as RayPolicyCpu::hitDistances (Exact),
  /// or in the arithmetic set by setMath.
  void hitDistances(Vec3f x_m, std::vector<float>& out);
  const PolicyParams& policy() const;
  const RaycastParams& raycast() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rmpbench
