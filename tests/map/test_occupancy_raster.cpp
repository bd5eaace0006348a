// computeOccupancy (rasterized per obstacle) against computeOccupancyReference (World queried at
// every voxel centre): byte-identical over generated worlds of both generators, voxel sizes that
// do and do not divide the arena, with and without walls and robot inflation, and hand-made
// worlds whose surfaces pass exactly through voxel centres (where a wrong comparison, a changed
// summation order or a shifted centre would flip voxels).
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <string>
#include <vector>

#include "rmpbench/map/voxel_map.h"
#include "rmpbench/worlds/generator.h"

namespace rmpbench {
namespace {

/// Number of voxels where the two paths disagree (and the occupied count, to see the world is not
/// trivially empty or full).
void expectSame(const World& w, double voxel, double radius, int threads, const std::string& what) {
  const GridSpec g = GridSpec::covering(w.bounds, voxel);
  std::vector<uint8_t> ref, fast;
  computeOccupancyReference(w, g, radius, 1, ref);
  computeOccupancy(w, g, radius, threads, fast);
  ASSERT_EQ(ref.size(), fast.size());
  size_t diff = 0, first = ref.size();
  for (size_t a = 0; a < ref.size(); ++a)
    if (ref[a] != fast[a]) {
      if (!diff) first = a;
      ++diff;
    }
  EXPECT_EQ(diff, 0u) << what << " voxel " << voxel << " radius " << radius << ": first at "
                      << first << " (reference " << int(first < ref.size() ? ref[first] : 0) << ")";
}

TEST(OccupancyRaster, EqualsReferenceOnGeneratedWorlds) {
  int worlds = 0;
  for (const char* kind : {"reference", "csg"})
    for (int obstacles : {0, 50, 200})
      for (uint64_t seed : {0, 1, 2}) {
        GeneratorConfig c;
        c.kind = kind;
        c.obstacles = obstacles;
        c.seed = seed;
        c.p_csg = 0.5;
        if (seed == 2) c.wall_thickness_m = 0.0;  // arena edge only
        const World w = generateWorld(c);
        const std::string what =
            std::string(kind) + " o" + std::to_string(obstacles) + " s" + std::to_string(seed);
        // 0.2 and 0.13 / 0.37 (do not divide 10.4: the last centres fall outside the bounds).
        for (double voxel : {0.2, 0.37, 0.13}) expectSame(w, voxel, 0.0, 1 + seed % 2, what);
        ++worlds;
      }
  EXPECT_EQ(worlds, 18);
}

// Moving-obstacle worlds: the map planners' map is that of atTime(0) (docs/method.md §2.8); also
// later times (obstacles moved off the seed layout, so centres no longer sit where the static
// world put them) and the dynamic World itself. Boxes carry no rotation in this project's CSG
// (axis-aligned only), so there is no rotated case to test.
TEST(OccupancyRaster, EqualsReferenceOnMovingWorlds) {
  int worlds = 0;
  for (const char* motion : {"back-and-forth", "linear"})
    for (uint64_t seed : {0, 1}) {
      GeneratorConfig c;
      c.kind = "reference";
      c.obstacles = 120;
      c.seed = seed;
      c.moving_fraction = 0.5;
      c.moving_motion = motion;
      const World w = generateWorld(c);
      ASSERT_TRUE(w.isDynamic());
      const std::string what = std::string(motion) + " s" + std::to_string(seed);
      expectSame(w, 0.2, 0.0, 2, what + " (dynamic world)");
      for (double t : {0.0, 1.3, 7.9}) {
        const World at = w.atTime(t);
        expectSame(at, 0.2, 0.0, 1, what + " t=" + std::to_string(t));
        expectSame(at, 0.37, 0.0, 2, what + " t=" + std::to_string(t));
      }
      expectSame(w.atTime(0.0), 0.2, 0.15, 1, what + " t=0 inflated");
      ++worlds;
    }
  EXPECT_EQ(worlds, 4);
}

TEST(OccupancyRaster, EqualsReferenceWithRobotRadius) {
  for (const char* kind : {"reference", "csg"}) {
    GeneratorConfig c;
    c.kind = kind;
    c.obstacles = 60;
    c.seed = 7;
    c.p_csg = 0.5;
    const World w = generateWorld(c);
    for (double radius : {0.05, 0.25}) expectSame(w, 0.3, radius, 2, kind);
  }
}

// A run's stop ends the occupancy too (MapOptions::cancel, read per i-plane and per obstacle, as
// the EDT reads it per plane): a flag set before the raster leaves every plane unwritten (before,
// the whole occupancy ran first: walls and obstacles set); an unset flag changes no bit.
TEST(OccupancyRaster, CancelFlagStopsTheRasterAndOtherwiseChangesNothing) {
  GeneratorConfig c;
  c.obstacles = 60;
  c.seed = 3;
  const World w = generateWorld(c);
  const GridSpec g = GridSpec::covering(w.bounds, 0.2);
  for (double radius : {0.0, 0.15})
    for (int threads : {1, 2}) {
      std::vector<uint8_t> plain, with_flag, cancelled;
      computeOccupancy(w, g, radius, threads, plain);
      std::atomic<bool> cancel{false};
      computeOccupancy(w, g, radius, threads, with_flag, &cancel);
      EXPECT_EQ(plain, with_flag) << "radius " << radius << ", threads " << threads;
      ASSERT_GT(std::count(plain.begin(), plain.end(), uint8_t{1}), 0);
      cancel = true;
      computeOccupancy(w, g, radius, threads, cancelled, &cancel);
      ASSERT_EQ(cancelled.size(), g.count());
      EXPECT_EQ(std::count(cancelled.begin(), cancelled.end(), uint8_t{1}), 0)
          << "radius " << radius << ", threads " << threads << ": planes rastered after the cancel";
    }
}

/// Surfaces through voxel centres: a sphere centred on a centre whose radius is a whole number of
/// voxels, boxes whose faces lie on centres, nested unions, a non-union root, difference and
/// intersection, and walls whose inner face lies on a centre plane.
TEST(OccupancyRaster, EqualsReferenceOnBoundaryCases) {
  const double v = 0.1;
  World w;
  w.bounds = Aabb{Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(3.2, 3.0, 2.6)};
  w.wall_thickness_m = 0.25;  // inner face at 0.25 = a centre coordinate
  const Eigen::Vector3d c0(1.05, 1.05, 1.05);
  w.geometry = CsgNode::combine(
      CsgOp::Union,
      {CsgNode::sphere(c0, 5 * v), CsgNode::sphere(Eigen::Vector3d(2.25, 1.55, 1.35), 3 * v),
       CsgNode::box(Eigen::Vector3d(2.05, 2.05, 1.05), Eigen::Vector3d(0.6, 0.4, 0.8)),
       CsgNode::combine(
           CsgOp::Union,
           {CsgNode::combine(CsgOp::Union,
                             {CsgNode::sphere(Eigen::Vector3d(0.75, 2.35, 1.95), 0.3)})}),
       CsgNode::combine(
           CsgOp::Difference,
           {CsgNode::box(Eigen::Vector3d(2.45, 0.65, 1.85), Eigen::Vector3d(0.8, 0.8, 0.8)),
            CsgNode::sphere(Eigen::Vector3d(2.45, 0.65, 2.25), 0.3)}),
       CsgNode::combine(
           CsgOp::Intersection,
           {CsgNode::sphere(Eigen::Vector3d(1.65, 2.45, 0.65), 0.4),
            CsgNode::box(Eigen::Vector3d(1.85, 2.45, 0.65), Eigen::Vector3d(0.4, 0.4, 0.4))})});
  for (int threads : {1, 3}) expectSame(w, v, 0.0, threads, "boundary");
  expectSame(w, v, 0.15, 2, "boundary inflated");

  World single = w;  // a root that is not a union
  single.geometry = CsgNode::sphere(c0, 0.5);
  expectSame(single, v, 0.0, 1, "sphere root");
  World none = w;
  none.geometry = CsgNode::combine(CsgOp::Union, {});
  none.wall_thickness_m = 0.0;
  expectSame(none, v, 0.0, 1, "empty");
  World solid = w;
  solid.wall_thickness_m = 1.5;  // walls meet: no free space at all
  expectSame(solid, v, 0.0, 1, "degenerate");
}

}  // namespace
}  // namespace rmpbench
