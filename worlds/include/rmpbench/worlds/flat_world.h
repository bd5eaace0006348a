#pragma once
/// A world flattened into plain numbers, shared by the host World queries and the device
/// (RMPB_HD; no Eigen, no CUDA headers). The CSG tree becomes a postfix program over a bit stack;
/// each leaf carries the closed/open flavour of its inside test (CsgNode::contains is closed, the
/// subtrahends of a difference are open, docs/method.md §2). Host and device run the functions of
/// this header for the same query, so their answers are equal bit for bit: products and sums are
/// rounded one by one (mulRn/addRn/subRn on the device, -ffp-contract=off on the host), never
/// fused.
#include <math.h>

#include <cstdint>
#include <vector>

#include "rmpbench/core/hd.h"

namespace rmpbench {
class World;
struct CsgNode;
}  // namespace rmpbench

namespace rmpbench::flat {

/// Postfix instructions. Leaves push one bit; Or/And pop two and push one; AndNot pops b, a and
/// pushes a && !b; False pushes 0.
enum class FlatOp : int32_t { Sphere = 0, Box = 1, Or = 2, And = 3, AndNot = 4, False = 5 };

/// One postfix instruction. Sphere: c, h[0] = radius. Box: c, h = half side lengths.
struct FlatNode {
  FlatOp op = FlatOp::False;
  int32_t open = 0;  ///< 1: strict (interior) test, 0: closed test
  double c[3] = {0, 0, 0};
  double h[3] = {0, 0, 0};
};

/// Device-copyable view of a flattened world (pointers into device or host memory).
struct FlatWorldView {
  const FlatNode* nodes = nullptr;  ///< postfix program of the geometry
  int num_nodes = 0;
  const FlatNode* prims = nullptr;  ///< the leaves of a union-of-primitives world (else null)
  int num_prims = 0;
  /// Open free interior (bounds shrunk by the walls); everything outside it is occupied.
  /// `degenerate`: no free interior at all.
  double in_lo[3] = {0, 0, 0}, in_hi[3] = {0, 0, 0};
  int degenerate = 0;
  int union_only = 0;  ///< 1: geometry is a union of primitives (exact segment tests)
};

/// Deepest bit stack a postfix program may need (geometryContains keeps it in 64 bits).
constexpr int kMaxFlatStack = 64;

// ---- Host builder (worlds/src/flat_world.cpp) ---------------------------------------------------

/// A postfix program of one CSG subtree.
struct FlatProgram {
  std::vector<FlatNode> nodes;
  int max_stack = 0;  ///< deepest bit stack the program needs (<= kMaxFlatStack supported)
};

/// Host-side flattened world (owning vectors).
struct FlatWorld {
  std::vector<FlatNode> nodes, prims;
  double in_lo[3] = {0, 0, 0}, in_hi[3] = {0, 0, 0};
  bool degenerate = false;
  bool union_only = true;
  int max_stack = 0;  ///< deepest bit stack the program needs (<= kMaxFlatStack supported)
  /// A view whose pointers are `nodes_ptr` / `prims_ptr` (host or device copies of the vectors).
  FlatWorldView view(const FlatNode* nodes_ptr, const FlatNode* prims_ptr) const;
  /// A view of the host vectors themselves (valid while this object lives unchanged).
  FlatWorldView hostView() const { return view(nodes.data(), prims.data()); }
};

/// The leaf instruction of a primitive (`open`: strict inside test).
FlatNode flatLeaf(const CsgNode& primitive, bool open);
/// Postfix program of a subtree with CsgNode::contains (closed) semantics; max_stack may exceed
/// kMaxFlatStack (the caller decides what to do with such a tree).
FlatProgram flattenNode(const CsgNode& node);
/// Free interior of a world (bounds shrunk by the walls), as FlatWorldView stores it; no geometry.
FlatWorldView wallsView(const World& world);
/// Flattens walls + geometry. InputError if the tree needs a bit stack deeper than kMaxFlatStack.
FlatWorld flattenWorld(const World& world);

// ---- Queries (host and device) ------------------------------------------------------------------

#if defined(__CUDA_ARCH__)
RMPB_HD double mulRn(double a, double b) { return __dmul_rn(a, b); }
RMPB_HD double addRn(double a, double b) { return __dadd_rn(a, b); }
RMPB_HD double subRn(double a, double b) { return __dsub_rn(a, b); }
#else
RMPB_HD double mulRn(double a, double b) { return a * b; }
RMPB_HD double addRn(double a, double b) { return a + b; }
RMPB_HD double subRn(double a, double b) { return a - b; }
#endif

/// Inside test of one leaf, as CsgNode::contains (closed) or its strict twin (open).
RMPB_HD bool leafInside(const FlatNode& n, const double p[3]) {
  if (n.op == FlatOp::Sphere) {
    const double dx = subRn(p[0], n.c[0]), dy = subRn(p[1], n.c[1]), dz = subRn(p[2], n.c[2]);
    const double d2 = addRn(addRn(mulRn(dx, dx), mulRn(dy, dy)), mulRn(dz, dz));
    const double r2 = mulRn(n.h[0], n.h[0]);
    return n.open ? d2 < r2 : d2 <= r2;
  }
  const double ax = fabs(subRn(p[0], n.c[0])), ay = fabs(subRn(p[1], n.c[1])),
               az = fabs(subRn(p[2], n.c[2]));
  if (n.open) return ax < n.h[0] && ay < n.h[1] && az < n.h[2];
  return ax <= n.h[0] && ay <= n.h[1] && az <= n.h[2];
}

/// Runs a postfix program at p (needs a bit stack of at most kMaxFlatStack).
RMPB_HD bool programContains(const FlatNode* nodes, int num_nodes, const double p[3]) {
  uint64_t st = 0;
  for (int i = 0; i < num_nodes; ++i) {
    const FlatNode& n = nodes[i];
    switch (n.op) {
      case FlatOp::Sphere:
      case FlatOp::Box:
        st = (st << 1) | (leafInside(n, p) ? 1u : 0u);
        break;
      case FlatOp::False:
        st <<= 1;
        break;
      default: {
        const uint64_t b = st & 1u;
        st >>= 1;
        const uint64_t a = st & 1u;
        const uint64_t r = n.op == FlatOp::Or    ? (a | b)
                           : n.op == FlatOp::And ? (a & b)
                                                 : (a & (b ^ 1u));
        st = (st & ~uint64_t{1}) | r;
      }
    }
  }
  return (st & 1u) != 0;
}

/// The geometry's inside test (walls excluded).
RMPB_HD bool geometryContains(const FlatWorldView& w, const double p[3]) {
  return programContains(w.nodes, w.num_nodes, p);
}

/// Walls and out-of-bounds as World::isOccupied: anything not strictly inside the free interior
/// (shrunk by inflate_m for a sphere robot).
RMPB_HD bool wallsContain(const FlatWorldView& w, const double p[3], double inflate_m) {
  if (w.degenerate) return true;
  for (int a = 0; a < 3; ++a)
    if (!(p[a] > addRn(w.in_lo[a], inflate_m) && p[a] < subRn(w.in_hi[a], inflate_m))) return true;
  return false;
}

/// World::isOccupied(p) for a point.
RMPB_HD bool worldOccupied(const FlatWorldView& w, const double p[3]) {
  return wallsContain(w, p, 0.0) || geometryContains(w, p);
}

/// Exact test: does the closed segment a→b touch the primitive inflated by rho (sphere exact;
/// box: the box grown by rho per axis, a superset when rho > 0)?
RMPB_HD bool segmentHitsPrim(const FlatNode& n, const double a[3], const double b[3], double rho) {
  const double d[3] = {subRn(b[0], a[0]), subRn(b[1], a[1]), subRn(b[2], a[2])};
  if (n.op == FlatOp::Sphere) {
    const double ac[3] = {subRn(n.c[0], a[0]), subRn(n.c[1], a[1]), subRn(n.c[2], a[2])};
    const double dd = addRn(addRn(mulRn(d[0], d[0]), mulRn(d[1], d[1])), mulRn(d[2], d[2]));
    double t = dd > 0
                   ? addRn(addRn(mulRn(ac[0], d[0]), mulRn(ac[1], d[1])), mulRn(ac[2], d[2])) / dd
                   : 0.0;
    t = t < 0 ? 0 : (t > 1 ? 1 : t);
    const double q[3] = {subRn(addRn(a[0], mulRn(t, d[0])), n.c[0]),
                         subRn(addRn(a[1], mulRn(t, d[1])), n.c[1]),
                         subRn(addRn(a[2], mulRn(t, d[2])), n.c[2])};
    const double r = addRn(n.h[0], rho);
    return addRn(addRn(mulRn(q[0], q[0]), mulRn(q[1], q[1])), mulRn(q[2], q[2])) <= mulRn(r, r);
  }
  double t0 = 0.0, t1 = 1.0;
  for (int k = 0; k < 3; ++k) {
    const double lo = subRn(subRn(n.c[k], n.h[k]), rho), hi = addRn(addRn(n.c[k], n.h[k]), rho);
    if (d[k] == 0.0) {
      if (a[k] < lo || a[k] > hi) return false;
      continue;
    }
    double ta = subRn(lo, a[k]) / d[k], tb = subRn(hi, a[k]) / d[k];
    if (ta > tb) {
      const double s = ta;
      ta = tb;
      tb = s;
    }
    t0 = ta > t0 ? ta : t0;
    t1 = tb < t1 ? tb : t1;
    if (t0 > t1) return false;
  }
  return true;
}

/// Does the segment a→b leave the free interior shrunk by rho? Exact: the interior is convex, so
/// the segment stays in it iff both endpoints do.
RMPB_HD bool segmentLeavesInterior(const FlatWorldView& w, const double a[3], const double b[3],
                                   double rho) {
  return wallsContain(w, a, rho) || wallsContain(w, b, rho);
}

/// Segment a→b against walls/bounds and the geometry. For union-of-primitive worlds exact per
/// primitive (the host runs the same test on the primitives its BVH does not cull); otherwise
/// the postfix inside test sampled every `sample_m` along the segment (approximate: the caller
/// marks the trial for a host re-check).
RMPB_HD bool segmentCollides(const FlatWorldView& w, const double a[3], const double b[3],
                             double rho, double sample_m) {
  if (segmentLeavesInterior(w, a, b, rho)) return true;
  if (w.union_only) {
    for (int i = 0; i < w.num_prims; ++i)
      if (segmentHitsPrim(w.prims[i], a, b, rho)) return true;
    return false;
  }
  const double d[3] = {subRn(b[0], a[0]), subRn(b[1], a[1]), subRn(b[2], a[2])};
  const double len = sqrt(addRn(addRn(mulRn(d[0], d[0]), mulRn(d[1], d[1])), mulRn(d[2], d[2])));
  int n = static_cast<int>(len / sample_m) + 1;
  if (n > 4096) n = 4096;
  for (int s = 0; s <= n; ++s) {
    const double t = static_cast<double>(s) / n;
    const double p[3] = {addRn(a[0], mulRn(t, d[0])), addRn(a[1], mulRn(t, d[1])),
                         addRn(a[2], mulRn(t, d[2]))};
    if (geometryContains(w, p)) return true;
  }
  return false;
}

}  // namespace rmpbench::flat
