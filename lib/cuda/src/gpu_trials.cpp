#include "rmpbench/cuda/gpu_trials.h"

#include <algorithm>
#include <numeric>
#include <sstream>

#include "cuda_util.h"
#include "kernels.h"
#include "rmpbench/core/counted.h"
#include "rmpbench/core/error.h"
#include "rmpbench/cuda/gpu.h"
#include "rmpbench/cuda/gpu_map.h"
#include "rmpbench/map/voxel_map.h"
#include "rmpbench/policy/halton.h"
#include "rmpbench/sim/reactive.h"
#include "rmpbench/worlds/world.h"
#include "trial_kernels.h"

namespace rmpbench {

using namespace cuda_detail;

namespace {

void validate(const std::vector<GpuTrialWorld>& worlds, const std::vector<GpuTrialSpec>& specs,
              const SimSettings& sim, const GpuTrialOptions& opt) {
  if (worlds.empty()) throw InputError("runTrialsGpu: no worlds");
  for (const GpuTrialWorld& w : worlds)
    if (!w.world || (!w.map && !w.gpu_map)) throw InputError("runTrialsGpu: world without a map");
  for (size_t i = 0; i < specs.size(); ++i) {
    if (specs[i].num_rays < 1) throw InputError("num_rays must be >= 1");
    if (specs[i].world < 0 || specs[i].world >= static_cast<int>(worlds.size()))
      throw InputError("runTrialsGpu: spec world index out of range");
    if (!(specs[i].observation_period_s >= 0))
      throw InputError("observation_period_s must be >= 0");
  }
  if (!(sim.dt_s > 0)) throw InputError("dt_s must be > 0");
  if (sim.max_steps < 1) throw InputError("max_steps must be >= 1");
  if (opt.check_every_steps < 1) throw InputError("check_every_steps must be >= 1");
  if (!(opt.collision_sample_m > 0)) throw InputError("collision_sample_m must be > 0");
}

}  // namespace

std::vector<PlanResult> runTrialsGpuMulti(const std::vector<GpuTrialWorld>& worlds,
                                          const std::vector<GpuTrialSpec>& specs,
                                          const SimSettings& sim, const GpuTrialOptions& opt) {
  requireGpu("runTrialsGpu");
  validate(worlds, specs, sim, opt);
  std::vector<PlanResult> results(specs.size());
  if (specs.empty()) return results;
  GpuStream stream;
  const cudaStream_t s = asStream(stream.handle());

  // Worlds: device maps (uploaded unless given) and flattened geometry.
  std::vector<std::unique_ptr<GpuMap>> uploaded;
  std::vector<FlatWorld> flats;
  std::vector<DeviceBuffer<FlatNode>> nodes, prims;
  std::vector<TrialWorldDev> wdev(worlds.size());
  // fast_half trials trace a half copy of their world's ESDF (made once per world).
  std::vector<char> wants_half(worlds.size(), 0);
  for (const GpuTrialSpec& g : specs)
    if (g.math == GpuMath::FastHalf) wants_half[g.world] = 1;
  std::vector<DeviceBuffer<unsigned short>> halves(worlds.size());
  for (size_t w = 0; w < worlds.size(); ++w) {
    FieldView esdf;
    if (worlds[w].gpu_map) {
      esdf = worlds[w].gpu_map->deviceEsdfView();
    } else {
      uploaded.push_back(std::make_unique<GpuMap>(stream));
      uploaded.back()->upload(*worlds[w].map);
      esdf = uploaded.back()->deviceEsdfView();
    }
    // The device judges each step against a static flat world (docs/method.md §5.3).
    if (worlds[w].world->isDynamic())
      throw InputError(
          "GPU trials judge static worlds only; this world has moving obstacles (run it on CPU "
          "threads)");
    flats.push_back(flattenWorld(*worlds[w].world));
    const FlatWorld& f = flats.back();
    nodes.emplace_back(f.nodes.size());
    prims.emplace_back(f.prims.size());
    if (!f.nodes.empty())
      CUDA_CHECK(cudaMemcpy(nodes.back().get(), f.nodes.data(), f.nodes.size() * sizeof(FlatNode),
                            cudaMemcpyHostToDevice));
    if (!f.prims.empty())
      CUDA_CHECK(cudaMemcpy(prims.back().get(), f.prims.data(), f.prims.size() * sizeof(FlatNode),
                            cudaMemcpyHostToDevice));
    wdev[w].esdf = esdf;
    if (wants_half[w] && batchRefillApplies(esdf, RaycastParams{})) {
      const long long count = static_cast<long long>(esdf.nx) * esdf.ny * esdf.nz;
      halves[w].resize(static_cast<size_t>(count));
      launchFieldToHalf(esdf.data, halves[w].get(), count, s);
      wdev[w].esdf_half = halves[w].get();
    }
    wdev[w].world = f.view(nodes.back().get(), prims.back().get());
  }

  const int n = static_cast<int>(specs.size());
  std::vector<TrialSpecDev> sdev(n);
  int max_rays = 1;
  for (int t = 0; t < n; ++t) {
    const GpuTrialSpec& g = specs[t];
    sdev[t].policy = g.policy;
    sdev[t].raycast = g.raycast;
    sdev[t].num_rays = g.num_rays;
    sdev[t].world = g.world;
    sdev[t].scale = g.policy.normalize_by_rays ? 1.f / static_cast<float>(g.num_rays) : 1.f;
    sdev[t].observation_period_s = g.observation_period_s;
    // The fast modes trace with the nearest lookup on grids below 2³¹ voxels; else exact.
    const FieldView& fv = wdev[g.world].esdf;
    const bool fast_ok = g.math != GpuMath::Exact && batchRefillApplies(fv, g.raycast) &&
                         (g.math == GpuMath::Fast || wdev[g.world].esdf_half != nullptr);
    sdev[t].math = !fast_ok ? 0 : g.math == GpuMath::Fast ? 1 : 2;
    for (int a = 0; a < 3; ++a) {
      sdev[t].start_m[a] = g.start_m[a];
      sdev[t].goal_m[a] = g.goal_m[a];
    }
    max_rays = std::max(max_rays, g.num_rays);
  }
  // Largest ray counts first, so the longest trials start in the first wave.
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return specs[a].num_rays > specs[b].num_rays; });

  std::vector<Vec3f> dirs_host(max_rays);
  for (int i = 0; i < max_rays; ++i) dirs_host[i] = haltonDirection(static_cast<unsigned>(i));

  const int stride = sim.max_steps + 1;
  const size_t path_bytes = static_cast<size_t>(n) * stride * 3 * sizeof(double);
  size_t free_b = 0, total_b = 0;
  CUDA_CHECK(cudaMemGetInfo(&free_b, &total_b));
  if (path_bytes > free_b * 0.8) {
    std::ostringstream ss;
    ss << "runTrialsGpu: paths of " << counted(n, "trial") << " need " << (path_bytes >> 20)
       << " MiB, " << (free_b >> 20) << " MiB free on the device";
    throw ResourceError(ss.str());
  }
  DeviceBuffer<TrialWorldDev> d_worlds(wdev.size());
  DeviceBuffer<TrialSpecDev> d_specs(n);
  DeviceBuffer<TrialStateDev> d_states(n);
  DeviceBuffer<int> d_order(n);
  DeviceBuffer<Vec3f> d_dirs(max_rays);
  DeviceBuffer<double> d_paths(static_cast<size_t>(n) * stride * 3);
  PinnedBuffer<unsigned> done(1, true);
  *done.get() = 0;
  CUDA_CHECK(cudaMemcpyAsync(d_worlds.get(), wdev.data(), wdev.size() * sizeof(TrialWorldDev),
                             cudaMemcpyHostToDevice, s));
  CUDA_CHECK(cudaMemcpyAsync(d_specs.get(), sdev.data(), n * sizeof(TrialSpecDev),
                             cudaMemcpyHostToDevice, s));
  CUDA_CHECK(
      cudaMemcpyAsync(d_order.get(), order.data(), n * sizeof(int), cudaMemcpyHostToDevice, s));
  CUDA_CHECK(cudaMemcpyAsync(d_dirs.get(), dirs_host.data(), max_rays * sizeof(Vec3f),
                             cudaMemcpyHostToDevice, s));

  CudaEvent e0, e1;
  e0.record(s);
  launchTrialInit(d_specs.get(), n, sim, d_states.get(), d_paths.get(), stride, s);
  int launched_steps = 0, launches = 0;
  while (launched_steps < sim.max_steps) {
    const int k = std::min(opt.check_every_steps, sim.max_steps - launched_steps);
    launchTrialSteps(d_specs.get(), d_worlds.get(), d_states.get(), d_paths.get(), stride,
                     d_order.get(), n, d_dirs.get(), sim, opt.collision_sample_m, k,
                     done.devicePtr(), s);
    launched_steps += k;
    ++launches;
    CUDA_CHECK(cudaStreamSynchronize(s));
    if (static_cast<int>(*done.get()) >= n) break;
  }
  e1.record(s);
  e1.synchronize();
  const double batch_s = e1.elapsedMsSince(e0) * 1e-3;

  std::vector<TrialStateDev> states(n);
  CUDA_CHECK(
      cudaMemcpy(states.data(), d_states.get(), n * sizeof(TrialStateDev), cudaMemcpyDeviceToHost));
  std::vector<double> path_host(static_cast<size_t>(n) * stride * 3);
  CUDA_CHECK(cudaMemcpy(path_host.data(), d_paths.get(), path_bytes, cudaMemcpyDeviceToHost));
  for (int t = 0; t < n; ++t) {
    PlanResult& r = results[t];
    const TrialStateDev& st = states[t];
    r.outcome = loopOutcome(st.loop.status);
    r.steps = st.loop.step;
    r.path_m.resize(st.path_len);
    const double* p = path_host.data() + static_cast<size_t>(t) * stride * 3;
    for (int i = 0; i < st.path_len; ++i)
      r.path_m[i] = Eigen::Vector3d(p[3 * i], p[3 * i + 1], p[3 * i + 2]);
    // This trial's own device time (docs/method.md §5); the batch's wall time is another figure.
    const double policy_s = st.policy_ns * 1e-9, integrate_s = st.integrate_ns * 1e-9;
    r.planning_time_s = policy_s + integrate_s;
    r.stats["timers"] = {
        {"policy", policy_s}, {"integrate", integrate_s}, {"collision", st.collision_ns * 1e-9}};
    r.stats["device"] = "gpu";
    r.stats["batch_time_s"] = batch_s;
    r.stats["batch_trials"] = n;
    r.stats["needs_host_check"] = wdev[specs[t].world].world.union_only == 0;
    r.stats["gpu_launches"] = launches;
    if (specs[t].observation_period_s > 0) r.stats["observations"] = st.observations;
    // The arithmetic the rays actually ran (an exact trial carries no key, as before).
    if (sdev[t].math != 0) r.stats["gpu_math"] = sdev[t].math == 1 ? "fast" : "fast_half";
    if (st.loop.status == kLoopNonFinite) r.stats["error"] = "non-finite state";
  }
  return results;
}

std::vector<PlanResult> runTrialsGpu(const World& world, const VoxelMap& map,
                                     const std::vector<GpuTrialSpec>& specs, const SimSettings& sim,
                                     const GpuTrialOptions& options) {
  std::vector<GpuTrialSpec> s = specs;
  for (GpuTrialSpec& g : s) g.world = 0;
  GpuTrialWorld w;
  w.world = &world;
  w.map = &map;
  return runTrialsGpuMulti({w}, s, sim, options);
}

}  // namespace rmpbench
