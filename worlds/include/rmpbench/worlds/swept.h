#pragma once
/// Queries of a world with moving primitives over time (docs/method.md §2.8, §5.3): the robot
/// moves linearly from a at time t0 to b at time t1, every moving primitive by its Motion. The
/// step is split at the motions' breakpoints, so on each piece both move linearly, and the
/// robot's segment relative to the primitive is tested against the primitive at its written
/// centre: exact, however fast either moves (no sampling, no tunnelling).
#include <Eigen/Core>
#include <vector>

#include "rmpbench/worlds/flat_world.h"
#include "rmpbench/worlds/world.h"

namespace rmpbench {

class SweptQueries {
 public:
  /// InputError if a motion is not on a primitive reached from the root through unions
  /// (World::validateMotions). For a static world the queries are World::queries() itself.
  explicit SweptQueries(const World& world);
  bool isDynamic() const { return !moving_.empty(); }
  /// True if the robot sphere (radius robot_radius_m) moving linearly from a at t0_s to b at
  /// t1_s touches walls, a static obstacle, or a moving primitive at its position at each instant
  /// of [t0_s, t1_s]. t1_s <= t0_s: the segment a→b against the world frozen at t0_s. Static
  /// worlds: WorldQueries::segmentCollides(a, b, robot_radius_m), bit for bit. Moving
  /// primitives: exact for a point robot and spheres; a sphere robot against a box is sphere
  /// traced along the relative segment (tolerance 1e-6 m, as World::segmentCollides).
  /// Thread-safe; allocates only on the first calls of a thread (breakpoint scratch).
  bool segmentCollides(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double t0_s, double t1_s,
                       double robot_radius_m) const;
  /// World::signedDistance of the world at time t_s.
  double signedDistance(const Eigen::Vector3d& p, double t_s) const;

 private:
  struct Moving {
    CsgNode node;  ///< at its written centre, with its motion
    flat::FlatNode leaf;
  };
  bool movingHit(const Moving& m, const Eigen::Vector3d& a, const Eigen::Vector3d& b, double t0_s,
                 double t1_s, double rho) const;
  WorldQueries static_;  ///< walls and the static obstacles
  std::vector<Moving> moving_;
};

}  // namespace rmpbench
