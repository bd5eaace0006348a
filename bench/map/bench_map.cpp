// Map build costs over the paper's 10.4 m arena: the signed EDT and occupancy, per voxel.
// Occupancy comes from the reference world generator (100 obstacles, seed 0), so run lengths and
// envelope sizes are realistic. Args: voxels per axis (52, 104, 208 = 0.2, 0.1, 0.05 m), threads.
// BM_BuildMap: the whole build (occupancy + signed ESDF, no TSDF) on one thread, over reference
// worlds of 100 and 200 obstacles (seed 0), the project's map-build target (52³, ≤ 2 ms on one
// core); time it with cpu_time on a shared machine (taskset -c 1; min of repetitions). Counters:
// per_voxel = wall time per voxel; cpu_ns_per_voxel = process CPU time (all threads) per voxel,
// which stays meaningful on a shared, loaded machine (wall ≈ cpu / threads when idle).
#include <benchmark/benchmark.h>

#include <ctime>
#include <map>
#include <vector>

#include "rmpbench/map/voxel_map.h"
#include "rmpbench/worlds/generator.h"

namespace rmpbench {
namespace {

const World& referenceWorld(int obstacles = 100) {
  static std::map<int, World> cache;
  auto it = cache.find(obstacles);
  if (it == cache.end()) {
    GeneratorConfig c;
    c.kind = "reference";
    c.obstacles = obstacles;
    c.seed = 0;
    it = cache.emplace(obstacles, generateWorld(c)).first;
  }
  return it->second;
}

GridSpec arenaGrid(int n) { return GridSpec::covering(referenceWorld().bounds, 10.4 / n); }

/// Occupancy per grid size, computed once (outside the timed loops).
const std::vector<uint8_t>& occupancy(int n) {
  static std::map<int, std::vector<uint8_t>> cache;
  auto it = cache.find(n);
  if (it == cache.end()) {
    std::vector<uint8_t> occ;
    computeOccupancy(referenceWorld(), arenaGrid(n), 0.0, 0, occ);
    it = cache.emplace(n, std::move(occ)).first;
  }
  return it->second;
}

double processCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

void setPerVoxel(benchmark::State& state, size_t voxels, double cpu_s) {
  state.counters["cpu_ns_per_voxel"] =
      cpu_s / (static_cast<double>(state.iterations()) * static_cast<double>(voxels)) * 1e9;
  // kIsRate | kInvert of (iterations · voxels) = wall seconds per voxel (printed as "…ns").
  state.counters["per_voxel"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * voxels,
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["voxels"] = static_cast<double>(voxels);
}

void BM_SignedEdt(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const int threads = static_cast<int>(state.range(1));
  const GridSpec g = arenaGrid(n);
  const std::vector<uint8_t>& occ = occupancy(n);
  std::vector<float> esdf(g.count());  // reused, as a map rebuild would
  size_t occupied = 0;
  for (uint8_t o : occ) occupied += o;
  const double cpu0 = processCpuSeconds();
  for (auto _ : state) {
    signedEdt(g, occ, threads, esdf);
    benchmark::DoNotOptimize(esdf.data());
    benchmark::ClobberMemory();
  }
  setPerVoxel(state, g.count(), processCpuSeconds() - cpu0);
  state.counters["occupied_fraction"] = static_cast<double>(occupied) / g.count();
}
BENCHMARK(BM_SignedEdt)
    ->ArgsProduct({{52, 104, 208}, {1, 2}})
    ->ArgNames({"n", "threads"})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

void BM_Occupancy(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const int threads = static_cast<int>(state.range(1));
  const GridSpec g = arenaGrid(n);
  std::vector<uint8_t> occ;
  computeOccupancy(referenceWorld(), g, 0.0, threads, occ);  // builds the world's query cache
  const double cpu0 = processCpuSeconds();
  for (auto _ : state) {
    computeOccupancy(referenceWorld(), g, 0.0, threads, occ);
    benchmark::DoNotOptimize(occ.data());
  }
  setPerVoxel(state, g.count(), processCpuSeconds() - cpu0);
}
BENCHMARK(BM_Occupancy)
    ->ArgsProduct({{52, 104, 208}, {1, 2}})
    ->ArgNames({"n", "threads"})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

void BM_BuildMap(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const World& w = referenceWorld(static_cast<int>(state.range(1)));
  MapOptions o;
  o.voxel_size_m = 10.4 / n;
  o.threads = 1;
  o.build_tsdf = false;
  w.isOccupied(w.start_m);  // the world's own query cache is built once, outside the timing
  MapTimings t, sum;
  for (auto _ : state) {
    const VoxelMap m = buildMap(w, o, &t);
    benchmark::DoNotOptimize(m.esdf_m.data());
    sum.occupancy_s += t.occupancy_s;
    sum.esdf_s += t.esdf_s;
  }
  const double it = static_cast<double>(state.iterations());
  state.counters["occupancy_ms"] = sum.occupancy_s / it * 1e3;
  state.counters["esdf_ms"] = sum.esdf_s / it * 1e3;
}
BENCHMARK(BM_BuildMap)
    ->ArgsProduct({{52, 104}, {100, 200}})
    ->ArgNames({"n", "obstacles"})
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace rmpbench

BENCHMARK_MAIN();
