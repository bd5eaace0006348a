#pragma once
/// Helpers shared by the world tests: generated worlds and random points in a box.
#include <Eigen/Core>
#include <string>

#include "rmpbench/worlds/generator.h"
#include "rmpbench/worlds/rng.h"
#include "rmpbench/worlds/world.h"

namespace rmpbench::test_support {

/// A generated world of `kind` (reference | csg) with half of its nodes CSG for `csg`.
inline World makeWorld(const std::string& kind, int obstacles, uint64_t seed, double walls = 0.2) {
  GeneratorConfig c;
  c.kind = kind;
  c.obstacles = obstacles;
  c.seed = seed;
  c.wall_thickness_m = walls;
  c.p_csg = 0.5;
  return generateWorld(c);
}

/// A uniform random point of box `b`.
inline Eigen::Vector3d randomPoint(Rng& rng, const Aabb& b) {
  return Eigen::Vector3d(rng.uniform(b.min.x(), b.max.x()), rng.uniform(b.min.y(), b.max.y()),
                         rng.uniform(b.min.z(), b.max.z()));
}

}  // namespace rmpbench::test_support
