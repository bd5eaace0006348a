#pragma once
/// Arithmetic modes of the batched GPU ray policy and of the GPU trials (docs/method.md, "GPU
/// arithmetic modes"). No CUDA headers.

namespace rmpbench {

/// Exact is the default everywhere (and the one the CPU is compared with bitwise); the fast modes
/// are for throughput, with their deviation from Exact measured (tests/cuda, results/gpu/NOTES.md).
enum class GpuMath {
  Exact,     ///< the CPU's float operations (no FMA): hit distances bitwise the CPU's
  Fast,      ///< FMA, hardware exp/log, approximate division, float per-thread sums
  FastHalf,  ///< Fast, tracing an IEEE-half copy of the ESDF (rounded toward −∞)
};

/// "exact" | "fast" | "fast_half".
inline const char* gpuMathName(GpuMath m) {
  return m == GpuMath::Exact ? "exact" : m == GpuMath::Fast ? "fast" : "fast_half";
}

}  // namespace rmpbench
