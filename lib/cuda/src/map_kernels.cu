// Device map building: occupancy from the flattened CSG program, exact signed EDT.
//
// EDT: separable (z, y, x), each 1D pass exact in int32 like the CPU's Felzenszwalb–Huttenlocher.
// One block transforms TW lines held in shared memory; each output scans outward from its own
// position and stops once the squared offset alone reaches the best value found (g >= 0, so no
// farther site can win): the exact minimum of (x − q)² + g(q) at a cost proportional to the
// distance instead of the line length. Every voxel is a zero of exactly one of the two functions
// (distance to occupied / to free), so one signed int32 carries both, as in the CPU code.
#include <algorithm>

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

/// Pass kinds: from occupancy bytes to int32, int32 to int32, int32 to float metres.
enum PassMode { kFromOcc = 0, kMiddle = 1, kFinal = 2 };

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

template <int kMode>
__global__ void edtPassKernel(const void* __restrict__ in_v, int32_t* __restrict__ out_sq,
                              float* __restrict__ out_esdf, float* __restrict__ out_tsdf,
                              int32_t* __restrict__ out_sq_copy, PassDesc d) {
  extern __shared__ int32_t smem[];
  int32_t* g_occ = smem;                  // [TW][Lp] squared distance to an occupied site
  int32_t* g_free = smem + d.TW * d.Lp;   // [TW][Lp] squared distance to a free site
  int32_t* res = smem + 2 * d.TW * d.Lp;  // [TW][Lp] signed result
  const int w0 = blockIdx.x * d.TW;
  const int tw = min(d.TW, d.nw - w0);
  const long long base = blockIdx.y * d.Su + w0 * d.Sw;
  const int total = tw * d.L;
  const bool q_fast = d.Sq == 1;
  for (int idx = threadIdx.x; idx < total; idx += blockDim.x) {
    const int w = q_fast ? idx / d.L : idx % tw;
    const int q = q_fast ? idx % d.L : idx / tw;
    const long long a = base + w * d.Sw + q * d.Sq;
    int32_t go, gf;
    if (kMode == kFromOcc) {
      const bool o = static_cast<const uint8_t*>(in_v)[a] != 0;
      go = o ? 0 : kInf;
      gf = o ? kInf : 0;
    } else {
      const int32_t s = static_cast<const int32_t*>(in_v)[a];
      if (s < 0) {
        go = 0;
        gf = -s;  // -(-kEdtNoSite) = kInf: stays "no site"
      } else {
        gf = 0;
        go = s;
      }
    }
    g_occ[w * d.Lp + q] = go;
    g_free[w * d.Lp + q] = gf;
  }
  __syncthreads();
  for (int idx = threadIdx.x; idx < total; idx += blockDim.x) {
    const int w = idx / d.L, x = idx % d.L;
    const bool occupied = g_occ[w * d.Lp + x] == 0;
    const int32_t* g = (occupied ? g_free : g_occ) + w * d.Lp;
    int32_t m = g[x];
    for (int off = 1; off < d.L; ++off) {
      const int32_t off2 = off * off;
      if (off2 >= m) break;
      const int lo = x - off, hi = x + off;
      if (lo < 0 && hi >= d.L) break;
      int32_t v = kInf;
      if (lo >= 0) v = g[lo];
      if (hi < d.L) v = min(v, g[hi]);
      m = min(m, off2 + v);
    }
    if (m >= kInf) m = kInf;
    res[w * d.Lp + x] = occupied ? -m : m;
  }
  __syncthreads();
  for (int idx = threadIdx.x; idx < total; idx += blockDim.x) {
    const int w = q_fast ? idx / d.L : idx % tw;
    const int q = q_fast ? idx % d.L : idx / tw;
    const long long a = base + w * d.Sw + q * d.Sq;
    const int32_t s = res[w * d.Lp + q];
    if (kMode == kFinal) {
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

PassDesc makePass(int L, int nw, long long Su, long long Sw, long long Sq) {
  PassDesc d{};
  d.L = L;
  d.Lp = (L + 3) / 4 * 4 + 1;  // +1 word: rows start in different banks
  const int max_bytes = 96 * 1024;
  int tw = 32;
  while (tw > 1 && 3LL * tw * d.Lp * 4 > max_bytes) tw /= 2;
  if (3LL * tw * d.Lp * 4 > 200 * 1024)
    throw InputError("voxel_size_m: grid axis too long for the GPU EDT (> 17000 voxels)");
  d.TW = tw;
  d.nw = nw;
  d.Su = Su;
  d.Sw = Sw;
  d.Sq = Sq;
  return d;
}

template <int kMode>
void runPass(const void* in, int32_t* out_sq, float* esdf, float* tsdf, int32_t* sq_copy,
             const PassDesc& d, int outer, cudaStream_t s) {
  const size_t smem = 3ull * d.TW * d.Lp * sizeof(int32_t);
  CUDA_CHECK(cudaFuncSetAttribute(edtPassKernel<kMode>, cudaFuncAttributeMaxDynamicSharedMemorySize,
                                  static_cast<int>(smem)));
  const dim3 grid((d.nw + d.TW - 1) / d.TW, outer);
  edtPassKernel<kMode><<<grid, 256, smem, s>>>(in, out_sq, esdf, tsdf, sq_copy, d);
  RMPB_CHECK_LAUNCH("edtPassKernel");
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
  PassDesc pz = makePass(g.nz, g.nx * g.ny, 0, nz, 1);
  PassDesc py = makePass(g.ny, g.nz, ny * nz, 1, nz);
  PassDesc px = makePass(g.nx, g.nz, nz, 1, ny * nz);
  px.voxel_m = g.voxel_size_m;
  px.diag_m = static_cast<float>(std::sqrt(static_cast<double>(nx * nx + ny * ny + nz * nz)) *
                                 g.voxel_size_m);
  px.trunc_m = tsdf_trunc_m;
  runPass<kFromOcc>(occ, sq_a, nullptr, nullptr, nullptr, pz, 1, stream);
  runPass<kMiddle>(sq_a, sq_b, nullptr, nullptr, nullptr, py, g.nx, stream);
  runPass<kFinal>(sq_b, nullptr, esdf, tsdf, sq_out, px, g.ny, stream);
}

}  // namespace rmpbench::cuda_detail
