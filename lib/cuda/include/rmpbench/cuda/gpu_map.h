#pragma once
/// Voxel maps on the GPU: occupancy of the CSG world per voxel (exact, bitwise equal to
/// computeOccupancy for a point robot), exact signed EDT (equal to signedEdt), TSDF. No CUDA
/// headers here (PIMPL).
#include <cstdint>
#include <memory>
#include <vector>

#include "rmpbench/cuda/gpu.h"
#include "rmpbench/map/field_view.h"
#include "rmpbench/map/voxel_map.h"

namespace rmpbench {

class World;

/// Device time of each build stage, milliseconds (CUDA events).
struct GpuMapTimings {
  double occupancy_ms = 0, esdf_ms = 0, total_ms = 0;
};

/// A dense map living in device memory; enqueues its work on an injected stream.
class GpuMap {
 public:
  /// Work goes to `stream`, which must outlive the map.
  explicit GpuMap(GpuStream& stream);
  ~GpuMap();
  GpuMap(GpuMap&&) noexcept;
  GpuMap& operator=(GpuMap&&) noexcept;
  GpuMap(const GpuMap&) = delete;  ///< NOTE: owns device memory; copies would alias it
  GpuMap& operator=(const GpuMap&) = delete;

  /// Builds occupancy, ESDF and TSDF of `world` on the device (options validated as buildMap).
  /// A robot_radius_m > 0 computes the inflated occupancy on the host (computeOccupancy) and
  /// the EDT on the device. Blocks until done.
  void build(const World& world, const MapOptions& options, GpuMapTimings* timings = nullptr);
  /// Exact signed EDT (and TSDF) of a host occupancy grid, on the device. Blocks until done.
  void buildFromOccupancy(const GridSpec& grid, const std::vector<uint8_t>& occupied,
                          double tsdf_truncation_vox, GpuMapTimings* timings = nullptr);
  /// Uploads a map built on the host (its ESDF, TSDF and occupancy).
  void upload(const VoxelMap& map);
  /// Copies occupancy, ESDF and TSDF back into a host VoxelMap.
  VoxelMap download() const;
  /// Signed squared voxel distances of the last build (as signedEdtSquaredVox), for tests.
  std::vector<int32_t> downloadSquaredVox() const;

  const GridSpec& grid() const;
  /// View of the device ESDF (data is a device pointer: pass it to device code only).
  FieldView deviceEsdfView() const;
  /// View of the device TSDF (data is a device pointer; null if not built).
  FieldView deviceTsdfView() const;
  GpuStream& stream() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rmpbench
