// Host side of the GPU CHOMP batch (docs/method.md §6.5): uploads each map's ESDF once, lays out
// the per-trial buffers, picks shared or global workspaces, runs one launch and reads back.
#include "rmpbench/cuda/gpu_chomp.h"

#include <algorithm>
#include <map>
#include <memory>
#include <sstream>
#include <string>

#include "chomp_kernels.h"
#include "cuda_util.h"
#include "rmpbench/core/counted.h"
#include "rmpbench/core/error.h"
#include "rmpbench/cuda/gpu.h"
#include "rmpbench/cuda/gpu_map.h"
#include "rmpbench/map/voxel_map.h"

namespace rmpbench {

using namespace cuda_detail;

namespace {

void validate(const std::vector<const VoxelMap*>& maps, const std::vector<GpuChompTrial>& trials) {
  for (const VoxelMap* m : maps)
    if (m == nullptr) throw InputError("runChompGpu: a map is null");
  for (const GpuChompTrial& t : trials) {
    const chomp::core::Params& p = t.params;
    if (p.n < 1) throw InputError("runChompGpu: waypoints must be >= 1");
    if (p.max_iterations < 0) throw InputError("runChompGpu: max_iterations must be >= 0");
    if (!(p.lambda > 0)) throw InputError("runChompGpu: lambda must be > 0");
    if (p.objective == chomp::Objective::Reference && !(p.fd_step_m > 0))
      throw InputError("runChompGpu: fd_step_m must be > 0 for objective=reference");
    if (t.map < 0 || t.map >= static_cast<int>(maps.size()))
      throw InputError("runChompGpu: trial map index out of range");
  }
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + mid, v.end());
  if (v.size() % 2 == 1) return v[mid];
  return 0.5 * (v[mid] + *std::max_element(v.begin(), v.begin() + mid));
}

}  // namespace

std::vector<GpuChompResult> runChompGpu(const std::vector<const VoxelMap*>& maps,
                                        const std::vector<GpuChompTrial>& trials,
                                        GpuChompBatchInfo* info) {
  requireGpu("runChompGpu");
  validate(maps, trials);
  std::vector<GpuChompResult> results(trials.size());
  if (info) *info = GpuChompBatchInfo{};
  if (trials.empty()) return results;
  GpuStream stream;
  const cudaStream_t s = asStream(stream.handle());

  // Maps: each ESDF once (the batch may span many worlds).
  std::vector<std::unique_ptr<GpuMap>> uploaded;
  std::vector<FieldView> fields;
  for (const VoxelMap* m : maps) {
    uploaded.push_back(std::make_unique<GpuMap>(stream));
    uploaded.back()->upload(*m);
    fields.push_back(uploaded.back()->deviceEsdfView());
  }

  // Layout: per trial its workspace, waypoints and per-update times.
  const int nt = static_cast<int>(trials.size());
  std::vector<ChompTrialDev> tdev(nt);
  long long ws_total = 0, wp_total = 0, times_total = 0, ws_max = 0;
  for (int t = 0; t < nt; ++t) {
    ChompTrialDev& d = tdev[t];
    d.p = trials[t].params;
    for (int a = 0; a < 3; ++a) {
      d.start_m[a] = trials[t].start_m[a];
      d.goal_m[a] = trials[t].goal_m[a];
    }
    d.map = trials[t].map;
    const long long ws = chompWorkspaceDoubles(d.p);
    d.workspace_offset = ws_total;
    d.waypoint_offset = wp_total;
    d.times_offset = times_total;
    d.times_cap = std::min(d.p.max_iterations, kGpuChompTimedIterations);
    ws_total += ws;
    ws_max = std::max(ws_max, ws);
    wp_total += 3LL * d.p.n;
    times_total += d.times_cap;
  }

  // Shared memory when the largest workspace fits one block's opt-in limit, else global.
  int device = 0, optin = 0;
  CUDA_CHECK(cudaGetDevice(&device));
  CUDA_CHECK(cudaDeviceGetAttribute(&optin, cudaDevAttrMaxSharedMemoryPerBlockOptin, device));
  const size_t ws_bytes = static_cast<size_t>(ws_max) * sizeof(double);
  const bool use_shared = ws_bytes + chompStaticSharedBytes() <= static_cast<size_t>(optin);
  const size_t global_bytes = use_shared ? 0 : static_cast<size_t>(ws_total) * sizeof(double);
  const size_t need = global_bytes + static_cast<size_t>(wp_total) * sizeof(double) +
                      static_cast<size_t>(times_total) * sizeof(unsigned);
  size_t free_b = 0, total_b = 0;
  CUDA_CHECK(cudaMemGetInfo(&free_b, &total_b));
  if (static_cast<double>(need) > 0.8 * static_cast<double>(free_b)) {
    std::ostringstream ss;
    ss << "runChompGpu: " << counted(nt, "trial") << " need " << (need >> 20) << " MiB, "
       << (free_b >> 20) << " MiB free on the device";
    throw ResourceError(ss.str());
  }
  if (use_shared) chompAllowSharedBytes(ws_bytes);

  DeviceBuffer<ChompTrialDev> d_trials(nt);
  DeviceBuffer<FieldView> d_fields(fields.size());
  DeviceBuffer<double> d_ws(use_shared ? 0 : static_cast<size_t>(ws_total));
  DeviceBuffer<double> d_wp(static_cast<size_t>(wp_total));
  DeviceBuffer<unsigned> d_times(static_cast<size_t>(std::max(times_total, 1LL)));
  DeviceBuffer<ChompOutDev> d_out(nt);
  CUDA_CHECK(cudaMemcpyAsync(d_trials.get(), tdev.data(), nt * sizeof(ChompTrialDev),
                             cudaMemcpyHostToDevice, s));
  if (!fields.empty())
    CUDA_CHECK(cudaMemcpyAsync(d_fields.get(), fields.data(), fields.size() * sizeof(FieldView),
                               cudaMemcpyHostToDevice, s));

  CudaEvent e0, e1;
  e0.record(s);
  launchChomp(d_trials.get(), nt, d_fields.get(), d_ws.get(), use_shared ? ws_bytes : 0, d_wp.get(),
              d_out.get(), d_times.get(), s);
  e1.record(s);
  e1.synchronize();
  const double batch_s = e1.elapsedMsSince(e0) * 1e-3;

  std::vector<ChompOutDev> out(nt);
  std::vector<double> wp(static_cast<size_t>(wp_total));
  std::vector<unsigned> times(static_cast<size_t>(times_total));
  CUDA_CHECK(cudaMemcpy(out.data(), d_out.get(), nt * sizeof(ChompOutDev), cudaMemcpyDeviceToHost));
  CUDA_CHECK(cudaMemcpy(wp.data(), d_wp.get(), wp.size() * sizeof(double), cudaMemcpyDeviceToHost));
  if (times_total > 0)
    CUDA_CHECK(cudaMemcpy(times.data(), d_times.get(), times.size() * sizeof(unsigned),
                          cudaMemcpyDeviceToHost));
  for (int t = 0; t < nt; ++t) {
    const ChompTrialDev& d = tdev[t];
    const ChompOutDev& o = out[t];
    GpuChompResult& r = results[t];
    r.waypoints_m = Eigen::Map<const Eigen::Matrix3Xd>(wp.data() + d.waypoint_offset, 3, d.p.n);
    r.iterations = o.iterations;
    r.stop_reason = static_cast<chomp::StopReason>(o.stop_reason);
    r.initial_cost = o.initial_cost;
    r.final_cost = o.final_cost;
    r.device_time_s = o.total_ns * 1e-9;
    r.iteration_time_total_s = o.iterations_ns * 1e-9;
    std::vector<double> per;
    const int kept = std::min(o.iterations, d.times_cap);
    per.reserve(static_cast<size_t>(kept));
    for (int i = 0; i < kept; ++i) per.push_back(times[d.times_offset + i] * 1e-9);
    r.iteration_time_median_s = median(std::move(per));
  }
  if (info) {
    info->batch_time_s = batch_s;
    info->trials = nt;
    info->shared_workspace = use_shared;
    info->workspace_bytes = ws_bytes;
    info->threads_per_block = kChompBlock;
  }
  return results;
}

}  // namespace rmpbench
