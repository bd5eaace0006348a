#include "rmpbench/map/grid.h"

#include <cmath>
#include <sstream>

#include "rmpbench/core/error.h"

namespace rmpbench {

GridSpec GridSpec::covering(const Aabb& bounds, double voxel_size_m) {
  if (!std::isfinite(voxel_size_m) || voxel_size_m <= 0.0) {
    std::ostringstream ss;
    ss << "voxel_size_m must be finite and > 0 (got " << voxel_size_m << ")";
    throw InputError(ss.str());
  }
  const Eigen::Vector3d extent = bounds.extent();
  if (!extent.allFinite() || (extent.array() < 0.0).any()) {
    throw InputError("voxel_size_m: cannot grid non-finite or inverted bounds");
  }
  GridSpec g;
  g.origin_m = bounds.min;
  g.voxel_size_m = voxel_size_m;
  double count = 1.0;
  int n[3];
  for (int a = 0; a < 3; ++a) {
    // The 1e-9 keeps 10.4 / 0.2 = 52.000000000000007 from becoming 53 voxels.
    const double cells = std::max(1.0, std::ceil(extent[a] / voxel_size_m - 1e-9));
    count *= cells;
    if (cells > 2147483647.0 || count > 2147483648.0) {
      std::ostringstream ss;
      ss << "voxel_size_m = " << voxel_size_m << " gives more than 2^31 voxels over the bounds";
      throw InputError(ss.str());
    }
    n[a] = static_cast<int>(cells);
  }
  g.nx = n[0];
  g.ny = n[1];
  g.nz = n[2];
  return g;
}

}  // namespace rmpbench
