#pragma once
/// Dense voxel grid geometry: voxel (i, j, k) is centred at origin_m + (i+½, j+½,
/// k+½)·voxel_size_m; linear index (i·ny + j)·nz + k (C order, so a NumPy array of shape (nx, ny,
/// nz)).
#include <Eigen/Core>
#include <cstddef>
#include <cstdint>

#include "rmpbench/worlds/csg.h"

namespace rmpbench {

struct GridSpec {
  Eigen::Vector3d origin_m = Eigen::Vector3d::Zero();  ///< min corner of voxel (0,0,0)
  double voxel_size_m = 0.2;
  int nx = 0, ny = 0, nz = 0;

  /// Grid covering `bounds` with ceil(extent / voxel) voxels per axis. InputError if voxel <= 0,
  /// non-finite, or the grid would exceed 2^31 voxels.
  static GridSpec covering(const Aabb& bounds, double voxel_size_m);
  size_t count() const { return static_cast<size_t>(nx) * ny * nz; }
  size_t index(int i, int j, int k) const { return (static_cast<size_t>(i) * ny + j) * nz + k; }
  Eigen::Vector3d center(int i, int j, int k) const {
    return origin_m + (Eigen::Vector3d(i, j, k).array() + 0.5).matrix() * voxel_size_m;
  }
};

}  // namespace rmpbench
