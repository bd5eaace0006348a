// Exact signed Euclidean distance transform (Felzenszwalb & Huttenlocher 2012, "Distance
// Transforms of Sampled Functions"), separable over z, y, x.
//
// Both signs share one int32 field: a free voxel holds +(squared distance to the nearest occupied
// site), an occupied voxel −(squared distance to the nearest free site). This works because every
// voxel is a zero of exactly one of the two functions through all three passes, so the other value
// is the only one that needs storing. Each 1D pass does both signs in one sweep, run by run (see
// transformLine), so the signed transform costs about as much as one unsigned transform.
//
// Exactness: all arithmetic is integer. Envelope breakpoints are kept as fractions n/d and
// compared by cross-multiplication in int64, so no rounding ever enters the decisions.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <sstream>
#include <thread>
#include <vector>

#include "rmpbench/core/error.h"
#include "rmpbench/core/system.h"
#include "rmpbench/map/voxel_map.h"

namespace rmpbench {
namespace {

/// One parabola of a lower envelope: vertex v, h = g(v) + v², left breakpoint zn / zd (zd > 0).
struct Parabola {
  int32_t v, h, zn, zd;
};

/// Incremental lower envelope of parabolas (x − v)² + g(v), vertices pushed in increasing order.
struct Envelope {
  Parabola* p = nullptr;
  int top = -1;

  void push(int32_t q, int32_t h) {
    while (top > 0) {
      const Parabola& t = p[top];
      const int32_t n = h - t.h;
      const int32_t d = 2 * (q - t.v);
      // Intersection s = n / d with the top parabola; the top is hidden if s <= its breakpoint.
      if (static_cast<int64_t>(n) * t.zd > static_cast<int64_t>(t.zn) * d) {
        p[++top] = {q, h, n, d};
        return;
      }
      --top;
    }
    if (top == 0) {
      // The first parabola is never hidden (its breakpoint is −∞).
      p[++top] = {q, h, h - p[0].h, 2 * (q - p[0].v)};
    } else {
      p[top = 0] = {q, h, -1, 0};  // breakpoint unused
    }
  }
};

/// Squared distance of the envelope at x, walking the cursor k forward (x increases).
inline int32_t evalAt(const Envelope& e, int& k, int32_t x) {
  while (k < e.top && static_cast<int64_t>(e.p[k + 1].zn) < static_cast<int64_t>(x) * e.p[k + 1].zd)
    ++k;
  const Parabola& t = e.p[k];
  return x * (x - 2 * t.v) + t.h;  // (x − v)² + g(v)
}

/// Per-thread scratch, allocated once per thread (no per-line allocation).
struct Scratch {
  std::vector<Parabola> env;   // lower envelope of one run (plus its boundaries)
  std::vector<int32_t> lines;  // kBlock transposed lines
  std::vector<int32_t> tile;   // kBlock columns × rows, row-major
  std::vector<int32_t> slab;   // one x-slab (ny·nz) of the z and y passes
};

constexpr int kBlock = 16;  // columns gathered per tile: 64 bytes of int32 per row

/// One signed 1D pass over a contiguous line (in-place allowed), run by run. For a voxel x in a
/// run [s, e] of one class, the candidates are the voxels of the other class (value 0) and the
/// voxels of x's own class carrying their distance so far. Any candidate outside [s, e] is beaten
/// by the run's boundary voxel s − 1 or e + 1 (strictly closer, value 0), so each run needs only
/// its own voxels plus its two boundary voxels: small, independent lower envelopes.
void transformLine(const int32_t* in, int32_t* out, int n, Scratch& scratch) {
  Envelope env{scratch.env.data()};
  int32_t s = 0;
  while (s < n) {
    const bool occ = in[s] < 0;
    int32_t e = s;
    while (e + 1 < n && (in[e + 1] < 0) == occ) ++e;
    env.top = -1;
    if (s > 0) env.push(s - 1, (s - 1) * (s - 1));
    for (int32_t q = s; q <= e; ++q) {
      const int32_t a = occ ? -in[q] : in[q];
      if (a != kEdtNoSite) env.push(q, q * q + a);
    }
    if (e + 1 < n) env.push(e + 1, (e + 1) * (e + 1));
    if (env.top < 0) {
      for (int32_t x = s; x <= e; ++x) out[x] = occ ? -kEdtNoSite : kEdtNoSite;
    } else {
      int k = 0;
      for (int32_t x = s; x <= e; ++x) {
        const int32_t d = evalAt(env, k, x);
        out[x] = occ ? -d : d;
      }
    }
    s = e + 1;
  }
}

/// First pass along a contiguous z line, straight from occupancy: 1D distance to the nearest
/// voxel of the other class, squared and signed.
void firstPass(const uint8_t* occ, int32_t* out, int n) {
  constexpr int32_t kFar = 1 << 20;  // > any axis length allowed (see the size check)
  int32_t last_occ = -kFar, last_free = -kFar;
  for (int32_t k = 0; k < n; ++k) {
    if (occ[k]) {
      last_occ = k;
      out[k] = k - last_free;  // distance to the previous free voxel (positive for now)
    } else {
      last_free = k;
      out[k] = k - last_occ;
    }
  }
  int32_t next_occ = n - 1 + kFar, next_free = n - 1 + kFar;
  for (int32_t k = n - 1; k >= 0; --k) {
    int32_t d;
    if (occ[k]) {
      next_occ = k;
      d = std::min(out[k], next_free - k);
      out[k] = d >= kFar ? -kEdtNoSite : -(d * d);
    } else {
      next_free = k;
      d = std::min(out[k], next_occ - k);
      out[k] = d >= kFar ? kEdtNoSite : d * d;
    }
  }
}

/// Transforms the `cols` columns of a rows × cols int32 matrix with row stride `stride`
/// (in place), kBlock columns at a time through contiguous transposed lines.
void transformColumns(int32_t* m, int rows, int cols, size_t stride, Scratch& s) {
  int32_t* lines = s.lines.data();
  for (int c0 = 0; c0 < cols; c0 += kBlock) {
    const int w = std::min(kBlock, cols - c0);
    for (int r = 0; r < rows; ++r) {
      const int32_t* src = m + r * stride + c0;
      for (int c = 0; c < w; ++c) lines[c * rows + r] = src[c];
    }
    for (int c = 0; c < w; ++c) transformLine(lines + c * rows, lines + c * rows, rows, s);
    for (int r = 0; r < rows; ++r) {
      int32_t* dst = m + r * stride + c0;
      for (int c = 0; c < w; ++c) dst[c] = lines[c * rows + r];
    }
  }
}

/// Last (x) pass over the (i, k) plane of one y-row: `rows` = nx rows of `cols` = nz values with
/// row stride `stride`, read as int32 bit patterns from `field` and overwritten with
/// convert(squared distance) of type Out (4 bytes, so the caller's output array doubles as the
/// intermediate field and no extra memory is needed). Every block is read fully before it is
/// written, so working in place is safe.
template <class Out, class Convert>
void lastPass(Out* field, int rows, int cols, size_t stride, Scratch& s, Convert convert) {
  static_assert(sizeof(Out) == sizeof(int32_t), "the output doubles as the int32 field");
  int32_t* lines = s.lines.data();
  int32_t* tile = s.tile.data();
  for (int c0 = 0; c0 < cols; c0 += kBlock) {
    const int w = std::min(kBlock, cols - c0);
    for (int r = 0; r < rows; ++r) std::memcpy(tile + r * kBlock, field + r * stride + c0, w * 4);
    for (int r = 0; r < rows; ++r)
      for (int c = 0; c < w; ++c) lines[c * rows + r] = tile[r * kBlock + c];
    for (int c = 0; c < w; ++c)
      if (rows > 1) transformLine(lines + c * rows, lines + c * rows, rows, s);
    for (int r = 0; r < rows; ++r) {
      Out* dst = field + r * stride + c0;
      for (int c = 0; c < w; ++c) dst[c] = convert(lines[c * rows + r]);
    }
  }
}

/// Runs fn(begin, end) over [0, n) split into `threads` contiguous chunks.
template <class Fn>
void parallelFor(int n, int threads, Fn fn) {
  threads = std::max(1, std::min(threads, n));
  if (threads == 1) {
    fn(0, n);
    return;
  }
  std::vector<std::thread> pool;
  pool.reserve(threads - 1);
  for (int t = 1; t < threads; ++t) {
    pool.emplace_back(fn, static_cast<int>(static_cast<int64_t>(n) * t / threads),
                      static_cast<int>(static_cast<int64_t>(n) * (t + 1) / threads));
  }
  fn(0, static_cast<int>(static_cast<int64_t>(n) / threads));
  for (auto& th : pool) th.join();
}

Scratch makeScratch(int max_len) {
  Scratch s;
  s.env.resize(max_len);
  s.lines.resize(static_cast<size_t>(kBlock) * max_len);
  s.tile.resize(static_cast<size_t>(kBlock) * max_len);
  return s;
}

void checkEdtSize(int nx, int ny, int nz, size_t occupied_size) {
  if (nx <= 0 || ny <= 0 || nz <= 0) throw InputError("EDT: grid must have >= 1 voxel per axis");
  const int64_t diag2 =
      static_cast<int64_t>(nx) * nx + static_cast<int64_t>(ny) * ny + static_cast<int64_t>(nz) * nz;
  // Squared distances and envelope numerators are int32: keep every one below 2^30.
  if (diag2 >= (int64_t{1} << 30)) {
    std::ostringstream ss;
    ss << "voxel_size_m: grid " << nx << "x" << ny << "x" << nz
       << " is too long along an axis for the EDT (diagonal must be < 32768 voxels)";
    throw InputError(ss.str());
  }
  RMPB_CHECK(occupied_size == static_cast<size_t>(nx) * ny * nz);
}

}  // namespace

namespace {

/// The whole transform, written into `out` (count() values of 4 bytes) as convert(signed d²).
template <class Out, class Convert>
void runEdt(int nx, int ny, int nz, const std::vector<uint8_t>& occupied, int threads, Out* out,
            Convert convert) {
  if (threads <= 0) threads = static_cast<int>(hardwareThreads());
  const size_t plane = static_cast<size_t>(ny) * nz;
  const int max_len = std::max({nx, ny, nz});
  // z and y passes per x-slab in a per-thread buffer that stays in cache between the two; the
  // slab's int32 bits are then parked in the output array until the x pass.
  parallelFor(nx, threads, [&](int i0, int i1) {
    Scratch s = makeScratch(max_len);
    s.slab.resize(plane);
    int32_t* slab = s.slab.data();
    for (int i = i0; i < i1; ++i) {
      const uint8_t* occ = occupied.data() + i * plane;
      for (int j = 0; j < ny; ++j) firstPass(occ + static_cast<size_t>(j) * nz, slab + j * nz, nz);
      if (ny > 1) transformColumns(slab, ny, nz, nz, s);
      std::memcpy(out + i * plane, slab, plane * sizeof(int32_t));
    }
  });
  // x pass per y-row j: the (i, k) plane of row j has nx rows of nz contiguous values.
  parallelFor(ny, threads, [&](int j0, int j1) {
    Scratch s = makeScratch(max_len);
    for (int j = j0; j < j1; ++j)
      lastPass(out + static_cast<size_t>(j) * nz, nx, nz, plane, s, convert);
  });
}

}  // namespace

void signedEdtSquaredVox(int nx, int ny, int nz, const std::vector<uint8_t>& occupied, int threads,
                         std::vector<int32_t>& sq_vox) {
  checkEdtSize(nx, ny, nz, occupied.size());
  sq_vox.resize(occupied.size());
  runEdt(nx, ny, nz, occupied, threads, sq_vox.data(), [](int32_t v) { return v; });
}

void signedEdt(const GridSpec& grid, const std::vector<uint8_t>& occupied, int threads,
               std::vector<float>& esdf_m) {
  checkEdtSize(grid.nx, grid.ny, grid.nz, occupied.size());
  esdf_m.resize(occupied.size());
  const double voxel = grid.voxel_size_m;
  const float diag_m = static_cast<float>(std::sqrt(static_cast<double>(grid.nx) * grid.nx +
                                                    static_cast<double>(grid.ny) * grid.ny +
                                                    static_cast<double>(grid.nz) * grid.nz) *
                                          voxel);
  runEdt(grid.nx, grid.ny, grid.nz, occupied, threads, esdf_m.data(), [=](int32_t a) {
    const int32_t m = a < 0 ? -a : a;
    const float d =
        m == kEdtNoSite ? diag_m : static_cast<float>(std::sqrt(static_cast<double>(m)) * voxel);
    return a < 0 ? -d : d;
  });
}

}  // namespace rmpbench
