#pragma once
/// CSG geometry: spheres and axis-aligned boxes combined by union, intersection and difference.
#include <Eigen/Core>
#include <optional>
#include <vector>

#include "rmpbench/worlds/motion.h"

namespace rmpbench {

enum class CsgOp { Sphere, Box, Union, Intersection, Difference };

/// Axis-aligned bounding box [min, max] in world coordinates, metres.
struct Aabb {
  Eigen::Vector3d min = Eigen::Vector3d::Zero();
  Eigen::Vector3d max = Eigen::Vector3d::Zero();
  Eigen::Vector3d extent() const { return max - min; }
  bool contains(const Eigen::Vector3d& p) const {
    return (p.array() >= min.array()).all() && (p.array() <= max.array()).all();
  }
};

/// One CSG node. Leaves: Sphere (center_m, radius_m), Box (center_m, size_m = full side
/// lengths). Inner nodes: Union / Intersection of all children; Difference = first child minus
/// the union of the others.
struct CsgNode {
  CsgOp op = CsgOp::Union;
  Eigen::Vector3d center_m = Eigen::Vector3d::Zero();
  double radius_m = 0.0;
  Eigen::Vector3d size_m = Eigen::Vector3d::Zero();
  std::vector<CsgNode> children;
  /// Primitives only, optional: the primitive moves by motion->offset(t) (docs/method.md §2.8).
  /// Every static query (contains, signedDistance, ...) ignores it and answers for the written
  /// centre; World::atTime gives the snapshot at a time.
  std::optional<Motion> motion;

  static CsgNode sphere(const Eigen::Vector3d& center_m, double radius_m);
  static CsgNode box(const Eigen::Vector3d& center_m, const Eigen::Vector3d& size_m);
  static CsgNode combine(CsgOp op, std::vector<CsgNode> children);

  /// Returns this node (any type) with the given motion.
  CsgNode withMotion(Motion m) const;
  bool isPrimitive() const { return op == CsgOp::Sphere || op == CsgOp::Box; }
  /// True if the tree holds only unions and primitives (exact distance, FCL-checkable).
  bool isUnionOfPrimitives() const;
  /// Exact point-inside test (closed set: the surface counts as inside).
  bool contains(const Eigen::Vector3d& p) const;
  /// Signed distance, negative inside. Exact for primitives and unions of primitives;
  /// for intersection/difference a bound with |bound| <= |true distance| (safe for sphere tracing).
  double signedDistance(const Eigen::Vector3d& p) const;
  /// Sorted disjoint parameter intervals [t_in, t_out] where the line o + t·d (d unit) is inside,
  /// clipped to [0, t_max]. Exact for every node type (interval CSG).
  std::vector<std::pair<double, double>> rayIntervals(const Eigen::Vector3d& o,
                                                      const Eigen::Vector3d& d, double t_max) const;
  /// Axis-aligned bounds of the node (conservative for difference/intersection).
  Aabb bounds() const;
  /// True if this node or any node below it has a motion.
  bool hasMotion() const;
  /// Number of primitive leaves.
  size_t primitiveCount() const;
};

}  // namespace rmpbench
