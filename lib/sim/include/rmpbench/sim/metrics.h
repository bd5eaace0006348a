#pragma once
/// Path metrics (docs/method.md §5).
#include <Eigen/Core>
#include <vector>

namespace rmpbench {

class World;

/// Mean over consecutive segment pairs of 1 − atan2(‖a×b‖, a·b)/π (1 = straight). Zero-length
/// segments are skipped; fewer than two segments gives 1.
double smoothness(const std::vector<Eigen::Vector3d>& path_m);
double pathLength(const std::vector<Eigen::Vector3d>& path_m);
/// Minimum World::signedDistance over the path's points (metres; negative = penetration).
double minClearance(const World& world, const std::vector<Eigen::Vector3d>& path_m);
/// Index of the first segment the checker judges colliding, or -1.
int firstCollidingSegment(const class CollisionChecker& checker,
                          const std::vector<Eigen::Vector3d>& path_m, double robot_radius_m);
/// As above with a time per state: state i at time i·dt_s, segment i judged over
/// [i·dt_s, (i+1)·dt_s] (CollisionChecker::segmentCollidesDuring; docs/method.md §5.3). For a
/// static world the same answer as the untimed overload.
int firstCollidingSegment(const class CollisionChecker& checker,
                          const std::vector<Eigen::Vector3d>& path_m, double robot_radius_m,
                          double dt_s);
/// Minimum signed distance over the path's points, state i against the world at time i·dt_s
/// (static worlds: minClearance(world, path_m)).
double minClearance(const World& world, const std::vector<Eigen::Vector3d>& path_m, double dt_s);

}  // namespace rmpbench
