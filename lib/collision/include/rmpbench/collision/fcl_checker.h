#pragma once
/// Exact collision checking of a swept robot sphere against a union-of-primitives world with FCL
/// (continuous collision by conservative advancement). FCL types stay behind a PIMPL so users of
/// this header do not compile FCL.
#include <Eigen/Core>
#include <cstddef>
#include <memory>
#include <string>

#include "rmpbench/sim/collision.h"

namespace rmpbench {

class World;

/// FCL judge for worlds whose geometry is a union of spheres and boxes (InputError otherwise).
///
/// Model: one FCL object per primitive, plus six wall slabs, each reaching from `thickness`
/// inside `bounds` to well outside them (outside the bounds counts as occupied, with or without
/// walls). Objects live in a DynamicAABBTreeCollisionManager built once in the constructor.
/// segmentCollides() first rejects segments with an endpoint outside `bounds`, then queries the
/// tree with the swept sphere's AABB and runs fcl::continuousCollide
/// (CCDC_CONSERVATIVE_ADVANCEMENT, translation motion, libccd GJK solver with FCL's analytic
/// sphere–sphere and sphere–box distances) against each candidate until one hits.
///
/// Accuracy: for convex pairs under translation, conservative advancement never misses a contact
/// (the distance along the motion is convex, so its linear bound is safe). FCL 0.7 can skip a
/// contact when an advancement step lands exactly on it (zero closest-point normal); the robot's
/// motion bound therefore carries a slack of 1e-3 of its speed (fcl_checker.cpp says why), which
/// keeps the bound safe and closes that hole. It can report contact for a true clearance below
/// about kTimeTolerance * |b − a|, because FCL 0.7 stops advancing when the remaining time step
/// falls below a fixed 1e-4 (ContinuousCollisionRequest::toc_err is not used by the shape–shape
/// solver). A point robot (radius 0) is modelled as a sphere of kPointRobotRadius_m, i.e. 1 µm
/// conservative.
///
/// Moving primitives (docs/method.md §5.3) are kept out of the tree; segmentCollidesDuring()
/// splits the step at their motions' breakpoints and runs fcl::continuousCollide with both the
/// robot and the primitive translating over each piece (linear, as the analytic checker).
/// segmentCollides() of a dynamic world judges against the primitives frozen at t = 0.
///
/// Thread safety: the structure is immutable after construction and every query builds its own
/// query object, motions and results; FCL's tree query is a read-only traversal. Concurrent const
/// calls are safe.
class FclChecker final : public CollisionChecker {
 public:
  /// Radius of the sphere that stands in for a point robot (robot_radius_m below this).
  static constexpr double kPointRobotRadius_m = 1e-6;
  /// FCL's fixed conservative-advancement time tolerance (fraction of the segment).
  static constexpr double kTimeTolerance = 1e-4;

  /// Builds the FCL objects (keeps no reference to `world`); InputError if the geometry has
  /// intersection/difference nodes.
  explicit FclChecker(const World& world);
  ~FclChecker() override;
  FclChecker(const FclChecker&) = delete;  // NOTE: owns the FCL tree whose leaves point at objects.
  FclChecker& operator=(const FclChecker&) = delete;

  /// True if the sphere of radius robot_radius_m swept from a to b touches an obstacle or a wall,
  /// or an endpoint lies outside the world bounds.
  bool segmentCollides(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                       double robot_radius_m) const override;
  bool segmentCollidesDuring(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double t0_s,
                             double t1_s, double robot_radius_m) const override;
  std::string name() const override { return "fcl"; }
  /// Number of FCL objects of the static tree (static primitives + 6 wall slabs).
  std::size_t objectCount() const;

 private:
  /// The tree: walls, bounds and the static primitives.
  bool staticCollides(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                      double robot_radius_m) const;
  struct Impl;
  std::unique_ptr<const Impl> impl_;
};

}  // namespace rmpbench
