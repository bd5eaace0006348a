#include "rmpbench/map/voxel_map.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>

#include "cancel.h"
#include "rmpbench/core/error.h"
#include "rmpbench/core/system.h"

namespace rmpbench {
namespace {

void requireFinite(double v, const char* field, bool allow_zero_or_more) {
  const bool ok = std::isfinite(v) && (allow_zero_or_more ? v >= 0.0 : v > 0.0);
  if (!ok) {
    std::ostringstream ss;
    ss << field << " must be finite and " << (allow_zero_or_more ? ">= 0" : "> 0") << " (got " << v
       << ")";
    throw InputError(ss.str());
  }
}

}  // namespace

FieldView makeFieldView(const GridSpec& grid, const float* data) {
  FieldView v;
  v.data = data;
  v.nx = grid.nx;
  v.ny = grid.ny;
  v.nz = grid.nz;
  for (int a = 0; a < 3; ++a) v.origin_m[a] = static_cast<float>(grid.origin_m[a]);
  v.voxel_size_m = static_cast<float>(grid.voxel_size_m);
  v.inv_voxel_size = static_cast<float>(1.0 / grid.voxel_size_m);
  return v;
}

double VoxelMap::occupiedFraction() const {
  if (occupied.empty()) return 0.0;
  size_t n = 0;
  for (uint8_t o : occupied) n += o;
  return static_cast<double>(n) / static_cast<double>(occupied.size());
}

double VoxelMap::occupiedFraction(const Aabb& region) const {
  size_t inside = 0, occ = 0;
  for (int i = 0; i < grid.nx; ++i)
    for (int j = 0; j < grid.ny; ++j)
      for (int k = 0; k < grid.nz; ++k) {
        if (!region.contains(grid.center(i, j, k))) continue;
        ++inside;
        occ += occupied[grid.index(i, j, k)];
      }
  return inside == 0 ? 0.0 : static_cast<double>(occ) / static_cast<double>(inside);
}

FieldView VoxelMap::esdfView() const {
  return makeFieldView(grid, esdf_m.empty() ? nullptr : esdf_m.data());
}

FieldView VoxelMap::tsdfView() const {
  return makeFieldView(grid, tsdf_m.empty() ? nullptr : tsdf_m.data());
}

namespace {

/// Voxels along each axis of the map of `world` at `voxel_size_m`, as GridSpec::covering counts
/// them, in doubles (an absurd voxel size gives counts beyond any integer type).
std::array<double, 3> voxelsPerAxis(const World& world, double voxel_size_m) {
  std::array<double, 3> n;
  for (int a = 0; a < 3; ++a)
    n[a] = std::max(1.0, std::ceil(world.bounds.extent()[a] / voxel_size_m - 1e-9));
  return n;
}

}  // namespace

double mapMemoryBytes(const World& world, const MapOptions& options) {
  const std::array<double, 3> n = voxelsPerAxis(world, options.voxel_size_m);
  // occupancy (1) + ESDF (4; the EDT parks its int32 squared distances in it) + TSDF (4) bytes a
  // voxel; the EDT's per-thread plane buffers are small beside them.
  return std::min(n[0] * n[1] * n[2] * kMapBytesPerVoxel, 1.8e19);
}

void checkMapFits(const World& world, const MapOptions& options) {
  requireFinite(options.voxel_size_m, "voxel_size_m", false);
  // Memory check before GridSpec::covering, so that an absurd voxel size is reported as the
  // resource problem it is (covering would refuse > 2^31 voxels as an InputError).
  const std::array<double, 3> n = voxelsPerAxis(world, options.voxel_size_m);
  std::ostringstream what;
  what << "map of " << n[0] << "x" << n[1] << "x" << n[2] << " voxels at " << options.voxel_size_m
       << " m";
  checkAllocation(static_cast<uint64_t>(mapMemoryBytes(world, options)), what.str());
}

VoxelMap buildMap(const World& world, const MapOptions& options, MapTimings* timings) {
  const double t0 = monotonicSeconds();
  requireFinite(options.voxel_size_m, "voxel_size_m", false);
  requireFinite(options.robot_radius_m, "robot_radius_m", true);
  requireFinite(options.tsdf_truncation_vox, "tsdf_truncation_vox", true);
  if (options.threads < 0) throw InputError("threads must be >= 0 (0 = all hardware threads)");

  checkMapFits(world, options);

  VoxelMap map;
  map.grid = GridSpec::covering(world.bounds, options.voxel_size_m);
  MapTimings t;
  double s = monotonicSeconds();
  computeOccupancy(world, map.grid, options.robot_radius_m, options.threads, map.occupied,
                   options.cancel);
  t.occupancy_s = monotonicSeconds() - s;

  const auto cancelled = [&options] { return detail::cancelRequested(options.cancel); };
  if (cancelled()) throw MapCancelled();
  s = monotonicSeconds();
  signedEdt(map.grid, map.occupied, options.threads, map.esdf_m, options.cancel);
  t.esdf_s = monotonicSeconds() - s;
  if (cancelled()) throw MapCancelled();

  map.tsdf_truncation_m = static_cast<float>(options.tsdf_truncation_vox * options.voxel_size_m);
  if (options.build_tsdf) {
    s = monotonicSeconds();
    const float tau = map.tsdf_truncation_m;
    map.tsdf_m.resize(map.esdf_m.size());
    std::transform(map.esdf_m.begin(), map.esdf_m.end(), map.tsdf_m.begin(),
                   [tau](float d) { return std::clamp(d, -tau, tau); });
    t.tsdf_s = monotonicSeconds() - s;
  }
  t.total_s = monotonicSeconds() - t0;
  if (timings) *timings = t;
  return map;
}

}  // namespace rmpbench
