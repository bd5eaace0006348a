#pragma once
/// Dense voxel grid geometry: voxel (i, j, k) is centred at origin_m + (i+½, j+½,
/// k+½)·voxel_size_m; linear index (i·ny + j)·nz + k (C order, so a NumPy array of shape (nx, ny,
/// nz)).
#include <Eigen/Core>
#include <cstddef>
#include <cstdint>

#include "rmpbench/worlds/csg.h"

namespace rmpbench {

/// Geometry of a dense, axis-aligned grid of cubic voxels.
struct GridSpec {
  Eigen::Vector3d origin_m = Eigen::Vector3d::Zero();  ///< min corner of voxel (0,0,0)
  double voxel_size_m = 0.2;                           ///< voxel edge length
  int nx = 0, ny = 0, nz = 0;                          ///< voxels per axis

  /// Grid covering `bounds` with ceil(extent / voxel − 1e-9) voxels per axis (at least 1).
  /// InputError naming voxel_size_m if voxel <= 0, non-finite, or the grid exceeds 2^31 voxels.
  static GridSpec covering(const Aabb& bounds, double voxel_size_m);
  /// Number of voxels, nx·ny·nz.
  size_t count() const { return static_cast<size_t>(nx) * ny * nz; }
  /// Linear C-order index of voxel (i, j, k).
  size_t index(int i, int j, int k) const { return (static_cast<size_t>(i) * ny + j) * nz + k; }
  /// Centre of voxel (i, j, k), metres.
  Eigen::Vector3d center(int i, int j, int k) const {
    return origin_m + (Eigen::Vector3d(i, j, k).array() + 0.5).matrix() * voxel_size_m;
  }
};

}  // namespace rmpbench
