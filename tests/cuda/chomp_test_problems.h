#pragma once
/// The CHOMP test problems shared by test_chomp_gpu.cpp and test_chomp_emulated.cpp: reference
/// worlds (seeds 0..count-1) on 0.2 m maps with their planning start and goal, and the resolved
/// options of a preset at that voxel size.
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "chomp/chomp_planner.h"
#include "rmpbench/map/voxel_map.h"
#include "rmpbench/sim/collision.h"
#include "rmpbench/worlds/generator.h"
#include "rmpbench/worlds/world.h"

namespace rmpbench::chomp::test {

struct Problem {
  World world;
  VoxelMap map;
  Eigen::Vector3d start, goal;
};

inline std::vector<Problem> problems(int count, int obstacles) {
  std::vector<Problem> out;
  for (int s = 0; s < count; ++s) {
    GeneratorConfig c;
    c.kind = "reference";
    c.obstacles = obstacles;
    c.seed = static_cast<uint64_t>(s);
    Problem p;
    p.world = generateWorld(c);
    MapOptions mo;
    mo.voxel_size_m = 0.2;
    mo.build_tsdf = false;
    p.map = buildMap(p.world, mo);
    const AnalyticChecker checker(p.world);
    const PlanningContext ctx = makePlanningContext(p.world, p.map, checker);
    p.start = ctx.start_m;
    p.goal = ctx.goal_m;
    out.push_back(std::move(p));
  }
  return out;
}

inline ChompOptions optionsOf(const std::string& preset) {
  return resolvedOptions(chompPreset(preset), 0.2, 0.0);
}

}  // namespace rmpbench::chomp::test
