#pragma once
/// Voxel maps of a world: occupancy at voxel centres, exact signed ESDF and TSDF (metres).
#include <atomic>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "rmpbench/core/declare.h"
#include "rmpbench/map/field_view.h"
#include "rmpbench/map/grid.h"
#include "rmpbench/worlds/world.h"

namespace rmpbench {

/// How to build a map; buildMap validates every field (InputError naming it).
struct MapOptions {
  double voxel_size_m = 0.2;         ///< edge length of a cubic voxel, > 0
  double robot_radius_m = 0.0;       ///< occupancy of the world inflated by this radius, >= 0
  double tsdf_truncation_vox = 1.0;  ///< TSDF = clamp(ESDF, ±truncation·voxel), >= 0
  int threads = 0;                   ///< 0 = all hardware threads
  bool build_tsdf = true;            ///< false leaves VoxelMap::tsdf_m empty
  /// Set (e.g. by a run's stop request): buildMap stops within an i-plane or an obstacle of the
  /// occupancy or a plane of the EDT (nearly all of a build's time) and throws MapCancelled.
  /// Null = never. Not a map parameter.
  const std::atomic<bool>* cancel = nullptr;
};

/// buildMap stopped by MapOptions::cancel: no map.
class MapCancelled : public std::runtime_error {
 public:
  MapCancelled() : std::runtime_error("map build cancelled") {}
};

/// The declaration of the map options an experiment sets (its "map" block; the robot radius
/// comes from the simulation settings, threads and the TSDF switch from the command).
template <class V>
void visitParams(V& v, MapOptions& o) {
  v.field("voxel_size", o.voxel_size_m, Range::above(0), "m", "edge length of a cubic voxel");
  v.field("tsdf_truncation_vox", o.tsdf_truncation_vox, Range::above(0), "vox",
          "TSDF = clamp(ESDF, ±truncation·voxel)");
}

/// Wall time of each build stage, seconds (monotonic clock).
struct MapTimings {
  double occupancy_s = 0, esdf_s = 0, tsdf_s = 0, total_s = 0;
};

/// Magnitude that signedEdtSquaredVox stores where no site of the other class exists anywhere.
constexpr int32_t kEdtNoSite = 1 << 30;

/// A dense map over a GridSpec: occupancy, signed ESDF and TSDF, all C order.
struct VoxelMap {
  GridSpec grid;
  std::vector<uint8_t> occupied;  ///< 1 = voxel centre inside an obstacle (or wall)
  std::vector<float> esdf_m;      ///< signed: + free (distance to nearest occupied centre),
                                  ///< − occupied (−distance to nearest free centre)
  std::vector<float> tsdf_m;      ///< ESDF clamped to ±truncation (empty if not built)
  float tsdf_truncation_m = 0.f;

  /// Fraction of all voxels that are occupied (walls included).
  double occupiedFraction() const;
  /// Fraction of the voxels whose centre lies in `region` (e.g. World::interior()) that are
  /// occupied; 0 if no centre lies in it.
  double occupiedFraction(const Aabb& region) const;
  FieldView esdfView() const;  ///< View of esdf_m (origin, voxel size, inverse voxel size filled).
  FieldView tsdfView() const;  ///< View of tsdf_m (data is null if the TSDF was not built).
};

/// A FieldView of `data` (nx·ny·nz floats, host or device memory) laid out as `grid`.
FieldView makeFieldView(const GridSpec& grid, const float* data);

/// Builds occupancy, ESDF and (optionally) TSDF. Checks memory before allocating
/// (ResourceError if the grid does not fit), validates options (InputError naming the field);
/// MapCancelled once options.cancel is set (checked per occupancy i-plane and obstacle, per EDT
/// plane and between the stages).
VoxelMap buildMap(const World& world, const MapOptions& options, MapTimings* timings = nullptr);
/// Host bytes a voxel of a map as a run builds it: occupancy (1), signed ESDF (4), TSDF (4).
constexpr double kMapBytesPerVoxel = 1 + 4 + 4;
/// The one memory estimate of the map of `world` at options.voxel_size_m (bytes, capped at
/// 1.8e19): kMapBytesPerVoxel per voxel of GridSpec::covering's grid. It counts the TSDF whether
/// or not options.build_tsdf builds one, so `rmpbench map` (which builds it only for --tsdf-npy)
/// and `rmpbench run` give one figure for one world and voxel size (docs/formats.md, map).
double mapMemoryBytes(const World& world, const MapOptions& options);
/// ResourceError if mapMemoryBytes(world, options) would not fit in the memory available now
/// (what buildMap checks first; the runner checks it before the first trial).
void checkMapFits(const World& world, const MapOptions& options);

/// Occupancy of voxel centres (exact CSG inside test, inflated by robot_radius_m), multi-threaded:
/// World::isOccupied (or signedDistance <= robot_radius_m) at every centre, bit for bit, computed
/// by rasterizing each obstacle over its own bounding box. `cancel` (may be null) is read per
/// i-plane of the walls and the inflation and per obstacle: once set, the raster stops soon and
/// `occupied` is unspecified (the caller, e.g. buildMap, checks the flag).
void computeOccupancy(const World& world, const GridSpec& grid, double robot_radius_m, int threads,
                      std::vector<uint8_t>& occupied, const std::atomic<bool>* cancel = nullptr);
/// The same occupancy by the per-voxel World queries (the reference computeOccupancy is tested
/// against; slow: every centre asks the world).
void computeOccupancyReference(const World& world, const GridSpec& grid, double robot_radius_m,
                               int threads, std::vector<uint8_t>& occupied);

/// Exact signed Euclidean distance transform (separable, Felzenszwalb–Huttenlocher), metres,
/// between voxel centres. With no occupied voxel at all every value is +diagonal (the grid's
/// diagonal length, nx·ny·nz box, metres: larger than any real distance); with no free voxel
/// every value is −diagonal. Deterministic: identical for any thread count.
/// `cancel` (may be null) is read per plane: once set, the transform stops soon and esdf_m is
/// unspecified (the caller, e.g. buildMap, checks the flag).
void signedEdt(const GridSpec& grid, const std::vector<uint8_t>& occupied, int threads,
               std::vector<float>& esdf_m, const std::atomic<bool>* cancel = nullptr);
/// The same transform in exact integers: +d² (free) / −d² (occupied), squared voxel units;
/// ±kEdtNoSite where the other class is absent from the grid. InputError if nx²+ny²+nz² >= 2^30.
void signedEdtSquaredVox(int nx, int ny, int nz, const std::vector<uint8_t>& occupied, int threads,
                         std::vector<int32_t>& sq_vox);

namespace detail {
/// Tests only: run the EDT's column scans on the portable path even where AVX2 is available (the
/// results are the same integers; this lets the tests prove it). Not thread-safe with a running
/// transform.
void setEdtPortableScan(bool on);
}  // namespace detail

/// Writes a NumPy .npy v1.0 file (C order, '<f4' or '|u1') of shape (nx, ny, nz); atomic.
void writeNpy(const std::string& path, const GridSpec& grid, const std::vector<float>& values);
void writeNpy(const std::string& path, const GridSpec& grid, const std::vector<uint8_t>& values);

/// A .npy array as read: dtype ('<f4' or '|u1', what writeNpy writes), C-order shape, raw bytes.
struct NpyArray {
  std::string descr;
  std::vector<size_t> shape;
  std::string data;  ///< exactly product(shape) * item size bytes, little-endian
};
/// Parses the bytes of a .npy file (format versions 1.0, 2.0, 3.0; docs/formats.md). A bad magic,
/// header, dtype, Fortran order, shape or a data size that does not match is an InputError
/// "SOURCE: .npy ...: message".
NpyArray parseNpy(const std::string& bytes, const std::string& source);
/// Reads and parses a .npy file (a regular file; InputError naming it otherwise).
NpyArray readNpy(const std::string& path);

}  // namespace rmpbench
