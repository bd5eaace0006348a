// LiDAR-policy evaluation rate vs beams (docs/method.md §7.6): one obstacle RMP per returned beam
// summed by the shared accumulator, on one CPU core and on the GPU (pairs uploaded from host
// memory per query; or the scan simulated on the device and evaluated there). The pairs are real
// returns of an OS-0 128 scan in the garage scenario (every beam within 2.5 m of a surface,
// placed beside a pillar), repeated to the beam count asked for. A benchmark, not a test.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <string>
#include <vector>

#include "rmpbench/lidar/sensor.h"
#include "rmpbench/policy/observation.h"
#include "rmpbench/policy/pair_policy.h"
#include "rmpbench/policy/presets.h"
#include "rmpbench/worlds/scenarios.h"
#ifdef RMPBENCH_WITH_CUDA
#include "rmpbench/cuda/gpu.h"
#include "rmpbench/cuda/gpu_lidar.h"
#endif

using namespace rmpbench;

namespace {

const double kX[3] = {3.6, 6.6, 1.5}, kV[3] = {0, 0, 0};

struct Pairs {
  std::vector<Vec3f> dir;
  std::vector<float> dist;
};

/// n pairs: the returns of one OS-0 128 scan in the garage, repeated.
const Pairs& scanPairs(int n) {
  static Pairs base = [] {
    const Scenario sc = builtinScenario("garage");
    const LidarModel m(lidarSensorPreset("os0-128"));
    const flat::FlatWorld fw = flat::flattenWorld(sc.world);
    std::vector<float> r(m.beams());
    simulateScan(m, 1, fw.hostView(), kX, kV, 0, r.data());
    Pairs p;
    const lidar::BeamSetup s = m.beamSetup(1);
    for (int i = 0; i < m.beams(); ++i) {
      if (r[i] < 0) continue;
      Vec3f d;
      float dd;
      lidar::beamPair(s, i, &m.directions()[3 * i], r[i], kX, kV, &d, &dd);
      p.dir.push_back(d);
      p.dist.push_back(dd);
    }
    return p;
  }();
  static Pairs out;
  out.dir.resize(n);
  out.dist.resize(n);
  for (int i = 0; i < n; ++i) {
    out.dir[i] = base.dir[i % base.dir.size()];
    out.dist[i] = base.dist[i % base.dist.size()];
  }
  return out;
}

void BM_LidarPolicyCpu(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const Pairs& p = scanPairs(n);
  const PolicyParams pol = policyPreset("lidar-paper");
  const ObservationView view{p.dir.data(), p.dist.data(), n, 1.f};
  const Vec3f vel{0.4f, -0.1f, 0.f};
  for (auto _ : state) {
    RmpSum sum;
    accumulateObservation(pol, view, vel, &sum);
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(state.iterations() * n);
  state.counters["Hz"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_LidarPolicyCpu)
    ->Arg(1024)
    ->Arg(4096)
    ->Arg(16384)
    ->Arg(32768)
    ->Arg(65536)
    ->Arg(131072)
    ->Arg(262144)
    ->Unit(benchmark::kMicrosecond);

/// The same sum in SIMD lanes (what LidarScanSource runs): accumulatePairsSimd on SoA directions.
void BM_LidarPolicyCpuSimd(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const Pairs& p = scanPairs(n);
  std::vector<float> ux(n), uy(n), uz(n);
  for (int i = 0; i < n; ++i) {
    ux[i] = p.dir[i].x;
    uy[i] = p.dir[i].y;
    uz[i] = p.dir[i].z;
  }
  const PolicyParams pol = policyPreset("lidar-paper");
  const Vec3f vel{0.4f, -0.1f, 0.f};
  for (auto _ : state) {
    RmpSum sum;
    accumulatePairsSimd(pol, ux.data(), uy.data(), uz.data(), p.dist.data(), n, vel, 1.f, &sum);
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(state.iterations() * n);
  state.counters["Hz"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_LidarPolicyCpuSimd)
    ->Arg(1024)
    ->Arg(4096)
    ->Arg(16384)
    ->Arg(32768)
    ->Arg(65536)
    ->Arg(131072)
    ->Arg(262144)
    ->Unit(benchmark::kMicrosecond);

/// The CPU scan itself (simulation cost, not the robot's): one OS-1 64 scan of the garage.
void BM_LidarScanCpu(benchmark::State& state) {
  const Scenario sc = builtinScenario("garage");
  const LidarModel m(lidarSensorPreset(state.range(0) == 0 ? "os1-64" : "os0-128"));
  const flat::FlatWorld fw = flat::flattenWorld(sc.world);
  std::vector<float> r(m.beams());
  uint64_t scan = 0;
  for (auto _ : state) {
    simulateScan(m, 1, fw.hostView(), kX, kV, scan++, r.data());
    benchmark::DoNotOptimize(r.data());
  }
  state.SetItemsProcessed(state.iterations() * m.beams());
  state.SetLabel(state.range(0) == 0 ? "os1-64" : "os0-128");
}
BENCHMARK(BM_LidarScanCpu)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

#ifdef RMPBENCH_WITH_CUDA
/// Single query on the GPU including the upload of n pairs from host memory.
void BM_LidarPolicyGpuUpload(benchmark::State& state) {
  if (!gpuAvailable()) {
    state.SkipWithError("no GPU");
    return;
  }
  const int n = static_cast<int>(state.range(0));
  const Pairs& p = scanPairs(n);
  const Scenario sc = builtinScenario("garage");
  const LidarModel m(lidarSensorPreset("os0-128"));
  GpuStream stream;
  GpuLidar gpu(m, flat::flattenWorld(sc.world), 1, stream, n);
  const PolicyParams pol = policyPreset("lidar-paper");
  const Vec3f vel{0.4f, -0.1f, 0.f};
  for (auto _ : state)
    benchmark::DoNotOptimize(gpu.evaluatePairs(p.dir.data(), p.dist.data(), n, pol, vel));
  state.SetItemsProcessed(state.iterations() * n);
  state.counters["Hz"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_LidarPolicyGpuUpload)
    ->Arg(1024)
    ->Arg(16384)
    ->Arg(32768)
    ->Arg(131072)
    ->Arg(262144)
    ->Unit(benchmark::kMicrosecond);

/// Single query on the GPU including the upload of a whole range image (one float per beam, the
/// sensor's own format): arg 0 from the pinned staging buffer, 1 from pageable host memory.
void BM_LidarRangesGpuUpload(benchmark::State& state) {
  if (!gpuAvailable()) {
    state.SkipWithError("no GPU");
    return;
  }
  const Scenario sc = builtinScenario("garage");
  const LidarModel m(lidarSensorPreset(state.range(1) == 0 ? "os1-64" : "os0-128"));
  const flat::FlatWorld fw = flat::flattenWorld(sc.world);
  std::vector<float> pageable(m.beams());
  simulateScan(m, 1, fw.hostView(), kX, kV, 0, pageable.data());
  GpuStream stream;
  GpuLidar gpu(m, fw, 1, stream);
  std::copy(pageable.begin(), pageable.end(), gpu.rangeStaging());
  const float* src = state.range(0) == 0 ? gpu.rangeStaging() : pageable.data();
  const PolicyParams pol = policyPreset("lidar-paper");
  const Vec3f vel{0.4f, -0.1f, 0.f};
  for (auto _ : state) benchmark::DoNotOptimize(gpu.evaluateRanges(src, kX, kV, pol, vel));
  state.SetItemsProcessed(state.iterations() * m.beams());
  state.SetLabel(std::string(state.range(1) == 0 ? "os1-64" : "os0-128") +
                 (state.range(0) == 0 ? " pinned" : " pageable"));
  state.counters["Hz"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_LidarRangesGpuUpload)
    ->Args({0, 0})
    ->Args({1, 0})
    ->Args({0, 1})
    ->Args({1, 1})
    ->Unit(benchmark::kMicrosecond);

/// A whole scan simulated on the GPU and its beam policy evaluated there, per control step.
void BM_LidarScanEvalGpu(benchmark::State& state) {
  if (!gpuAvailable()) {
    state.SkipWithError("no GPU");
    return;
  }
  const Scenario sc = builtinScenario("garage");
  const LidarModel m(lidarSensorPreset(state.range(0) == 0 ? "os1-64" : "os0-128"));
  GpuStream stream;
  GpuLidar gpu(m, flat::flattenWorld(sc.world), 1, stream);
  const PolicyParams pol = policyPreset("lidar-paper");
  const Vec3f vel{0.4f, -0.1f, 0.f};
  uint64_t scan = 0;
  for (auto _ : state) benchmark::DoNotOptimize(gpu.scanAndEvaluate(kX, kV, scan++, pol, vel));
  state.SetItemsProcessed(state.iterations() * m.beams());
  state.SetLabel(state.range(0) == 0 ? "os1-64" : "os0-128");
  state.counters["Hz"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_LidarScanEvalGpu)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

/// Closed-loop LiDAR trials on the GPU (runLidarTrialsGpu): `trials` copies of the garage trial
/// for 400 control steps each (they time out there: fixed work), the scan simulated at every
/// control step (observation_period_s = dt) or at the sensor rate. "Hz" = control steps per second
/// of one trial (each: its scan when due, its beam policy, combination, vehicle step, judging);
/// "steps/s" = over all trials of the batch.
void BM_LidarTrialBatchGpu(benchmark::State& state) {
  if (!gpuAvailable()) {
    state.SkipWithError("no GPU");
    return;
  }
  const Scenario sc = builtinScenario("garage");
  const LidarModel m(lidarSensorPreset(state.range(0) == 0 ? "os1-64" : "os0-128"));
  const int trials = static_cast<int>(state.range(1));
  const bool every_step = state.range(2) != 0;
  SimSettings sim;
  sim.dt_s = 0.01;
  sim.max_steps = 400;
  sim.stuck_window_steps = 1000;
  std::vector<GpuLidarTrialSpec> specs(trials);
  for (int t = 0; t < trials; ++t) {
    specs[t].start_m = sc.world.start_m;
    specs[t].goal_m = sc.world.goal_m;
    specs[t].seed = static_cast<uint64_t>(t);
  }
  GpuLidarBatchOptions opt;
  opt.observation_period_s = every_step ? sim.dt_s : 0.0;
  opt.check_every_steps = 100;
  const PolicyParams pol = policyPreset("lidar-paper");
  long long steps = 0;
  for (auto _ : state) {
    const std::vector<PlanResult> r = runLidarTrialsGpu({&sc.world}, specs, m, pol, sim, opt);
    for (const PlanResult& x : r) steps += x.steps;
  }
  state.SetLabel(std::string(state.range(0) == 0 ? "os1-64" : "os0-128") +
                 (every_step ? " scan every step" : " scan at sensor rate"));
  state.counters["Hz"] =
      benchmark::Counter(static_cast<double>(steps) / trials, benchmark::Counter::kIsRate);
  state.counters["steps/s"] =
      benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_LidarTrialBatchGpu)
    ->Args({0, 1, 1})
    ->Args({0, 1, 0})
    ->Args({0, 64, 1})
    ->Args({1, 1, 1})
    ->Args({1, 16, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
#endif

}  // namespace

BENCHMARK_MAIN();
