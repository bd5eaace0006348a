#include "rmpbench/worlds/world.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <numeric>
#include <string>

#include "rmpbench/core/error.h"
#include "rmpbench/worlds/flat_world.h"

namespace rmpbench {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kLeafSize = 2;    // primitives per BVH leaf
constexpr int kStackSize = 64;  // BVH depth is ~log2(n / kLeafSize): 64 is ample
/// Sphere tracing gives up (and reports a collision, conservatively) after this many steps.
constexpr int kMaxTraceSteps = 100000;
constexpr double kTraceTolerance_m = 1e-6;

enum class LeafKind : int { Sphere, Box, Complex };

/// One obstacle of the root union, flattened for fast queries.
struct Leaf {
  LeafKind kind = LeafKind::Sphere;
  Eigen::Vector3d c = Eigen::Vector3d::Zero();  ///< centre
  Eigen::Vector3d h = Eigen::Vector3d::Zero();  ///< box half extents
  double r = 0.0;                               ///< sphere radius
  int complex = -1;                             ///< index into WorldAccel::complex
  Aabb box;                                     ///< bounds, inflated slightly (culling only)
  /// Inside and segment tests run the shared flat_world.h code (the device's): a primitive is
  /// one closed leaf instruction; a complex node is a postfix program in WorldAccel::programs
  /// (prog_begin < 0: too deep for the 64-bit stack, CsgNode::contains answers instead).
  flat::FlatNode prim;
  int prog_begin = -1, prog_size = 0;
};

/// The geometry key: every number the World's answers depend on, as raw bit patterns (so -0.0,
/// +0.0 and NaNs compare as edits too). Seven words of bounds and walls, then the tree in
/// pre-order, kNodeWords words per node: op and child count, centre, radius, size.
constexpr size_t kNodeWords = 8;

uint64_t bits(double x) {
  uint64_t u;
  static_assert(sizeof(u) == sizeof(x));
  std::memcpy(&u, &x, sizeof(u));
  return u;
}

void nodeWords(const CsgNode& n, uint64_t* k) {
  k[0] = (static_cast<uint64_t>(n.op) << 56) ^ static_cast<uint64_t>(n.children.size());
  k[1] = bits(n.center_m[0]);
  k[2] = bits(n.center_m[1]);
  k[3] = bits(n.center_m[2]);
  k[4] = bits(n.radius_m);
  k[5] = bits(n.size_m[0]);
  k[6] = bits(n.size_m[1]);
  k[7] = bits(n.size_m[2]);
}

void appendNodeKey(const CsgNode& n, std::vector<uint64_t>& key) {
  key.resize(key.size() + kNodeWords);
  nodeWords(n, key.data() + key.size() - kNodeWords);
  for (const CsgNode& c : n.children) appendNodeKey(c, key);
}

/// Compares n's subtree with the key from k on (advancing k); false at the first difference.
bool sameNodeKey(const CsgNode& n, const uint64_t*& k, const uint64_t* end) {
  if (static_cast<size_t>(end - k) < kNodeWords) return false;
  // Word by word from the node (no temporary: a store-to-load round trip would stall).
  const uint64_t diff =
      (k[0] ^ ((static_cast<uint64_t>(n.op) << 56) ^ static_cast<uint64_t>(n.children.size()))) |
      (k[1] ^ bits(n.center_m[0])) | (k[2] ^ bits(n.center_m[1])) | (k[3] ^ bits(n.center_m[2])) |
      (k[4] ^ bits(n.radius_m)) | (k[5] ^ bits(n.size_m[0])) | (k[6] ^ bits(n.size_m[1])) |
      (k[7] ^ bits(n.size_m[2]));
  if (diff != 0) return false;
  k += kNodeWords;
  for (const CsgNode& c : n.children)
    if (!sameNodeKey(c, k, end)) return false;
  return true;
}

std::vector<uint64_t> worldKey(const World& w) {
  std::vector<uint64_t> key;
  for (int a = 0; a < 3; ++a) {
    key.push_back(bits(w.bounds.min[a]));
    key.push_back(bits(w.bounds.max[a]));
  }
  key.push_back(bits(w.wall_thickness_m));
  appendNodeKey(w.geometry, key);
  return key;
}

bool sameWorldKey(const World& w, const std::vector<uint64_t>& key) {
  constexpr size_t kHead = 7;
  if (key.size() < kHead) return false;
  uint64_t diff = 0;
  for (int a = 0; a < 3; ++a)
    diff |= (key[2 * a] ^ bits(w.bounds.min[a])) | (key[2 * a + 1] ^ bits(w.bounds.max[a]));
  diff |= key[6] ^ bits(w.wall_thickness_m);
  if (diff != 0) return false;
  const uint64_t* k = key.data() + kHead;
  const uint64_t* end = key.data() + key.size();
  return sameNodeKey(w.geometry, k, end) && k == end;
}

struct BvhNode {
  Aabb box;
  int first = 0, count = 0;  ///< leaf range when count > 0
  int right = -1;            ///< inner node: left child is this + 1
};

double boxSdf(const Eigen::Vector3d& p, const Eigen::Vector3d& c, const Eigen::Vector3d& h) {
  const Eigen::Vector3d q = (p - c).cwiseAbs() - h;
  return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
}

/// Squared distance from p to box (0 inside).
double outsideDistSq(const Aabb& b, const Eigen::Vector3d& p) {
  const Eigen::Vector3d e = (b.min - p).cwiseMax(p - b.max).cwiseMax(0.0);
  return e.squaredNorm();
}

/// Slab test of the ray against box over [0, t_max]; conservative (NaN axes ignored).
bool rayHitsBox(const Aabb& b, const Eigen::Vector3d& o, const Eigen::Vector3d& inv, double t_max) {
  double t0 = 0.0, t1 = t_max;
  for (int i = 0; i < 3; ++i) {
    double a = (b.min[i] - o[i]) * inv[i], c = (b.max[i] - o[i]) * inv[i];
    if (a > c) std::swap(a, c);
    t0 = std::max(t0, a);  // NaN (0 * inf) leaves t0 unchanged
    t1 = std::min(t1, c);
    if (t0 > t1) return false;
  }
  return true;
}

}  // namespace

namespace detail {

struct WorldAccel {
  /// The key of the world this was built from (worldKey), compared exactly on every query, so
  /// any edit of the world rebuilds the structure.
  std::vector<uint64_t> key;
  Aabb bounds;
  // Free interior box (bounds minus walls); `degenerate` = no free space at all.
  Eigen::Vector3d in_lo, in_hi, in_c, in_h;
  bool degenerate = false;
  flat::FlatWorldView walls;  ///< the same interior for the shared flat_world.h tests
  bool union_only = true;     ///< geometry is a union of primitives (flat segment test exact)
  std::vector<Leaf> leaves;
  std::vector<BvhNode> nodes;
  std::vector<CsgNode> complex;
  std::vector<flat::FlatNode> programs;  ///< postfix programs of the complex leaves

  bool matches(const World& w) const { return sameWorldKey(w, key); }

  void flatten(const CsgNode& n) {
    if (n.op == CsgOp::Union) {
      for (const CsgNode& c : n.children) flatten(c);
      return;
    }
    Leaf leaf;
    const Aabb b = n.bounds();
    if ((b.min.array() > b.max.array()).any()) return;  // provably empty
    const double eps =
        1e-9 * (1.0 + std::max(b.min.cwiseAbs().maxCoeff(), b.max.cwiseAbs().maxCoeff()));
    leaf.box = Aabb{b.min.array() - eps, b.max.array() + eps};
    if (n.op == CsgOp::Sphere) {
      leaf.kind = LeafKind::Sphere;
      leaf.c = n.center_m;
      leaf.r = n.radius_m;
      leaf.prim = flat::flatLeaf(n, false);
    } else if (n.op == CsgOp::Box) {
      leaf.kind = LeafKind::Box;
      leaf.c = n.center_m;
      leaf.h = 0.5 * n.size_m;
      leaf.prim = flat::flatLeaf(n, false);
    } else {
      leaf.kind = LeafKind::Complex;
      leaf.complex = static_cast<int>(complex.size());
      complex.push_back(n);
      const flat::FlatProgram prog = flat::flattenNode(n);
      if (prog.max_stack <= flat::kMaxFlatStack) {
        leaf.prog_begin = static_cast<int>(programs.size());
        leaf.prog_size = static_cast<int>(prog.nodes.size());
        programs.insert(programs.end(), prog.nodes.begin(), prog.nodes.end());
      }
    }
    leaves.push_back(leaf);
  }

  int build(std::vector<int>& idx, int begin, int end) {
    const int self = static_cast<int>(nodes.size());
    nodes.emplace_back();
    Aabb box{Eigen::Vector3d::Constant(kInf), Eigen::Vector3d::Constant(-kInf)};
    Aabb cent = box;
    for (int i = begin; i < end; ++i) {
      const Aabb& b = leaves[idx[i]].box;
      box.min = box.min.cwiseMin(b.min);
      box.max = box.max.cwiseMax(b.max);
      const Eigen::Vector3d m = 0.5 * (b.min + b.max);
      cent.min = cent.min.cwiseMin(m);
      cent.max = cent.max.cwiseMax(m);
    }
    nodes[self].box = box;
    if (end - begin <= kLeafSize) {
      nodes[self].first = begin;
      nodes[self].count = end - begin;
      return self;
    }
    int axis = 0;
    (cent.max - cent.min).maxCoeff(&axis);
    const int mid = begin + (end - begin) / 2;
    std::nth_element(idx.begin() + begin, idx.begin() + mid, idx.begin() + end, [&](int a, int b) {
      const double ca = leaves[a].box.min[axis] + leaves[a].box.max[axis];
      const double cb = leaves[b].box.min[axis] + leaves[b].box.max[axis];
      return ca < cb || (ca == cb && a < b);
    });
    build(idx, begin, mid);
    const int right = build(idx, mid, end);
    nodes[self].right = right;
    return self;
  }

  explicit WorldAccel(const World& w) : key(worldKey(w)), bounds(w.bounds) {
    walls = flat::wallsView(w);
    union_only = w.geometry.isUnionOfPrimitives();
    in_lo = w.bounds.min.array() + w.wall_thickness_m;
    in_hi = w.bounds.max.array() - w.wall_thickness_m;
    degenerate = !(in_lo.array() < in_hi.array()).all();
    in_c = 0.5 * (in_lo + in_hi);
    in_h = (0.5 * (in_hi - in_lo)).cwiseMax(0.0);
    flatten(w.geometry);
    if (leaves.empty()) return;
    std::vector<int> idx(leaves.size());
    std::iota(idx.begin(), idx.end(), 0);
    build(idx, 0, static_cast<int>(idx.size()));
    std::vector<Leaf> sorted;
    sorted.reserve(leaves.size());
    for (int i : idx) sorted.push_back(leaves[i]);
    leaves.swap(sorted);
  }

  // The grid below is built lazily, by the query that makes the world's kGridAfterQueries-th
  // isOccupied/signedDistance call: building it costs about as much as tens of thousands of
  // BVH queries, and a trial's world (start/goal checks, the clearance metric) asks far fewer.
  // Both paths return the same values (AcceleratedQueriesEqualNaiveDefinitions checks both:
  // it asks 200 000). Other threads keep using the BVH while one builds; they read the grid
  // only after grid_state is 2 (release/acquire).
  static constexpr uint32_t kGridAfterQueries = 1u << 15;
  mutable std::atomic<uint32_t> queries{0};
  mutable std::atomic<int> grid_state{0};  ///< 0: not built, 1: building, 2: built (or gave up)

  /// True if the grid answers this query; counts the query and builds the grid on the
  /// kGridAfterQueries-th.
  bool useGrid() const {
    const int st = grid_state.load(std::memory_order_acquire);
    if (st == 2) return grid;
    if (st == 1 || degenerate || leaves.empty()) return false;
    if (queries.fetch_add(1, std::memory_order_relaxed) + 1 < kGridAfterQueries) return false;
    int expected = 0;
    if (!grid_state.compare_exchange_strong(expected, 1, std::memory_order_acq_rel)) return false;
    buildGrid();
    grid_state.store(2, std::memory_order_release);
    return grid;
  }

  // Uniform grid over the bounds (the hot path for per-voxel and per-step queries). Per cell:
  //  - full: the cell lies inside one primitive (by a 1e-9 m margin) -> occupied;
  //  - occ list: leaves whose box overlaps the cell (contains() tests only these);
  //  - sd list: leaves that can be the minimum anywhere in the cell. signedDistance is
  //    1-Lipschitz, so with centre value d_i and half-diagonal r, leaf i ranges over
  //    [d_i - r, d_i + r]; leaves with d_i - r > U = min_k (d_k + r) never win -> exact result.
  // Written once by buildGrid (under grid_state 1), read only after grid_state is 2.
  mutable bool grid = false;
  mutable Eigen::Vector3d g_origin, g_inv_cell, g_cell;
  mutable int g_n[3] = {1, 1, 1};
  mutable std::vector<uint8_t> g_full;
  mutable std::vector<uint32_t> g_occ_begin, g_occ, g_sd_begin, g_sd;

  int cellOf(const Eigen::Vector3d& p) const {
    int idx[3];
    for (int i = 0; i < 3; ++i) {
      // p lies in the bounds (callers check), so the index is within [0, n] before clamping.
      const int k = static_cast<int>((p[i] - g_origin[i]) * g_inv_cell[i]);
      idx[i] = std::min(std::max(k, 0), g_n[i] - 1);
    }
    return (idx[2] * g_n[1] + idx[1]) * g_n[0] + idx[0];
  }

  Aabb cellBox(int x, int y, int z) const {
    const Eigen::Vector3d lo = g_origin + Eigen::Vector3d(x, y, z).cwiseProduct(g_cell);
    const Eigen::Vector3d hi = lo + g_cell;
    const double eps = 1e-9 * (1.0 + std::max(lo.cwiseAbs().maxCoeff(), hi.cwiseAbs().maxCoeff()));
    return Aabb{lo.array() - eps, hi.array() + eps};
  }

  static bool overlaps(const Aabb& a, const Aabb& b) {
    return (a.min.array() <= b.max.array()).all() && (b.min.array() <= a.max.array()).all();
  }

  bool leafCoversBox(const Leaf& l, const Aabb& b) const {
    constexpr double margin = 1e-9;
    if (l.kind == LeafKind::Box)
      return ((b.min - l.c).array() >= -(l.h.array() - margin)).all() &&
             ((b.max - l.c).array() <= l.h.array() - margin).all();
    if (l.kind == LeafKind::Sphere) {
      // Convex: the box is inside if its farthest corner is.
      const Eigen::Vector3d far = (b.min - l.c).cwiseAbs().cwiseMax((b.max - l.c).cwiseAbs());
      return far.norm() <= l.r - margin;
    }
    return false;
  }

  /// Appends to `out` every leaf whose value can be <= bound somewhere within r of q.
  void collectCandidates(const Eigen::Vector3d& q, double r, double bound,
                         std::vector<uint32_t>& out) const {
    int stack[kStackSize];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
      const int ni = stack[--top];
      const BvhNode& n = nodes[ni];
      // Leaves never go below the distance to their box; inside a box they may be negative.
      const double d2 = outsideDistSq(n.box, q);
      if (d2 > 0.0 && std::sqrt(d2) - r > bound) continue;
      if (n.count > 0) {
        for (int i = n.first; i < n.first + n.count; ++i)
          if (leafDistance(leaves[i], q) - r <= bound) out.push_back(static_cast<uint32_t>(i));
      } else {
        stack[top++] = n.right;
        stack[top++] = ni + 1;
      }
    }
  }

  void buildGrid() const {
    constexpr int kCellsPerAxis = 24;
    constexpr size_t kMaxItems = size_t{1} << 24;  // memory guard: fall back to the BVH
    const Eigen::Vector3d ext = bounds.extent();
    const double target = ext.maxCoeff() / kCellsPerAxis;
    for (int i = 0; i < 3; ++i) {
      g_n[i] = std::min(64, std::max(1, static_cast<int>(std::ceil(ext[i] / target))));
      g_cell[i] = ext[i] / g_n[i];
      g_inv_cell[i] = 1.0 / g_cell[i];
    }
    g_origin = bounds.min;
    const size_t cells = static_cast<size_t>(g_n[0]) * g_n[1] * g_n[2];
    g_full.assign(cells, 0);
    // Overlap lists, filled leaf by leaf over the cells its box covers.
    std::vector<std::vector<uint32_t>> occ(cells);
    size_t items = 0;
    for (size_t li = 0; li < leaves.size(); ++li) {
      const Aabb& b = leaves[li].box;
      int lo[3], hi[3];
      for (int i = 0; i < 3; ++i) {
        // Clamp in floating point first: boxes far outside the bounds must not overflow int.
        const double a = std::floor((b.min[i] - g_origin[i]) * g_inv_cell[i]) - 1;
        const double z = std::floor((b.max[i] - g_origin[i]) * g_inv_cell[i]) + 1;
        lo[i] = static_cast<int>(std::min(std::max(a, 0.0), static_cast<double>(g_n[i])));
        hi[i] = static_cast<int>(std::min(std::max(z, -1.0), static_cast<double>(g_n[i] - 1)));
      }
      for (int z = lo[2]; z <= hi[2]; ++z)
        for (int y = lo[1]; y <= hi[1]; ++y)
          for (int x = lo[0]; x <= hi[0]; ++x) {
            const Aabb cb = cellBox(x, y, z);
            if (!overlaps(cb, b)) continue;
            const size_t c = (static_cast<size_t>(z) * g_n[1] + y) * g_n[0] + x;
            if (leafCoversBox(leaves[li], cb)) g_full[c] = 1;
            occ[c].push_back(static_cast<uint32_t>(li));
            if (++items > kMaxItems) return;
          }
    }
    g_occ_begin.assign(1, 0);
    for (size_t c = 0; c < cells; ++c) {
      if (!g_full[c]) g_occ.insert(g_occ.end(), occ[c].begin(), occ[c].end());
      g_occ_begin.push_back(static_cast<uint32_t>(g_occ.size()));
    }
    // Distance candidate lists.
    g_sd_begin.assign(1, 0);
    for (int z = 0; z < g_n[2]; ++z)
      for (int y = 0; y < g_n[1]; ++y)
        for (int x = 0; x < g_n[0]; ++x) {
          const Aabb cb = cellBox(x, y, z);
          const Eigen::Vector3d q = 0.5 * (cb.min + cb.max);
          const double r = 0.5 * (cb.max - cb.min).norm() * (1.0 + 1e-12) + 1e-12;
          const double bound = signedDistanceBvh(q) + r + 1e-9;
          collectCandidates(q, r, bound, g_sd);
          if (g_sd.size() > kMaxItems) return;
          g_sd_begin.push_back(static_cast<uint32_t>(g_sd.size()));
        }
    grid = true;
  }

  /// The leaf's inside test: the device's code (flat_world.h) for every leaf whose program fits.
  bool leafContains(const Leaf& l, const Eigen::Vector3d& p) const {
    switch (l.kind) {
      case LeafKind::Sphere:
      case LeafKind::Box:
        return flat::leafInside(l.prim, p.data());
      case LeafKind::Complex:
        if (l.prog_begin >= 0)
          return flat::programContains(programs.data() + l.prog_begin, l.prog_size, p.data());
        return complex[l.complex].contains(p);
    }
    return false;
  }

  double leafDistance(const Leaf& l, const Eigen::Vector3d& p) const {
    switch (l.kind) {
      case LeafKind::Sphere:
        return (p - l.c).norm() - l.r;
      case LeafKind::Box:
        return boxSdf(p, l.c, l.h);
      case LeafKind::Complex: {
        // The node's bound, tightened by its bounding box (a valid lower bound outside it).
        const double d = complex[l.complex].signedDistance(p);
        const double out2 = outsideDistSq(l.box, p);
        return out2 > 0.0 ? std::max(d, std::sqrt(out2)) : d;
      }
    }
    return kInf;
  }

  /// First t in [0, t_max] where the ray enters leaf l, or a negative value if none.
  double leafFirstHit(const Leaf& l, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                      double t_max) const {
    switch (l.kind) {
      case LeafKind::Sphere: {
        const Eigen::Vector3d oc = o - l.c;
        const double a = d.squaredNorm();
        const double b = oc.dot(d);
        const double disc = b * b - a * (oc.squaredNorm() - l.r * l.r);
        if (disc < 0.0) return -1.0;
        const double s = std::sqrt(disc);
        const double t1 = (-b + s) / a;
        if (t1 < 0.0) return -1.0;
        const double t = std::max((-b - s) / a, 0.0);
        return t <= t_max ? t : -1.0;
      }
      case LeafKind::Box: {
        double tin = 0.0, tout = t_max;
        for (int i = 0; i < 3; ++i) {
          const double lo = l.c[i] - l.h[i], hi = l.c[i] + l.h[i];
          if (d[i] == 0.0) {
            if (o[i] < lo || o[i] > hi) return -1.0;
            continue;
          }
          double t0 = (lo - o[i]) / d[i], t1 = (hi - o[i]) / d[i];
          if (t0 > t1) std::swap(t0, t1);
          tin = std::max(tin, t0);
          tout = std::min(tout, t1);
          if (tin > tout) return -1.0;
        }
        return tin;
      }
      case LeafKind::Complex: {
        const auto iv = complex[l.complex].rayIntervals(o, d, t_max);
        return iv.empty() ? -1.0 : iv.front().first;
      }
    }
    return -1.0;
  }

  /// World::isOccupied: flat::worldOccupied with the BVH/grid culling leaves that cannot contain
  /// p (the root union is the OR of its leaves, so skipping false ones keeps the answer).
  bool contains(const Eigen::Vector3d& p) const {
    if (flat::wallsContain(walls, p.data(), 0.0)) return true;
    if (useGrid()) {
      const int c = cellOf(p);
      if (g_full[c]) return true;
      for (uint32_t k = g_occ_begin[c]; k < g_occ_begin[c + 1]; ++k)
        if (leafContains(leaves[g_occ[k]], p)) return true;
      return false;
    }
    if (nodes.empty()) return false;
    int stack[kStackSize];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
      const BvhNode& n = nodes[stack[--top]];
      if (!n.box.contains(p)) continue;
      if (n.count > 0) {
        for (int i = n.first; i < n.first + n.count; ++i)
          if (leaves[i].box.contains(p) && leafContains(leaves[i], p)) return true;
      } else {
        stack[top++] = n.right;
        stack[top++] = static_cast<int>(&n - nodes.data()) + 1;
      }
    }
    return false;
  }

  double signedDistance(const Eigen::Vector3d& p) const {
    if (bounds.contains(p) && useGrid()) {
      const int c = cellOf(p);
      double best = -boxSdf(p, in_c, in_h);
      for (uint32_t k = g_sd_begin[c]; k < g_sd_begin[c + 1]; ++k)
        best = std::min(best, leafDistance(leaves[g_sd[k]], p));
      return best;
    }
    return signedDistanceBvh(p);
  }

  double signedDistanceBvh(const Eigen::Vector3d& p) const {
    // Walls: the occupied set is the complement of the open interior box.
    double best = -boxSdf(p, in_c, in_h);
    if (nodes.empty()) return best;
    // A subtree is skipped when its box is farther than the best value so far; leaves never
    // return less than the distance to their box, so the result equals the plain minimum.
    auto pruned = [&](const Aabb& b) {
      const double d2 = outsideDistSq(b, p);
      return d2 > 0.0 && (best <= 0.0 || d2 >= best * best);
    };
    int stack[kStackSize];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
      const int ni = stack[--top];
      const BvhNode& n = nodes[ni];
      if (pruned(n.box)) continue;
      if (n.count > 0) {
        for (int i = n.first; i < n.first + n.count; ++i)
          best = std::min(best, leafDistance(leaves[i], p));
      } else {
        const int l = ni + 1, r = n.right;
        const bool left_first = outsideDistSq(nodes[l].box, p) <= outsideDistSq(nodes[r].box, p);
        stack[top++] = left_first ? r : l;  // farther one waits
        stack[top++] = left_first ? l : r;
      }
    }
    return best;
  }

  /// flat::segmentCollides of a union-of-primitives world: the primitives whose (slightly
  /// inflated) boxes miss the segment's box by more than rho are culled, the rest run the
  /// device's exact per-primitive test.
  bool segmentHitsUnion(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double rho) const {
    if (flat::segmentLeavesInterior(walls, a.data(), b.data(), rho)) return true;
    if (nodes.empty()) return false;
    const Aabb seg{a.cwiseMin(b).array() - rho, a.cwiseMax(b).array() + rho};
    int stack[kStackSize];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
      const int ni = stack[--top];
      const BvhNode& n = nodes[ni];
      if (!overlaps(n.box, seg)) continue;
      if (n.count > 0) {
        for (int i = n.first; i < n.first + n.count; ++i)
          if (overlaps(leaves[i].box, seg) &&
              flat::segmentHitsPrim(leaves[i].prim, a.data(), b.data(), rho))
            return true;
      } else {
        stack[top++] = n.right;
        stack[top++] = ni + 1;
      }
    }
    return false;
  }

  std::optional<double> raycast(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                                double t_max) const {
    if (contains(o)) return 0.0;
    // Exit of the open interior box = first wall point.
    double wall_t = kInf;
    for (int i = 0; i < 3; ++i) {
      if (d[i] > 0.0) wall_t = std::min(wall_t, (in_hi[i] - o[i]) / d[i]);
      if (d[i] < 0.0) wall_t = std::min(wall_t, (in_lo[i] - o[i]) / d[i]);
    }
    bool hit = wall_t <= t_max;
    double best = hit ? wall_t : t_max;
    if (!nodes.empty()) {
      const Eigen::Vector3d inv = d.cwiseInverse();
      int stack[kStackSize];
      int top = 0;
      stack[top++] = 0;
      while (top > 0) {
        const BvhNode& n = nodes[stack[--top]];
        if (!rayHitsBox(n.box, o, inv, best)) continue;
        if (n.count > 0) {
          for (int i = n.first; i < n.first + n.count; ++i) {
            const double t = leafFirstHit(leaves[i], o, d, best);
            if (t >= 0.0 && (!hit || t < best)) {
              best = t;
              hit = true;
            }
          }
        } else {
          stack[top++] = n.right;
          stack[top++] = static_cast<int>(&n - nodes.data()) + 1;
        }
      }
    }
    if (!hit) return std::nullopt;
    return best;
  }
};

WorldAccelCache::WorldAccelCache() = default;
WorldAccelCache::~WorldAccelCache() = default;
// A copy shares the source's structure (immutable; a copy edited later fails the key compare of
// its next query and rebuilds, as any edited world does): copying a queried world costs no rebuild.
WorldAccelCache::WorldAccelCache(const WorldAccelCache& other) {
  std::lock_guard<std::mutex> lock(other.mutex_);
  accel_ = other.accel_;
  current_.store(accel_.get(), std::memory_order_release);
}
WorldAccelCache& WorldAccelCache::operator=(const WorldAccelCache& other) {
  if (this == &other) return *this;
  std::shared_ptr<const WorldAccel> a;
  {
    std::lock_guard<std::mutex> lock(other.mutex_);
    a = other.accel_;
  }
  reset();
  std::lock_guard<std::mutex> lock(mutex_);
  accel_ = std::move(a);
  current_.store(accel_.get(), std::memory_order_release);
  return *this;
}

const WorldAccel& WorldAccelCache::get(const World& w) const {
  const WorldAccel* a = current_.load(std::memory_order_acquire);
  if (a != nullptr && a->matches(w)) return *a;
  return *share(w);
}

std::shared_ptr<const WorldAccel> WorldAccelCache::share(const World& w) const {
  std::lock_guard<std::mutex> lock(mutex_);
  if (accel_ && accel_->matches(w)) return accel_;
  // The world was edited (or never queried). Edits never overlap queries, so no query of the
  // World can still use the structure retired by the previous rebuild: drop it, and retire the
  // current one (a thread that loaded it before this rebuild may still be comparing its key).
  // WorldQueries snapshots hold their own references.
  retired_ = std::move(accel_);
  accel_ = std::make_shared<const WorldAccel>(w);
  current_.store(accel_.get(), std::memory_order_release);
  return accel_;
}

void WorldAccelCache::reset() {
  std::lock_guard<std::mutex> lock(mutex_);
  current_.store(nullptr, std::memory_order_release);
  accel_.reset();
  retired_.reset();
}

}  // namespace detail

namespace {

bool segmentCollidesWith(const detail::WorldAccel& acc, const Eigen::Vector3d& a,
                         const Eigen::Vector3d& b, double robot_radius_m) {
  // Point robot in a union of primitives: the device's exact test (flat_world.h), same lines.
  if (robot_radius_m <= 0.0 && acc.union_only) return acc.segmentHitsUnion(a, b, 0.0);
  const Eigen::Vector3d ab = b - a;
  const double len = ab.norm();
  if (robot_radius_m <= 0.0) {
    if (len == 0.0) return acc.contains(a);
    return acc.raycast(a, ab / len, len).has_value();
  }
  // Sphere tracing: signedDistance is 1-Lipschitz and never exceeds the true distance, so a
  // step of (d - radius) stays in the free space of the robot centre.
  const Eigen::Vector3d dir = len > 0.0 ? Eigen::Vector3d(ab / len) : Eigen::Vector3d::Zero();
  double t = 0.0;
  for (int step = 0; step < kMaxTraceSteps; ++step) {
    const double clearance = acc.signedDistance(a + t * dir) - robot_radius_m;
    if (clearance < kTraceTolerance_m) return true;
    if (t >= len) return false;
    t = std::min(len, t + clearance);
  }
  return true;  // pathological grazing: report a collision (conservative)
}

}  // namespace

bool World::isOccupied(const Eigen::Vector3d& p) const { return cache_.get(*this).contains(p); }

double World::signedDistance(const Eigen::Vector3d& p) const {
  return cache_.get(*this).signedDistance(p);
}

std::optional<double> World::raycast(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir,
                                     double max_length_m) const {
  return cache_.get(*this).raycast(origin, dir, max_length_m);
}

bool World::segmentCollides(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                            double robot_radius_m) const {
  return segmentCollidesWith(cache_.get(*this), a, b, robot_radius_m);
}

WorldQueries World::queries() const { return WorldQueries(cache_.share(*this)); }

WorldQueries::WorldQueries(std::shared_ptr<const detail::WorldAccel> accel)
    : accel_(std::move(accel)) {}

bool WorldQueries::isOccupied(const Eigen::Vector3d& p) const { return accel_->contains(p); }

double WorldQueries::signedDistance(const Eigen::Vector3d& p) const {
  return accel_->signedDistance(p);
}

std::optional<double> WorldQueries::raycast(const Eigen::Vector3d& origin,
                                            const Eigen::Vector3d& dir, double max_length_m) const {
  return accel_->raycast(origin, dir, max_length_m);
}

bool WorldQueries::segmentCollides(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                   double robot_radius_m) const {
  return segmentCollidesWith(*accel_, a, b, robot_radius_m);
}

Aabb World::interior() const {
  return Aabb{bounds.min.array() + wall_thickness_m, bounds.max.array() - wall_thickness_m};
}

}  // namespace rmpbench

namespace rmpbench {

namespace {

CsgNode nodeAtTime(const CsgNode& n, double t_s) {
  CsgNode out;
  out.op = n.op;
  out.center_m = n.center_m;
  out.radius_m = n.radius_m;
  out.size_m = n.size_m;
  if (n.motion) out.center_m = n.center_m + n.motion->offset(t_s);
  out.children.reserve(n.children.size());
  for (const CsgNode& c : n.children) out.children.push_back(nodeAtTime(c, t_s));
  return out;
}

CsgNode withoutMoving(const CsgNode& n) {
  if (n.isPrimitive() && n.motion) return CsgNode::combine(CsgOp::Union, {});
  CsgNode out = n;
  if (n.op != CsgOp::Union) return out;
  out.children.clear();
  for (const CsgNode& c : n.children)
    if (!(c.isPrimitive() && c.motion)) out.children.push_back(withoutMoving(c));
  return out;
}

void checkMotions(const CsgNode& n, bool under_union, const std::string& where) {
  if (n.motion) {
    if (!n.isPrimitive())
      throw InputError(where + ": a motion may only be given to a sphere or a box");
    if (!under_union)
      throw InputError(where +
                       ": a moving primitive must be reached from the root through unions only "
                       "(not inside an intersection or difference)");
    n.motion->validate((where + ".motion").c_str());
  }
  for (size_t i = 0; i < n.children.size(); ++i)
    checkMotions(n.children[i], under_union && n.op == CsgOp::Union,
                 where + ".children[" + std::to_string(i) + "]");
}

}  // namespace

World World::atTime(double t_s) const {
  World w;
  w.bounds = bounds;
  w.wall_thickness_m = wall_thickness_m;
  w.start_m = start_m;
  w.goal_m = goal_m;
  w.geometry = isDynamic() ? nodeAtTime(geometry, t_s) : geometry;
  return w;
}

World World::staticPart() const {
  World w;
  w.bounds = bounds;
  w.wall_thickness_m = wall_thickness_m;
  w.start_m = start_m;
  w.goal_m = goal_m;
  w.geometry = withoutMoving(geometry);
  return w;
}

void World::validateMotions() const { checkMotions(geometry, true, "geometry"); }

}  // namespace rmpbench
