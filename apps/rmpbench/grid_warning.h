#pragma once
/// The warning of the commands that build one map outside a run (`map`, `policy`) for a grid
/// that `rmpbench run` would refuse: fewer than kMinVoxelsAcross voxels across an arena axis
/// (docs/formats.md "map"), with the largest voxel size the run's check accepts.
#include <cstdio>

#include "rmpbench/core/counted.h"
#include "rmpbench/core/text.h"
#include "rmpbench/experiment/experiment.h"
#include "rmpbench/worlds/world.h"

namespace rmpbench::cli {

inline void warnCoarseGrid(const World& world, double voxel_size_m) {
  const double across = voxelsAcrossArena(world, voxel_size_m);
  if (across >= kMinVoxelsAcross) return;
  std::fprintf(stderr,
               "rmpbench: warning: --voxel-size %s m leaves %s across the arena's shortest axis "
               "(%s m); rmpbench run refuses fewer than %d (it accepts a voxel size <= %s m "
               "here)\n",
               gText(voxel_size_m).c_str(),
               counted(static_cast<long long>(across), "voxel").c_str(),
               gText(world.bounds.extent().minCoeff()).c_str(), kMinVoxelsAcross,
               gText(largestVoxelSize(world, kMinVoxelsAcross)).c_str());
}

}  // namespace rmpbench::cli
