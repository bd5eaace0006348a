#pragma once
/// Analytic distance functions shared by the CHOMP tests (no map, no world).
#include <Eigen/Core>

#include "chomp/chomp_optimizer.h"

namespace rmpbench::chomp::test_support {

/// Signed distance to one sphere (smooth everywhere except its centre).
inline DistanceFn sphereDistance(const Eigen::Vector3d& center_m, double radius_m) {
  return [center_m, radius_m](const Eigen::Vector3d& p, Eigen::Vector3d* grad) {
    const Eigen::Vector3d r = p - center_m;
    const double norm = r.norm();
    if (grad) *grad = norm > 0 ? Eigen::Vector3d(r / norm) : Eigen::Vector3d::UnitX();
    return norm - radius_m;
  };
}

/// No obstacle within reach: 100 m everywhere, zero gradient.
inline DistanceFn emptyDistance() {
  return [](const Eigen::Vector3d&, Eigen::Vector3d* grad) {
    if (grad) grad->setZero();
    return 100.0;
  };
}

}  // namespace rmpbench::chomp::test_support
