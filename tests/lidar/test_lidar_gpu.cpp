// GpuLidar vs the CPU scan (docs/method.md §7.4). Every test skips without a GPU;
// RMPBENCH_REQUIRE_GPU=1 makes a missing GPU a failure. Tolerances:
// - ranges: within 1e-5 m relative of the CPU's, and the same beams return (the cast is the same
//   double source; device log/cos of the noise may differ from glibc by an ulp: the float range
//   absorbs it). A beam whose noisy range lands within that rounding of min/max range may flip:
//   at most 1 in 10⁴.
// - (ΣA, ΣAf): relative 1e-4 (device expf differs from glibc by an ulp or two; sums in double,
//   in another order).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "rmpbench/core/error.h"
#include "rmpbench/core/json_check.h"
#include "rmpbench/cuda/gpu.h"
#include "rmpbench/cuda/gpu_lidar.h"
#include "rmpbench/map/voxel_map.h"
#include "rmpbench/planners/planner.h"
#include "rmpbench/policy/presets.h"
#include "rmpbench/sim/collision.h"
#include "rmpbench/sim/metrics.h"
#include "rmpbench/worlds/generator.h"
#include "rmpbench/worlds/scenarios.h"

#include "../require_gpu.h"
#include "lidar_agree.h"

using namespace rmpbench;

namespace {

double relErr(const RmpSum& a, const RmpSum& b) {
  double num = 0, den = 0;
  for (int k = 0; k < 6; ++k) {
    num += (a.A[k] - b.A[k]) * (a.A[k] - b.A[k]);
    den += b.A[k] * b.A[k];
  }
  for (int k = 0; k < 3; ++k) {
    num += (a.Af[k] - b.Af[k]) * (a.Af[k] - b.Af[k]);
    den += b.Af[k] * b.Af[k];
  }
  return std::sqrt(num) / std::max(std::sqrt(den), 1e-30);
}

void compareScans(const LidarModel& m, const World& w, const double x[3], const double v[3]) {
  const flat::FlatWorld fw = flat::flattenWorld(w);
  GpuStream stream;
  GpuLidar gpu(m, fw, 5, stream);
  std::vector<float> cpu_r(m.beams()), gpu_r(m.beams());
  for (uint64_t scan = 0; scan < 3; ++scan) {
    simulateScan(m, 5, fw.hostView(), x, v, scan, cpu_r.data());
    gpu.scan(0, x, v, scan, gpu_r.data());
    int flips = 0, returns = 0;
    for (int i = 0; i < m.beams(); ++i) {
      if ((cpu_r[i] >= 0) != (gpu_r[i] >= 0)) {
        ++flips;
        continue;
      }
      if (cpu_r[i] < 0) continue;
      ++returns;
      ASSERT_NEAR(gpu_r[i], cpu_r[i], 1e-5 * std::max(1.f, cpu_r[i])) << "beam " << i;
    }
    EXPECT_LE(flips, m.beams() / 10000);
    EXPECT_GT(returns, m.beams() / 4);
  }
}

}  // namespace

TEST(GpuLidar, ScanEqualsCpuScanInTheGarage) {
  REQUIRE_GPU();
  const Scenario sc = builtinScenario("garage");
  LidarSensorParams p = lidarSensorPreset("os0-128");
  p.range_sigma_m = 0.03;
  p.dropout = 0.1;
  p.mount_z_m = 0.1;
  const LidarModel m(p);
  const double x[3] = {3.0, 6.5, 1.5}, v[3] = {0.5, 0.1, 0};
  compareScans(m, sc.world, x, v);
}

TEST(GpuLidar, ScanEqualsCpuScanInCsgWorlds) {
  REQUIRE_GPU();
  GeneratorConfig g;
  g.kind = "csg";
  g.obstacles = 60;
  g.seed = 2;
  g.p_csg = 0.8;
  const World w = generateWorld(g);
  LidarSensorParams p = lidarSensorPreset("os1-64");
  p.sweep_motion = true;
  const LidarModel m(p);
  const double x[3] = {1, 1, 1}, v[3] = {1, 1, 0.5};
  compareScans(m, w, x, v);
}

TEST(GpuLidar, BeamPolicyEqualsCpuAccumulator) {
  REQUIRE_GPU();
  const Scenario sc = builtinScenario("garage");
  const LidarModel m(lidarSensorPreset("os1-64"));
  const flat::FlatWorld fw = flat::flattenWorld(sc.world);
  const PolicyParams pol = policyPreset("lidar-paper");
  const double x[3] = {3.6, 6.6, 1.5}, v[3] = {0, 0, 0};
  const Vec3f vel{0.4f, -0.1f, 0.f};
  std::vector<float> r(m.beams());
  simulateScan(m, 9, fw.hostView(), x, v, 0, r.data());
  std::vector<Vec3f> dirs;
  std::vector<float> dist;
  const lidar::BeamSetup s = m.beamSetup(9);
  for (int i = 0; i < m.beams(); ++i) {
    if (r[i] < 0) continue;
    Vec3f d;
    float dd;
    lidar::beamPair(s, i, &m.directions()[3 * i], r[i], x, v, &d, &dd);
    dirs.push_back(d);
    dist.push_back(dd);
  }
  RmpSum cpu;
  accumulateObservation(pol, ObservationView{dirs.data(), dist.data(), (int)dirs.size(), 1.f}, vel,
                        &cpu);
  ASSERT_GT(cpu.A[0] + cpu.A[3] + cpu.A[5], 0.0);  // obstacles within the radius
  GpuStream stream;
  GpuLidar gpu(m, fw, 9, stream);
  EXPECT_LT(relErr(gpu.evaluatePairs(dirs.data(), dist.data(), (int)dirs.size(), pol, vel), cpu),
            1e-4);
  EXPECT_LT(relErr(gpu.scanAndEvaluate(x, v, 0, pol, vel), cpu), 1e-4);
  EXPECT_LT(relErr(gpu.evaluateRanges(r.data(), x, v, pol, vel), cpu), 1e-4);
  std::copy(r.begin(), r.end(), gpu.rangeStaging());
  EXPECT_LT(relErr(gpu.evaluateRanges(gpu.rangeStaging(), x, v, pol, vel), cpu), 1e-4);
}

// ---- Closed-loop trial batches (docs/method.md §7.4, runLidarTrialsGpu via lidar's make_batch).
// Agreement with the CPU planner and its tolerance: lidar_agree.h.

namespace {

struct LoopCase {
  std::string label;
  const World* world = nullptr;
  uint64_t seed = 0;
};

ParamValues lidarValues(const nlohmann::json& j) {
  return PlannerRegistry::instance().get("lidar").schema.parse(JsonIn(j, "lidar"));
}

/// Runs every case on the CPU planner and as one GPU batch (the runner's path: make_batch), checks
/// the host re-judging of the GPU paths and counts the trials that do not agree.
std::vector<PlanResult> expectBatchEqualsCpu(const ParamValues& v, const SimSettings& sim,
                                             const std::vector<LoopCase>& cases) {
  const PlannerType& type = PlannerRegistry::instance().get("lidar");
  if (!type.make_batch) {
    ADD_FAILURE() << "lidar has no make_batch in a CUDA build";
    return {};
  }
  std::unique_ptr<BatchPlanner> batch = type.make_batch(v, Device::Gpu);
  if (batch == nullptr) {
    ADD_FAILURE() << "no GPU batch planner";
    return {};
  }
  EXPECT_EQ(type.make_batch(v, Device::Cpu), nullptr);
  MapOptions mo;
  mo.voxel_size_m = 1.0;
  mo.build_tsdf = false;
  mo.threads = 1;
  std::vector<std::unique_ptr<VoxelMap>> maps;
  std::vector<std::unique_ptr<AnalyticChecker>> checkers;
  std::vector<PlanningContext> ctxs;
  for (const LoopCase& c : cases) {
    maps.push_back(std::make_unique<VoxelMap>(buildMap(c.world->atTime(0.0), mo)));
    checkers.push_back(std::make_unique<AnalyticChecker>(*c.world));
    ctxs.push_back(makePlanningContext(*c.world, *maps.back(), *checkers.back(), sim, c.seed));
  }
  std::vector<const PlanningContext*> ptrs;
  for (const auto& c : ctxs) ptrs.push_back(&c);
  const std::vector<PlanResult> gpu = batch->planBatch(ptrs);
  if (gpu.size() != cases.size()) {
    ADD_FAILURE() << gpu.size() << " results for " << cases.size() << " trials";
    return {};
  }
  std::vector<PlanResult> cpu;
  std::vector<std::string> labels;
  for (size_t i = 0; i < cases.size(); ++i) {
    cpu.push_back(type.make(v)->plan(ctxs[i]));
    labels.push_back(cases[i].label);
    const PlanResult& g = gpu[i];
    if (g.path_m.empty()) {
      ADD_FAILURE() << cases[i].label << ": empty path";
      return {};
    }
    EXPECT_EQ(g.path_m.front(), ctxs[i].start_m);
    EXPECT_EQ(g.stats["device"], "gpu");
    EXPECT_EQ(g.stats["beams"], cpu.back().stats["beams"]);
    // The runner's re-judging (judgeTrial) of a device success: no collision over time.
    if (g.outcome == Outcome::Success) {
      EXPECT_EQ(firstCollidingSegment(*checkers[i], g.path_m, sim.robot_radius_m, sim.dt_s), -1)
          << cases[i].label;
    }
  }
  test::expectTrialsAgree(labels, cpu, gpu, "gpu");
  return gpu;
}

SimSettings lidarSim(int max_steps) {
  SimSettings sim;  // experiments/lidar.json
  sim.dt_s = 0.01;
  sim.max_steps = max_steps;
  sim.stuck_window_steps = 500;
  return sim;
}

}  // namespace

TEST(GpuLidarTrials, StaticScenariosEqualTheCpuPlanner) {
  REQUIRE_GPU();
  const Scenario garage = builtinScenario("garage"), office = builtinScenario("office");
  std::vector<LoopCase> cases;
  for (const Scenario* sc : {&garage, &office})
    for (uint64_t seed = 0; seed < 4; ++seed)
      cases.push_back({sc->name + " seed " + std::to_string(seed), &sc->world, seed});
  // lidar-paper-os1-noisy of experiments/lidar.json: every seed its own noise.
  expectBatchEqualsCpu(
      lidarValues({{"sensor", "os1-64"}, {"range_sigma_m", 0.03}, {"dropout", 0.1}}),
      lidarSim(6000), cases);
}

TEST(GpuLidarTrials, MovingObstaclesEqualTheCpuPlanner) {
  REQUIRE_GPU();
  const Scenario crossing = builtinScenario("crossing");
  ASSERT_TRUE(crossing.world.isDynamic());
  std::vector<LoopCase> cases;
  for (uint64_t seed = 0; seed < 4; ++seed)
    cases.push_back({"crossing seed " + std::to_string(seed), &crossing.world, seed});
  expectBatchEqualsCpu(lidarValues({{"sensor", "os1-64"}, {"range_sigma_m", 0.02}}), lidarSim(6000),
                       cases);
}

TEST(GpuLidarTrials, HoldAgainstAMovingObstacleEqualsTheCpuPlanner) {
  REQUIRE_GPU();
  const Scenario sc = builtinScenario("moving-obstacle");
  SimSettings sim = lidarSim(static_cast<int>(sc.hold_s / 0.01));
  sim.goal_tolerance_m = -1;  // hold: as `rmpbench lidar` runs it (no goal or stuck test)
  sim.stuck_window_steps = sim.max_steps + 1;
  std::vector<LoopCase> cases{{"moving-obstacle", &sc.world, 0}};
  const std::vector<PlanResult> gpu =
      expectBatchEqualsCpu(lidarValues({{"sensor", "os1-64"}}), sim, cases);
  ASSERT_EQ(gpu.size(), 1u);
  // As the CPU planner (test_lidar): held to the end, pushed aside and back, no collision.
  const PlanResult& r = gpu[0];
  EXPECT_EQ(r.outcome, Outcome::Timeout) << outcomeName(r.outcome);
  EXPECT_EQ(r.steps, sim.max_steps);
  const AnalyticChecker checker(sc.world);
  EXPECT_EQ(firstCollidingSegment(checker, r.path_m, 0.0, sim.dt_s), -1);
  double pushed = 0;
  for (const auto& x : r.path_m) pushed = std::max(pushed, (x - sc.world.goal_m).norm());
  EXPECT_GT(pushed, 1.0);
  EXPECT_LT((r.path_m.back() - sc.world.goal_m).norm(), 0.1);
}

TEST(GpuLidarTrials, MultirotorLatencySweepAndMountEqualTheCpuPlanner) {
  REQUIRE_GPU();
  const Scenario garage = builtinScenario("garage"), crossing = builtinScenario("crossing");
  SimSettings sim = lidarSim(6000);
  sim.vehicle = Vehicle::Multirotor;
  std::vector<LoopCase> cases;
  for (uint64_t seed = 0; seed < 2; ++seed) {
    cases.push_back({"garage multirotor " + std::to_string(seed), &garage.world, seed});
    cases.push_back({"crossing multirotor " + std::to_string(seed), &crossing.world, seed});
  }
  // Latency of 2.4 scan periods (5 pending slots), each column at its own time, sensor 0.1 m up;
  // thinned to 16 × 256 beams: this batch also runs under compute-sanitizer (lidar_gpu.sh).
  expectBatchEqualsCpu(lidarValues({{"sensor", "generic"},
                                    {"channels", 16},
                                    {"columns", 256},
                                    {"latency_s", 0.24},
                                    {"sweep_motion", true},
                                    {"mount_z_m", 0.1}}),
                       sim, cases);
}

TEST(GpuLidarTrials, LatencyBeyondTheDeviceSlotsRunsOnCpuThreads) {
  REQUIRE_GPU();
  const ParamValues v = lidarValues({{"sensor", "os1-64"}, {"latency_s", 5.0}});
  EXPECT_EQ(PlannerRegistry::instance().get("lidar").make_batch(v, Device::Gpu), nullptr);
  const Scenario sc = builtinScenario("garage");
  LidarSensorParams p = lidarSensorPreset("os1-64");
  p.latency_s = 5.0;
  GpuLidarTrialSpec spec;
  EXPECT_THROW(runLidarTrialsGpu({&sc.world}, {spec}, LidarModel(p), policyPreset("lidar-paper"),
                                 lidarSim(100)),
               InputError);
}

TEST(GpuLidarTrials, SameBatchTwiceGivesTheSameBits) {
  REQUIRE_GPU();
  // Fixed-order sums only (block partials added in block order; atomics only on the timers).
  const Scenario garage = builtinScenario("garage"), crossing = builtinScenario("crossing");
  LidarSensorParams p = lidarSensorPreset("os1-64");
  p.channels = 16;
  p.columns = 256;
  p.range_sigma_m = 0.03;
  p.dropout = 0.1;
  const LidarModel m(p);
  std::vector<GpuLidarTrialSpec> specs(4);
  for (int t = 0; t < 4; ++t) {
    const World& w = t % 2 ? crossing.world : garage.world;
    specs[t].start_m = w.start_m;
    specs[t].goal_m = w.goal_m;
    specs[t].world = t % 2;
    specs[t].seed = static_cast<uint64_t>(t / 2);
  }
  const std::vector<const World*> worlds{&garage.world, &crossing.world};
  const auto a = runLidarTrialsGpu(worlds, specs, m, policyPreset("lidar-paper"), lidarSim(800));
  const auto b = runLidarTrialsGpu(worlds, specs, m, policyPreset("lidar-paper"), lidarSim(800));
  ASSERT_EQ(a.size(), 4u);
  ASSERT_EQ(b.size(), 4u);
  for (int t = 0; t < 4; ++t) {
    EXPECT_EQ(a[t].outcome, b[t].outcome);
    EXPECT_EQ(a[t].steps, b[t].steps);
    ASSERT_EQ(a[t].path_m.size(), b[t].path_m.size());
    for (size_t s = 0; s < a[t].path_m.size(); ++s) ASSERT_EQ(a[t].path_m[s], b[t].path_m[s]);
    EXPECT_EQ(a[t].stats["scans"], (a[t].steps - 1) / 5 + 1);  // 20 Hz at 100 Hz control
  }
}
