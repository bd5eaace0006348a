// CHOMP on the GPU (lib/cuda gpu_chomp.h, docs/method.md §6.5) against the CPU optimizer. Every
// test skips with a message when no GPU is present (RMPBENCH_REQUIRE_GPU=1: fails instead).
// Tolerances (and why):
// - solver banded, every objective: bitwise. Both sides run the same chomp_core.h lines per
//   waypoint, sum in waypoint order (thread 0 on the device), round without FMA (-fmad=false,
//   -ffp-contract=off), and sqrt / division are IEEE on both; the ESDF lookups are FieldView's
//   float code. So waypoints after k updates, costs, iteration counts and stop reasons are equal.
// - solver dense on the device is a dense Cholesky of tridiag(−1, 2, −1) whose products with
//   structural zeros are exact zeros: bitwise the banded step (host test ChompCore.*), so bitwise
//   the CPU's banded run. Against the CPU's dense solve (Eigen's pivoted LDLT, another rounding):
//   waypoints within 1e-9 m after 10 updates (each update's solve differs by ~1e-16·cond(A)
//   ≈ 1e-12 relative), the same iteration count and stop reason in at least 7 of 8 full runs
//   (the CPU's own dense and banded runs agree in all 240 cases of results/chomp_reference).
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "../require_gpu.h"
#include "chomp/chomp_optimizer.h"
#include "chomp/chomp_planner.h"
#include "chomp_test_problems.h"
#include "rmpbench/core/error.h"
#include "rmpbench/core/param_archive.h"
#include "rmpbench/cuda/gpu.h"
#include "rmpbench/cuda/gpu_chomp.h"
#include "rmpbench/map/voxel_map.h"
#include "rmpbench/planners/planner.h"
#include "rmpbench/sim/collision.h"
#include "rmpbench/worlds/generator.h"
#include "rmpbench/worlds/world.h"

using namespace rmpbench;
using namespace rmpbench::chomp;

namespace {

using rmpbench::chomp::test::optionsOf;
using rmpbench::chomp::test::Problem;
using rmpbench::chomp::test::problems;

struct CpuRun {
  Eigen::Matrix3Xd xi;
  ChompSummary summary;
};

CpuRun runCpu(const ChompOptions& o, const Problem& p) {
  ChompOptimizer opt(o);
  opt.initialize(p.start, p.goal);
  CpuRun r;
  r.summary = opt.optimize(esdfDistance(p.map.esdfView(), o.lookup));
  r.xi = opt.waypoints();
  return r;
}

std::vector<GpuChompResult> runGpu(const ChompOptions& o, const std::vector<Problem>& ps,
                                   GpuChompBatchInfo* info = nullptr) {
  std::vector<const VoxelMap*> maps;
  std::vector<GpuChompTrial> trials;
  for (size_t i = 0; i < ps.size(); ++i) {
    maps.push_back(&ps[i].map);
    GpuChompTrial t;
    t.params = coreParams(o);
    t.start_m = ps[i].start;
    t.goal_m = ps[i].goal;
    t.map = static_cast<int>(i);
    trials.push_back(t);
  }
  return runChompGpu(maps, trials, info);
}

void expectBitwise(const CpuRun& c, const GpuChompResult& g, const std::string& what) {
  ASSERT_EQ(g.waypoints_m.cols(), c.xi.cols()) << what;
  double worst = 0;
  int differ = 0;
  for (Eigen::Index i = 0; i < c.xi.cols(); ++i)
    for (int a = 0; a < 3; ++a)
      if (g.waypoints_m(a, i) != c.xi(a, i)) {
        ++differ;
        worst = std::max(worst, std::abs(g.waypoints_m(a, i) - c.xi(a, i)));
      }
  EXPECT_EQ(differ, 0) << what << ": " << differ << " coordinates differ, worst by " << worst
                       << " m";
  EXPECT_EQ(g.iterations, c.summary.iterations) << what;
  EXPECT_EQ(g.stop_reason, c.summary.stop_reason) << what;
  EXPECT_EQ(g.initial_cost.total, c.summary.initial_cost.total) << what;
  EXPECT_EQ(g.final_cost.total, c.summary.final_cost.total) << what;
  EXPECT_EQ(g.final_cost.smooth, c.summary.final_cost.smooth) << what;
  EXPECT_EQ(g.final_cost.obstacle, c.summary.final_cost.obstacle) << what;
}

}  // namespace

TEST(ChompGpu, BandedEqualsTheCpuBitForBitAfterKUpdates) {
  REQUIRE_GPU();
  const std::vector<Problem> ps = problems(6, 100);
  // Every objective and variant the banded solve serves, 25 updates each (tolerance 0).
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
    o.max_iterations = 25;
    o.tolerance = 0.0;
    const std::vector<GpuChompResult> g = runGpu(o, ps);
    ASSERT_EQ(g.size(), ps.size());
    for (size_t i = 0; i < ps.size(); ++i)
      expectBitwise(runCpu(o, ps[i]), g[i], name + ", world " + std::to_string(i));
  }
}

TEST(ChompGpu, BandedFullRunsEqualTheCpu) {
  REQUIRE_GPU();
  // Until the stop rules fire (or the cap): same iteration counts, stop reasons and paths.
  const std::vector<Problem> ps = problems(8, 150);
  for (const char* preset : {"reference", "ours"}) {
    ChompOptions o = optionsOf(preset);
    o.solver = Solver::Banded;
    o.max_iterations = 1000;
    const std::vector<GpuChompResult> g = runGpu(o, ps);
    for (size_t i = 0; i < ps.size(); ++i)
      expectBitwise(runCpu(o, ps[i]), g[i],
                    std::string(preset) + " banded, world " + std::to_string(i));
  }
}

TEST(ChompGpu, DenseIsTheBandedStepAndCloseToTheCpuDense) {
  REQUIRE_GPU();
  const std::vector<Problem> ps = problems(8, 100);
  ChompOptions dense = optionsOf("reference");  // solver dense
  ASSERT_EQ(dense.solver, Solver::Dense);
  ChompOptions banded = dense;
  banded.solver = Solver::Banded;
  // k = 10 updates.
  dense.max_iterations = banded.max_iterations = 10;
  dense.tolerance = banded.tolerance = 0.0;
  GpuChompBatchInfo info;
  std::vector<GpuChompResult> g = runGpu(dense, ps, &info);
  EXPECT_TRUE(info.shared_workspace) << "n = 198 dense fits one block's shared memory";
  for (size_t i = 0; i < ps.size(); ++i) {
    expectBitwise(runCpu(banded, ps[i]), g[i], "dense vs CPU banded, world " + std::to_string(i));
    const CpuRun c = runCpu(dense, ps[i]);
    EXPECT_LE((g[i].waypoints_m - c.xi).cwiseAbs().maxCoeff(), 1e-9) << "world " << i;
  }
  // Full runs (cap 100).
  dense.max_iterations = banded.max_iterations = 100;
  dense.tolerance = banded.tolerance = 1e-4;
  g = runGpu(dense, ps);
  int same = 0;
  for (size_t i = 0; i < ps.size(); ++i) {
    expectBitwise(runCpu(banded, ps[i]), g[i], "full dense vs CPU banded " + std::to_string(i));
    const CpuRun c = runCpu(dense, ps[i]);
    same += g[i].iterations == c.summary.iterations && g[i].stop_reason == c.summary.stop_reason;
  }
  EXPECT_GE(same, 7) << "of 8 full runs with the CPU dense solve's iterations and stop reason";
}

TEST(ChompGpu, GlobalWorkspaceWhenSharedMemoryIsTooSmall) {
  REQUIRE_GPU();
  // n = 300 dense: the packed triangle alone is 353 KiB, more than a block's shared memory.
  const std::vector<Problem> ps = problems(3, 100);
  ChompOptions dense = optionsOf("reference");
  dense.waypoints = 300;
  dense.max_iterations = 15;
  ChompOptions banded = dense;
  banded.solver = Solver::Banded;
  GpuChompBatchInfo info;
  const std::vector<GpuChompResult> g = runGpu(dense, ps, &info);
  EXPECT_FALSE(info.shared_workspace);
  EXPECT_EQ(info.trials, 3);
  EXPECT_GT(info.batch_time_s, 0.0);
  for (size_t i = 0; i < ps.size(); ++i)
    expectBitwise(runCpu(banded, ps[i]), g[i], "global workspace, world " + std::to_string(i));
}

TEST(ChompGpu, TimeLimitStopsTheTrial) {
  REQUIRE_GPU();
  const std::vector<Problem> ps = problems(2, 100);
  ChompOptions o = optionsOf("reference");
  o.solver = Solver::Banded;
  o.tolerance = 0.0;
  o.max_iterations = 10000000;
  o.time_limit_s = 1e-7;  // 100 ns: the first update cannot finish in time
  const std::vector<GpuChompResult> g = runGpu(o, ps);
  for (const GpuChompResult& r : g) {
    EXPECT_EQ(r.stop_reason, StopReason::TimeLimit);
    EXPECT_LT(r.iterations, 100);
    EXPECT_GT(r.device_time_s, 0.0);
  }
}

TEST(ChompGpu, BatchPlannerMatchesThePlanner) {
  REQUIRE_GPU();
  // Through the registry, as `rmpbench run --device gpu` does: make_batch(Gpu) over contexts of
  // several worlds against make()->plan() per context (banded: the same paths bit for bit).
  const std::vector<Problem> ps = problems(4, 100);
  const PlannerType& type = PlannerRegistry::instance().get("chomp");
  ASSERT_TRUE(type.make_batch);
  EXPECT_EQ(
      type.make_batch(type.schema.parse(JsonIn(nlohmann::json::object(), "chomp")), Device::Cpu),
      nullptr);
  const nlohmann::json cfg = {{"solver", "banded"}, {"max_iterations", 200}};
  const ParamValues values = type.schema.parse(JsonIn(cfg, "chomp"));
  std::vector<std::unique_ptr<AnalyticChecker>> checkers;
  std::vector<PlanningContext> ctxs;
  for (const Problem& p : ps) {
    checkers.push_back(std::make_unique<AnalyticChecker>(p.world));
    ctxs.push_back(makePlanningContext(p.world, p.map, *checkers.back()));
    ctxs.back().sim.robot_radius_m = 0.05;
  }
  std::vector<const PlanningContext*> ptrs;
  for (const auto& c : ctxs) ptrs.push_back(&c);
  const std::vector<PlanResult> batch = type.make_batch(values, Device::Gpu)->planBatch(ptrs);
  ASSERT_EQ(batch.size(), ctxs.size());
  auto cpu = type.make(values);
  for (size_t i = 0; i < ctxs.size(); ++i) {
    const PlanResult c = cpu->plan(ctxs[i]);
    const PlanResult& g = batch[i];
    EXPECT_EQ(g.outcome, c.outcome);
    EXPECT_EQ(g.steps, c.steps);
    ASSERT_EQ(g.path_m.size(), c.path_m.size());
    for (size_t k = 0; k < c.path_m.size(); ++k)
      ASSERT_EQ(g.path_m[k], c.path_m[k]) << "world " << i << " point " << k;
    EXPECT_EQ(g.stats["stop_reason"], c.stats["stop_reason"]);
    EXPECT_EQ(g.stats["final_total_cost"], c.stats["final_total_cost"]);
    EXPECT_EQ(g.stats["solver"], "banded");
    EXPECT_EQ(g.stats["device"], "gpu");
    EXPECT_EQ(g.stats["batch_trials"], 4);
    EXPECT_GT(g.stats["batch_time_s"].get<double>(), 0.0);
    EXPECT_GT(g.planning_time_s, 0.0);
    EXPECT_GE(g.stats["iteration_time_total_s"].get<double>(), 0.0);
  }
}

TEST(ChompGpu, BadSettingsAreInputErrors) {
  REQUIRE_GPU();
  const std::vector<Problem> ps = problems(1, 50);
  GpuChompTrial t;
  t.params = coreParams(optionsOf("reference"));
  t.start_m = ps[0].start;
  t.goal_m = ps[0].goal;
  t.map = 1;  // out of range
  EXPECT_THROW(runChompGpu({&ps[0].map}, {t}), InputError);
  t.map = 0;
  t.params.fd_step_m = 0.0;
  EXPECT_THROW(runChompGpu({&ps[0].map}, {t}), InputError);
  EXPECT_TRUE(runChompGpu({&ps[0].map}, {}).empty());
}

TEST(ChompGpu, WithoutAGpuRunChompGpuIsAResourceError) {
  if (gpuAvailable()) GTEST_SKIP() << "a GPU is present; this checks the no-GPU path";
  const std::vector<Problem> ps = problems(1, 50);
  GpuChompTrial t;
  t.params = coreParams(optionsOf("ours"));
  EXPECT_THROW(runChompGpu({&ps[0].map}, {t}), ResourceError);
}
