#pragma once
/// Voxel maps of a world: occupancy at voxel centres, exact signed ESDF and TSDF (metres).
#include <cstdint>
#include <vector>

#include "rmpbench/map/field_view.h"
#include "rmpbench/map/grid.h"
#include "rmpbench/worlds/world.h"

namespace rmpbench {

struct MapOptions {
  double voxel_size_m = 0.2;
  double robot_radius_m = 0.0;      ///< occupancy of the world inflated by this radius
  double tsdf_truncation_vox = 1.0; ///< TSDF = clamp(ESDF, ±truncation·voxel)
  int threads = 0;                  ///< 0 = all hardware threads
  bool build_tsdf = true;
};

struct MapTimings {
  double occupancy_s = 0, esdf_s = 0, tsdf_s = 0, total_s = 0;
};

struct VoxelMap {
  GridSpec grid;
  std::vector<uint8_t> occupied;  ///< 1 = voxel centre inside an obstacle (or wall)
  std::vector<float> esdf_m;      ///< signed: + free (distance to nearest occupied centre),
                                  ///< − occupied (−distance to nearest free centre)
  std::vector<float> tsdf_m;      ///< ESDF clamped to ±truncation (empty if not built)
  float tsdf_truncation_m = 0.f;

  double occupiedFraction() const;
  FieldView esdfView() const;
  FieldView tsdfView() const;
};

/// Builds occupancy, ESDF and (optionally) TSDF. Checks memory before allocating
/// (ResourceError if the grid does not fit), validates options (InputError naming the field).
VoxelMap buildMap(const World& world, const MapOptions& options, MapTimings* timings = nullptr);

/// Occupancy of voxel centres (exact CSG inside test, inflated by robot_radius_m), multi-threaded.
void computeOccupancy(const World& world, const GridSpec& grid, double robot_radius_m, int threads,
                      std::vector<uint8_t>& occupied);

/// Exact signed Euclidean distance transform (separable, Felzenszwalb–Huttenlocher), metres.
/// An all-free grid gets +inf... clamped to the grid diagonal; all-occupied gets −diagonal.
void signedEdt(const GridSpec& grid, const std::vector<uint8_t>& occupied, int threads,
               std::vector<float>& esdf_m);

/// Writes a NumPy .npy file (C order) of shape (nx, ny, nz); atomic.
void writeNpy(const std::string& path, const GridSpec& grid, const std::vector<float>& values);
void writeNpy(const std::string& path, const GridSpec& grid, const std::vector<uint8_t>& values);

}  // namespace rmpbench
