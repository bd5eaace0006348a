// GpuLidar: device buffers and launches of the LiDAR kernels (lidar_kernels.cu).
#include "rmpbench/cuda/gpu_lidar.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include "cuda_util.h"
#include "kernels.h"
#include "lidar_kernels.h"
#include "rmpbench/core/error.h"
#include "rmpbench/sim/lidar_trial.h"
#include "rmpbench/sim/reactive.h"
#include "rmpbench/worlds/world.h"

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

// ---- Closed-loop trial batches ----------------------------------------------------------------

namespace {

/// A world's device copy for a batch (LidarTrialWorldDev), owned.
struct LidarWorldUpload {
  LidarWorldData host;
  DeviceBuffer<flat::FlatNode> scan_nodes, scan_prims, judge_nodes, judge_prims, moving;
  DeviceBuffer<double> offsets;
  LidarTrialWorldDev dev;
};

template <class T>
void upload(DeviceBuffer<T>& d, const std::vector<T>& h) {
  d.resize(std::max<size_t>(1, h.size()));
  if (!h.empty())
    CUDA_CHECK(cudaMemcpy(d.get(), h.data(), h.size() * sizeof(T), cudaMemcpyHostToDevice));
}

void uploadWorld(const World& world, const std::vector<double>& scan_times, const SimSettings& sim,
                 LidarWorldUpload* u) {
  u->host = lidarWorldData(world, scan_times, sim);
  const LidarWorldData& h = u->host;
  upload(u->scan_nodes, h.scan_nodes);
  upload(u->scan_prims, h.scan_prims);
  upload(u->judge_nodes, h.judge.nodes);
  upload(u->judge_prims, h.judge.prims);
  upload(u->moving, h.moving);
  upload(u->offsets, h.offsets);
  u->dev.scan = h.scanView(u->scan_nodes.get(), u->scan_prims.get());
  u->dev.judge =
      h.judgeView(u->judge_nodes.get(), u->judge_prims.get(), u->moving.get(), u->offsets.get());
}

}  // namespace

std::vector<PlanResult> runLidarTrialsGpu(const std::vector<const World*>& worlds,
                                          const std::vector<GpuLidarTrialSpec>& specs,
                                          const LidarModel& model, const PolicyParams& policy,
                                          const SimSettings& sim, const GpuLidarBatchOptions& opt) {
  requireGpu("runLidarTrialsGpu");
  if (worlds.empty()) throw InputError("runLidarTrialsGpu: no worlds");
  for (const World* w : worlds)
    if (w == nullptr) throw InputError("runLidarTrialsGpu: null world");
  for (const GpuLidarTrialSpec& g : specs)
    if (g.world < 0 || g.world >= static_cast<int>(worlds.size()))
      throw InputError("runLidarTrialsGpu: spec world index out of range");
  if (!(sim.dt_s > 0)) throw InputError("dt_s must be > 0");
  if (sim.max_steps < 1) throw InputError("max_steps must be >= 1");
  if (opt.check_every_steps < 1) throw InputError("check_every_steps must be >= 1");
  if (!(opt.collision_sample_m > 0)) throw InputError("collision_sample_m must be > 0");
  if (!(opt.observation_period_s >= 0)) throw InputError("observation_period_s must be >= 0");
  validateVehicle(sim);
  std::vector<PlanResult> results(specs.size());
  if (specs.empty()) return results;

  LidarTrialConfig b = lidarTrialConfig(model, policy, sim, opt.observation_period_s);
  b.collision_sample_m = opt.collision_sample_m;
  const std::vector<double> scan_times = lidarScanTimes(b);
  const int blocks_per_trial = lidarBlocks(b.beams);

  GpuStream stream;
  const cudaStream_t s = asStream(stream.handle());
  std::vector<LidarWorldUpload> up(worlds.size());
  std::vector<LidarTrialWorldDev> wdev(worlds.size());
  for (size_t w = 0; w < worlds.size(); ++w) {
    uploadWorld(*worlds[w], scan_times, sim, &up[w]);
    wdev[w] = up[w].dev;
  }
  DeviceBuffer<LidarTrialWorldDev> d_worlds(wdev.size());
  CUDA_CHECK(cudaMemcpy(d_worlds.get(), wdev.data(), wdev.size() * sizeof(LidarTrialWorldDev),
                        cudaMemcpyHostToDevice));
  DeviceBuffer<double> d_dirs(model.directions().size());
  CUDA_CHECK(cudaMemcpy(d_dirs.get(), model.directions().data(),
                        model.directions().size() * sizeof(double), cudaMemcpyHostToDevice));
  b.dirs = d_dirs.get();

  // Sub-batches that fit: ranges (slots + 1 scans), partial sums and the path of each trial.
  const int stride = sim.max_steps + 1;
  const size_t per_trial = static_cast<size_t>(b.slots + 1) * b.beams * sizeof(float) +
                           static_cast<size_t>(blocks_per_trial) * kSumWidth * sizeof(double) +
                           static_cast<size_t>(stride) * 3 * sizeof(double) +
                           sizeof(LidarTrialState) + sizeof(LidarTrialSpecDev);
  size_t free_b = 0, total_b = 0;
  CUDA_CHECK(cudaMemGetInfo(&free_b, &total_b));
  const size_t fit = static_cast<size_t>(static_cast<double>(free_b) * 0.7) / per_trial;
  if (fit < 1) {
    std::ostringstream ss;
    ss << "runLidarTrialsGpu: one trial needs " << (per_trial >> 20) << " MiB, " << (free_b >> 20)
       << " MiB free on the device";
    throw ResourceError(ss.str());
  }
  const int n_all = static_cast<int>(specs.size());
  const int chunk = static_cast<int>(std::min<size_t>({fit, 65535, specs.size()}));

  DeviceBuffer<LidarTrialSpecDev> d_specs(chunk);
  DeviceBuffer<LidarTrialState> d_states(chunk);
  DeviceBuffer<float> d_ranges(static_cast<size_t>(chunk) * (b.slots + 1) * b.beams);
  DeviceBuffer<double> d_partials(static_cast<size_t>(chunk) * blocks_per_trial * kSumWidth);
  DeviceBuffer<double> d_paths(static_cast<size_t>(chunk) * stride * 3);
  PinnedBuffer<unsigned> done(1, true);
  std::vector<LidarTrialSpecDev> sdev(chunk);
  std::vector<LidarTrialState> states(chunk);
  std::vector<double> path_host(static_cast<size_t>(chunk) * stride * 3);

  for (int c0 = 0; c0 < n_all; c0 += chunk) {
    const int n = std::min(chunk, n_all - c0);
    for (int t = 0; t < n; ++t) {
      const GpuLidarTrialSpec& g = specs[c0 + t];
      sdev[t].world = g.world;
      sdev[t].seed = g.seed;
      for (int a = 0; a < 3; ++a) {
        sdev[t].start_m[a] = g.start_m[a];
        sdev[t].goal_m[a] = g.goal_m[a];
      }
    }
    CUDA_CHECK(cudaMemcpyAsync(d_specs.get(), sdev.data(), n * sizeof(LidarTrialSpecDev),
                               cudaMemcpyHostToDevice, s));
    *done.get() = 0;
    CudaEvent e0, e1;
    e0.record(s);
    launchLidarTrialInit(b, d_specs.get(), n, d_states.get(), d_paths.get(), stride, s);
    int steps = 0, launches = 1;
    // The step loop: launches only (no allocation, no copy); a mapped counter is polled.
    while (steps < sim.max_steps) {
      const int k = std::min(opt.check_every_steps, sim.max_steps - steps);
      for (int i = 0; i < k; ++i)
        launchLidarTrialStep(b, d_specs.get(), d_worlds.get(), d_states.get(), d_ranges.get(),
                             d_partials.get(), d_paths.get(), stride, n, done.devicePtr(), s);
      steps += k;
      launches += 3 * k;
      CUDA_CHECK(cudaStreamSynchronize(s));
      if (static_cast<int>(*done.get()) >= n) break;
    }
    e1.record(s);
    e1.synchronize();
    const double batch_s = e1.elapsedMsSince(e0) * 1e-3;
    CUDA_CHECK(cudaMemcpy(states.data(), d_states.get(), n * sizeof(LidarTrialState),
                          cudaMemcpyDeviceToHost));
    CUDA_CHECK(cudaMemcpy(path_host.data(), d_paths.get(),
                          static_cast<size_t>(n) * stride * 3 * sizeof(double),
                          cudaMemcpyDeviceToHost));
    for (int t = 0; t < n; ++t) {
      PlanResult& r = results[c0 + t];
      const LidarTrialState& st = states[t];
      const LidarWorldData& wd = up[specs[c0 + t].world].host;
      r.outcome = loopOutcome(st.loop.status);
      r.steps = st.loop.step;
      r.path_m.resize(st.path_len);
      const double* p = path_host.data() + static_cast<size_t>(t) * stride * 3;
      for (int i = 0; i < st.path_len; ++i)
        r.path_m[i] = Eigen::Vector3d(p[3 * i], p[3 * i + 1], p[3 * i + 2]);
      // The trial's own device time of its policy and integration (scans excluded, as on the
      // CPU); the batch's wall time is another figure.
      const double policy_s = st.policy_ns * 1e-9, integrate_s = st.integrate_ns * 1e-9;
      r.planning_time_s = policy_s + integrate_s;
      r.stats["timers"] = {{"policy", policy_s},
                           {"integrate", integrate_s},
                           {"collision", st.collision_ns * 1e-9},
                           {"scan", st.scan_ns * 1e-9}};
      r.stats["beams"] = b.beams;
      r.stats["scans"] = st.scans;
      r.stats["scans_seen"] = st.delivered;
      r.stats["device"] = "gpu";
      r.stats["batch_time_s"] = batch_s;
      r.stats["batch_trials"] = n;
      r.stats["gpu_launches"] = launches;
      r.stats["needs_host_check"] = wd.dynamic || !wd.judge.union_only;
      if (st.loop.status == kLoopNonFinite) r.stats["error"] = "non-finite state";
    }
  }
  return results;
}

}  // namespace rmpbench
