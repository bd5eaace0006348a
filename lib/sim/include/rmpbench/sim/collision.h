#pragma once
/// Collision judges for trajectories against the true world.
#include <Eigen/Core>
#include <memory>
#include <string>

#include "rmpbench/worlds/world.h"

namespace rmpbench {

/// Decides whether a robot sphere swept along a segment touches an obstacle. Thread-safe.
class CollisionChecker {
 public:
  virtual ~CollisionChecker() = default;
  /// True if the sphere of radius robot_radius_m swept from a to b touches an obstacle.
  virtual bool segmentCollides(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                               double robot_radius_m) const = 0;
  virtual std::string name() const = 0;  ///< recorded in trials.jsonl ("analytic", "fcl")
};

/// Exact CSG checker (World::segmentCollides of the world as it was at construction, as every
/// checker judges).
class AnalyticChecker final : public CollisionChecker {
 public:
  explicit AnalyticChecker(const World& world) : queries_(world.queries()) {}
  bool segmentCollides(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                       double robot_radius_m) const override;
  std::string name() const override { return "analytic"; }

 private:
  WorldQueries queries_;
};

/// The best checker for a world: FCL for unions of primitives when built with FCL, else analytic.
/// `kind` = "auto" | "analytic" | "fcl" (InputError if "fcl" cannot judge this world).
std::unique_ptr<CollisionChecker> makeCollisionChecker(const World& world, const std::string& kind);

}  // namespace rmpbench
