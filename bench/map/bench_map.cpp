// Map build costs over the paper's 10.4 m arena: the signed EDT and occupancy, per voxel.
// Occupancy comes from the reference world generator (100 obstacles, seed 0), so run lengths and
// envelope sizes are realistic. Args: voxels per axis (52, 104, 208 = 0.2, 0.1, 0.05 m), threads.
#include <benchmark/benchmark.h>

#include <map>
#include <vector>

#include "rmpbench/map/voxel_map.h"
#include "rmpbench/worlds/generator.h"

namespace rmpbench {
namespace {

const World& referenceWorld() {
  static const World w = [] {
    GeneratorConfig c;
    c.kind = "reference";
    c.obstacles = 100;
    c.seed = 0;
    return generateWorld(c);
  }();
  return w;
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

void setPerVoxel(benchmark::State& state, size_t voxels) {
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
  for (auto _ : state) {
    signedEdt(g, occ, threads, esdf);
    benchmark::DoNotOptimize(esdf.data());
    benchmark::ClobberMemory();
  }
  setPerVoxel(state, g.count());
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
  for (auto _ : state) {
    computeOccupancy(referenceWorld(), g, 0.0, threads, occ);
    benchmark::DoNotOptimize(occ.data());
  }
  setPerVoxel(state, g.count());
}
BENCHMARK(BM_Occupancy)
    ->ArgsProduct({{52, 104, 208}, {1, 2}})
    ->ArgNames({"n", "threads"})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace rmpbench

BENCHMARK_MAIN();
