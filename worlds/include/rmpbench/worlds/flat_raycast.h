#pragma once
/// Exact ray casting of a flattened world (docs/method.md §7.2), shared by the host LiDAR scan
/// and the device (RMPB_HD; the same source on both). A ray o + t·d (d unit) meets a sphere or a
/// box in one closed parameter interval; CSG nodes combine the interval lists of their operands
/// (union: merge, intersection: overlap, difference: a minus b), run over the postfix program of
/// flat_world.h with a fixed-size stack. Each stack entry keeps at most kRayIntervals intervals
/// and the horizon below which its list is exact; when the answer lies beyond the root's horizon
/// the cast restarts there, so the first hit is exact for any program within kMaxRayStack.
/// Union-of-primitive worlds take the direct path: the nearest entry over their primitives.
#include <math.h>

#include "rmpbench/worlds/flat_world.h"

namespace rmpbench::flat {

constexpr int kRayIntervals = 4;  ///< intervals kept per stack entry
constexpr int kMaxRayStack = 16;  ///< deepest program the ray cast supports

/// The interval [*t0, *t1] of t where o + t·d lies in the closed leaf (d unit); false if the
/// line misses it.
RMPB_HD bool leafRayInterval(const FlatNode& n, const double o[3], const double d[3], double* t0,
                             double* t1) {
  if (n.op == FlatOp::Sphere) {
    const double oc[3] = {o[0] - n.c[0], o[1] - n.c[1], o[2] - n.c[2]};
    const double b = oc[0] * d[0] + oc[1] * d[1] + oc[2] * d[2];
    const double cc = oc[0] * oc[0] + oc[1] * oc[1] + oc[2] * oc[2] - n.h[0] * n.h[0];
    const double disc = b * b - cc;
    if (disc < 0.0) return false;
    const double s = sqrt(disc);
    *t0 = -b - s;
    *t1 = -b + s;
    return true;
  }
  double lo = -INFINITY, hi = INFINITY;
  for (int k = 0; k < 3; ++k) {
    if (d[k] == 0.0) {
      if (fabs(o[k] - n.c[k]) > n.h[k]) return false;
      continue;
    }
    double ta = (n.c[k] - n.h[k] - o[k]) / d[k], tb = (n.c[k] + n.h[k] - o[k]) / d[k];
    if (ta > tb) {
      const double s = ta;
      ta = tb;
      tb = s;
    }
    lo = ta > lo ? ta : lo;
    hi = tb < hi ? tb : hi;
    if (lo > hi) return false;
  }
  *t0 = lo;
  *t1 = hi;
  return true;
}

/// A sorted list of disjoint closed intervals on [ts, te], exact below `horizon`.
struct RaySpan {
  int n = 0;
  double horizon = 0;
  double lo[kRayIntervals], hi[kRayIntervals];
};

namespace ray_detail {

/// Stores up to 2·kRayIntervals sorted disjoint intervals into *out, keeping the first
/// kRayIntervals below `horizon` and lowering the horizon to the first one dropped.
RMPB_HD void storeSpan(const double* lo, const double* hi, int n, double horizon, RaySpan* out) {
  out->n = 0;
  for (int i = 0; i < n; ++i) {
    if (lo[i] >= horizon) break;
    if (out->n == kRayIntervals) {
      horizon = lo[i];
      break;
    }
    out->lo[out->n] = lo[i];
    out->hi[out->n] = hi[i];
    ++out->n;
  }
  out->horizon = horizon;
}

RMPB_HD void spanUnion(const RaySpan& a, const RaySpan& b, RaySpan* out) {
  double lo[2 * kRayIntervals], hi[2 * kRayIntervals];
  int n = 0, i = 0, j = 0;
  while (i < a.n || j < b.n) {
    const bool take_a = j >= b.n || (i < a.n && a.lo[i] <= b.lo[j]);
    const double l = take_a ? a.lo[i] : b.lo[j], h = take_a ? a.hi[i] : b.hi[j];
    if (take_a)
      ++i;
    else
      ++j;
    if (n > 0 && l <= hi[n - 1]) {
      if (h > hi[n - 1]) hi[n - 1] = h;
    } else {
      lo[n] = l;
      hi[n] = h;
      ++n;
    }
  }
  storeSpan(lo, hi, n, a.horizon < b.horizon ? a.horizon : b.horizon, out);
}

RMPB_HD void spanIntersect(const RaySpan& a, const RaySpan& b, RaySpan* out) {
  double lo[2 * kRayIntervals], hi[2 * kRayIntervals];
  int n = 0, i = 0, j = 0;
  while (i < a.n && j < b.n) {
    const double l = a.lo[i] > b.lo[j] ? a.lo[i] : b.lo[j];
    const double h = a.hi[i] < b.hi[j] ? a.hi[i] : b.hi[j];
    if (l <= h) {
      lo[n] = l;
      hi[n] = h;
      ++n;
    }
    if (a.hi[i] < b.hi[j])
      ++i;
    else
      ++j;
  }
  storeSpan(lo, hi, n, a.horizon < b.horizon ? a.horizon : b.horizon, out);
}

/// a minus b (b's intervals open: what remains keeps its end points).
RMPB_HD void spanSubtract(const RaySpan& a, const RaySpan& b, RaySpan* out) {
  double lo[2 * kRayIntervals], hi[2 * kRayIntervals];
  int n = 0, j = 0;
  for (int i = 0; i < a.n; ++i) {
    double cur = a.lo[i];
    while (j < b.n && b.hi[j] < cur) ++j;
    int k = j;
    while (k < b.n && b.lo[k] <= a.hi[i]) {
      if (b.lo[k] > cur && n < 2 * kRayIntervals) {
        lo[n] = cur;
        hi[n] = b.lo[k];
        ++n;
      }
      if (b.hi[k] > cur) cur = b.hi[k];
      ++k;
    }
    if (cur < a.hi[i] && n < 2 * kRayIntervals) {
      lo[n] = cur;
      hi[n] = a.hi[i];
      ++n;
    }
    if (n >= 2 * kRayIntervals) break;
  }
  storeSpan(lo, hi, n, a.horizon < b.horizon ? a.horizon : b.horizon, out);
}

/// The geometry's intervals on [ts, te] (program within kMaxRayStack).
RMPB_HD void programSpan(const FlatNode* nodes, int num_nodes, const double o[3], const double d[3],
                         double ts, double te, RaySpan* out) {
  RaySpan st[kMaxRayStack];
  int top = 0;
  for (int i = 0; i < num_nodes; ++i) {
    const FlatNode& nd = nodes[i];
    if (nd.op == FlatOp::Sphere || nd.op == FlatOp::Box || nd.op == FlatOp::False) {
      RaySpan& s = st[top++];
      s.n = 0;
      s.horizon = te;
      double t0, t1;
      if (nd.op != FlatOp::False && leafRayInterval(nd, o, d, &t0, &t1) && t1 >= ts && t0 <= te) {
        s.lo[0] = t0 > ts ? t0 : ts;
        s.hi[0] = t1 < te ? t1 : te;
        s.n = 1;
      }
      continue;
    }
    const RaySpan a = st[top - 2], b = st[top - 1];
    RaySpan* r = &st[top - 2];
    if (nd.op == FlatOp::Or)
      spanUnion(a, b, r);
    else if (nd.op == FlatOp::And)
      spanIntersect(a, b, r);
    else
      spanSubtract(a, b, r);
    --top;
  }
  if (top == 0) {
    out->n = 0;
    out->horizon = te;
    return;
  }
  *out = st[top - 1];
}

}  // namespace ray_detail

/// First t in [0, t_max] where the ray o + t·d (d unit) meets the geometry (walls excluded), or
/// −1 if none. A program deeper than kMaxRayStack must not be passed (the host checks).
RMPB_HD double geometryRaycast(const FlatWorldView& w, const double o[3], const double d[3],
                               double t_max) {
  if (w.union_only && w.prims != nullptr) {
    double best = -1.0;
    for (int i = 0; i < w.num_prims; ++i) {
      double t0, t1;
      if (!leafRayInterval(w.prims[i], o, d, &t0, &t1) || t1 < 0.0 || t0 > t_max) continue;
      const double t = t0 > 0.0 ? t0 : 0.0;
      if (best < 0.0 || t < best) best = t;
    }
    return best;
  }
  double ts = 0.0;
  for (int iter = 0; iter < 4096 && ts <= t_max; ++iter) {
    RaySpan r;
    ray_detail::programSpan(w.nodes, w.num_nodes, o, d, ts, t_max, &r);
    if (r.n > 0 && r.lo[0] < r.horizon) return r.lo[0];
    if (!(r.horizon < t_max) || !(r.horizon > ts)) return -1.0;
    ts = r.horizon;
  }
  return ts <= t_max ? ts : -1.0;  // never reached for finite programs; conservative
}

/// Where the ray leaves the open free interior (0 if o is not strictly inside it).
RMPB_HD double wallsRaycast(const FlatWorldView& w, const double o[3], const double d[3]) {
  if (wallsContain(w, o, 0.0)) return 0.0;
  double t = INFINITY;
  for (int k = 0; k < 3; ++k) {
    if (d[k] > 0.0) {
      const double tk = (w.in_hi[k] - o[k]) / d[k];
      t = tk < t ? tk : t;
    } else if (d[k] < 0.0) {
      const double tk = (w.in_lo[k] - o[k]) / d[k];
      t = tk < t ? tk : t;
    }
  }
  return t;
}

/// World::raycast on the flat world: the first occupied t in [0, t_max] (walls and bounds
/// included), or −1 if none.
RMPB_HD double worldRaycast(const FlatWorldView& w, const double o[3], const double d[3],
                            double t_max) {
  const double tw = wallsRaycast(w, o, d);
  const double lim = tw < t_max ? tw : t_max;
  const double tg = geometryRaycast(w, o, d, lim);
  if (tg >= 0.0) return tg;
  return tw <= t_max ? tw : -1.0;
}

}  // namespace rmpbench::flat
