// The GPU CHOMP kernel's own source (lib/cuda/src/chomp_kernels.cu) compiled for the host and run
// with one std::thread per CUDA thread (tests/cuda/chomp_emulation.h), against the CPU optimizer.
// Needs no GPU: it checks the kernel's phases, barriers, strided loops and shared/global
// workspace layout before a device ever runs them. Tolerance: bitwise (the same chomp_core.h
// lines on the same host; test_chomp_gpu.cpp says why the device rounds alike too), for the
// banded solve, and for the dense solve against the CPU's banded run (its products with
// structural zeros are exact zeros).
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "chomp/chomp_optimizer.h"
#include "chomp/chomp_planner.h"
#include "chomp_test_problems.h"
#include "rmpbench/map/voxel_map.h"
#include "rmpbench/sim/collision.h"
#include "rmpbench/worlds/generator.h"
#include "rmpbench/worlds/world.h"

// Last: the emulation's macros (threadIdx, __shared__, ...) must not reach the headers above.
#include "chomp_emulation.h"
#define RMPB_CHOMP_HOST_EMULATION 1
#include "chomp_kernels.cu"

using namespace rmpbench;
using namespace rmpbench::chomp;
namespace cd = rmpbench::cuda_detail;

namespace {

using rmpbench::chomp::test::optionsOf;
using rmpbench::chomp::test::Problem;
using rmpbench::chomp::test::problems;

struct ChompRun {
  Eigen::Matrix3Xd xi;
  int iterations = 0;
  StopReason stop = StopReason::MaxIterations;
  ChompCost initial, final_cost;
};

ChompRun runCpu(const ChompOptions& o, const Problem& p) {
  ChompOptimizer opt(o);
  opt.initialize(p.start, p.goal);
  const ChompSummary s = opt.optimize(esdfDistance(p.map.esdfView(), o.lookup));
  return {opt.waypoints(), s.iterations, s.stop_reason, s.initial_cost, s.final_cost};
}

/// The kernel on the host, laid out as runChompGpu does (gpu_chomp.cpp).
std::vector<ChompRun> runEmulated(const ChompOptions& o, const std::vector<Problem>& ps,
                                  int threads, bool shared) {
  const int nt = static_cast<int>(ps.size());
  std::vector<cd::ChompTrialDev> trials(nt);
  std::vector<FieldView> fields;
  long long ws_total = 0, wp_total = 0, times_total = 0, ws_max = 0;
  for (int t = 0; t < nt; ++t) {
    cd::ChompTrialDev& d = trials[t];
    d.p = coreParams(o);
    for (int a = 0; a < 3; ++a) {
      d.start_m[a] = ps[t].start[a];
      d.goal_m[a] = ps[t].goal[a];
    }
    d.map = t;
    fields.push_back(ps[t].map.esdfView());
    const long long ws = cd::chompWorkspaceDoubles(d.p);
    d.workspace_offset = ws_total;
    d.waypoint_offset = wp_total;
    d.times_offset = times_total;
    d.times_cap = std::min(d.p.max_iterations, 64);
    ws_total += ws;
    ws_max = std::max(ws_max, ws);
    wp_total += 3LL * d.p.n;
    times_total += d.times_cap;
  }
  std::vector<double> global(shared ? 0 : static_cast<size_t>(ws_total),
                             std::numeric_limits<double>::quiet_NaN());
  std::vector<double> wp(static_cast<size_t>(wp_total));
  std::vector<unsigned> times(static_cast<size_t>(std::max(times_total, 1LL)));
  std::vector<cd::ChompOutDev> out(nt);
  cd::emulation::launch(nt, threads, shared ? static_cast<size_t>(ws_max) : 0, cd::chompKernel,
                        static_cast<const cd::ChompTrialDev*>(trials.data()),
                        static_cast<const FieldView*>(fields.data()), global.data(), shared ? 1 : 0,
                        wp.data(), out.data(), times.data());
  std::vector<ChompRun> runs(nt);
  for (int t = 0; t < nt; ++t) {
    runs[t].xi =
        Eigen::Map<const Eigen::Matrix3Xd>(wp.data() + trials[t].waypoint_offset, 3, trials[t].p.n);
    runs[t].iterations = out[t].iterations;
    runs[t].stop = static_cast<StopReason>(out[t].stop_reason);
    runs[t].initial = out[t].initial_cost;
    runs[t].final_cost = out[t].final_cost;
  }
  return runs;
}

void expectBitwise(const ChompRun& c, const ChompRun& g, const std::string& what) {
  ASSERT_EQ(g.xi.cols(), c.xi.cols()) << what;
  int differ = 0;
  double worst = 0;
  for (Eigen::Index i = 0; i < c.xi.cols(); ++i)
    for (int a = 0; a < 3; ++a)
      if (!(g.xi(a, i) == c.xi(a, i))) {
        ++differ;
        worst = std::max(worst, std::abs(g.xi(a, i) - c.xi(a, i)));
      }
  EXPECT_EQ(differ, 0) << what << ": worst by " << worst << " m";
  EXPECT_EQ(g.iterations, c.iterations) << what;
  EXPECT_EQ(g.stop, c.stop) << what;
  EXPECT_EQ(g.initial.total, c.initial.total) << what;
  EXPECT_EQ(g.final_cost.total, c.final_cost.total) << what;
  EXPECT_EQ(g.final_cost.smooth, c.final_cost.smooth) << what;
  EXPECT_EQ(g.final_cost.obstacle, c.final_cost.obstacle) << what;
}

}  // namespace

TEST(ChompEmulated, BandedKernelEqualsTheCpuBitForBit) {
  const std::vector<Problem> ps = problems(2, 100);
  std::vector<std::pair<std::string, ChompOptions>> variants;
  ChompOptions ref = optionsOf("reference");
  ref.solver = Solver::Banded;
  variants.emplace_back("reference banded", ref);
  variants.emplace_back("ours", optionsOf("ours"));
  ChompOptions exact = optionsOf("ours");
  exact.gradient = GradientKind::Exact;
  exact.init = InitKind::Quintic;
  exact.robot_radius_m = 0.1;
  variants.emplace_back("ours exact quintic radius", exact);
  ChompOptions capped = optionsOf("ours");
  capped.max_step_m = 0.02;
  capped.lookup = DistanceLookup::Nearest;
  variants.emplace_back("ours max_step nearest", capped);
  for (auto& [name, o] : variants) {
    o.max_iterations = 20;
    o.tolerance = 0.0;
    for (int threads : {32, 7}) {  // fewer threads than waypoints: every loop strides
      for (bool shared : {true, false}) {
        const std::vector<ChompRun> g = runEmulated(o, ps, threads, shared);
        for (size_t i = 0; i < ps.size(); ++i)
          expectBitwise(runCpu(o, ps[i]), g[i],
                        name + ", " + std::to_string(threads) + " threads, " +
                            (shared ? "shared" : "global") + ", world " + std::to_string(i));
      }
    }
  }
}

TEST(ChompEmulated, FullRunsStopAsTheCpu) {
  const std::vector<Problem> ps = problems(3, 150);
  for (const char* preset : {"reference", "ours"}) {
    ChompOptions o = optionsOf(preset);
    o.solver = Solver::Banded;
    o.max_iterations = 400;
    const std::vector<ChompRun> g = runEmulated(o, ps, 16, true);
    for (size_t i = 0; i < ps.size(); ++i) {
      const ChompRun c = runCpu(o, ps[i]);
      expectBitwise(c, g[i], std::string(preset) + ", world " + std::to_string(i));
      EXPECT_GT(c.iterations, 0);
    }
  }
}

TEST(ChompEmulated, DenseKernelEqualsTheCpuBandedBitForBit) {
  const std::vector<Problem> ps = problems(2, 100);
  ChompOptions dense = optionsOf("reference");
  ASSERT_EQ(dense.solver, Solver::Dense);
  dense.max_iterations = 4;
  dense.tolerance = 0.0;
  ChompOptions banded = dense;
  banded.solver = Solver::Banded;
  for (int threads : {8, 3}) {
    for (bool shared : {true, false}) {
      const std::vector<ChompRun> g = runEmulated(dense, ps, threads, shared);
      for (size_t i = 0; i < ps.size(); ++i) {
        expectBitwise(runCpu(banded, ps[i]), g[i],
                      "dense, " + std::to_string(threads) + " threads, world " + std::to_string(i));
        // and close to the CPU's own dense (Eigen LDLT) run
        EXPECT_LE((g[i].xi - runCpu(dense, ps[i]).xi).cwiseAbs().maxCoeff(), 1e-9);
      }
    }
  }
}

TEST(ChompEmulated, TimeLimitStops) {
  const std::vector<Problem> ps = problems(1, 50);
  ChompOptions o = optionsOf("reference");
  o.solver = Solver::Banded;
  o.tolerance = 0.0;
  o.max_iterations = 1000000;
  o.time_limit_s = 1e-7;
  const std::vector<ChompRun> g = runEmulated(o, ps, 4, true);
  EXPECT_EQ(g[0].stop, StopReason::TimeLimit);
  EXPECT_LT(g[0].iterations, 1000);
}
