#include "rmpbench/worlds/swept.h"

#include <algorithm>
#include <cmath>

namespace rmpbench {

namespace {

constexpr int kMaxTraceSteps = 100000;
constexpr double kTraceTolerance_m = 1e-6;

void collectMoving(const CsgNode& n, std::vector<CsgNode>& out) {
  if (n.isPrimitive()) {
    if (n.motion) out.push_back(n);
    return;
  }
  if (n.op == CsgOp::Union)
    for (const CsgNode& c : n.children) collectMoving(c, out);
}

/// Segment a→b of a sphere robot (radius rho > 0) against one box, by sphere tracing its exact
/// signed distance (conservative: a step never skips a contact).
bool traceBox(const CsgNode& box, const Eigen::Vector3d& a, const Eigen::Vector3d& b, double rho) {
  const Eigen::Vector3d ab = b - a;
  const double len = ab.norm();
  const Eigen::Vector3d dir = len > 0.0 ? Eigen::Vector3d(ab / len) : Eigen::Vector3d::Zero();
  double t = 0.0;
  for (int step = 0; step < kMaxTraceSteps; ++step) {
    const double clearance = box.signedDistance(a + t * dir) - rho;
    if (clearance < kTraceTolerance_m) return true;
    if (t >= len) return false;
    t = std::min(len, t + clearance);
  }
  return true;
}

}  // namespace

SweptQueries::SweptQueries(const World& world)
    : static_(world.isDynamic() ? world.staticPart().queries() : world.queries()) {
  if (!world.isDynamic()) return;
  world.validateMotions();
  std::vector<CsgNode> nodes;
  collectMoving(world.geometry, nodes);
  for (CsgNode& n : nodes) {
    Moving m;
    m.leaf = flat::flatLeaf(n, false);
    m.node = std::move(n);
    moving_.push_back(std::move(m));
  }
}

bool SweptQueries::movingHit(const Moving& m, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                             double t0_s, double t1_s, double rho) const {
  const Motion& motion = *m.node.motion;
  thread_local std::vector<double> times;
  times.clear();
  times.push_back(t0_s);
  if (t1_s > t0_s) {
    motion.breakpoints(t0_s, t1_s, times);
    times.push_back(t1_s);
  }
  const double span = t1_s - t0_s;
  // The robot's position at time t (linear over the step) relative to the primitive.
  auto relative = [&](double t) -> Eigen::Vector3d {
    const Eigen::Vector3d p = span > 0.0 ? Eigen::Vector3d(a + ((t - t0_s) / span) * (b - a)) : a;
    return p - motion.offset(t);
  };
  auto hit = [&](const Eigen::Vector3d& p, const Eigen::Vector3d& q) {
    if (rho > 0.0 && m.node.op == CsgOp::Box) return traceBox(m.node, p, q, rho);
    return flat::segmentHitsPrim(m.leaf, p.data(), q.data(), rho);
  };
  if (times.size() == 1) {
    const Eigen::Vector3d off = motion.offset(t0_s);
    return hit(a - off, b - off);
  }
  Eigen::Vector3d p = relative(times[0]);
  for (size_t i = 1; i < times.size(); ++i) {
    const Eigen::Vector3d q =
        i + 1 == times.size() ? Eigen::Vector3d(b - motion.offset(t1_s)) : relative(times[i]);
    if (hit(p, q)) return true;
    p = q;
  }
  return false;
}

bool SweptQueries::segmentCollides(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double t0_s,
                                   double t1_s, double robot_radius_m) const {
  if (static_.segmentCollides(a, b, robot_radius_m)) return true;
  const double rho = std::max(robot_radius_m, 0.0);
  for (const Moving& m : moving_)
    if (movingHit(m, a, b, t0_s, t1_s, rho)) return true;
  return false;
}

double SweptQueries::signedDistance(const Eigen::Vector3d& p, double t_s) const {
  double d = static_.signedDistance(p);
  for (const Moving& m : moving_)
    d = std::min(d, m.node.signedDistance(p - m.node.motion->offset(t_s)));
  return d;
}

}  // namespace rmpbench
