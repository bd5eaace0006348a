#pragma once
/// A world: CSG geometry plus optional walls inside the bounds, and a start and goal.
#include <Eigen/Core>
#include <atomic>
#include <memory>
#include <mutex>
#include <optional>

#include "rmpbench/worlds/csg.h"

namespace rmpbench {

class World;

namespace detail {
struct WorldAccel;
/// Lazily built query acceleration (a BVH over the leaves of the root union), thread-safe.
/// NOTE: copies and moves start empty, so an edited copy never sees a stale structure.
class WorldAccelCache {
 public:
  WorldAccelCache();
  ~WorldAccelCache();
  WorldAccelCache(const WorldAccelCache&);
  WorldAccelCache& operator=(const WorldAccelCache&);
  /// Returns the structure for `w`, building it on first use (under a mutex).
  const WorldAccel& get(const World& w) const;
  /// Drops the structure (not thread-safe: call only while no query runs).
  void reset();

 private:
  mutable std::mutex mutex_;
  mutable std::atomic<bool> ready_{false};
  mutable std::unique_ptr<WorldAccel> accel_;
};
}  // namespace detail

class World {
 public:
  Aabb bounds;                    ///< arena, metres
  double wall_thickness_m = 0.0;  ///< 0 = no walls; else solid slabs on all six faces
  Eigen::Vector3d start_m = Eigen::Vector3d(1, 1, 1);
  Eigen::Vector3d goal_m = Eigen::Vector3d(9, 9, 9);
  CsgNode geometry;  ///< root (a Union, possibly empty)

  bool hasWalls() const { return wall_thickness_m > 0.0; }
  /// Exact inside test of walls ∪ geometry (surface counts as inside). Outside `bounds` = inside.
  bool isOccupied(const Eigen::Vector3d& p) const;
  /// Signed distance to walls ∪ geometry, negative inside; exact when geometry is a union of
  /// primitives, otherwise a bound (see CsgNode::signedDistance).
  double signedDistance(const Eigen::Vector3d& p) const;
  /// Distance along unit `dir` from `origin` to the first occupied point within max_length_m
  /// (0 if origin is occupied); nullopt if none. Exact (interval CSG, walls included).
  std::optional<double> raycast(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir,
                                double max_length_m) const;
  /// True if the segment a→b touches the obstacles inflated by robot_radius_m. Exact for a point
  /// robot; for a sphere robot, conservative sphere tracing on signedDistance (tolerance 1e-6 m).
  bool segmentCollides(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                       double robot_radius_m = 0.0) const;
  /// Interior free region: bounds shrunk by the walls.
  Aabb interior() const;
  /// Queries build an acceleration structure on first use; call this after editing the fields
  /// of a world that was already queried (editing is never allowed concurrently with queries).
  void invalidateQueryCache() { cache_.reset(); }

 private:
  detail::WorldAccelCache cache_;
};

}  // namespace rmpbench
