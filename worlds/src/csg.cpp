#include "rmpbench/worlds/csg.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "rmpbench/core/error.h"

namespace rmpbench {

namespace {

using Interval = std::pair<double, double>;
using Intervals = std::vector<Interval>;
constexpr double kInf = std::numeric_limits<double>::infinity();

/// Exact signed distance of an axis-aligned box with half extents `h` centred at `c`.
double boxSdf(const Eigen::Vector3d& p, const Eigen::Vector3d& c, const Eigen::Vector3d& h) {
  const Eigen::Vector3d q = (p - c).cwiseAbs() - h;
  return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
}

/// Open-interior test: strictly inside (used by difference so that results stay closed sets).
bool interiorContains(const CsgNode& n, const Eigen::Vector3d& p) {
  switch (n.op) {
    case CsgOp::Sphere:
      return (p - n.center_m).squaredNorm() < n.radius_m * n.radius_m;
    case CsgOp::Box:
      return ((p - n.center_m).cwiseAbs().array() < 0.5 * n.size_m.array()).all();
    case CsgOp::Union:
      for (const CsgNode& c : n.children)
        if (interiorContains(c, p)) return true;
      return false;
    case CsgOp::Intersection:
      if (n.children.empty()) return false;
      for (const CsgNode& c : n.children)
        if (!interiorContains(c, p)) return false;
      return true;
    case CsgOp::Difference:
      if (n.children.empty() || !interiorContains(n.children[0], p)) return false;
      for (size_t i = 1; i < n.children.size(); ++i)
        if (n.children[i].contains(p)) return false;
      return true;
  }
  return false;
}

/// Sorts and merges touching/overlapping closed intervals in place.
void normalize(Intervals& v) {
  if (v.size() < 2) return;
  std::sort(v.begin(), v.end());
  size_t k = 0;
  for (size_t i = 1; i < v.size(); ++i) {
    if (v[i].first <= v[k].second) {
      v[k].second = std::max(v[k].second, v[i].second);
    } else {
      v[++k] = v[i];
    }
  }
  v.resize(k + 1);
}

/// Intersection of two sorted disjoint lists of closed intervals.
Intervals intersect(const Intervals& a, const Intervals& b) {
  Intervals out;
  size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    const double lo = std::max(a[i].first, b[j].first);
    const double hi = std::min(a[i].second, b[j].second);
    if (lo <= hi) out.emplace_back(lo, hi);
    if (a[i].second < b[j].second) {
      ++i;
    } else {
      ++j;
    }
  }
  return out;
}

/// a minus the open interiors of b (both sorted, disjoint): the result stays closed.
Intervals subtract(const Intervals& a, const Intervals& b) {
  Intervals out;
  size_t j = 0;
  for (Interval cur : a) {
    while (j < b.size() && b[j].second <= cur.first) ++j;  // b entirely left of cur
    size_t k = j;
    bool alive = true;
    while (k < b.size() && b[k].first < cur.second) {
      if (b[k].first > cur.first) out.emplace_back(cur.first, b[k].first);
      if (b[k].second >= cur.second) {
        // A boundary point shared by both stays (consistent with contains(): closed sets).
        if (b[k].second == cur.second) out.emplace_back(cur.second, cur.second);
        alive = false;
        break;
      }
      cur.first = std::max(cur.first, b[k].second);
      ++k;
    }
    if (alive) out.push_back(cur);
  }
  normalize(out);
  return out;
}

/// Unclipped intervals along the whole line o + t·d (t may be negative or infinite).
Intervals lineIntervals(const CsgNode& n, const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  switch (n.op) {
    case CsgOp::Sphere: {
      const Eigen::Vector3d oc = o - n.center_m;
      const double a = d.squaredNorm();
      const double b = oc.dot(d);
      const double c = oc.squaredNorm() - n.radius_m * n.radius_m;
      const double disc = b * b - a * c;
      if (!(a > 0.0) || disc < 0.0) {
        if (!(a > 0.0) && c <= 0.0) return {{-kInf, kInf}};
        return {};
      }
      const double s = std::sqrt(disc);
      return {{(-b - s) / a, (-b + s) / a}};
    }
    case CsgOp::Box: {
      double tin = -kInf, tout = kInf;
      for (int i = 0; i < 3; ++i) {
        const double lo = n.center_m[i] - 0.5 * n.size_m[i];
        const double hi = n.center_m[i] + 0.5 * n.size_m[i];
        if (d[i] == 0.0) {
          if (o[i] < lo || o[i] > hi) return {};
          continue;
        }
        double t0 = (lo - o[i]) / d[i], t1 = (hi - o[i]) / d[i];
        if (t0 > t1) std::swap(t0, t1);
        tin = std::max(tin, t0);
        tout = std::min(tout, t1);
      }
      if (tin > tout) return {};
      return {{tin, tout}};
    }
    case CsgOp::Union: {
      Intervals all;
      for (const CsgNode& c : n.children) {
        Intervals ci = lineIntervals(c, o, d);
        all.insert(all.end(), ci.begin(), ci.end());
      }
      normalize(all);
      return all;
    }
    case CsgOp::Intersection: {
      if (n.children.empty()) return {};
      Intervals acc = lineIntervals(n.children[0], o, d);
      for (size_t i = 1; i < n.children.size() && !acc.empty(); ++i)
        acc = intersect(acc, lineIntervals(n.children[i], o, d));
      return acc;
    }
    case CsgOp::Difference: {
      if (n.children.empty()) return {};
      Intervals acc = lineIntervals(n.children[0], o, d);
      if (acc.empty()) return acc;
      Intervals rest;
      for (size_t i = 1; i < n.children.size(); ++i) {
        Intervals ci = lineIntervals(n.children[i], o, d);
        rest.insert(rest.end(), ci.begin(), ci.end());
      }
      normalize(rest);
      return subtract(acc, rest);
    }
  }
  return {};
}

Aabb emptyAabb() { return Aabb{Eigen::Vector3d::Constant(kInf), Eigen::Vector3d::Constant(-kInf)}; }

}  // namespace

CsgNode CsgNode::sphere(const Eigen::Vector3d& center_m, double radius_m) {
  RMPB_CHECK(radius_m > 0.0 && center_m.allFinite() && std::isfinite(radius_m));
  CsgNode n;
  n.op = CsgOp::Sphere;
  n.center_m = center_m;
  n.radius_m = radius_m;
  return n;
}

CsgNode CsgNode::box(const Eigen::Vector3d& center_m, const Eigen::Vector3d& size_m) {
  RMPB_CHECK((size_m.array() > 0.0).all() && center_m.allFinite() && size_m.allFinite());
  CsgNode n;
  n.op = CsgOp::Box;
  n.center_m = center_m;
  n.size_m = size_m;
  return n;
}

CsgNode CsgNode::combine(CsgOp op, std::vector<CsgNode> children) {
  RMPB_CHECK(op == CsgOp::Union || op == CsgOp::Intersection || op == CsgOp::Difference);
  RMPB_CHECK(op == CsgOp::Union || !children.empty());
  CsgNode n;
  n.op = op;
  n.children = std::move(children);
  return n;
}

bool CsgNode::isUnionOfPrimitives() const {
  if (isPrimitive()) return true;
  if (op != CsgOp::Union) return false;
  for (const CsgNode& c : children)
    if (!c.isUnionOfPrimitives()) return false;
  return true;
}

bool CsgNode::contains(const Eigen::Vector3d& p) const {
  switch (op) {
    case CsgOp::Sphere:
      return (p - center_m).squaredNorm() <= radius_m * radius_m;
    case CsgOp::Box:
      return ((p - center_m).cwiseAbs().array() <= 0.5 * size_m.array()).all();
    case CsgOp::Union:
      for (const CsgNode& c : children)
        if (c.contains(p)) return true;
      return false;
    case CsgOp::Intersection:
      if (children.empty()) return false;
      for (const CsgNode& c : children)
        if (!c.contains(p)) return false;
      return true;
    case CsgOp::Difference:
      // Regularized difference: A minus the open interior of the rest, so the set stays closed.
      if (children.empty() || !children[0].contains(p)) return false;
      for (size_t i = 1; i < children.size(); ++i)
        if (interiorContains(children[i], p)) return false;
      return true;
  }
  return false;
}

double CsgNode::signedDistance(const Eigen::Vector3d& p) const {
  switch (op) {
    case CsgOp::Sphere:
      return (p - center_m).norm() - radius_m;
    case CsgOp::Box:
      return boxSdf(p, center_m, 0.5 * size_m);
    case CsgOp::Union: {
      double d = kInf;
      for (const CsgNode& c : children) d = std::min(d, c.signedDistance(p));
      return d;
    }
    case CsgOp::Intersection: {
      // max of the children: exact inside, a lower bound outside.
      if (children.empty()) return kInf;
      double d = -kInf;
      for (const CsgNode& c : children) d = std::max(d, c.signedDistance(p));
      return d;
    }
    case CsgOp::Difference: {
      // max(d0, -min(rest)): a bound with |bound| <= |true distance| and the right sign.
      if (children.empty()) return kInf;
      double rest = kInf;
      for (size_t i = 1; i < children.size(); ++i)
        rest = std::min(rest, children[i].signedDistance(p));
      return std::max(children[0].signedDistance(p), -rest);
    }
  }
  return kInf;
}

std::vector<std::pair<double, double>> CsgNode::rayIntervals(const Eigen::Vector3d& o,
                                                             const Eigen::Vector3d& d,
                                                             double t_max) const {
  // Clip only at the end: clipping before a difference would leave spurious boundary points.
  Intervals all = lineIntervals(*this, o, d);
  Intervals out;
  out.reserve(all.size());
  for (const Interval& iv : all) {
    const double lo = std::max(iv.first, 0.0), hi = std::min(iv.second, t_max);
    if (lo <= hi) out.emplace_back(lo, hi);
  }
  return out;
}

Aabb CsgNode::bounds() const {
  switch (op) {
    case CsgOp::Sphere:
      return Aabb{center_m.array() - radius_m, center_m.array() + radius_m};
    case CsgOp::Box:
      return Aabb{center_m - 0.5 * size_m, center_m + 0.5 * size_m};
    case CsgOp::Union: {
      Aabb b = emptyAabb();
      for (const CsgNode& c : children) {
        const Aabb cb = c.bounds();
        b.min = b.min.cwiseMin(cb.min);
        b.max = b.max.cwiseMax(cb.max);
      }
      return b;
    }
    case CsgOp::Intersection: {
      if (children.empty()) return emptyAabb();
      Aabb b = children[0].bounds();
      for (size_t i = 1; i < children.size(); ++i) {
        const Aabb cb = children[i].bounds();
        b.min = b.min.cwiseMax(cb.min);
        b.max = b.max.cwiseMin(cb.max);
      }
      if ((b.min.array() > b.max.array()).any()) return emptyAabb();
      return b;
    }
    case CsgOp::Difference:
      return children.empty() ? emptyAabb() : children[0].bounds();
  }
  return emptyAabb();
}

size_t CsgNode::primitiveCount() const {
  if (isPrimitive()) return 1;
  size_t n = 0;
  for (const CsgNode& c : children) n += c.primitiveCount();
  return n;
}

}  // namespace rmpbench

namespace rmpbench {

CsgNode CsgNode::withMotion(Motion m) const {
  CsgNode n = *this;
  n.motion = std::move(m);
  return n;
}

bool CsgNode::hasMotion() const {
  if (motion) return true;
  for (const CsgNode& c : children)
    if (c.hasMotion()) return true;
  return false;
}

}  // namespace rmpbench
