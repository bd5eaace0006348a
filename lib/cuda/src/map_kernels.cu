// Device map building: occupancy from the flattened CSG program, exact signed EDT.
//
// EDT: separable (z, y, x), each 1D pass exact in int32 like the CPU's Felzenszwalb–Huttenlocher.
// Every voxel is a zero of exactly one of the two functions (distance to occupied / to free), so
// one signed int32 carries both, as in the CPU code.
// - z pass (contiguous, from occupancy): the CPU's two linear sweeps, one warp per line, as
//   warp-wide prefix-max / suffix-min scans of the last / next occupied and free index.
// - y and x passes: min_q (x − q)² + f(q) per line, one warp per line held in shared memory. The
//   cost is Monge, so its leftmost argmin is non-decreasing in x: the warp finds the exact
//   leftmost argmin at every 32nd x (full scan + warp reduction), then each lane of a 32-wide
//   segment scans only the q between the argmins at the segment's ends (the same q for all
//   lanes: broadcast loads, no divergence). Data-independent O(L) work per line.
#include <algorithm>
#include <climits>

#include "cuda_util.h"
#include "kernels.h"
#include "rmpbench/map/voxel_map.h"

namespace rmpbench::cuda_detail {
namespace {

constexpr int32_t kInf = kEdtNoSite;  // "no site": any sum with it stays >= kInf (no overflow)

__global__ void occupancyKernel(FlatWorldView w, GridDesc g, uint8_t* occ) {
  const long long n = g.count();
  for (long long v = blockIdx.x * static_cast<long long>(blockDim.x) + threadIdx.x; v < n;
       v += static_cast<long long>(gridDim.x) * blockDim.x) {
    const int k = static_cast<int>(v % g.nz);
    const long long ij = v / g.nz;
    const int j = static_cast<int>(ij % g.ny);
    const int i = static_cast<int>(ij / g.ny);
    // GridSpec::center: origin + (i + 0.5)·voxel, each operation rounded (no FMA).
    const double p[3] = {addRn(g.origin_m[0], mulRn(i + 0.5, g.voxel_size_m)),
                         addRn(g.origin_m[1], mulRn(j + 0.5, g.voxel_size_m)),
                         addRn(g.origin_m[2], mulRn(k + 0.5, g.voxel_size_m))};
    occ[v] = worldOccupied(w, p) ? 1 : 0;
  }
}

struct PassDesc {
  int L;   ///< line length
  int Lp;  ///< padded row length in shared memory
  int TW;  ///< lines per block
  int nw;  ///< lines along the tiled dimension
  long long Su, Sw, Sq;
  double voxel_m;
  float diag_m;
  float trunc_m;
};

constexpr unsigned kFull = 0xffffffffu;

__device__ __forceinline__ int warpPrefixMax(int v, int lane) {
#pragma unroll
  for (int o = 1; o < 32; o <<= 1) {
    const int t = __shfl_up_sync(kFull, v, o);
    if (lane >= o) v = max(v, t);
  }
  return v;
}

__device__ __forceinline__ int warpSuffixMin(int v, int lane) {
#pragma unroll
  for (int o = 1; o < 32; o <<= 1) {
    const int t = __shfl_down_sync(kFull, v, o);
    if (lane + o < 32) v = min(v, t);
  }
  return v;
}

__device__ __forceinline__ int32_t signedSq(bool occupied, int d, int far) {
  if (d >= far) return occupied ? -kInf : kInf;
  return occupied ? -(d * d) : d * d;
}

/// z pass from occupancy, one warp per contiguous line of length L (as the CPU's firstPass):
/// signed squared 1D distance to the nearest voxel of the other class. Lines of up to 256
/// voxels keep the forward result in registers; longer ones park it in `out`.
__global__ void edtFirstPassKernel(const uint8_t* __restrict__ occ, int32_t* __restrict__ out,
                                   int L, long long nlines) {
  const int lane = threadIdx.x & 31;
  const long long line = (blockIdx.x * static_cast<long long>(blockDim.x) + threadIdx.x) >> 5;
  if (line >= nlines) return;  // uniform per warp
  const uint8_t* o = occ + line * L;
  int32_t* r = out + line * L;
  constexpr int kFar = 1 << 20;  // > any axis length allowed
  const int nch = (L + 31) >> 5;
  int last_occ = -kFar, last_free = -kFar;
  int next_occ = L + kFar, next_free = L + kFar;
  if (nch <= 8) {
    int32_t fwd[8];
    bool oc[8];
#pragma unroll
    for (int c = 0; c < 8; ++c) {
      if (c < nch) {
        const int k = (c << 5) + lane;
        const bool in = k < L;
        const bool ok = in && o[k] != 0;
        oc[c] = ok;
        int po = warpPrefixMax(in && ok ? k : -kFar, lane);
        int pf = warpPrefixMax(in && !ok ? k : -kFar, lane);
        po = max(po, last_occ);
        pf = max(pf, last_free);
        last_occ = __shfl_sync(kFull, po, 31);
        last_free = __shfl_sync(kFull, pf, 31);
        fwd[c] = k - (ok ? pf : po);
      }
    }
#pragma unroll
    for (int c = 7; c >= 0; --c) {
      if (c < nch) {
        const int k = (c << 5) + lane;
        const bool in = k < L;
        const bool ok = oc[c];
        int no = warpSuffixMin(in && ok ? k : L + kFar, lane);
        int nf = warpSuffixMin(in && !ok ? k : L + kFar, lane);
        no = min(no, next_occ);
        nf = min(nf, next_free);
        next_occ = __shfl_sync(kFull, no, 0);
        next_free = __shfl_sync(kFull, nf, 0);
        if (in) r[k] = signedSq(ok, min(fwd[c], (ok ? nf : no) - k), kFar);
      }
    }
    return;
  }
  for (int c = 0; c < nch; ++c) {
    const int k = (c << 5) + lane;
    const bool in = k < L;
    const bool ok = in && o[k] != 0;
    int po = warpPrefixMax(in && ok ? k : -kFar, lane);
    int pf = warpPrefixMax(in && !ok ? k : -kFar, lane);
    po = max(po, last_occ);
    pf = max(pf, last_free);
    last_occ = __shfl_sync(kFull, po, 31);
    last_free = __shfl_sync(kFull, pf, 31);
    if (in) r[k] = k - (ok ? pf : po);  // read back below by this same thread
  }
  for (int c = nch - 1; c >= 0; --c) {
    const int k = (c << 5) + lane;
    const bool in = k < L;
    const bool ok = in && o[k] != 0;
    int no = warpSuffixMin(in && ok ? k : L + kFar, lane);
    int nf = warpSuffixMin(in && !ok ? k : L + kFar, lane);
    no = min(no, next_occ);
    nf = min(nf, next_free);
    next_occ = __shfl_sync(kFull, no, 0);
    next_free = __shfl_sync(kFull, nf, 0);
    if (in) r[k] = signedSq(ok, min(r[k], (ok ? nf : no) - k), kFar);
  }
}

/// Leftmost argmin of (value, index) pairs across the warp (every lane gets the result).
__device__ __forceinline__ void warpArgmin(int& v, int& q) {
#pragma unroll
  for (int o = 16; o; o >>= 1) {
    const int ov = __shfl_xor_sync(kFull, v, o);
    const int oq = __shfl_xor_sync(kFull, q, o);
    if (ov < v || (ov == v && oq < q)) {
      v = ov;
      q = oq;
    }
  }
}

/// y or x pass: TW lines per block in shared memory, one warp per line (see the file comment).
/// For a free voxel f(q) = max(s(q), 0) (distance to an occupied site), for an occupied one
/// f(q) = max(−s(q), 0); ±kInf stays "no site" and every sum stays below 2^31.
template <bool kLast>
__global__ void edtLineKernel(const int32_t* __restrict__ in, int32_t* __restrict__ out_sq,
                              float* __restrict__ out_esdf, float* __restrict__ out_tsdf,
                              int32_t* __restrict__ out_sq_copy, PassDesc d) {
  extern __shared__ int32_t smem[];
  int32_t* sv = smem;                      // [TW][Lp] signed input
  int32_t* res = smem + d.TW * d.Lp;       // [TW][Lp] signed result
  int32_t* amin = smem + 2 * d.TW * d.Lp;  // per warp: [2][S + 1] sample argmins
  const int L = d.L;
  const int w0 = blockIdx.x * d.TW;
  const int tw = min(d.TW, d.nw - w0);
  const long long base = blockIdx.y * d.Su + w0 * d.Sw;
  const int total = tw * L;
  for (int idx = threadIdx.x; idx < total; idx += blockDim.x) {
    const int w = idx % tw, q = idx / tw;
    sv[w * d.Lp + q] = in[base + w * d.Sw + q * d.Sq];
  }
  __syncthreads();
  const int lane = threadIdx.x & 31, warp = threadIdx.x >> 5, nwarps = blockDim.x >> 5;
  const int S = (L + 31) >> 5;
  int32_t* ap = amin + warp * 2 * (S + 1);  // argmins of the "to occupied" function (free x)
  int32_t* am = ap + (S + 1);               // argmins of the "to free" function (occupied x)
  for (int w = warp; w < tw; w += nwarps) {
    const int32_t* g = sv + w * d.Lp;
    for (int s = 0; s < S; ++s) {
      const int x0 = s << 5;
      int vp = INT_MAX, qp = 0, vm = INT_MAX, qm = 0;
      for (int q = lane; q < L; q += 32) {
        const int32_t t = g[q];
        const int dq = x0 - q;
        const int d2 = dq * dq;
        const int cp = d2 + max(t, 0), cm = d2 + max(-t, 0);
        if (cp < vp) {
          vp = cp;
          qp = q;
        }
        if (cm < vm) {
          vm = cm;
          qm = q;
        }
      }
      warpArgmin(vp, qp);
      warpArgmin(vm, qm);
      if (lane == 0) {
        ap[s] = qp;
        am[s] = qm;
      }
    }
    if (lane == 0) {
      ap[S] = L - 1;
      am[S] = L - 1;
    }
    __syncwarp();
    for (int s = 0; s < S; ++s) {
      const int x = (s << 5) + lane;
      const bool occupied = x < L && g[x] < 0;
      const int sgn = occupied ? -1 : 1;
      const int lo = min(ap[s], am[s]), hi = max(ap[s + 1], am[s + 1]);
      int m = INT_MAX;
      for (int q = lo; q <= hi; ++q) {
        const int dq = x - q;
        m = min(m, dq * dq + max(sgn * g[q], 0));
      }
      if (x < L) {
        if (m >= kInf) m = kInf;
        res[w * d.Lp + x] = occupied ? -m : m;
      }
    }
    __syncwarp();  // ap / am are reused by the next line
  }
  __syncthreads();
  for (int idx = threadIdx.x; idx < total; idx += blockDim.x) {
    const int w = idx % tw, q = idx / tw;
    const long long a = base + w * d.Sw + q * d.Sq;
    const int32_t s = res[w * d.Lp + q];
    if (kLast) {
      const int32_t mag = s < 0 ? -s : s;
      // As signedEdt: sqrt in double times the voxel size, rounded once to float.
      const float dist =
          mag == kInf ? d.diag_m
                      : static_cast<float>(__dmul_rn(sqrt(static_cast<double>(mag)), d.voxel_m));
      const float e = s < 0 ? -dist : dist;
      out_esdf[a] = e;
      if (out_tsdf) out_tsdf[a] = fminf(fmaxf(e, -d.trunc_m), d.trunc_m);
      if (out_sq_copy) out_sq_copy[a] = s;
    } else {
      out_sq[a] = s;
    }
  }
}

/// Shared memory of one block: input and result rows of Lp per line, the per-warp argmins.
size_t passSmem(const PassDesc& d, int warps) {
  const int S = (d.L + 31) / 32;
  return (2ull * d.TW * d.Lp + 2ull * warps * (S + 1)) * sizeof(int32_t);
}

constexpr int kLineThreads = 512;  // edtLineKernel: 16 warps, each a line at a time

PassDesc makePass(int L, int nw, long long Su, long long Sw, long long Sq) {
  PassDesc d{};
  d.L = L;
  d.Lp = (L + 3) / 4 * 4 + 1;  // +1 word: rows start in different banks
  d.nw = nw;
  d.Su = Su;
  d.Sw = Sw;
  d.Sq = Sq;
  const size_t max_bytes = 96 * 1024;
  d.TW = 32;
  while (d.TW > 1 && passSmem(d, kLineThreads / 32) > max_bytes) d.TW /= 2;
  if (passSmem(d, kLineThreads / 32) > 200 * 1024)
    throw InputError("voxel_size_m: grid axis too long for the GPU EDT (> 25000 voxels)");
  return d;
}

template <bool kLast>
void runLinePass(const int32_t* in, int32_t* out_sq, float* esdf, float* tsdf, int32_t* sq_copy,
                 const PassDesc& d, int outer, cudaStream_t s) {
  const size_t smem = passSmem(d, kLineThreads / 32);
  CUDA_CHECK(cudaFuncSetAttribute(edtLineKernel<kLast>, cudaFuncAttributeMaxDynamicSharedMemorySize,
                                  static_cast<int>(smem)));
  const dim3 grid((d.nw + d.TW - 1) / d.TW, outer);
  edtLineKernel<kLast><<<grid, kLineThreads, smem, s>>>(in, out_sq, esdf, tsdf, sq_copy, d);
  RMPB_CHECK_LAUNCH("edtLineKernel");
}

}  // namespace

void launchOccupancy(const FlatWorldView& world, const GridDesc& grid, uint8_t* occ,
                     cudaStream_t stream) {
  const long long n = grid.count();
  const int blocks = static_cast<int>(std::min<long long>((n + 255) / 256, 1 << 20));
  occupancyKernel<<<blocks, 256, 0, stream>>>(world, grid, occ);
  RMPB_CHECK_LAUNCH("occupancyKernel");
}

void launchSignedEdt(const uint8_t* occ, const GridDesc& g, int32_t* sq_a, int32_t* sq_b,
                     float* esdf, float* tsdf, float tsdf_trunc_m, int32_t* sq_out,
                     cudaStream_t stream) {
  const long long nx = g.nx, ny = g.ny, nz = g.nz;
  if (nx > 65535 || ny > 65535) throw InputError("voxel_size_m: grid too large for the GPU EDT");
  // z: lines (i, j) contiguous; y: lines (i, k), stride nz; x: lines (j, k), stride ny·nz.
  PassDesc py = makePass(g.ny, g.nz, ny * nz, 1, nz);
  PassDesc px = makePass(g.nx, g.nz, nz, 1, ny * nz);
  px.voxel_m = g.voxel_size_m;
  px.diag_m = static_cast<float>(std::sqrt(static_cast<double>(nx * nx + ny * ny + nz * nz)) *
                                 g.voxel_size_m);
  px.trunc_m = tsdf_trunc_m;
  const long long lines = nx * ny;
  const long long blocks = (lines + 7) / 8;  // 8 warps (lines) per block
  edtFirstPassKernel<<<static_cast<unsigned>(blocks), 256, 0, stream>>>(occ, sq_a, g.nz, lines);
  RMPB_CHECK_LAUNCH("edtFirstPassKernel");
  runLinePass<false>(sq_a, sq_b, nullptr, nullptr, nullptr, py, g.nx, stream);
  runLinePass<true>(sq_b, nullptr, esdf, tsdf, sq_out, px, g.ny, stream);
}

}  // namespace rmpbench::cuda_detail
