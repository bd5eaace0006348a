// GpuLidar: device buffers and launches of the LiDAR kernels (lidar_kernels.cu).
#include "rmpbench/cuda/gpu_lidar.h"

#include <algorithm>
#include <string>

#include "cuda_util.h"
#include "kernels.h"
#include "lidar_kernels.h"

namespace rmpbench {

using namespace cuda_detail;

struct GpuLidar::Impl {
  const LidarModel* model = nullptr;
  lidar::BeamSetup setup;
  GpuStream* stream = nullptr;
  int beams = 0, max_pairs = 0;
  DeviceBuffer<double> dirs;
  DeviceBuffer<flat::FlatNode> nodes, prims;
  flat::FlatWorldView view;
  DeviceBuffer<float> ranges;
  DeviceBuffer<double> partials, out;
  PinnedBuffer<double> out_host;
  PinnedBuffer<float> staging;  // a range image the caller may fill (pinned: fast upload)
  DeviceBuffer<Vec3f> pair_dirs;
  DeviceBuffer<float> pair_dist;

  cudaStream_t s() const { return asStream(stream->handle()); }

  RmpSum finish(int blocks) {
    launchLidarFinalSum(partials.get(), blocks, out.get(), s());
    CUDA_CHECK(cudaMemcpyAsync(out_host.get(), out.get(), kSumWidth * sizeof(double),
                               cudaMemcpyDeviceToHost, s()));
    stream->synchronize();
    RmpSum r;
    for (int k = 0; k < 6; ++k) r.A[k] = out_host.get()[k];
    for (int k = 0; k < 3; ++k) r.Af[k] = out_host.get()[6 + k];
    return r;
  }
};

GpuLidar::GpuLidar(const LidarModel& model, const flat::FlatWorld& world, uint64_t seed,
                   GpuStream& stream, int max_pairs)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.model = &model;
  m.setup = model.beamSetup(seed);
  m.stream = &stream;
  m.beams = model.beams();
  m.max_pairs = max_pairs > 0 ? max_pairs : m.beams;
  m.dirs.resize(model.directions().size());
  CUDA_CHECK(cudaMemcpy(m.dirs.get(), model.directions().data(),
                        model.directions().size() * sizeof(double), cudaMemcpyHostToDevice));
  m.ranges.resize(m.beams);
  m.partials.resize(static_cast<size_t>(lidarBlocks(std::max(m.beams, m.max_pairs))) * kSumWidth);
  m.out.resize(kSumWidth);
  m.out_host.allocate(kSumWidth, false);
  m.staging.allocate(m.beams, false);
  m.pair_dirs.resize(m.max_pairs);
  m.pair_dist.resize(m.max_pairs);
  setWorld(world);
}

GpuLidar::~GpuLidar() = default;

void GpuLidar::setWorld(const flat::FlatWorld& world) {
  checkRaycastable(world);
  Impl& m = *impl_;
  if (m.nodes.size() < world.nodes.size()) m.nodes.resize(world.nodes.size());
  if (m.prims.size() < world.prims.size()) m.prims.resize(world.prims.size());
  if (!world.nodes.empty())
    CUDA_CHECK(cudaMemcpy(m.nodes.get(), world.nodes.data(),
                          world.nodes.size() * sizeof(flat::FlatNode), cudaMemcpyHostToDevice));
  if (!world.prims.empty())
    CUDA_CHECK(cudaMemcpy(m.prims.get(), world.prims.data(),
                          world.prims.size() * sizeof(flat::FlatNode), cudaMemcpyHostToDevice));
  m.view = world.view(world.nodes.empty() ? nullptr : m.nodes.get(),
                      world.prims.empty() ? nullptr : m.prims.get());
}

void GpuLidar::scan(double, const double x_m[3], const double v_mps[3], uint64_t scan,
                    float* ranges) {
  Impl& m = *impl_;
  LidarState st;
  for (int k = 0; k < 3; ++k) {
    st.x[k] = x_m[k];
    st.v[k] = v_mps[k];
  }
  launchLidarScan(m.setup, m.view, m.dirs.get(), st, scan, m.beams, m.ranges.get(), m.s());
  CUDA_CHECK(cudaMemcpyAsync(ranges, m.ranges.get(), m.beams * sizeof(float),
                             cudaMemcpyDeviceToHost, m.s()));
  m.stream->synchronize();
}

RmpSum GpuLidar::scanAndEvaluate(const double x_m[3], const double v_mps[3], uint64_t scan,
                                 const PolicyParams& policy, Vec3f vel_mps) {
  Impl& m = *impl_;
  LidarState st;
  for (int k = 0; k < 3; ++k) {
    st.x[k] = x_m[k];
    st.v[k] = v_mps[k];
  }
  const float scale = policy.normalize_by_rays ? 1.f / static_cast<float>(m.beams) : 1.f;
  const int blocks = lidarBlocks(m.beams);
  launchLidarScanEval(m.setup, m.view, m.dirs.get(), st, scan, m.beams, policy, vel_mps, scale,
                      m.partials.get(), m.s());
  return m.finish(blocks);
}

float* GpuLidar::rangeStaging() { return impl_->staging.get(); }

RmpSum GpuLidar::evaluateRanges(const float* ranges, const double x_m[3], const double v_mps[3],
                                const PolicyParams& policy, Vec3f vel_mps) {
  Impl& m = *impl_;
  LidarState st;
  for (int k = 0; k < 3; ++k) {
    st.x[k] = x_m[k];
    st.v[k] = v_mps[k];
  }
  CUDA_CHECK(cudaMemcpyAsync(m.ranges.get(), ranges, m.beams * sizeof(float),
                             cudaMemcpyHostToDevice, m.s()));
  const float scale = policy.normalize_by_rays ? 1.f / static_cast<float>(m.beams) : 1.f;
  launchLidarRangesEval(m.setup, m.dirs.get(), m.ranges.get(), st, m.beams, policy, vel_mps, scale,
                        m.partials.get(), m.s());
  return m.finish(lidarBlocks(m.beams));
}

RmpSum GpuLidar::evaluatePairs(const Vec3f* dir_W, const float* distance_m, int n,
                               const PolicyParams& policy, Vec3f vel_mps, float scale) {
  Impl& m = *impl_;
  if (n < 0 || n > m.max_pairs)
    throw InputError("pairs: at most " + std::to_string(m.max_pairs) + " (got " +
                     std::to_string(n) + ")");
  if (n > 0) {
    CUDA_CHECK(cudaMemcpyAsync(m.pair_dirs.get(), dir_W, n * sizeof(Vec3f), cudaMemcpyHostToDevice,
                               m.s()));
    CUDA_CHECK(cudaMemcpyAsync(m.pair_dist.get(), distance_m, n * sizeof(float),
                               cudaMemcpyHostToDevice, m.s()));
  }
  const int blocks = lidarBlocks(n);
  launchLidarPairsEval(m.pair_dirs.get(), m.pair_dist.get(), n, policy, vel_mps, scale,
                       m.partials.get(), m.s());
  return m.finish(blocks);
}

}  // namespace rmpbench
