#pragma once
/// A non-owning view of a dense float distance field (ESDF or TSDF, metres), usable from host and
/// device code. Same layout as GridSpec.
#include <cmath>

#include "rmpbench/core/hd.h"

namespace rmpbench {

/// Plain data (copyable to a kernel by value); does not own `data`.
struct FieldView {
  const float* data = nullptr;    ///< nx·ny·nz values, C order
  int nx = 0, ny = 0, nz = 0;     ///< voxels per axis
  float origin_m[3] = {0, 0, 0};  ///< min corner of voxel (0,0,0)
  float voxel_size_m = 0.2f;      ///< voxel edge length
  float inv_voxel_size = 5.0f;    ///< 1 / voxel_size_m

  /// True if p lies in the grid's box (half-open: the max faces are outside).
  RMPB_HD bool insideGrid(float x, float y, float z) const {
    const float gx = (x - origin_m[0]) * inv_voxel_size;
    const float gy = (y - origin_m[1]) * inv_voxel_size;
    const float gz = (z - origin_m[2]) * inv_voxel_size;
    return gx >= 0.f && gy >= 0.f && gz >= 0.f && gx < nx && gy < ny && gz < nz;
  }
  /// Value of voxel (i, j, k); indices must be in range.
  RMPB_HD float at(int i, int j, int k) const {
    return data[(static_cast<long long>(i) * ny + j) * nz + k];
  }
  /// Value of the voxel containing p. Caller ensures insideGrid(p).
  RMPB_HD float nearest(float x, float y, float z) const {
    const int i = static_cast<int>((x - origin_m[0]) * inv_voxel_size);
    const int j = static_cast<int>((y - origin_m[1]) * inv_voxel_size);
    const int k = static_cast<int>((z - origin_m[2]) * inv_voxel_size);
    return at(clampi(i, nx), clampi(j, ny), clampi(k, nz));
  }
  /// Trilinear interpolation between voxel centres (clamped at the border).
  RMPB_HD float trilinear(float x, float y, float z) const {
    const float gx = (x - origin_m[0]) * inv_voxel_size - 0.5f;
    const float gy = (y - origin_m[1]) * inv_voxel_size - 0.5f;
    const float gz = (z - origin_m[2]) * inv_voxel_size - 0.5f;
    const float fx = floorf(gx), fy = floorf(gy), fz = floorf(gz);
    const float tx = gx - fx, ty = gy - fy, tz = gz - fz;
    const int i0 = clampi(static_cast<int>(fx), nx), i1 = clampi(static_cast<int>(fx) + 1, nx);
    const int j0 = clampi(static_cast<int>(fy), ny), j1 = clampi(static_cast<int>(fy) + 1, ny);
    const int k0 = clampi(static_cast<int>(fz), nz), k1 = clampi(static_cast<int>(fz) + 1, nz);
    const float c00 = at(i0, j0, k0) * (1 - tx) + at(i1, j0, k0) * tx;
    const float c10 = at(i0, j1, k0) * (1 - tx) + at(i1, j1, k0) * tx;
    const float c01 = at(i0, j0, k1) * (1 - tx) + at(i1, j0, k1) * tx;
    const float c11 = at(i0, j1, k1) * (1 - tx) + at(i1, j1, k1) * tx;
    const float c0 = c00 * (1 - ty) + c10 * ty, c1 = c01 * (1 - ty) + c11 * ty;
    return c0 * (1 - tz) + c1 * tz;
  }
  /// Grid coordinates (voxel units, voxel (i,j,k) spans [i, i+1)) of a point in metres.
  RMPB_HD void toGrid(float x, float y, float z, float g[3]) const {
    g[0] = (x - origin_m[0]) * inv_voxel_size;
    g[1] = (y - origin_m[1]) * inv_voxel_size;
    g[2] = (z - origin_m[2]) * inv_voxel_size;
  }
  /// insideGrid for grid coordinates.
  RMPB_HD bool insideGridG(float gx, float gy, float gz) const {
    return gx >= 0.f && gy >= 0.f && gz >= 0.f && gx < nx && gy < ny && gz < nz;
  }
  /// Value of the voxel containing grid point g; caller ensures insideGridG(g) (no clamping).
  RMPB_HD float nearestG(float gx, float gy, float gz) const {
    return at(static_cast<int>(gx), static_cast<int>(gy), static_cast<int>(gz));
  }
  /// Trilinear value at grid point g (clamped at the border).
  RMPB_HD float trilinearG(float gx, float gy, float gz) const {
    return trilinear(origin_m[0] + gx * voxel_size_m, origin_m[1] + gy * voxel_size_m,
                     origin_m[2] + gz * voxel_size_m);
  }
  /// Central-difference gradient of the trilinear field (metres per metre), step = one voxel.
  RMPB_HD void gradient(float x, float y, float z, float g[3]) const {
    const float h = voxel_size_m;
    g[0] = (trilinear(x + h, y, z) - trilinear(x - h, y, z)) / (2 * h);
    g[1] = (trilinear(x, y + h, z) - trilinear(x, y - h, z)) / (2 * h);
    g[2] = (trilinear(x, y, z + h) - trilinear(x, y, z - h)) / (2 * h);
  }

 private:
  RMPB_HD static int clampi(int v, int n) { return v < 0 ? 0 : (v >= n ? n - 1 : v); }
};

}  // namespace rmpbench
