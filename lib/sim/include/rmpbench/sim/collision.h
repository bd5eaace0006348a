#pragma once
/// Collision judges for trajectories against the true world.
#include <Eigen/Core>
#include <memory>
#include <string>

#include "rmpbench/worlds/swept.h"
#include "rmpbench/worlds/world.h"

namespace rmpbench {

/// Decides whether a robot sphere swept along a segment touches an obstacle. Thread-safe.
class CollisionChecker {
 public:
  virtual ~CollisionChecker() = default;
  /// True if the sphere of radius robot_radius_m swept from a to b touches an obstacle.
  /// In a world with moving obstacles: against the obstacles frozen at t = 0.
  virtual bool segmentCollides(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                               double robot_radius_m) const = 0;
  /// The robot moving linearly from a at time t0_s to b at time t1_s, against every moving
  /// obstacle at its position at each instant of the step (swept obstacle vs swept robot,
  /// docs/method.md §5.3). Static worlds: segmentCollides(a, b, robot_radius_m), bit for bit
  /// (the default, for checkers of static worlds).
  virtual bool segmentCollidesDuring(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                     double t0_s, double t1_s, double robot_radius_m) const {
    (void)t0_s;
    (void)t1_s;
    return segmentCollides(a, b, robot_radius_m);
  }
  virtual std::string name() const = 0;  ///< recorded in trials.jsonl ("analytic", "fcl")
};

/// Exact CSG checker (World::segmentCollides of the world as it was at construction, as every
/// checker judges); moving primitives by SweptQueries (exact relative-motion segments).
class AnalyticChecker final : public CollisionChecker {
 public:
  explicit AnalyticChecker(const World& world) : queries_(world) {}
  bool segmentCollides(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                       double robot_radius_m) const override;
  bool segmentCollidesDuring(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double t0_s,
                             double t1_s, double robot_radius_m) const override;
  std::string name() const override { return "analytic"; }

 private:
  SweptQueries queries_;
};

/// The best checker for a world: FCL for unions of primitives when built with FCL, else analytic.
/// `kind` = "auto" | "analytic" | "fcl" (InputError if "fcl" cannot judge this world).
std::unique_ptr<CollisionChecker> makeCollisionChecker(const World& world, const std::string& kind);

}  // namespace rmpbench
