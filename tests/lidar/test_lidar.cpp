// LiDAR sensor models, exact scans, noise and the scan source (docs/method.md §7). Tolerances:
// - ranges of known scenes: 1e-5 m (the cast is in double, the range is returned as a float:
//   relative rounding 6e-8 of ranges below 10 m);
// - flat ray cast vs World::raycast (the host's interval CSG, in double): 1e-9 m;
// - noise statistics: mean within 4 standard errors, σ within 3 %, dropout within 4 binomial
//   standard deviations (deterministic: the streams are seeded, so these are fixed numbers).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "rmpbench/core/error.h"
#include "rmpbench/lidar/sensor.h"
#include "rmpbench/map/voxel_map.h"
#include "rmpbench/planners/planner.h"
#include "rmpbench/policy/pair_policy.h"
#include "rmpbench/policy/presets.h"
#include "rmpbench/sim/collision.h"
#include "rmpbench/sim/lidar_source.h"
#include "rmpbench/sim/metrics.h"
#include "rmpbench/worlds/flat_raycast.h"
#include "rmpbench/worlds/generator.h"
#include "rmpbench/worlds/scenarios.h"

using namespace rmpbench;

namespace {

constexpr double kDeg = M_PI / 180.0;

World openWorld(std::vector<CsgNode> parts) {
  World w;
  w.bounds = Aabb{Eigen::Vector3d(-50, -50, -50), Eigen::Vector3d(50, 50, 50)};
  w.wall_thickness_m = 0;
  w.geometry = CsgNode::combine(CsgOp::Union, std::move(parts));
  return w;
}

LidarSensorParams small(int channels, int columns, double vmin, double vmax) {
  LidarSensorParams p = lidarSensorPreset("generic");
  p.channels = channels;
  p.columns = columns;
  p.vertical_min_deg = vmin;
  p.vertical_max_deg = vmax;
  p.range_sigma_m = 0;
  p.dropout = 0;
  p.mount_z_m = 0;
  p.min_range_m = 0.2;
  p.max_range_m = 40;
  return p;
}

const double kOrigin[3] = {0, 0, 0}, kRest[3] = {0, 0, 0};

}  // namespace

TEST(LidarModel, BeamCountsAndDirectionsOfEachSensor) {
  struct Case {
    const char* name;
    int channels, columns;
    double vmax_deg, rate_hz;
  };
  for (const Case c : {Case{"os1-64", 64, 512, 16.6, 20}, Case{"os0-128", 128, 2048, 45, 10}}) {
    const LidarModel m(lidarSensorPreset(c.name));
    ASSERT_EQ(m.beams(), c.channels * c.columns) << c.name;
    EXPECT_DOUBLE_EQ(m.periodSeconds(), 1.0 / c.rate_hz);
    const auto& d = m.directions();
    ASSERT_EQ(d.size(), 3u * m.beams());
    for (int col : {0, 1, c.columns / 4, c.columns - 1})
      for (int ch : {0, c.channels / 2, c.channels - 1}) {
        const double* u = &d[3 * (col * c.channels + ch)];
        const double el = (-c.vmax_deg + 2 * c.vmax_deg * ch / (c.channels - 1)) * kDeg;
        const double az = 2 * M_PI * col / c.columns;
        EXPECT_NEAR(u[0], std::cos(el) * std::cos(az), 1e-12) << c.name << " " << col << " " << ch;
        EXPECT_NEAR(u[1], std::cos(el) * std::sin(az), 1e-12);
        EXPECT_NEAR(u[2], std::sin(el), 1e-12);
      }
    for (int i = 0; i < m.beams(); ++i)
      ASSERT_NEAR(d[3 * i] * d[3 * i] + d[3 * i + 1] * d[3 * i + 1] + d[3 * i + 2] * d[3 * i + 2],
                  1.0, 1e-12);
  }
  EXPECT_THROW(lidarSensorPreset("os2"), InputError);
}

TEST(LidarModel, GenericFromParametersAndExplicitElevations) {
  const LidarModel m(small(3, 8, -10, 10));
  EXPECT_EQ(m.beams(), 24);
  EXPECT_NEAR(m.directions()[3 * 1 + 2], 0.0, 1e-15);  // column 0, middle channel: horizontal
  const LidarModel e(small(1, 4, 0, 0), {-30.0, 0.0, 5.0, 60.0});
  EXPECT_EQ(e.channels(), 4);
  EXPECT_NEAR(e.directions()[3 * 3 + 2], std::sin(60 * kDeg), 1e-12);
  LidarSensorParams bad = small(3, 8, 10, -10);
  EXPECT_THROW(LidarModel{bad}, InputError);
  bad = small(3, 8, -10, 10);
  bad.min_range_m = 50;
  EXPECT_THROW(LidarModel{bad}, InputError);
}

// Kills: "min_range_m: must be < max_range_m" without the values, or the other field blamed
// where the user gave only it.
TEST(LidarModel, RulesAcrossFieldsNameBothValues) {
  LidarSensorParams p = small(3, 8, -10, 10);
  p.min_range_m = 10;
  p.max_range_m = 1;
  try {
    LidarModel m(p);
    ADD_FAILURE() << "accepted min_range_m 10 > max_range_m 1";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "min_range_m: 10 m must be < max_range_m 1 m");
  }
  auto c = lidarSensorConflict(p, {{"max_range_m", 1}});
  ASSERT_TRUE(c.has_value());
  EXPECT_EQ(c->param + ": " + c->value + " " + c->rule,
            "max_range_m: 1 m must be > min_range_m 10 m");
  p.max_range_m = 10;  // equal: still refused (strict)
  EXPECT_TRUE(lidarSensorConflict(p).has_value());
  p = small(3, 8, 30, -30);
  c = lidarSensorConflict(p);
  ASSERT_TRUE(c.has_value());
  EXPECT_EQ(c->param + ": " + c->value + " " + c->rule,
            "vertical_min_deg: 30 deg must be <= vertical_max_deg -30 deg");
  EXPECT_FALSE(lidarSensorConflict(small(3, 8, 5, 5)).has_value());  // equal elevations: fine
}

TEST(LidarModel, MountYawRotatesEveryBeam) {
  LidarSensorParams p = small(3, 8, -10, 10);
  p.mount_yaw_deg = 90;
  const LidarModel m(p);
  const double* u = &m.directions()[3 * 1];  // azimuth 0 of the sensor → +y of the body
  EXPECT_NEAR(u[0], 0.0, 1e-12);
  EXPECT_NEAR(u[1], 1.0, 1e-12);
}

TEST(LidarScan, SphereAndBoxFaceGiveAnalyticRanges) {
  const World w = openWorld({CsgNode::sphere(Eigen::Vector3d(5, 0, 0), 1.0),
                             CsgNode::box(Eigen::Vector3d(0, 6, 0), Eigen::Vector3d(2, 2, 2))});
  const LidarModel m(small(3, 8, -10, 10));
  const flat::FlatWorld fw = flat::flattenWorld(w);
  std::vector<float> r(m.beams());
  simulateScan(m, 1, fw.hostView(), kOrigin, kRest, 0, r.data());
  // Column 0 (+x): the sphere. Horizontal beam: 5 − 1; at ±10°: b − √(b² − (25 − 1)), b = 5cos10°.
  const double b = 5 * std::cos(10 * kDeg);
  EXPECT_NEAR(r[1], 4.0, 1e-5);
  EXPECT_NEAR(r[0], b - std::sqrt(b * b - 24), 1e-5);
  EXPECT_NEAR(r[2], b - std::sqrt(b * b - 24), 1e-5);
  // Column 2 (+y): the face y = 5 of the box; at ±10° the slant range 5/cos10° (z = ±0.88 < 1).
  EXPECT_NEAR(r[2 * 3 + 1], 5.0, 1e-5);
  EXPECT_NEAR(r[2 * 3 + 0], 5.0 / std::cos(10 * kDeg), 1e-5);
  EXPECT_NEAR(r[2 * 3 + 2], 5.0 / std::cos(10 * kDeg), 1e-5);
  // Columns 4 and 6 (−x, −y): nothing within 40 m (no walls).
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(r[4 * 3 + k], -1.f);
    EXPECT_EQ(r[6 * 3 + k], -1.f);
  }
}

TEST(LidarScan, MountOffsetAndMinMaxRange) {
  const World w = openWorld({CsgNode::sphere(Eigen::Vector3d(5, 0, 0), 1.0)});
  const flat::FlatWorld fw = flat::flattenWorld(w);
  LidarSensorParams p = small(3, 8, -10, 10);
  p.mount_x_m = 3.85;  // 0.15 m from the sphere: closer than the 0.2 m minimum → dropped
  {
    const LidarModel m(p);
    std::vector<float> r(m.beams());
    simulateScan(m, 1, fw.hostView(), kOrigin, kRest, 0, r.data());
    EXPECT_EQ(r[1], -1.f);
  }
  p.mount_x_m = 1.0;
  p.max_range_m = 2.5;  // the sphere is 3 m from the sensor: beyond the maximum → dropped
  {
    const LidarModel m(p);
    std::vector<float> r(m.beams());
    simulateScan(m, 1, fw.hostView(), kOrigin, kRest, 0, r.data());
    EXPECT_EQ(r[1], -1.f);
  }
  p.max_range_m = 40;
  {
    const LidarModel m(p);
    std::vector<float> r(m.beams());
    simulateScan(m, 1, fw.hostView(), kOrigin, kRest, 0, r.data());
    EXPECT_NEAR(r[1], 3.0, 1e-5);
    // The pair is seen from the body: the point (4, 0, 0) at 4 m along +x.
    Vec3f dir;
    float dist;
    lidar::beamPair(m.beamSetup(1), 1, &m.directions()[3], r[1], kOrigin, kRest, &dir, &dist);
    EXPECT_NEAR(dist, 4.0, 1e-5);
    EXPECT_NEAR(dir.x, 1.0, 1e-6);
  }
}

TEST(LidarScan, FlatRaycastEqualsWorldRaycastOnCsgWorlds) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  int hits = 0, rays = 0;
  for (uint64_t seed = 0; seed < 6; ++seed) {
    GeneratorConfig g;
    g.kind = "csg";
    g.obstacles = 40;
    g.seed = seed;
    g.p_csg = 0.8;
    const World w = generateWorld(g);
    const flat::FlatWorld fw = flat::flattenWorld(w);
    ASSERT_LE(fw.max_stack, flat::kMaxRayStack);
    ASSERT_FALSE(fw.union_only);
    for (int i = 0; i < 400; ++i) {
      Eigen::Vector3d o(5.2 + 4 * u(rng), 5.2 + 4 * u(rng), 5.2 + 4 * u(rng));
      Eigen::Vector3d d(u(rng), u(rng), u(rng));
      d.normalize();
      const std::optional<double> ref = w.raycast(o, d, 20.0);
      const double t = flat::worldRaycast(fw.hostView(), o.data(), d.data(), 20.0);
      ++rays;
      if (!ref) {
        EXPECT_LT(t, 0.0) << "seed " << seed << " ray " << i;
      } else {
        ++hits;
        EXPECT_NEAR(t, *ref, 1e-9) << "seed " << seed << " ray " << i;
      }
    }
  }
  EXPECT_GT(hits, rays / 2);
}

TEST(LidarScan, NoiseAndDropoutMatchTheirParameters) {
  World w;  // a closed room: every beam hits a wall
  w.bounds = Aabb{Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(20, 20, 20)};
  w.wall_thickness_m = 0.5;
  w.geometry = CsgNode::combine(CsgOp::Union, {});
  const flat::FlatWorld fw = flat::flattenWorld(w);
  LidarSensorParams p = lidarSensorPreset("os1-64");
  const LidarModel exact(p);
  p.range_sigma_m = 0.05;
  p.dropout = 0.2;
  const LidarModel noisy(p);
  const double x[3] = {10, 10, 10};
  std::vector<float> r0(exact.beams()), r1(noisy.beams()), r2(noisy.beams());
  simulateScan(exact, 7, fw.hostView(), x, kRest, 0, r0.data());
  simulateScan(noisy, 7, fw.hostView(), x, kRest, 0, r1.data());
  simulateScan(noisy, 7, fw.hostView(), x, kRest, 0, r2.data());
  EXPECT_EQ(r1, r2);  // same seed, same scan → same numbers
  double sum = 0, sum2 = 0;
  int kept = 0, dropped = 0;
  for (int i = 0; i < noisy.beams(); ++i) {
    ASSERT_GT(r0[i], 0.f);
    if (r1[i] < 0) {
      ++dropped;
      continue;
    }
    const double e = static_cast<double>(r1[i]) - r0[i];
    sum += e;
    sum2 += e * e;
    ++kept;
  }
  const int n = noisy.beams();
  const double mean = sum / kept, sd = std::sqrt(sum2 / kept - mean * mean);
  EXPECT_LT(std::fabs(mean), 4 * 0.05 / std::sqrt(kept));
  EXPECT_NEAR(sd, 0.05, 0.03 * 0.05);
  EXPECT_NEAR(static_cast<double>(dropped) / n, 0.2, 4 * std::sqrt(0.2 * 0.8 / n));
  std::vector<float> r3(noisy.beams());  // another seed or scan draws other numbers
  simulateScan(noisy, 8, fw.hostView(), x, kRest, 0, r3.data());
  EXPECT_NE(r1, r3);
  simulateScan(noisy, 7, fw.hostView(), x, kRest, 1, r3.data());
  EXPECT_NE(r1, r3);
}

TEST(LidarScan, SweepMotionTakesEachColumnFromItsOwnPosition) {
  const World w = openWorld({CsgNode::box(Eigen::Vector3d(0, 6, 0), Eigen::Vector3d(40, 2, 40))});
  const flat::FlatWorld fw = flat::flattenWorld(w);
  LidarSensorParams p = small(1, 4, 0, 0);
  p.sweep_motion = true;
  p.rate_hz = 10;  // 0.1 s per revolution
  const LidarModel m(p);
  const double v[3] = {0, 2, 0};  // moving toward the wall y = 5 at 2 m/s
  std::vector<float> r(m.beams());
  simulateScan(m, 1, fw.hostView(), kOrigin, v, 0, r.data());
  // Column 1 (+y) is taken 0.1·(1 − 2/4) = 0.05 s before the scan time: 0.1 m further back.
  EXPECT_NEAR(r[1], 5.1, 1e-5);
}

TEST(LidarSource, ScansAtTheSensorRateWithLatency) {
  const World w = openWorld({CsgNode::sphere(Eigen::Vector3d(1, 0, 0), 0.5)});
  LidarSensorParams p = small(3, 8, -10, 10);
  p.rate_hz = 20;
  p.latency_s = 0.03;
  const LidarModel m(p);
  CpuLidarScanner scanner(m, w, 1);
  const PolicyParams policy = policyPreset("lidar-paper");
  LidarScanSource src(m, scanner, policy);
  std::vector<double> held;
  for (int k = 0; k < 100; ++k) {  // 1 s at 100 Hz
    src.observe(k * 0.01, Vec3f{0, 0, 0});
    held.push_back(src.heldScanTime());
  }
  EXPECT_EQ(src.scans(), 20);
  EXPECT_EQ(src.delivered(), 20);  // the last one (t = 0.95) arrives at 0.98
  EXPECT_EQ(held[2], -1);          // nothing before the first scan arrives at 0.03
  EXPECT_DOUBLE_EQ(held[3], 0.0);
  EXPECT_NEAR(held[7], 0.0, 1e-12);  // the scan of 0.05 arrives at 0.08
  EXPECT_NEAR(held[8], 0.05, 1e-12);
  EXPECT_EQ(src.heldPairs(), 3);  // the three beams of column 0 (+x) see the sphere
  Observation obs;
  src.copyObservation(obs);
  ASSERT_EQ(obs.dir_W.size(), 3u);
  EXPECT_NEAR(obs.distance_m[1], 0.5, 1e-6);
  EXPECT_NEAR(obs.dir_W[1].x, 1.0, 1e-6);
  const RmpSum s = src.obstacleSum(Vec3f{0, 0, 0}, Vec3f{0, 0, 0});
  EXPECT_GT(s.A[0], 0.0);
  EXPECT_LT(s.Af[0], 0.0);  // pushed away from the sphere (−x)
}

TEST(LidarSource, SimdSumEqualsTheAccumulatorWithinFloatRounding) {
  // Tolerance 1e-5 relative: the lanes' e^x / ln(1 + x) differ from libm by a few ulp and the
  // double sums run in four slots.
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-1.f, 1.f), dist(0.f, 2.f);
  const int n = 1000;
  std::vector<Vec3f> dir(n);
  std::vector<float> ux(n), uy(n), uz(n), d(n);
  for (int i = 0; i < n; ++i) {
    Vec3f v{u(rng), u(rng), u(rng)};
    const float len = norm(v);
    dir[i] = (1.f / len) * v;
    ux[i] = dir[i].x;
    uy[i] = dir[i].y;
    uz[i] = dir[i].z;
    d[i] = dist(rng);
  }
  for (const char* preset : {"lidar-paper", "lidar-reference", "paper-printed"}) {
    const PolicyParams p = policyPreset(preset);
    const Vec3f vel{0.7f, -0.2f, 0.1f};
    RmpSum ref, simd;
    accumulateObservation(p, ObservationView{dir.data(), d.data(), n, 1.f}, vel, &ref);
    accumulatePairsSimd(p, ux.data(), uy.data(), uz.data(), d.data(), n, vel, 1.f, &simd);
    for (int k = 0; k < 6; ++k)
      EXPECT_NEAR(simd.A[k], ref.A[k], 1e-5 * std::fabs(ref.A[0])) << preset;
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR(simd.Af[k], ref.Af[k], 1e-5 * std::fabs(ref.Af[0]) + 1e-9) << preset;
  }
}

TEST(LidarPlanner, GarageIsReachedWithoutCollision) {
  const Scenario sc = builtinScenario("garage");
  const PlannerType& type = PlannerRegistry::instance().get("lidar");
  const ParamValues v = type.schema.parse(JsonIn(nlohmann::json::object(), "lidar"));
  SimSettings sim;
  sim.dt_s = 0.01;
  sim.max_steps = 8000;
  sim.stuck_window_steps = 500;
  MapOptions mo;
  mo.voxel_size_m = 0.5;
  mo.build_tsdf = false;
  mo.threads = 1;
  const VoxelMap map = buildMap(sc.world, mo);
  const AnalyticChecker checker(sc.world);
  const PlanningContext ctx = makePlanningContext(sc.world, map, checker, sim, 0);
  const PlanResult r = type.make(v)->plan(ctx);
  EXPECT_EQ(r.outcome, Outcome::Success) << outcomeName(r.outcome) << " after " << r.steps;
  EXPECT_EQ(firstCollidingSegment(checker, r.path_m, 0.0), -1);
  EXPECT_GT(minClearance(sc.world, r.path_m), 0.0);
  EXPECT_EQ(r.stats["beams"].get<int>(), 64 * 512);
  // Scans at 20 Hz while control runs at 100 Hz: one scan per 5 steps.
  EXPECT_EQ(r.stats["scans"].get<int>(), (r.steps - 1) / 5 + 1);
}

TEST(LidarPlanner, MovingObstaclePushesTheRobotAsideAndItReturns) {
  const Scenario sc = builtinScenario("moving-obstacle");
  ASSERT_TRUE(sc.world.isDynamic());
  ASSERT_GT(sc.hold_s, 0);
  const PlannerType& type = PlannerRegistry::instance().get("lidar");
  const ParamValues v = type.schema.parse(JsonIn(nlohmann::json::object(), "lidar"));
  SimSettings sim;  // hold: as `rmpbench lidar` runs it (no goal test, no stuck test)
  sim.dt_s = 0.01;
  sim.max_steps = static_cast<int>(sc.hold_s / sim.dt_s);
  sim.goal_tolerance_m = -1;
  sim.stuck_window_steps = sim.max_steps + 1;
  MapOptions mo;
  mo.voxel_size_m = 0.5;
  mo.build_tsdf = false;
  mo.threads = 1;
  const VoxelMap map = buildMap(sc.world, mo);
  const AnalyticChecker checker(sc.world);
  const PlanningContext ctx = makePlanningContext(sc.world, map, checker, sim, 0);
  const PlanResult r = type.make(v)->plan(ctx);
  EXPECT_EQ(r.outcome, Outcome::Timeout) << outcomeName(r.outcome);  // held to the end
  EXPECT_EQ(r.steps, sim.max_steps);
  EXPECT_EQ(firstCollidingSegment(checker, r.path_m, 0.0, sim.dt_s), -1);
  EXPECT_GT(minClearance(sc.world, r.path_m, sim.dt_s), 0.0);
  double pushed = 0;
  for (const auto& x : r.path_m) pushed = std::max(pushed, (x - sc.world.goal_m).norm());
  EXPECT_GT(pushed, 1.0);                                      // pushed aside ...
  EXPECT_LT((r.path_m.back() - sc.world.goal_m).norm(), 0.1);  // ... and back
}

TEST(Scenarios, UnknownNameListsTheKnownOnes) {
  try {
    builtinScenario("parking");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("garage"), std::string::npos);
  }
  for (const auto& name : builtinScenarioNames()) {
    const Scenario s = builtinScenario(name);
    EXPECT_FALSE(s.world.isOccupied(s.world.start_m)) << name;
    EXPECT_FALSE(s.world.isOccupied(s.world.goal_m)) << name;
  }
}
