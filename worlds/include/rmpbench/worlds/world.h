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
/// Keyed by the whole world: every query compares the structure's key (bounds, walls, the tree's
/// ops and child counts, every primitive parameter) with the world, and rebuilds on any
/// difference, so an edit after a query never gives stale answers. A copy shares the source's
/// structure (a copy edited later rebuilds on its next query).
class WorldAccelCache {
 public:
  WorldAccelCache();
  ~WorldAccelCache();
  WorldAccelCache(const WorldAccelCache&);
  WorldAccelCache& operator=(const WorldAccelCache&);
  /// Returns the structure for `w`, (re)building it under a mutex when `w` differs from it.
  const WorldAccel& get(const World& w) const;
  /// As get(), shared: the structure outlives later edits and rebuilds.
  std::shared_ptr<const WorldAccel> share(const World& w) const;
  /// Drops the structure (not thread-safe: call only while no query runs).
  void reset();

 private:
  mutable std::mutex mutex_;
  mutable std::atomic<const WorldAccel*> current_{nullptr};
  mutable std::shared_ptr<const WorldAccel> accel_;
  mutable std::shared_ptr<const WorldAccel> retired_;  ///< the previous one (see get())
};
}  // namespace detail

/// The queries of a world as it was when World::queries() was taken: the same answers as the
/// World's methods, without their per-call key check (O(size of the tree)), and unaffected by
/// later edits of the world (take a new one after editing). For hot loops over a world that
/// does not change (voxel maps, collision checkers, planners). Cheap to copy; thread-safe.
class WorldQueries {
 public:
  /// World::isOccupied.
  bool isOccupied(const Eigen::Vector3d& p) const;
  /// World::signedDistance.
  double signedDistance(const Eigen::Vector3d& p) const;
  /// World::raycast.
  std::optional<double> raycast(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir,
                                double max_length_m) const;
  /// World::segmentCollides.
  bool segmentCollides(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                       double robot_radius_m = 0.0) const;

 private:
  friend class World;
  explicit WorldQueries(std::shared_ptr<const detail::WorldAccel> accel);
  std::shared_ptr<const detail::WorldAccel> accel_;
};

class World {
 public:
  Aabb bounds;                    ///< arena, metres
  double wall_thickness_m = 0.0;  ///< 0 = no walls; else solid slabs on all six faces
  Eigen::Vector3d start_m = Eigen::Vector3d(1, 1, 1);
  Eigen::Vector3d goal_m = Eigen::Vector3d(9, 9, 9);
  CsgNode geometry;  ///< root (a Union, possibly empty)

  bool hasWalls() const { return wall_thickness_m > 0.0; }
  /// True if some primitive has a motion (docs/method.md §2.8). The queries below ignore
  /// motions (they answer for the written centres); atTime() gives the world at a time.
  bool isDynamic() const { return geometry.hasMotion(); }
  /// A static snapshot at time t_s: every moving primitive translated by its offset at t_s and
  /// its motion dropped; bounds, walls, start and goal unchanged. A static world gives a copy.
  World atTime(double t_s) const;
  /// The world without its moving primitives (unions keep their other children).
  World staticPart() const;
  /// Throws InputError unless every motion sits on a primitive reached from the root through
  /// unions only (what swept judging supports; world files are checked the same way).
  void validateMotions() const;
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
  /// robot (a union of primitives runs the device's per-primitive test of flat_world.h, other
  /// CSG the interval raycast); for a sphere robot, conservative sphere tracing on
  /// signedDistance (tolerance 1e-6 m).
  bool segmentCollides(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                       double robot_radius_m = 0.0) const;
  /// Interior free region: bounds shrunk by the walls.
  Aabb interior() const;
  /// A snapshot of the queries for hot loops (see WorldQueries).
  WorldQueries queries() const;
  /// Queries build an acceleration structure on first use; each query compares its key with
  /// the fields and rebuilds it after any edit (edits are never allowed concurrently with
  /// queries). This only frees it early.
  void invalidateQueryCache() { cache_.reset(); }

 private:
  detail::WorldAccelCache cache_;
};

}  // namespace rmpbench
