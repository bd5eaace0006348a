#include "rmpbench/cuda/gpu_map.h"

#include <cmath>
#include <sstream>

#include "cuda_util.h"
#include "kernels.h"
#include "rmpbench/core/system.h"
#include "rmpbench/map/voxel_map.h"
#include "rmpbench/worlds/world.h"

namespace rmpbench {

using namespace cuda_detail;

struct GpuMap::Impl {
  GpuStream* stream = nullptr;
  GridSpec grid;
  float tsdf_trunc_m = 0.f;
  bool has_tsdf = false;
  DeviceBuffer<uint8_t> occ;
  DeviceBuffer<float> esdf, tsdf;
  DeviceBuffer<int32_t> sq_a, sq_b;
  DeviceBuffer<FlatNode> nodes;

  cudaStream_t s() const { return asStream(stream->handle()); }

  GridDesc desc() const {
    GridDesc d;
    for (int a = 0; a < 3; ++a) d.origin_m[a] = grid.origin_m[a];
    d.voxel_size_m = grid.voxel_size_m;
    d.nx = grid.nx;
    d.ny = grid.ny;
    d.nz = grid.nz;
    return d;
  }

  void allocate(const GridSpec& g, bool tsdf_on) {
    size_t free_b = 0, total_b = 0;
    CUDA_CHECK(cudaMemGetInfo(&free_b, &total_b));
    const size_t need = g.count() * (1 + 4 + 4 + 4 + (tsdf_on ? 4 : 0));
    if (need > free_b * 0.9) {
      std::ostringstream ss;
      ss << "GPU map: " << g.nx << "x" << g.ny << "x" << g.nz << " needs " << need / (1 << 20)
         << " MiB of device memory, " << free_b / (1 << 20) << " MiB free";
      throw ResourceError(ss.str());
    }
    grid = g;
    occ.resize(g.count());
    esdf.resize(g.count());
    sq_a.resize(g.count());
    sq_b.resize(g.count());
    tsdf.resize(tsdf_on ? g.count() : 0);
    has_tsdf = tsdf_on;
  }

  void edt(GpuMapTimings* t, CudaEvent* start_total) {
    CudaEvent e0, e1;
    e0.record(s());
    launchSignedEdt(occ.get(), desc(), sq_a.get(), sq_b.get(), esdf.get(),
                    has_tsdf ? tsdf.get() : nullptr, tsdf_trunc_m, nullptr, s());
    e1.record(s());
    e1.synchronize();
    if (t) {
      t->esdf_ms = e1.elapsedMsSince(e0);
      t->total_ms = start_total ? e1.elapsedMsSince(*start_total) : t->esdf_ms;
    }
  }
};

GpuMap::GpuMap(GpuStream& stream) : impl_(std::make_unique<Impl>()) { impl_->stream = &stream; }
GpuMap::~GpuMap() = default;
GpuMap::GpuMap(GpuMap&&) noexcept = default;
GpuMap& GpuMap::operator=(GpuMap&&) noexcept = default;

namespace {
void validate(const MapOptions& o) {
  if (!std::isfinite(o.robot_radius_m) || o.robot_radius_m < 0)
    throw InputError("robot_radius_m must be finite and >= 0");
  if (!std::isfinite(o.tsdf_truncation_vox) || o.tsdf_truncation_vox < 0)
    throw InputError("tsdf_truncation_vox must be finite and >= 0");
}
float truncation(const GridSpec& g, double vox) { return static_cast<float>(vox * g.voxel_size_m); }
}  // namespace

void GpuMap::build(const World& world, const MapOptions& options, GpuMapTimings* timings) {
  validate(options);
  const GridSpec g = GridSpec::covering(world.bounds, options.voxel_size_m);
  Impl& m = *impl_;
  m.allocate(g, options.build_tsdf);
  m.tsdf_trunc_m = truncation(g, options.tsdf_truncation_vox);
  CudaEvent e0, e1;
  if (options.robot_radius_m > 0) {
    std::vector<uint8_t> occ;
    const double t0 = monotonicSeconds();
    computeOccupancy(world, g, options.robot_radius_m, options.threads, occ);
    CUDA_CHECK(cudaMemcpyAsync(m.occ.get(), occ.data(), occ.size(), cudaMemcpyHostToDevice, m.s()));
    e0.record(m.s());
    if (timings) timings->occupancy_ms = (monotonicSeconds() - t0) * 1e3;
    m.edt(timings, nullptr);
    if (timings) timings->total_ms += timings->occupancy_ms;
    return;
  }
  const FlatWorld flat = flattenWorld(world);
  m.nodes.resize(flat.nodes.size());
  if (!flat.nodes.empty())
    CUDA_CHECK(cudaMemcpyAsync(m.nodes.get(), flat.nodes.data(),
                               flat.nodes.size() * sizeof(FlatNode), cudaMemcpyHostToDevice,
                               m.s()));
  e0.record(m.s());
  launchOccupancy(flat.view(m.nodes.get(), nullptr), m.desc(), m.occ.get(), m.s());
  e1.record(m.s());
  m.edt(timings, &e0);
  if (timings) timings->occupancy_ms = e1.elapsedMsSince(e0);
}

void GpuMap::buildFromOccupancy(const GridSpec& grid, const std::vector<uint8_t>& occupied,
                                double tsdf_truncation_vox, GpuMapTimings* timings) {
  RMPB_CHECK(occupied.size() == grid.count());
  Impl& m = *impl_;
  m.allocate(grid, true);
  m.tsdf_trunc_m = truncation(grid, tsdf_truncation_vox);
  CUDA_CHECK(cudaMemcpyAsync(m.occ.get(), occupied.data(), occupied.size(), cudaMemcpyHostToDevice,
                             m.s()));
  if (timings) timings->occupancy_ms = 0;
  m.edt(timings, nullptr);
}

void GpuMap::upload(const VoxelMap& map) {
  Impl& m = *impl_;
  m.allocate(map.grid, !map.tsdf_m.empty());
  m.tsdf_trunc_m = map.tsdf_truncation_m;
  RMPB_CHECK(map.esdf_m.size() == map.grid.count());
  CUDA_CHECK(cudaMemcpyAsync(m.esdf.get(), map.esdf_m.data(), m.esdf.bytes(),
                             cudaMemcpyHostToDevice, m.s()));
  if (map.occupied.size() == map.grid.count())
    CUDA_CHECK(cudaMemcpyAsync(m.occ.get(), map.occupied.data(), m.occ.bytes(),
                               cudaMemcpyHostToDevice, m.s()));
  if (m.has_tsdf)
    CUDA_CHECK(cudaMemcpyAsync(m.tsdf.get(), map.tsdf_m.data(), m.tsdf.bytes(),
                               cudaMemcpyHostToDevice, m.s()));
  // The scratch is not needed for an uploaded map.
  m.sq_a.resize(0);
  m.sq_b.resize(0);
  m.stream->synchronize();
}

VoxelMap GpuMap::download() const {
  const Impl& m = *impl_;
  VoxelMap out;
  out.grid = m.grid;
  out.occupied.resize(m.grid.count());
  out.esdf_m.resize(m.grid.count());
  CUDA_CHECK(cudaMemcpyAsync(out.occupied.data(), m.occ.get(), m.occ.bytes(),
                             cudaMemcpyDeviceToHost, m.s()));
  CUDA_CHECK(cudaMemcpyAsync(out.esdf_m.data(), m.esdf.get(), m.esdf.bytes(),
                             cudaMemcpyDeviceToHost, m.s()));
  if (m.has_tsdf) {
    out.tsdf_m.resize(m.grid.count());
    CUDA_CHECK(cudaMemcpyAsync(out.tsdf_m.data(), m.tsdf.get(), m.tsdf.bytes(),
                               cudaMemcpyDeviceToHost, m.s()));
  }
  out.tsdf_truncation_m = m.tsdf_trunc_m;
  m.stream->synchronize();
  return out;
}

std::vector<int32_t> GpuMap::downloadSquaredVox() const {
  const Impl& m = *impl_;
  RMPB_CHECK(m.sq_a.size() == m.grid.count());
  DeviceBuffer<int32_t> sq(m.grid.count());
  launchSignedEdt(m.occ.get(), m.desc(), m.sq_a.get(), m.sq_b.get(), m.esdf.get(), nullptr, 0.f,
                  sq.get(), m.s());
  std::vector<int32_t> out(m.grid.count());
  CUDA_CHECK(cudaMemcpyAsync(out.data(), sq.get(), sq.bytes(), cudaMemcpyDeviceToHost, m.s()));
  m.stream->synchronize();
  return out;
}

const GridSpec& GpuMap::grid() const { return impl_->grid; }

FieldView GpuMap::deviceEsdfView() const { return makeFieldView(impl_->grid, impl_->esdf.get()); }
FieldView GpuMap::deviceTsdfView() const {
  return makeFieldView(impl_->grid, impl_->has_tsdf ? impl_->tsdf.get() : nullptr);
}
GpuStream& GpuMap::stream() const { return *impl_->stream; }

}  // namespace rmpbench
