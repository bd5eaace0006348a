// Exact signed Euclidean distance transform, separable over z, y, x (docs/method.md §3).
//
// Both signs share one int32 field: a free voxel holds +(squared distance to the nearest occupied
// site), an occupied voxel −(squared distance to the nearest free site). This works because every
// voxel is a zero of exactly one of the two functions through all three passes, so the other value
// is the only one that needs storing. Each pass after the first reads it as two fields (F: the
// value where free, 0 where occupied; O the other way round), so both signs go in one sweep.
//
// The z pass is a run-length sweep straight from occupancy. The y and x passes scan outward from
// each voxel over its column, 8 columns at once (AVX2 when the CPU has it, the same loop portably
// otherwise), and stop as soon as d² reaches the largest value found so far in the block: the
// distances at 0.2 m are a few voxels, so this is a handful of vector steps per voxel, with no
// transposes. A block still open after kMaxScan rows (long free runs at fine voxels) takes the
// Felzenszwalb–Huttenlocher lower envelope of its columns ("Distance Transforms of Sampled
// Functions", 2012; transformLine), so the work per column stays O(rows · kMaxScan).
//
// Exactness: all arithmetic is integer, so every path gives the same bits. Envelope breakpoints
// are kept as fractions n/d and compared by cross-multiplication in int64.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <sstream>
#include <thread>
#include <vector>
#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

#include "cancel.h"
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
  std::vector<Parabola> env;       // lower envelope of one run (plus its boundaries)
  std::vector<int32_t> lines;      // one gathered column (envelope fallback)
  std::vector<int32_t> tile;       // envelope results of one block of columns: kLanes × rows
  std::vector<int32_t> slab;       // one x-slab (ny·nz) of the z and y passes
  std::vector<int32_t> block;      // scan results of one block of columns: rows × kLanes
  std::vector<uint8_t> unsettled;  // rows of that block left to the envelope
};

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

/// First pass along a contiguous z line, straight from occupancy: 1D squared distance to the
/// nearest voxel of the other class (kEdtNoSite if none), written as the two candidate fields of
/// the next pass (see split): f = it where free, 0 where occupied; o the other way round.
/// Branch-free (the class changes unpredictably along a line).
void firstPass(const uint8_t* occ, int32_t* f, int32_t* o, int n) {
  // The nearest voxel of the other class is just outside the run of equal voxels holding k: one
  // run-start (run-end) index carried through each sweep keeps the dependency chain short.
  constexpr int32_t kFar = 1 << 20;  // > any axis length allowed (see the size check)
  uint8_t prev = occ[0] != 0;
  int32_t start = 0;  // first index of k's run
  for (int32_t k = 0; k < n; ++k) {
    const uint8_t c = occ[k] != 0;
    start = c != prev ? k : start;
    prev = c;
    f[k] = start == 0 ? kFar : k - start + 1;
  }
  prev = occ[n - 1] != 0;
  int32_t end = n - 1;  // last index of k's run
  for (int32_t k = n - 1; k >= 0; --k) {
    const uint8_t c = occ[k] != 0;
    end = c != prev ? k : end;
    prev = c;
    const int32_t d = std::min(f[k], end == n - 1 ? kFar : end + 1 - k);
    const int32_t v = d >= kFar ? kEdtNoSite : d * d;
    f[k] = c ? 0 : v;
    o[k] = c ? v : 0;
  }
}

constexpr int kLanes = 8;     // columns scanned together (one or two SIMD registers)
constexpr int kMaxScan = 24;  // outward scan length before a block falls back to the envelope

/// Rounds a column count up to whole lanes (the padding columns hold 0 and never matter).
int padded(int cols) { return (cols + kLanes - 1) / kLanes * kLanes; }

/// Splits signed values into the two candidate fields of a pass: F = the value where free (the
/// squared distance to occupied so far), 0 where occupied (a site); O the other way round.
inline void split(const int32_t* v, int n, int32_t* f, int32_t* o) {
  for (int c = 0; c < n; ++c) {
    f[c] = v[c] > 0 ? v[c] : 0;
    o[c] = v[c] < 0 ? -v[c] : 0;
  }
}

/// The outward scan of one block of kLanes columns at row r (see scanColumns): true and
/// res[l] = signed d² when every lane settled within kMaxScan rows, false otherwise.
inline bool scanBlockPortable(const int32_t* f, const int32_t* o, int r, int rows, size_t stride,
                              int32_t* res) {
  int32_t bf[kLanes], bo[kLanes];
  int32_t mx = 0;
  for (int l = 0; l < kLanes; ++l) {
    bf[l] = f[l];
    bo[l] = o[l];
    mx = std::max(mx, bf[l] + bo[l]);  // one of the two is 0
  }
  for (int d = 1; d * d < mx; ++d) {
    if (d > kMaxScan) return false;
    const bool up = r - d >= 0, down = r + d < rows;
    if (!up && !down) break;
    const int32_t d2 = d * d;
    for (int side = 0; side < 2; ++side) {
      if (!(side ? down : up)) continue;
      const ptrdiff_t off = (side ? 1 : -1) * static_cast<ptrdiff_t>(d) * stride;
      for (int l = 0; l < kLanes; ++l) {
        bf[l] = std::min(bf[l], f[off + l] + d2);
        bo[l] = std::min(bo[l], o[off + l] + d2);
      }
    }
    mx = 0;
    for (int l = 0; l < kLanes; ++l) mx = std::max(mx, bf[l] + bo[l]);
  }
  for (int l = 0; l < kLanes; ++l) res[l] = bf[l] - bo[l];
  return true;
}

#if defined(__x86_64__) || defined(__i386__)
/// scanBlockPortable in AVX2 (8 lanes = one register); integer arithmetic, so the same bits.
__attribute__((target("avx2"))) inline bool scanBlockAvx2(const int32_t* f, const int32_t* o, int r,
                                                          int rows, size_t stride, int32_t* res) {
  static_assert(kLanes == 8, "one AVX2 register per block");
  __m256i bf = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(f));
  __m256i bo = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(o));
  for (int d = 1;; ++d) {
    const __m256i d2 = _mm256_set1_epi32(d * d);
    const __m256i open = _mm256_cmpgt_epi32(_mm256_add_epi32(bf, bo), d2);
    if (_mm256_testz_si256(open, open)) break;  // every lane <= d²: settled
    if (d > kMaxScan) return false;
    const bool up = r - d >= 0, down = r + d < rows;
    if (!up && !down) break;
    const ptrdiff_t off = static_cast<ptrdiff_t>(d) * stride;
    if (up) {
      bf = _mm256_min_epi32(
          bf, _mm256_add_epi32(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(f - off)), d2));
      bo = _mm256_min_epi32(
          bo, _mm256_add_epi32(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(o - off)), d2));
    }
    if (down) {
      bf = _mm256_min_epi32(
          bf, _mm256_add_epi32(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(f + off)), d2));
      bo = _mm256_min_epi32(
          bo, _mm256_add_epi32(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(o + off)), d2));
    }
  }
  _mm256_storeu_si256(reinterpret_cast<__m256i*>(res), _mm256_sub_epi32(bf, bo));
  return true;
}
#endif

/// Scans rows [0, rows) of one block of kLanes columns: res (rows × kLanes) gets the settled
/// values, unsettled[r] = 1 where row r needs the envelope. Returns whether any row does.
bool scanBlockColumnPortable(const int32_t* f, const int32_t* o, int rows, size_t stride,
                             int32_t* res, uint8_t* unsettled) {
  bool any = false;
  for (int r = 0; r < rows; ++r) {
    const size_t at = static_cast<size_t>(r) * stride;
    unsettled[r] = !scanBlockPortable(f + at, o + at, r, rows, stride, res + r * kLanes);
    any |= unsettled[r] != 0;
  }
  return any;
}

#if defined(__x86_64__) || defined(__i386__)
__attribute__((target("avx2"))) bool scanBlockColumnAvx2(const int32_t* f, const int32_t* o,
                                                         int rows, size_t stride, int32_t* res,
                                                         uint8_t* unsettled) {
  bool any = false;
  for (int r = 0; r < rows; ++r) {
    const size_t at = static_cast<size_t>(r) * stride;
    unsettled[r] = !scanBlockAvx2(f + at, o + at, r, rows, stride, res + r * kLanes);
    any |= unsettled[r] != 0;
  }
  return any;
}
#endif

using ScanBlockFn = bool (*)(const int32_t*, const int32_t*, int, size_t, int32_t*, uint8_t*);

std::atomic<bool> g_force_portable{false};

ScanBlockFn scanBlock() {
#if defined(__x86_64__) || defined(__i386__)
  static const bool avx2 = __builtin_cpu_supports("avx2");
  return avx2 && !g_force_portable.load(std::memory_order_relaxed) ? scanBlockColumnAvx2
                                                                   : scanBlockColumnPortable;
#else
  return scanBlockColumnPortable;
#endif
}

/// One signed 1D pass along the rows of a rows × padded(cols) pair of fields (row-major), every
/// column independently: out(r, c) = min over r' of (r − r')² + F(r', c) for free voxels (O = 0),
/// the same over O, negated, for occupied ones (F = 0). kLanes columns go together, scanning
/// outward from r until d² reaches the largest value found in the block (no farther candidate can
/// win): exact integers, the envelope's result bit for bit. A block still scanning after kMaxScan
/// rows (long open runs at fine voxels) takes the envelope's value per column (transformLine),
/// which bounds the work at O(rows · kMaxScan) per column. emit(r, c, signed d²) receives every
/// real column.
template <class Emit>
void scanColumns(const int32_t* F, const int32_t* O, int rows, int cols, Scratch& s, Emit emit) {
  const size_t stride = static_cast<size_t>(padded(cols));
  const ScanBlockFn scan = scanBlock();
  std::vector<int32_t>& env_out = s.tile;  // envelope results of a block: kLanes × rows
  int32_t* res = s.block.data();           // scan results of a block: rows × kLanes
  uint8_t* unsettled = s.unsettled.data();
  for (int c0 = 0; c0 < cols; c0 += kLanes) {
    const int w = std::min(kLanes, cols - c0);
    if (scan(F + c0, O + c0, rows, stride, res, unsettled)) {
      // Rows not settled within kMaxScan: the envelope over each column of the block.
      int32_t* line = s.lines.data();
      for (int l = 0; l < w; ++l) {
        for (int q = 0; q < rows; ++q) {
          const size_t a = static_cast<size_t>(q) * stride + c0 + l;
          line[q] = F[a] - O[a];
        }
        transformLine(line, env_out.data() + static_cast<size_t>(l) * rows, rows, s);
      }
      for (int r = 0; r < rows; ++r)
        if (unsettled[r])
          for (int l = 0; l < w; ++l)
            res[r * kLanes + l] = env_out[static_cast<size_t>(l) * rows + r];
    }
    for (int r = 0; r < rows; ++r)
      for (int l = 0; l < w; ++l) emit(r, c0 + l, res[r * kLanes + l]);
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
  s.lines.resize(max_len);
  s.tile.resize(static_cast<size_t>(kLanes) * max_len);
  s.block.resize(static_cast<size_t>(kLanes) * max_len);
  s.unsettled.resize(max_len);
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
/// `cancel` (may be null) is read before each plane of either pass: once set, the transform stops
/// within a plane's work and `out` is unspecified.
template <class Out, class Convert>
void runEdt(int nx, int ny, int nz, const std::vector<uint8_t>& occupied, int threads, Out* out,
            Convert convert, const std::atomic<bool>* cancel = nullptr) {
  const auto cancelled = [cancel] { return detail::cancelRequested(cancel); };
  if (threads <= 0) threads = static_cast<int>(hardwareThreads());
  const size_t plane = static_cast<size_t>(ny) * nz;
  const int max_len = std::max({nx, ny, nz});
  const int stride = padded(nz);
  // z and y passes per x-slab in per-thread buffers that stay in cache between the two; the
  // slab's int32 bits are then parked in the output array until the x pass.
  parallelFor(nx, threads, [&](int i0, int i1) {
    Scratch s = makeScratch(max_len);
    s.slab.resize(plane);
    std::vector<int32_t> F(static_cast<size_t>(ny) * stride, 0), O(F.size(), 0);
    int32_t* slab = s.slab.data();
    for (int i = i0; i < i1 && !cancelled(); ++i) {
      const uint8_t* occ = occupied.data() + i * plane;
      for (int j = 0; j < ny; ++j)
        firstPass(occ + static_cast<size_t>(j) * nz, F.data() + static_cast<size_t>(j) * stride,
                  O.data() + static_cast<size_t>(j) * stride, nz);
      scanColumns(F.data(), O.data(), ny, nz, s,
                  [&](int r, int c, int32_t v) { slab[r * nz + c] = v; });
      std::memcpy(out + i * plane, slab, plane * sizeof(int32_t));
    }
  });
  if (cancelled()) return;
  // x pass per y-row j: the (i, k) plane of row j has nx rows of nz contiguous values.
  parallelFor(ny, threads, [&](int j0, int j1) {
    Scratch s = makeScratch(max_len);
    std::vector<int32_t> row(nz), F(static_cast<size_t>(nx) * stride, 0), O(F.size(), 0);
    for (int j = j0; j < j1 && !cancelled(); ++j) {
      Out* base = out + static_cast<size_t>(j) * nz;
      for (int i = 0; i < nx; ++i) {
        std::memcpy(row.data(), base + i * plane, nz * sizeof(int32_t));
        split(row.data(), nz, F.data() + static_cast<size_t>(i) * stride,
              O.data() + static_cast<size_t>(i) * stride);
      }
      scanColumns(F.data(), O.data(), nx, nz, s,
                  [&](int r, int c, int32_t v) { base[r * plane + c] = convert(v); });
    }
  });
}

}  // namespace

namespace detail {
void setEdtPortableScan(bool on) { g_force_portable.store(on); }
}  // namespace detail

void signedEdtSquaredVox(int nx, int ny, int nz, const std::vector<uint8_t>& occupied, int threads,
                         std::vector<int32_t>& sq_vox) {
  checkEdtSize(nx, ny, nz, occupied.size());
  sq_vox.resize(occupied.size());
  runEdt(nx, ny, nz, occupied, threads, sq_vox.data(), [](int32_t v) { return v; });
}

void signedEdt(const GridSpec& grid, const std::vector<uint8_t>& occupied, int threads,
               std::vector<float>& esdf_m, const std::atomic<bool>* cancel) {
  checkEdtSize(grid.nx, grid.ny, grid.nz, occupied.size());
  esdf_m.resize(occupied.size());
  const double voxel = grid.voxel_size_m;
  const float diag_m = static_cast<float>(std::sqrt(static_cast<double>(grid.nx) * grid.nx +
                                                    static_cast<double>(grid.ny) * grid.ny +
                                                    static_cast<double>(grid.nz) * grid.nz) *
                                          voxel);
  // Metres of every squared distance up to the grid's diagonal² (the largest one possible), by
  // the same expression as beyond the table: the table changes no bit, only the sqrt count.
  const int64_t diag2 = static_cast<int64_t>(grid.nx) * grid.nx +
                        static_cast<int64_t>(grid.ny) * grid.ny +
                        static_cast<int64_t>(grid.nz) * grid.nz;
  constexpr int64_t kMaxTable = 1 << 16;
  std::vector<float> metres(static_cast<size_t>(std::min(diag2, kMaxTable) + 1));
  for (size_t m = 0; m < metres.size(); ++m)
    metres[m] = static_cast<float>(std::sqrt(static_cast<double>(m)) * voxel);
  const float* table = metres.data();
  const int32_t table_size = static_cast<int32_t>(metres.size());
  runEdt(
      grid.nx, grid.ny, grid.nz, occupied, threads, esdf_m.data(),
      [=](int32_t a) {
        const int32_t m = a < 0 ? -a : a;
        const float d = m < table_size ? table[m]
                        : m == kEdtNoSite
                            ? diag_m
                            : static_cast<float>(std::sqrt(static_cast<double>(m)) * voxel);
        return a < 0 ? -d : d;
      },
      cancel);
}

}  // namespace rmpbench
