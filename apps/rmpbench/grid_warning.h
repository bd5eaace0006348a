#pragma once
/// The warning of the commands that build one map outside a run (`map`, `policy`) for a grid
/// that `rmpbench run` would refuse: fewer than kMinVoxelsAcross voxels across an arena axis
/// (docs/formats.md "map").
#include <cstdio>

#include "rmpbench/experiment/experiment.h"
#include "rmpbench/worlds/world.h"

namespace rmpbench::cli {

inline void warnCoarseGrid(const World& world, double voxel_size_m) {
  const double across = voxelsAcrossArena(world, voxel_size_m);
  if (across >= kMinVoxelsAcross) return;
  std::fprintf(stderr,
               "rmpbench: warning: --voxel-size %g m leaves %g voxel%s across the arena's "
               "shortest axis (%g m); rmpbench run refuses fewer than %d\n",
               voxel_size_m, across, across == 1 ? "" : "s", world.bounds.extent().minCoeff(),
               kMinVoxelsAcross);
}

}  // namespace rmpbench::cli
