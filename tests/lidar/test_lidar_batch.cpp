// The arithmetic of the GPU LiDAR trial batch (rmpbench/sim/lidar_trial.h, docs/method.md §7.4)
// run on the host, against the CPU planner: the sensor bookkeeping exactly (scan calls and the
// held scan step by step), whole trials within the tolerance of lidar_agree.h. The device runs
// these functions in its kernels (lib/cuda lidar_kernels.cu); test_lidar_gpu compares the device
// itself. No GPU needed.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "lidar_agree.h"
#include "rmpbench/core/error.h"
#include "rmpbench/core/json_check.h"
#include "rmpbench/lidar/sensor.h"
#include "rmpbench/map/voxel_map.h"
#include "rmpbench/planners/planner.h"
#include "rmpbench/policy/presets.h"
#include "rmpbench/sim/collision.h"
#include "rmpbench/sim/lidar_source.h"
#include "rmpbench/sim/lidar_trial.h"
#include "rmpbench/sim/metrics.h"
#include "rmpbench/sim/reactive.h"
#include "rmpbench/worlds/scenarios.h"

using namespace rmpbench;

namespace {

/// Records every scan the source asks for.
class RecordingScanner final : public LidarScanner {
 public:
  struct Call {
    double t, x[3], v[3];
    uint64_t scan;
  };
  void scan(double t_s, const double x[3], const double v[3], uint64_t scan, float* r) override {
    calls.push_back({t_s, {x[0], x[1], x[2]}, {v[0], v[1], v[2]}, scan});
    r[0] = static_cast<float>(scan);  // marks the scan in its ranges
  }
  std::vector<Call> calls;
};

/// The batch's trial loop on the host, as lidar_kernels.cu runs it (scan of a due sensor, the held
/// scan's sum in blocks of 256 beams, command, vehicle step, judging, next step's bookkeeping).
PlanResult emulateBatchTrial(const LidarTrialConfig& b, const LidarWorldData& wd,
                             const PlanningContext& ctx) {
  const LidarScanWorld sw = wd.scanView(wd.scan_nodes.data(), wd.scan_prims.data());
  const LidarJudgeWorld jw = wd.judgeView(wd.judge.nodes.data(), wd.judge.prims.data(),
                                          wd.moving.data(), wd.offsets.data());
  std::vector<float> ranges(static_cast<size_t>(b.slots + 1) * b.beams);
  lidar::BeamSetup setup = b.setup;
  setup.seed = ctx.seed;
  const double start[3] = {ctx.start_m.x(), ctx.start_m.y(), ctx.start_m.z()};
  const double goal[3] = {ctx.goal_m.x(), ctx.goal_m.y(), ctx.goal_m.z()};
  LidarTrialState s;
  lidarTrialStart(b, start, goal, s);
  PlanResult r;
  r.path_m.push_back(ctx.start_m);
  while (s.loop.status == kLoopRunning) {
    if (s.scan_buf >= 0) {
      const flat::FlatWorldView view = lidarScanView(sw, s.scan_index);
      for (int i = 0; i < b.beams; ++i)
        ranges[static_cast<size_t>(s.scan_buf) * b.beams + i] =
            lidar::simulateBeam(setup, view, b.dirs + 3 * i, s.buf_x[s.scan_buf],
                                s.buf_v[s.scan_buf], static_cast<uint64_t>(s.scan_index), i);
    }
    RmpSum obs;
    if (s.held_buf >= 0)
      for (int i0 = 0; i0 < b.beams; i0 += 256) {
        RmpSum blk;
        for (int i = i0; i < std::min(b.beams, i0 + 256); ++i)
          lidarHeldBeam(b, s, i, ranges[static_cast<size_t>(s.held_buf) * b.beams + i], &blk);
        for (int k = 0; k < 6; ++k) obs.A[k] += blk.A[k];
        for (int k = 0; k < 3; ++k) obs.Af[k] += blk.Af[k];
      }
    double a[3];
    lidarCommand(b, goal, obs, s, a);
    const LoopProposal p = loopIntegrate(b.sim, s.loop, a);
    bool hit = false;
    if (p.finite) {
      r.path_m.emplace_back(p.x_m[0], p.x_m[1], p.x_m[2]);
      hit = lidarStepCollides(jw, s.loop.step, s.loop.x_m, p.x_m, b.sim.robot_radius_m,
                              b.collision_sample_m);
    }
    loopJudge(b.sim, goal, p, hit, &s.loop);
    if (s.loop.status == kLoopRunning) lidarSensorPrep(b, s);
  }
  r.outcome = loopOutcome(s.loop.status);
  r.steps = s.loop.step;
  r.stats["scans"] = s.scans;
  r.stats["scans_seen"] = s.delivered;
  return r;
}

ParamValues lidarValues(const nlohmann::json& j) {
  return PlannerRegistry::instance().get("lidar").schema.parse(JsonIn(j, "lidar"));
}

SimSettings lidarSim(int max_steps) {
  SimSettings sim;  // experiments/lidar.json
  sim.dt_s = 0.01;
  sim.max_steps = max_steps;
  sim.stuck_window_steps = 500;
  return sim;
}

/// CPU planner vs the emulated batch on each (scenario, seed).
void expectEmulationEqualsCpu(const ParamValues& v, const SimSettings& sim,
                              const std::vector<std::string>& scenarios,
                              const std::vector<uint64_t>& seeds) {
  const PlannerType& type = PlannerRegistry::instance().get("lidar");
  const LidarModel model(lidarSensorParamsFrom(v));
  const LidarTrialConfig b = lidarTrialConfig(model, policyParamsFrom(v), sim, 0.0);
  const std::vector<double> times = lidarScanTimes(b);
  MapOptions mo;
  mo.voxel_size_m = 1.0;
  mo.build_tsdf = false;
  mo.threads = 1;
  std::vector<std::string> labels;
  std::vector<PlanResult> cpu, emu;
  for (const std::string& name : scenarios) {
    const Scenario sc = builtinScenario(name);
    const LidarWorldData wd = lidarWorldData(sc.world, times, sim);
    const VoxelMap map = buildMap(sc.world.atTime(0.0), mo);
    const AnalyticChecker checker(sc.world);
    for (uint64_t seed : seeds) {
      const PlanningContext ctx = makePlanningContext(sc.world, map, checker, sim, seed);
      labels.push_back(name + " seed " + std::to_string(seed));
      cpu.push_back(type.make(v)->plan(ctx));
      emu.push_back(emulateBatchTrial(b, wd, ctx));
      if (emu.back().outcome == Outcome::Success) {  // the runner's re-judging
        EXPECT_EQ(firstCollidingSegment(checker, emu.back().path_m, 0.0, sim.dt_s), -1);
      }
    }
  }
  test::expectTrialsAgree(labels, cpu, emu, "emulated");
}

}  // namespace

TEST(LidarBatchArithmetic, SensorBookkeepingEqualsTheScanSourceExactly) {
  const World w;  // the scanner is a recorder: the world is never cast
  for (double latency : {0.0, 0.03, 0.24}) {
    LidarSensorParams p = lidarSensorPreset("generic");
    p.channels = 1;
    p.columns = 4;
    p.latency_s = latency;
    p.sweep_motion = true;
    const LidarModel m(p);
    const PolicyParams policy = policyPreset("lidar-paper");
    SimSettings sim;
    sim.dt_s = 0.013;  // not a divisor of the scan period: ticks fall between steps
    sim.max_steps = 300;
    RecordingScanner rec;
    LidarScanSource src(m, rec, policy);
    const LidarTrialConfig b = lidarTrialConfig(m, policy, sim, 0.0);
    EXPECT_EQ(b.slots, static_cast<int>(std::ceil(latency / 0.1)) + 2);
    LidarTrialState s;
    const double start[3] = {1.0, 2.0, 3.0}, goal[3] = {5, 5, 5};
    lidarTrialStart(b, start, goal, s);
    std::vector<float> bufs(b.slots + 1, -1.f);  // each range buffer's scan number
    size_t calls = 0;
    for (int k = 0; k < sim.max_steps; ++k) {
      // A wiggly path; the source sees it as floats, as ObstacleReactivePolicy hands it over.
      if (k > 0) {
        for (int a = 0; a < 3; ++a) s.loop.x_m[a] = start[a] + 0.37 * std::sin(0.05 * k + a);
        s.loop.step = k;
        lidarSensorPrep(b, s);
      }
      src.observe(loopTime(sim, k),
                  Vec3f{static_cast<float>(s.loop.x_m[0]), static_cast<float>(s.loop.x_m[1]),
                        static_cast<float>(s.loop.x_m[2])});
      if (s.scan_buf >= 0) {
        ASSERT_EQ(rec.calls.size(), calls + 1) << "step " << k;
        const RecordingScanner::Call& c = rec.calls.back();
        EXPECT_EQ(c.t, loopTime(sim, k));
        EXPECT_EQ(c.scan, static_cast<uint64_t>(s.scan_index));
        for (int a = 0; a < 3; ++a) {
          EXPECT_EQ(c.x[a], s.buf_x[s.scan_buf][a]) << "step " << k;
          EXPECT_EQ(c.v[a], s.buf_v[s.scan_buf][a]) << "step " << k;
        }
        bufs[s.scan_buf] = static_cast<float>(s.scan_index);
        ++calls;
      }
      ASSERT_EQ(rec.calls.size(), calls) << "step " << k;
      EXPECT_EQ(src.delivered(), s.delivered) << "step " << k;
      // The held scan is the same one (its number), taken at the same time.
      if (s.held_buf >= 0) {
        ASSERT_GE(src.delivered(), 1);
        EXPECT_EQ(src.heldScanTime(), rec.calls[static_cast<size_t>(bufs[s.held_buf])].t)
            << "step " << k << " latency " << latency;
      } else {
        EXPECT_EQ(src.delivered(), 0);
      }
    }
    EXPECT_EQ(src.scans(), s.scans);
    EXPECT_EQ(lidarScanTimes(b).size(), static_cast<size_t>(s.scans));
  }
}

TEST(LidarBatchArithmetic, TooMuchLatencyIsAnInputError) {
  LidarSensorParams p = lidarSensorPreset("os1-64");
  p.latency_s = 5.0;
  EXPECT_THROW(lidarTrialConfig(LidarModel(p), policyPreset("lidar-paper"), SimSettings{}, 0.0),
               InputError);
}

TEST(LidarBatchArithmetic, MovingOffsetsAndSnapshotsAreTheWorldAtTheirTimes) {
  const Scenario sc = builtinScenario("crossing");
  ASSERT_TRUE(sc.world.isDynamic());
  SimSettings sim = lidarSim(200);
  const LidarModel m(lidarSensorPreset("os1-64"));
  const LidarTrialConfig b = lidarTrialConfig(m, policyPreset("lidar-paper"), sim, 0.0);
  const std::vector<double> times = lidarScanTimes(b);
  ASSERT_EQ(times.size(), 40u);  // 20 Hz over 2 s
  const LidarWorldData wd = lidarWorldData(sc.world, times, sim);
  EXPECT_EQ(wd.snapshots, 40);
  EXPECT_EQ(wd.moving.size(), 3u);
  const flat::FlatWorld at = flat::flattenWorld(sc.world.atTime(times[17]));
  const LidarScanWorld sw = wd.scanView(wd.scan_nodes.data(), wd.scan_prims.data());
  const flat::FlatWorldView v = lidarScanView(sw, 17);
  ASSERT_EQ(v.num_prims, static_cast<int>(at.prims.size()));
  for (int i = 0; i < v.num_prims; ++i)
    for (int a = 0; a < 3; ++a) EXPECT_EQ(v.prims[i].c[a], at.prims[i].c[a]);
  // A step through where a moving sphere is at that time collides; the same step at t = 0 not.
  const LidarJudgeWorld jw = wd.judgeView(wd.judge.nodes.data(), wd.judge.prims.data(),
                                          wd.moving.data(), wd.offsets.data());
  const int k = 150;
  const double* o = wd.offsets.data() + static_cast<size_t>(k) * 3 * 3;  // sphere 0 at k·dt
  const double c[3] = {wd.moving[0].c[0] + o[0], wd.moving[0].c[1] + o[1],
                       wd.moving[0].c[2] + o[2]};
  const double a[3] = {c[0] - 0.01, c[1], c[2]}, bb[3] = {c[0] + 0.01, c[1], c[2]};
  EXPECT_TRUE(lidarStepCollides(jw, k, a, bb, 0.0, 0.005));
  const double* o0 = wd.offsets.data();
  if (std::abs(o[1] - o0[1]) > 1.0) {
    EXPECT_FALSE(lidarStepCollides(jw, 0, a, bb, 0.0, 0.005));
  }
  // The judging agrees with the host's swept checker on that step.
  const AnalyticChecker checker(sc.world);
  EXPECT_TRUE(checker.segmentCollidesDuring(Eigen::Vector3d(a[0], a[1], a[2]),
                                            Eigen::Vector3d(bb[0], bb[1], bb[2]), loopTime(sim, k),
                                            loopTime(sim, k + 1), 0.0));
}

TEST(LidarBatchArithmetic, StaticAndMovingScenariosEqualTheCpuPlanner) {
  // A noisy OS-1 64 thinned to 16 × 256 beams (the arithmetic is per beam; fewer keep the CPU
  // reference quick), two seeds per scenario.
  expectEmulationEqualsCpu(lidarValues({{"sensor", "os1-64"},
                                        {"channels", 16},
                                        {"columns", 256},
                                        {"range_sigma_m", 0.03},
                                        {"dropout", 0.1}}),
                           lidarSim(6000), {"garage", "office", "crossing"}, {0, 1});
}

TEST(LidarBatchArithmetic, MultirotorLatencySweepAndMountEqualTheCpuPlanner) {
  SimSettings sim = lidarSim(6000);
  sim.vehicle = Vehicle::Multirotor;
  expectEmulationEqualsCpu(
      lidarValues(
          {{"sensor", "generic"}, {"latency_s", 0.24}, {"sweep_motion", true}, {"mount_z_m", 0.1}}),
      sim, {"crossing"}, {0});
}
