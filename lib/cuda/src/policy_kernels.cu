// Ray-policy kernels: one thread per ray (Halton direction from a table identical to the CPU's),
// sphereTrace and accumulateRay from the shared policy headers, block reduction by warp shuffles
// in double. All math comes from rmpbench/policy/*.h; this file only schedules it.
#include <algorithm>
#include <cstdlib>
#include <cstring>

#include "cuda_util.h"
#include "kernels.h"
#include "ray_math.cuh"
#include "reduce.cuh"
#include "rmpbench/policy/ray_policy.h"

namespace rmpbench::cuda_detail {
namespace {

/// Traces ray i (if i < n) and accumulates its contribution into `acc`.
__device__ __forceinline__ void traceOne(const FieldView& esdf, const PolicyParams& p,
                                         const RaycastParams& rp, const Vec3f* dirs, int i,
                                         float scale, Vec3f x, Vec3f v, double acc[kSumWidth]) {
  const Vec3f dir = dirs[i];
  const float d = sphereTrace(esdf, rp, x, dir);
  if (d >= 0.f && d < p.radius_m) {  // as RayPolicyCpu::evaluate
    RmpSum s;
    accumulateRay(p, dir, d, v, scale, &s);
    for (int k = 0; k < 6; ++k) acc[k] += s.A[k];
    for (int k = 0; k < 3; ++k) acc[6 + k] += s.Af[k];
    acc[9] += 1.0;
  }
}

__global__ void __launch_bounds__(kRayBlock)
    rayPolicySingleKernelImpl(FieldView esdf, PolicyParams p, RaycastParams rp,
                              const Vec3f* __restrict__ dirs, int n, float scale, Vec3f x, Vec3f v,
                              double* __restrict__ partials, unsigned* counter, double* out) {
  double acc[kSumWidth] = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i < n) traceOne(esdf, p, rp, dirs, i, scale, x, v, acc);
  __shared__ double red[kRayBlock / 32][kSumWidth];
  __shared__ bool last;
  blockReduce<kRayBlock>(acc, red);  // thread 0 holds the block's sum
  if (gridDim.x == 1) {
    if (threadIdx.x == 0)
      for (int k = 0; k < kSumWidth; ++k) out[k] = acc[k];
    return;
  }
  if (threadIdx.x == 0) {
    for (int k = 0; k < kSumWidth; ++k) partials[blockIdx.x * kSumWidth + k] = acc[k];
    __threadfence();
    last = atomicAdd(counter, 1u) == gridDim.x - 1;
  }
  __syncthreads();
  if (!last) return;
  // The last block sums the partials in a fixed order (deterministic result).
  __threadfence();
  double tot[kSumWidth] = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
  for (int b = threadIdx.x; b < gridDim.x; b += blockDim.x)
    for (int k = 0; k < kSumWidth; ++k) tot[k] += __ldcg(&partials[b * kSumWidth + k]);
  blockReduce<kRayBlock>(tot, red);
  if (threadIdx.x == 0) {
    for (int k = 0; k < kSumWidth; ++k) out[k] = tot[k];
    *counter = 0;  // ready for the next launch (stream order)
  }
}

__global__ void __launch_bounds__(kRayBlock)
    rayPolicyBatchKernel(FieldView esdf, PolicyParams p, RaycastParams rp,
                         const Vec3f* __restrict__ dirs, int n, float scale,
                         const float* __restrict__ states, int bps, double* __restrict__ partials,
                         double* __restrict__ out) {
  const int b = blockIdx.x / bps, chunk = blockIdx.x % bps;
  const float* st = states + 6 * static_cast<long long>(b);
  const Vec3f x{st[0], st[1], st[2]}, v{st[3], st[4], st[5]};
  const int per = (n + bps - 1) / bps;
  const int r0 = chunk * per, r1 = min(n, r0 + per);
  double acc[kSumWidth] = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
  for (int i = r0 + threadIdx.x; i < r1; i += blockDim.x)
    traceOne(esdf, p, rp, dirs, i, scale, x, v, acc);
  __shared__ double red[kRayBlock / 32][kSumWidth];
  blockReduce<kRayBlock>(acc, red);
  if (threadIdx.x == 0) {
    double* dst = bps == 1 ? out + b * kSumWidth : partials + blockIdx.x * kSumWidth;
    for (int k = 0; k < kSumWidth; ++k) dst[k] = acc[k];
  }
}

/// Rays per warp tile of the refill kernel (shared-memory hit buffer).
constexpr int kWarpTile = 128;
constexpr int kBlockWarps = kRayBlock / 32;
/// Trace steps per refill round. Model (results/gpu/NOTES.md run 10): at 0.2 m a warp needs 4.62
/// rounds per ray at 1 step, 2.61 at 2, 1.95 at 3; with ~22 instructions per step and ~30 per
/// round of ballot and refill, 2 steps issue ~20 % less than 1, and 3 hardly less than 2.
constexpr int kTraceUnroll = 2;

/// Batched evaluation with lane refill (docs/method.md, "GPU arithmetic modes"): block = one state
/// (or one chunk of its rays); the block's first trace step is taken once (it samples the field
/// at x for every ray). Each warp then traces its own contiguous rays in tiles of kWarpTile:
/// phase 1, a lane whose ray finished writes its hit distance to shared memory by ray index and
/// takes the tile's next ray after the round of kTraceUnroll steps (ballot, no atomics); phase 2,
/// the hits within the radius, compacted in ray order, run the accumulate 32 at a time. The sum
/// order depends only on the hits, never on the schedule (deterministic). Nearest lookup, grids
/// below 2³¹ voxels.
template <bool kFast, class Cell>
__global__ void __launch_bounds__(kRayBlock, 4)
    rayPolicyBatchRefillKernel(FieldView esdf, const Cell* __restrict__ cells, PolicyParams p,
                               RaycastParams rp, const Vec3f* __restrict__ dirs, int n, float scale,
                               const float* __restrict__ states, int bps,
                               double* __restrict__ partials, double* __restrict__ out) {
  __shared__ float dist[kBlockWarps][kWarpTile];
  __shared__ short hit_at[kBlockWarps][kWarpTile];
  __shared__ double red[kRayBlock / 32][kSumWidth];
  const int b = blockIdx.x / bps, chunk = blockIdx.x % bps;
  const float* st = states + 6 * static_cast<long long>(b);
  const Vec3f x{st[0], st[1], st[2]}, v{st[3], st[4], st[5]};
  const int per = (n + bps - 1) / bps;
  const int r0 = chunk * per, r1 = min(n, r0 + per);
  const int lane = threadIdx.x & 31, warp = threadIdx.x >> 5;
  const unsigned lt = (1u << lane) - 1u;
  // This warp's rays: a contiguous range, a multiple of 32 long.
  const int wlen = ((max(0, r1 - r0) + kBlockWarps - 1) / kBlockWarps + 31) & ~31;
  const int w0 = min(r1, r0 + warp * wlen), w1 = min(r1, w0 + wlen);

  const TraceGeom g = traceGeom(esdf, rp);
  float o[3];
  esdf.toGrid(x.x, x.y, x.z, o);
  float t0;
  const bool decided = firstStep<kFast>(cells, esdf, g, o, &t0) || g.max_steps <= 1;
  const float s = esdf.inv_voxel_size;
  double acc[kSumWidth] = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
  float accf[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};
  int hits = 0;
  auto accumulate = [&](int i, float d) {
    if constexpr (kFast) {
      accumulateRayFast(p, dirs[i], d, v, scale, accf);
    } else {
      accumulateRayExact(p, dirs[i], d, v, scale, acc);
    }
    ++hits;
  };
  if (decided) {  // every ray hits at t0 (or none does)
    if (t0 >= 0.f && t0 < p.radius_m)
      for (int i = w0 + lane; i < w1; i += 32) accumulate(i, t0);
  } else {
    for (int tb = w0; tb < w1; tb += kWarpTile) {
      const int te = min(w1, tb + kWarpTile);
      // Phase 1: trace with refill.
      int ray = tb + lane;
      bool active = ray < te;
      GridRay r{o[0], o[1], o[2], 0.f, 0.f, 0.f};
      if (active) {
        const Vec3f d = dirs[ray];
        r.dx = d.x * s;
        r.dy = d.y * s;
        r.dz = d.z * s;
      }
      float t = t0;
      int steps = 1;
      int next = tb + 32;
      while (__any_sync(0xffffffffu, active)) {
        bool fin = false;
        float hit = 0.f;
        if (active) {
          // kTraceUnroll steps between refills: the ballot and refill cost is shared by them.
#pragma unroll
          for (int u = 0; u < kTraceUnroll; ++u) {
            float nt;
            if (traceStep<kFast>(cells, g, r, t, &nt) || ++steps >= g.max_steps) {
              fin = true;
              hit = nt;
              break;
            }
            t = nt;
          }
        }
        const unsigned m = __ballot_sync(0xffffffffu, fin);
        if (fin) {
          dist[warp][ray - tb] = hit;
          ray = next + __popc(m & lt);
          active = ray < te;
          if (active) {
            const Vec3f d = dirs[ray];
            r.dx = d.x * s;
            r.dy = d.y * s;
            r.dz = d.z * s;
            t = t0;
            steps = 1;
          }
        }
        next += __popc(m);
      }
      __syncwarp();
      // Phase 2: the hits within the radius, compacted in ray order.
      int count = 0;
      for (int c = tb; c < te; c += 32) {
        const int i = c + lane;
        const float d = i < te ? dist[warp][i - tb] : -1.f;
        const bool h = d >= 0.f && d < p.radius_m;  // as RayPolicyCpu::evaluate
        const unsigned m = __ballot_sync(0xffffffffu, h);
        if (h) hit_at[warp][count + __popc(m & lt)] = static_cast<short>(i - tb);
        count += __popc(m);
      }
      __syncwarp();
      for (int k = lane; k < count; k += 32) {
        const int i = hit_at[warp][k];
        accumulate(tb + i, dist[warp][i]);
      }
      __syncwarp();  // the next tile rewrites dist and hit_at
    }
  }
  if constexpr (kFast) {
    // Warp sums in float (one shuffle per value), then the warps' sums in double.
    float f[kSumWidth];
    for (int k = 0; k < 9; ++k) f[k] = accf[k];
    f[9] = static_cast<float>(hits);  // exact: < 2^24 hits per warp
#pragma unroll
    for (int k = 0; k < kSumWidth; ++k)
#pragma unroll
      for (int off = 16; off > 0; off >>= 1) f[k] += __shfl_down_sync(0xffffffffu, f[k], off);
    if (lane == 0)
      for (int k = 0; k < kSumWidth; ++k) red[warp][k] = f[k];
    __syncthreads();
    if (warp == 0) {
#pragma unroll
      for (int k = 0; k < kSumWidth; ++k) {
        double sum = lane < kBlockWarps ? red[lane][k] : 0.0;
#pragma unroll
        for (int off = kBlockWarps / 2; off > 0; off >>= 1)
          sum += __shfl_down_sync(0xffffffffu, sum, off);
        acc[k] = sum;
      }
    }
  } else {
    acc[9] = hits;
    blockReduce<kRayBlock>(acc, red);
  }
  if (threadIdx.x == 0) {
    double* dst = bps == 1 ? out + b * kSumWidth : partials + blockIdx.x * kSumWidth;
    for (int k = 0; k < kSumWidth; ++k) dst[k] = acc[k];
  }
}

/// Per-ray hit distances in the refill kernel's arithmetic (its firstStep / traceStep), for tests.
template <bool kFast, class Cell>
__global__ void hitDistanceMathKernel(FieldView esdf, const Cell* __restrict__ cells,
                                      RaycastParams rp, const Vec3f* dirs, int n, Vec3f x,
                                      float* out) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i >= n) return;
  const TraceGeom g = traceGeom(esdf, rp);
  float o[3];
  esdf.toGrid(x.x, x.y, x.z, o);
  float t0;
  if (firstStep<kFast>(cells, esdf, g, o, &t0) || g.max_steps <= 1) {
    out[i] = t0;
    return;
  }
  const float s = esdf.inv_voxel_size;
  const Vec3f d = dirs[i];
  out[i] = traceFrom<kFast>(cells, g, GridRay{o[0], o[1], o[2], d.x * s, d.y * s, d.z * s}, t0);
}

__global__ void fieldToHalfKernel(const float* __restrict__ in, unsigned short* __restrict__ out,
                                  long long n) {
  const long long i = blockIdx.x * static_cast<long long>(blockDim.x) + threadIdx.x;
  if (i < n) out[i] = __half_as_ushort(__float2half_rd(in[i]));  // toward −∞: never more clearance
}

__global__ void batchFinishKernel(const double* __restrict__ partials, int num_states, int bps,
                                  double* __restrict__ out) {
  const int t = blockIdx.x * blockDim.x + threadIdx.x;
  if (t >= num_states * kSumWidth) return;
  const int b = t / kSumWidth, k = t % kSumWidth;
  double s = 0;
  for (int c = 0; c < bps; ++c) s += partials[(b * bps + c) * kSumWidth + k];
  out[t] = s;
}

/// Reads the device's nanosecond clock.
__device__ __forceinline__ unsigned long long globalTimerNs() {
  unsigned long long t;
  asm volatile("mov.u64 %0, %%globaltimer;" : "=l"(t));
  return t;
}

/// Persistent single query (docs/method.md §4.2): the grid stays resident and
/// serves queries rung in mapped host memory. Block 0 polls the host doorbell and relays the
/// state through device memory; every block traces the same 256-ray chunks as the plain kernel
/// (chunk c = rays [256c, 256c + 256), reduced by the same blockReduce) and the last block sums
/// the chunk partials in the plain kernel's order, so results are bitwise those of the plain
/// path. The grid exits when no query comes for `idle_ns` (or on a stop request).
__global__ void __launch_bounds__(kRayBlock)
    rayPolicyPersistentKernel(FieldView esdf, PolicyParams p, RaycastParams rp,
                              const Vec3f* __restrict__ dirs, int n, float scale,
                              PersistentDoorbell* door, PersistentRelay* relay,
                              PersistentReply* reply, double* __restrict__ partials,
                              unsigned* counter, unsigned start_seq, unsigned long long idle_ns) {
  const int chunks = (n + kRayBlock - 1) / kRayBlock;
  __shared__ double red[kRayBlock / 32][kSumWidth];
  __shared__ float st[6];
  __shared__ unsigned cmd;
  __shared__ bool last;
  unsigned served = start_seq;
  for (;;) {
    if (threadIdx.x == 0) {
      unsigned s = served;
      if (blockIdx.x == 0) {
        // Poll the host doorbell; give the SMs back after idle_ns without a query.
        const unsigned long long t0 = globalTimerNs();
        for (;;) {
          s = *reinterpret_cast<volatile unsigned*>(&door->seq);
          if (s != served || *reinterpret_cast<volatile unsigned*>(&door->stop)) break;
          if (globalTimerNs() - t0 > idle_ns) break;
        }
        const bool stop = s == served;
        if (!stop) {
          volatile float* hs = door->state;
          for (int k = 0; k < 6; ++k) relay->state[k] = hs[k];
        }
        __threadfence();
        *reinterpret_cast<volatile unsigned*>(&relay->cmd) = stop ? kPersistentExit : s;
        cmd = stop ? kPersistentExit : s;
      } else {
        unsigned c;
        do {
          c = *reinterpret_cast<volatile unsigned*>(&relay->cmd);
        } while (c == served);
        cmd = c;
      }
      if (cmd != kPersistentExit) {
        __threadfence();
        for (int k = 0; k < 6; ++k) st[k] = __ldcg(&relay->state[k]);
      }
    }
    __syncthreads();
    if (cmd == kPersistentExit) return;
    served = cmd;
    const Vec3f x{st[0], st[1], st[2]}, v{st[3], st[4], st[5]};
    for (int c = blockIdx.x; c < chunks; c += gridDim.x) {
      double acc[kSumWidth] = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
      const int i = c * kRayBlock + threadIdx.x;
      if (i < n) traceOne(esdf, p, rp, dirs, i, scale, x, v, acc);
      blockReduce<kRayBlock>(acc, red);
      if (threadIdx.x == 0) {
        if (chunks == 1) {
          for (int k = 0; k < kSumWidth; ++k) reply->sum[k] = acc[k];
        } else {
          for (int k = 0; k < kSumWidth; ++k) partials[c * kSumWidth + k] = acc[k];
        }
      }
    }
    if (threadIdx.x == 0) {
      __threadfence();
      last = atomicAdd(counter, 1u) == gridDim.x - 1;
    }
    __syncthreads();
    if (last) {
      if (chunks > 1) {
        __threadfence();
        double tot[kSumWidth] = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
        for (int b = threadIdx.x; b < chunks; b += blockDim.x)
          for (int k = 0; k < kSumWidth; ++k) tot[k] += __ldcg(&partials[b * kSumWidth + k]);
        blockReduce<kRayBlock>(tot, red);
        if (threadIdx.x == 0)
          for (int k = 0; k < kSumWidth; ++k) reply->sum[k] = tot[k];
      }
      if (threadIdx.x == 0) {
        *counter = 0;  // the next query starts only after the host has read this reply
        __threadfence_system();
        *reinterpret_cast<volatile unsigned*>(&reply->seq) = served;
      }
    }
    __syncthreads();  // `st`, `cmd` and `last` are rewritten by the next round
  }
}

__global__ void hitDistanceKernel(FieldView esdf, RaycastParams rp, const Vec3f* dirs, int n,
                                  Vec3f x, float* out) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i < n) out[i] = sphereTrace(esdf, rp, x, dirs[i]);
}

}  // namespace

const void* rayPolicySingleKernel() {
  return reinterpret_cast<const void*>(&rayPolicySingleKernelImpl);
}

void launchRayPolicySingle(const FieldView& esdf, const PolicyParams& p, const RaycastParams& rp,
                           const Vec3f* dirs, int num_rays, float scale, Vec3f x, Vec3f v,
                           double* partials, unsigned* counter, double* out, cudaStream_t stream) {
  const int blocks = (num_rays + kRayBlock - 1) / kRayBlock;
  rayPolicySingleKernelImpl<<<blocks, kRayBlock, 0, stream>>>(esdf, p, rp, dirs, num_rays, scale, x,
                                                              v, partials, counter, out);
  RMPB_CHECK_LAUNCH("rayPolicySingleKernel");
}

int persistentGridBlocks(int num_rays) {
  int dev = 0, sms = 0, per_sm = 0;
  CUDA_CHECK(cudaGetDevice(&dev));
  CUDA_CHECK(cudaDeviceGetAttribute(&sms, cudaDevAttrMultiProcessorCount, dev));
  CUDA_CHECK(cudaOccupancyMaxActiveBlocksPerMultiprocessor(&per_sm, rayPolicyPersistentKernel,
                                                           kRayBlock, 0));
  const int chunks = (num_rays + kRayBlock - 1) / kRayBlock;
  // Every block must be resident at once (they wait on each other): at most what fits.
  return std::max(1, std::min(chunks, per_sm * sms));
}

void launchRayPolicyPersistent(const FieldView& esdf, const PolicyParams& p,
                               const RaycastParams& rp, const Vec3f* dirs, int num_rays,
                               float scale, int blocks, PersistentDoorbell* door,
                               PersistentRelay* relay, PersistentReply* reply, double* partials,
                               unsigned* counter, unsigned start_seq, unsigned long long idle_ns,
                               cudaStream_t stream) {
  rayPolicyPersistentKernel<<<blocks, kRayBlock, 0, stream>>>(esdf, p, rp, dirs, num_rays, scale,
                                                              door, relay, reply, partials, counter,
                                                              start_seq, idle_ns);
  RMPB_CHECK_LAUNCH("rayPolicyPersistentKernel");
}

bool batchRefillApplies(const FieldView& esdf, const RaycastParams& rp) {
  // A/B switch for run 10 (results/gpu/NOTES.md), to be removed after it: RMPB_BATCH_KERNEL=
  // per_ray runs the previous per-ray batch kernel (exact arithmetic) on the same card.
  static const bool per_ray = [] {
    const char* v = std::getenv("RMPB_BATCH_KERNEL");
    return v != nullptr && std::strcmp(v, "per_ray") == 0;
  }();
  const long long voxels = static_cast<long long>(esdf.nx) * esdf.ny * esdf.nz;
  return !per_ray && !rp.trilinear && voxels < (1ll << 31);
}

void launchRayPolicyBatch(const FieldView& esdf, const PolicyParams& p, const RaycastParams& rp,
                          const Vec3f* dirs, int num_rays, float scale, const float* states,
                          int num_states, int bps, double* partials, double* out,
                          cudaStream_t stream, GpuMathKind math, const unsigned short* half_field) {
  const int blocks = num_states * bps;
  if (!batchRefillApplies(esdf, rp)) {  // trilinear lookup or ≥ 2³¹ voxels: the per-ray kernel
    rayPolicyBatchKernel<<<blocks, kRayBlock, 0, stream>>>(esdf, p, rp, dirs, num_rays, scale,
                                                           states, bps, partials, out);
    RMPB_CHECK_LAUNCH("rayPolicyBatchKernel");
  } else if (math == GpuMathKind::Exact) {
    rayPolicyBatchRefillKernel<false, float><<<blocks, kRayBlock, 0, stream>>>(
        esdf, esdf.data, p, rp, dirs, num_rays, scale, states, bps, partials, out);
    RMPB_CHECK_LAUNCH("rayPolicyBatchRefillKernel<exact>");
  } else if (math == GpuMathKind::Fast) {
    rayPolicyBatchRefillKernel<true, float><<<blocks, kRayBlock, 0, stream>>>(
        esdf, esdf.data, p, rp, dirs, num_rays, scale, states, bps, partials, out);
    RMPB_CHECK_LAUNCH("rayPolicyBatchRefillKernel<fast>");
  } else {
    RMPB_CHECK(half_field != nullptr);
    rayPolicyBatchRefillKernel<true, unsigned short><<<blocks, kRayBlock, 0, stream>>>(
        esdf, half_field, p, rp, dirs, num_rays, scale, states, bps, partials, out);
    RMPB_CHECK_LAUNCH("rayPolicyBatchRefillKernel<fast_half>");
  }
  if (bps > 1) {
    const int n = num_states * kSumWidth;
    batchFinishKernel<<<(n + 255) / 256, 256, 0, stream>>>(partials, num_states, bps, out);
    RMPB_CHECK_LAUNCH("batchFinishKernel");
  }
}

void launchFieldToHalf(const float* field, unsigned short* half_field, long long count,
                       cudaStream_t stream) {
  if (count <= 0) return;
  fieldToHalfKernel<<<static_cast<unsigned>((count + 255) / 256), 256, 0, stream>>>(
      field, half_field, count);
  RMPB_CHECK_LAUNCH("fieldToHalfKernel");
}

void launchHitDistancesMath(const FieldView& esdf, const RaycastParams& rp, const Vec3f* dirs,
                            int num_rays, Vec3f x, float* out, cudaStream_t stream,
                            GpuMathKind math, const unsigned short* half_field) {
  const int blocks = (num_rays + 255) / 256;
  if (!batchRefillApplies(esdf, rp)) {
    launchHitDistances(esdf, rp, dirs, num_rays, x, out, stream);
  } else if (math == GpuMathKind::Exact) {  // the refill kernel's exact trace (ray_math.cuh)
    hitDistanceMathKernel<false, float>
        <<<blocks, 256, 0, stream>>>(esdf, esdf.data, rp, dirs, num_rays, x, out);
    RMPB_CHECK_LAUNCH("hitDistanceMathKernel<exact>");
  } else if (math == GpuMathKind::Fast) {
    hitDistanceMathKernel<true, float>
        <<<blocks, 256, 0, stream>>>(esdf, esdf.data, rp, dirs, num_rays, x, out);
    RMPB_CHECK_LAUNCH("hitDistanceMathKernel<fast>");
  } else {
    RMPB_CHECK(half_field != nullptr);
    hitDistanceMathKernel<true, unsigned short>
        <<<blocks, 256, 0, stream>>>(esdf, half_field, rp, dirs, num_rays, x, out);
    RMPB_CHECK_LAUNCH("hitDistanceMathKernel<fast_half>");
  }
}

void launchHitDistances(const FieldView& esdf, const RaycastParams& rp, const Vec3f* dirs,
                        int num_rays, Vec3f x, float* out, cudaStream_t stream) {
  hitDistanceKernel<<<(num_rays + 255) / 256, 256, 0, stream>>>(esdf, rp, dirs, num_rays, x, out);
  RMPB_CHECK_LAUNCH("hitDistanceKernel");
}

}  // namespace rmpbench::cuda_detail
