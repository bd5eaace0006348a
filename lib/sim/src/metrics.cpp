#include "rmpbench/sim/metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Geometry>

#include "rmpbench/sim/collision.h"
#include "rmpbench/worlds/swept.h"
#include "rmpbench/worlds/world.h"

namespace rmpbench {

double smoothness(const std::vector<Eigen::Vector3d>& path) {
  double sum = 0;
  int count = 0;
  Eigen::Vector3d prev = Eigen::Vector3d::Zero();
  bool have_prev = false;
  for (size_t i = 1; i < path.size(); ++i) {
    const Eigen::Vector3d seg = path[i] - path[i - 1];
    if (seg.squaredNorm() == 0.0) continue;
    if (have_prev) {
      const double angle = std::atan2(prev.cross(seg).norm(), prev.dot(seg));
      sum += 1.0 - angle / M_PI;
      ++count;
    }
    prev = seg;
    have_prev = true;
  }
  return count == 0 ? 1.0 : sum / count;
}

double pathLength(const std::vector<Eigen::Vector3d>& path) {
  double len = 0;
  for (size_t i = 1; i < path.size(); ++i) len += (path[i] - path[i - 1]).norm();
  return len;
}

double minClearance(const World& world, const std::vector<Eigen::Vector3d>& path) {
  double best = std::numeric_limits<double>::infinity();
  const WorldQueries queries = world.queries();  // checked once, not per point
  for (const auto& p : path) best = std::min(best, queries.signedDistance(p));
  return best;
}

int firstCollidingSegment(const CollisionChecker& checker, const std::vector<Eigen::Vector3d>& path,
                          double robot_radius_m) {
  for (size_t i = 1; i < path.size(); ++i)
    if (checker.segmentCollides(path[i - 1], path[i], robot_radius_m))
      return static_cast<int>(i - 1);
  return -1;
}

int firstCollidingSegment(const CollisionChecker& checker, const std::vector<Eigen::Vector3d>& path,
                          double robot_radius_m, double dt_s) {
  for (size_t i = 1; i < path.size(); ++i)
    if (checker.segmentCollidesDuring(path[i - 1], path[i], static_cast<double>(i - 1) * dt_s,
                                      static_cast<double>(i) * dt_s, robot_radius_m))
      return static_cast<int>(i - 1);
  return -1;
}

double minClearance(const World& world, const std::vector<Eigen::Vector3d>& path, double dt_s) {
  if (!world.isDynamic()) return minClearance(world, path);
  const SweptQueries queries(world);
  double best = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < path.size(); ++i)
    best = std::min(best, queries.signedDistance(path[i], static_cast<double>(i) * dt_s));
  return best;
}

}  // namespace rmpbench
