#pragma once
/// The 120-trial GPU batch that test_cuda.cpp (GPU vs CPU) and test_cuda_fast.cpp (fast vs exact)
/// both judge: 60 reference worlds of 120 obstacles (seeds 1000..1059) on default maps, each with
/// rmp-ray at 64 and 256 rays of `policy` and its default raycast at 0.2 m.
#include <cstdint>
#include <memory>
#include <vector>

#include "rmpbench/cuda/gpu_trials.h"
#include "rmpbench/map/voxel_map.h"
#include "rmpbench/policy/ray_policy.h"
#include "rmpbench/worlds/generator.h"
#include "rmpbench/worlds/world.h"

namespace rmpbench::test {

struct TrialBatch120 {
  std::vector<World> worlds;
  std::vector<VoxelMap> maps;
  std::vector<GpuTrialWorld> gpu_worlds;  ///< points into worlds/maps
  std::vector<GpuTrialSpec> specs;
};

/// Held by unique_ptr so the pointers in gpu_worlds stay valid.
inline std::unique_ptr<TrialBatch120> trialBatch120(const PolicyParams& policy) {
  auto b = std::make_unique<TrialBatch120>();
  const int kWorlds = 60;
  for (int s = 0; s < kWorlds; ++s) {
    GeneratorConfig c;
    c.kind = "reference";
    c.obstacles = 120;
    c.seed = static_cast<uint64_t>(1000 + s);
    b->worlds.push_back(generateWorld(c));
    b->maps.push_back(buildMap(b->worlds.back(), MapOptions{}));
  }
  for (int s = 0; s < kWorlds; ++s) {
    b->gpu_worlds.push_back(GpuTrialWorld{&b->worlds[s], &b->maps[s], nullptr});
    for (int rays : {64, 256}) {
      GpuTrialSpec spec;
      spec.num_rays = rays;
      spec.policy = policy;
      spec.raycast = defaultRaycastParams(policy, 0.2);
      spec.start_m = b->worlds[s].start_m;
      spec.goal_m = b->worlds[s].goal_m;
      spec.world = s;
      b->specs.push_back(spec);
    }
  }
  return b;
}

}  // namespace rmpbench::test
