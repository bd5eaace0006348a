#include "rmpbench/sim/collision.h"

#include "rmpbench/worlds/world.h"

namespace rmpbench {

bool AnalyticChecker::segmentCollides(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                      double robot_radius_m) const {
  return queries_.segmentCollides(a, b, robot_radius_m);
}

}  // namespace rmpbench
