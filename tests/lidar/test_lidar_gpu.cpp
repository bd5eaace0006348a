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
#include <cstdlib>

#include "rmpbench/cuda/gpu.h"
#include "rmpbench/cuda/gpu_lidar.h"
#include "rmpbench/policy/presets.h"
#include "rmpbench/worlds/generator.h"
#include "rmpbench/worlds/scenarios.h"

#include "../require_gpu.h"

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
