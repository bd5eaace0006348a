#include "rmpbench/sim/collision.h"

#include "rmpbench/worlds/world.h"

namespace rmpbench {

bool AnalyticChecker::segmentCollides(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                      double robot_radius_m) const {
  return queries_.segmentCollides(a, b, 0.0, 0.0, robot_radius_m);
}

bool AnalyticChecker::segmentCollidesDuring(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                            double t0_s, double t1_s, double robot_radius_m) const {
  return queries_.segmentCollides(a, b, t0_s, t1_s, robot_radius_m);
}

}  // namespace rmpbench
