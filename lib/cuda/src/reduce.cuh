#pragma once
/// Internal: block-wide sum of kSumWidth doubles by warp shuffles (thread 0 gets the result).
#include "kernels.h"

namespace rmpbench::cuda_detail {

template <int kBlock>
__device__ __forceinline__ void blockReduce(double v[kSumWidth], double (*red)[kSumWidth]) {
  static_assert(kBlock % 32 == 0 && kBlock <= 1024, "block must be whole warps");
#pragma unroll
  for (int k = 0; k < kSumWidth; ++k)
#pragma unroll
    for (int o = 16; o > 0; o >>= 1) v[k] += __shfl_down_sync(0xffffffffu, v[k], o);
  const int lane = threadIdx.x & 31, warp = threadIdx.x >> 5;
  __syncthreads();  // `red` may still be read by a previous reduction
  if (lane == 0)
#pragma unroll
    for (int k = 0; k < kSumWidth; ++k) red[warp][k] = v[k];
  __syncthreads();
  if (warp == 0) {
#pragma unroll
    for (int k = 0; k < kSumWidth; ++k) {
      double s = lane < kBlock / 32 ? red[lane][k] : 0.0;
#pragma unroll
      for (int o = 16; o > 0; o >>= 1) s += __shfl_down_sync(0xffffffffu, s, o);
      v[k] = s;
    }
  }
}

}  // namespace rmpbench::cuda_detail
