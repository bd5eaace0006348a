#pragma once
/// Internal: a world flattened for the device (no CUDA, no Eigen). The CSG tree becomes a postfix
/// program over a bit stack; each leaf carries the closed/open flavour of its inside test that
/// the recursive CPU code (CsgNode::contains / interiorContains) would use, so the device's
/// answers are the CPU's, bit for bit (products and sums are rounded one by one, never fused).
#include <math.h>

#include <cstdint>
#include <vector>

#include "rmpbench/core/hd.h"

namespace rmpbench {
class World;
}

namespace rmpbench::cuda_detail {

/// Postfix instructions. Leaves push one bit; Or/And pop two and push one; AndNot pops b, a and
/// pushes a && !b; False pushes 0.
enum FlatOp : int32_t { kSphere = 0, kBox = 1, kOr = 2, kAnd = 3, kAndNot = 4, kFalse = 5 };

/// One postfix instruction. Sphere: c, h[0] = radius. Box: c, h = half side lengths.
struct FlatNode {
  int32_t op = kFalse;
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
  /// Open free interior (bounds shrunk by the walls, computed as WorldAccel does); everything
  /// outside it is occupied. `degenerate`: no free interior at all.
  double in_lo[3] = {0, 0, 0}, in_hi[3] = {0, 0, 0};
  int degenerate = 0;
  int union_only = 0;  ///< 1: geometry is a union of primitives (exact segment tests)
};

/// Host-side flattened world (owning vectors).
struct FlatWorld {
  std::vector<FlatNode> nodes, prims;
  double in_lo[3] = {0, 0, 0}, in_hi[3] = {0, 0, 0};
  bool degenerate = false;
  bool union_only = true;
  int max_stack = 0;  ///< deepest bit stack the program needs (<= 64 supported)
  /// A view whose pointers are `nodes_ptr` / `prims_ptr` (host or device copies of the vectors).
  FlatWorldView view(const FlatNode* nodes_ptr, const FlatNode* prims_ptr) const;
};

/// Flattens walls + geometry. ResourceError-free; InputError if the tree is deeper than 64.
FlatWorld flattenWorld(const World& world);

#if defined(__CUDA_ARCH__)
RMPB_HD double mulRn(double a, double b) { return __dmul_rn(a, b); }
RMPB_HD double addRn(double a, double b) { return __dadd_rn(a, b); }
#else
RMPB_HD double mulRn(double a, double b) { return a * b; }
RMPB_HD double addRn(double a, double b) { return a + b; }
#endif

/// Inside test of one leaf, as CsgNode::contains (closed) or interiorContains (open).
RMPB_HD bool leafInside(const FlatNode& n, const double p[3]) {
  if (n.op == kSphere) {
    const double dx = p[0] - n.c[0], dy = p[1] - n.c[1], dz = p[2] - n.c[2];
    const double d2 = addRn(addRn(mulRn(dx, dx), mulRn(dy, dy)), mulRn(dz, dz));
    const double r2 = mulRn(n.h[0], n.h[0]);
    return n.open ? d2 < r2 : d2 <= r2;
  }
  const double ax = fabs(p[0] - n.c[0]), ay = fabs(p[1] - n.c[1]), az = fabs(p[2] - n.c[2]);
  if (n.open) return ax < n.h[0] && ay < n.h[1] && az < n.h[2];
  return ax <= n.h[0] && ay <= n.h[1] && az <= n.h[2];
}

/// Runs the postfix program at p (geometry only, walls excluded).
RMPB_HD bool geometryContains(const FlatWorldView& w, const double p[3]) {
  uint64_t st = 0;
  for (int i = 0; i < w.num_nodes; ++i) {
    const FlatNode& n = w.nodes[i];
    switch (n.op) {
      case kSphere:
      case kBox:
        st = (st << 1) | (leafInside(n, p) ? 1u : 0u);
        break;
      case kFalse:
        st <<= 1;
        break;
      default: {
        const uint64_t b = st & 1u;
        st >>= 1;
        const uint64_t a = st & 1u;
        const uint64_t r = n.op == kOr ? (a | b) : n.op == kAnd ? (a & b) : (a & (b ^ 1u));
        st = (st & ~uint64_t{1}) | r;
      }
    }
  }
  return (st & 1u) != 0;
}

/// Walls and out-of-bounds as World::isOccupied: anything not strictly inside the free interior
/// (shrunk by inflate_m for a sphere robot).
RMPB_HD bool wallsContain(const FlatWorldView& w, const double p[3], double inflate_m) {
  if (w.degenerate) return true;
  for (int a = 0; a < 3; ++a)
    if (!(p[a] > w.in_lo[a] + inflate_m && p[a] < w.in_hi[a] - inflate_m)) return true;
  return false;
}

/// World::isOccupied(p) for a point.
RMPB_HD bool worldOccupied(const FlatWorldView& w, const double p[3]) {
  return wallsContain(w, p, 0.0) || geometryContains(w, p);
}

/// Exact test: does the closed segment a→b touch the primitive inflated by rho (sphere exact;
/// box: the box grown by rho per axis, a superset when rho > 0)?
RMPB_HD bool segmentHitsPrim(const FlatNode& n, const double a[3], const double b[3], double rho) {
  const double d[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
  if (n.op == kSphere) {
    const double ac[3] = {n.c[0] - a[0], n.c[1] - a[1], n.c[2] - a[2]};
    const double dd = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
    double t = dd > 0 ? (ac[0] * d[0] + ac[1] * d[1] + ac[2] * d[2]) / dd : 0.0;
    t = t < 0 ? 0 : (t > 1 ? 1 : t);
    const double q[3] = {a[0] + t * d[0] - n.c[0], a[1] + t * d[1] - n.c[1],
                         a[2] + t * d[2] - n.c[2]};
    const double r = n.h[0] + rho;
    return q[0] * q[0] + q[1] * q[1] + q[2] * q[2] <= r * r;
  }
  double t0 = 0.0, t1 = 1.0;
  for (int k = 0; k < 3; ++k) {
    const double lo = n.c[k] - n.h[k] - rho, hi = n.c[k] + n.h[k] + rho;
    if (d[k] == 0.0) {
      if (a[k] < lo || a[k] > hi) return false;
      continue;
    }
    double ta = (lo - a[k]) / d[k], tb = (hi - a[k]) / d[k];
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

/// Segment a→b against walls/bounds (exact: the free interior is convex, so the segment stays
/// in it iff both endpoints do) and the geometry. For union-of-primitive worlds exact per
/// primitive; otherwise the postfix inside test sampled every `sample_m` along the segment
/// (approximate: the caller marks the trial for a host re-check).
RMPB_HD bool segmentCollides(const FlatWorldView& w, const double a[3], const double b[3],
                             double rho, double sample_m) {
  if (wallsContain(w, a, rho) || wallsContain(w, b, rho)) return true;
  if (w.union_only) {
    for (int i = 0; i < w.num_prims; ++i)
      if (segmentHitsPrim(w.prims[i], a, b, rho)) return true;
    return false;
  }
  const double d[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
  const double len = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
  int n = static_cast<int>(len / sample_m) + 1;
  if (n > 4096) n = 4096;
  for (int s = 0; s <= n; ++s) {
    const double t = static_cast<double>(s) / n;
    const double p[3] = {a[0] + t * d[0], a[1] + t * d[1], a[2] + t * d[2]};
    if (geometryContains(w, p)) return true;
  }
  return false;
}

}  // namespace rmpbench::cuda_detail
