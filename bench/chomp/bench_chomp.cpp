// CHOMP iteration rate on the ESDF of 0.2 m voxel maps: an empty arena (walls only) and a
// cluttered reference world of 100 obstacles, for preset ours (n = 200, trilinear, banded solve)
// and preset reference (n = 198, nearest, the authors' objective) with the dense LDLT of every
// update or the banded solve. Each benchmark iteration runs 250 CHOMP updates (tolerance 0, no
// convergence stop); the counter `chomp_iterations_per_s` is the rate of updates on one core.
#include <benchmark/benchmark.h>

#include <memory>

#include "chomp/chomp_optimizer.h"
#include "chomp/chomp_planner.h"
#include "rmpbench/map/voxel_map.h"
#include "rmpbench/worlds/generator.h"

namespace rmpbench {
namespace {

struct Scene {
  World world;
  VoxelMap map;
};

const Scene& scene(int obstacles) {
  static std::unique_ptr<Scene> scenes[2];
  std::unique_ptr<Scene>& s = scenes[obstacles > 0 ? 1 : 0];
  if (!s) {
    s = std::make_unique<Scene>();
    GeneratorConfig gc;
    gc.obstacles = obstacles;
    gc.seed = 1;
    s->world = generateWorld(gc);
    MapOptions mo;
    mo.voxel_size_m = 0.2;
    mo.build_tsdf = false;
    s->map = buildMap(s->world, mo);
  }
  return *s;
}

/// Variant: 0 = preset ours, 1 = preset reference (dense), 2 = preset reference, solver banded.
chomp::ChompOptions variant(int v) {
  chomp::ChompOptions o = chomp::chompPreset(v == 0 ? "ours" : "reference");
  if (v == 2) o.solver = chomp::Solver::Banded;
  o.fd_step_m = 0.2;  // the voxel size, as the planner sets it
  return o;
}

void BM_ChompIterations(benchmark::State& state) {
  const int obstacles = static_cast<int>(state.range(0));
  const Scene& sc = scene(obstacles);
  chomp::ChompOptions o = variant(static_cast<int>(state.range(1)));
  const int waypoints = o.waypoints;
  o.max_iterations = 250;
  o.tolerance = 0.0;  // always run the full cap
  chomp::ChompOptimizer opt(o);
  const chomp::DistanceFn dist = chomp::esdfDistance(sc.map.esdfView(), o.lookup);
  int64_t updates = 0;
  double obstacle_cost = 0;
  for (auto _ : state) {
    opt.initialize(sc.world.start_m, sc.world.goal_m);
    const chomp::ChompSummary s = opt.optimize(dist);
    updates += s.iterations;
    obstacle_cost = s.final_cost.obstacle;
    benchmark::DoNotOptimize(opt.waypoints().data());
  }
  state.counters["chomp_iterations_per_s"] =
      benchmark::Counter(static_cast<double>(updates), benchmark::Counter::kIsRate);
  state.counters["waypoint_evals_per_s"] =
      benchmark::Counter(static_cast<double>(updates) * waypoints, benchmark::Counter::kIsRate);
  state.counters["final_obstacle_cost"] = obstacle_cost;
}
BENCHMARK(BM_ChompIterations)
    ->ArgNames({"obstacles", "variant"})  // variant 0 ours, 1 reference dense, 2 reference banded
    ->ArgsProduct({{0, 100}, {0, 1, 2}})
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace rmpbench

BENCHMARK_MAIN();
