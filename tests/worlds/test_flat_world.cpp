// The flattened world of flat_world.h, compiled for the host exactly as the device compiles it:
// the "device path" (whole postfix program, every primitive, no culling) must give the host
// World's answers bit for bit, and its program must keep the closed/open flavour of every leaf
// (a difference removes the open interior of its subtrahends, so their surfaces stay occupied).
#include <gtest/gtest.h>

#include <cmath>

#include "rmpbench/core/error.h"
#include "rmpbench/worlds/flat_world.h"
#include "rmpbench/worlds/generator.h"
#include "rmpbench/worlds/rng.h"
#include "rmpbench/worlds/world.h"

namespace rmpbench {
namespace {

using V = Eigen::Vector3d;

World makeWorld(const std::string& kind, int obstacles, uint64_t seed, double walls = 0.2) {
  GeneratorConfig c;
  c.kind = kind;
  c.obstacles = obstacles;
  c.seed = seed;
  c.wall_thickness_m = walls;
  c.p_csg = 0.5;
  return generateWorld(c);
}

V randomPoint(Rng& rng, const Aabb& b) {
  return V(rng.uniform(b.min.x(), b.max.x()), rng.uniform(b.min.y(), b.max.y()),
           rng.uniform(b.min.z(), b.max.z()));
}

TEST(FlatWorld, DevicePathEqualsHostIsOccupied) {
  // Every leaf and the walls, on random points and on points of a 0.1 m lattice (which lie on
  // the walls' faces): the device runs the whole program, the host only the leaves its grid or
  // BVH does not cull. Mutants: a culling that drops a leaf containing p, an inside test that
  // differs between the two (e.g. < for <=).
  Rng rng(5);
  for (const char* kind : {"reference", "csg"}) {
    for (uint64_t seed : {1, 2}) {
      const World w = makeWorld(kind, 150, seed);
      const flat::FlatWorld f = flat::flattenWorld(w);
      const flat::FlatWorldView view = f.hostView();
      EXPECT_EQ(view.union_only != 0, w.geometry.isUnionOfPrimitives());
      const Aabb region{w.bounds.min.array() - 0.5, w.bounds.max.array() + 0.5};
      int occupied = 0;
      for (int i = 0; i < 50000; ++i) {
        const V p = randomPoint(rng, region);
        const bool occ = w.isOccupied(p);
        ASSERT_EQ(flat::worldOccupied(view, p.data()), occ) << kind << " " << p.transpose();
        occupied += occ;
      }
      EXPECT_GT(occupied, 10000) << kind;
      for (int i = 0; i <= 104; i += 4)
        for (int j = 0; j <= 104; j += 4)
          for (int k = 0; k <= 104; k += 4) {
            const V p(0.1 * i, 0.1 * j, 0.1 * k);
            ASSERT_EQ(flat::worldOccupied(view, p.data()), w.isOccupied(p)) << p.transpose();
          }
    }
  }
}

TEST(FlatWorld, DevicePathEqualsHostSegmentTestOfUnions) {
  // Point robot, union of primitives: the device loops over every primitive, the host over
  // those its BVH keeps; the answers must be the same (mutant: a culling box that misses a
  // primitive the segment touches, or a host test other than flat::segmentHitsPrim).
  Rng rng(7);
  const World w = makeWorld("reference", 150, 3);
  ASSERT_TRUE(w.geometry.isUnionOfPrimitives());
  const flat::FlatWorld f = flat::flattenWorld(w);
  const flat::FlatWorldView view = f.hostView();
  int hits = 0;
  for (int s = 0; s < 20000; ++s) {
    const V a = randomPoint(rng, w.bounds);
    V d(rng.normal(0, 1), rng.normal(0, 1), rng.normal(0, 1));
    const V b = a + rng.uniform(0.0, 2.0) * d.normalized();
    const bool hit = w.segmentCollides(a, b);
    ASSERT_EQ(flat::segmentCollides(view, a.data(), b.data(), 0.0, 0.005), hit) << s;
    hits += hit;
  }
  EXPECT_GT(hits, 4000);
  EXPECT_LT(hits, 16000);
}

/// Box with faces on exactly representable coordinates.
CsgNode cube(double cx, double cy, double cz, double side) {
  return CsgNode::box(V(cx, cy, cz), V(side, side, side));
}

TEST(FlatWorld, ProgramKeepsClosedAndOpenLeaves) {
  // Differences nested two deep, an intersection and a union, with every face on a 0.25 m
  // lattice: lattice points on the faces decide closed vs open. The program must equal
  // CsgNode::contains at every lattice point. Mutants: a difference whose subtrahends are not
  // flipped to open (or whose first child is), a nested difference that does not flip back.
  const CsgNode a = CsgNode::combine(
      CsgOp::Difference,
      {cube(4, 4, 4, 4), CsgNode::combine(CsgOp::Difference, {cube(4, 4, 4, 2), cube(4, 4, 4, 1)}),
       cube(6, 4, 4, 1)});
  const CsgNode b = CsgNode::combine(CsgOp::Intersection, {cube(8, 8, 8, 2), cube(8.5, 8, 8, 2)});
  const CsgNode c = CsgNode::combine(
      CsgOp::Union,
      {CsgNode::combine(CsgOp::Difference, {cube(3, 8, 8, 2), CsgNode::sphere(V(3, 8, 9), 0.5)}),
       CsgNode::combine(CsgOp::Union, {})});
  const CsgNode root = CsgNode::combine(CsgOp::Union, {a, b, c});
  const flat::FlatProgram prog = flat::flattenNode(root);
  ASSERT_LE(prog.max_stack, flat::kMaxFlatStack);
  int inside = 0, face_points = 0;
  for (int i = 0; i <= 44; ++i)
    for (int j = 0; j <= 44; ++j)
      for (int k = 0; k <= 44; ++k) {
        const V p(0.25 * i, 0.25 * j, 0.25 * k);
        const bool want = root.contains(p);
        ASSERT_EQ(
            flat::programContains(prog.nodes.data(), static_cast<int>(prog.nodes.size()), p.data()),
            want)
            << p.transpose();
        inside += want;
      }
  // Hand points: the inner cube's face (a subtrahend of a subtrahend), the removed shell's
  // outer face and the carved sphere's pole (surfaces of subtrahends: occupied), inside the shell
  // and inside the sphere (removed), the outer faces (occupied).
  for (const auto& [p, want] : std::vector<std::pair<V, bool>>{{V(4.5, 4, 4), true},
                                                               {V(5, 4, 4), true},
                                                               {V(4.75, 4, 4), false},
                                                               {V(2, 4, 4), true},
                                                               {V(3, 8, 8.5), true},
                                                               {V(3, 8, 8.75), false},
                                                               {V(3, 8, 7), true}}) {
    ASSERT_EQ(root.contains(p), want) << p.transpose();
    EXPECT_EQ(
        flat::programContains(prog.nodes.data(), static_cast<int>(prog.nodes.size()), p.data()),
        want)
        << p.transpose();
    ++face_points;
  }
  EXPECT_GT(inside, 1000);
  EXPECT_EQ(face_points, 7);
}

TEST(FlatWorld, LeafTestsAreTheHostsOperationByOperation) {
  // leafInside rounds as the host's Eigen expressions of CsgNode::contains do (no FMA: the
  // library and this test build with -ffp-contract=off): on points within a few ulps of a
  // sphere's surface the answers agree exactly. Mutant: d2 summed in another order or fused.
  Rng rng(11);
  const CsgNode s = CsgNode::sphere(V(1.1, 2.3, 3.7), 0.7071);
  const flat::FlatNode leaf = flat::flatLeaf(s, false);
  int inside = 0;
  for (int i = 0; i < 100000; ++i) {
    V d(rng.normal(0, 1), rng.normal(0, 1), rng.normal(0, 1));
    V p = s.center_m + 0.7071 * d.normalized();
    for (int a = 0; a < 3; ++a) p[a] = std::nextafter(p[a], rng.uniform(0, 1) < 0.5 ? -1e9 : 1e9);
    const bool want = s.contains(p);
    ASSERT_EQ(flat::leafInside(leaf, p.data()), want) << p.transpose();
    inside += want;
  }
  EXPECT_GT(inside, 20000);
  EXPECT_LT(inside, 80000);
}

TEST(FlatWorld, TooDeepTreeIsAnInputErrorForTheDeviceButNotTheHost) {
  // A chain of 70 nested intersections needs a 70-bit stack: the device refuses it with an
  // InputError; the host's complex leaf falls back to CsgNode::contains and still answers.
  CsgNode n = CsgNode::sphere(V(5, 5, 5), 1.0);
  for (int i = 0; i < 70; ++i)
    n = CsgNode::combine(CsgOp::Intersection, {CsgNode::sphere(V(5, 5, 5), 2.0 + i), n});
  World w;
  w.bounds = Aabb{V(0, 0, 0), V(10, 10, 10)};
  w.geometry = CsgNode::combine(CsgOp::Union, {n});
  EXPECT_GT(flat::flattenNode(n).max_stack, flat::kMaxFlatStack);
  EXPECT_THROW(flat::flattenWorld(w), InputError);
  EXPECT_TRUE(w.isOccupied(V(5, 5, 5.9)));
  EXPECT_FALSE(w.isOccupied(V(5, 5, 6.1)));
}

}  // namespace
}  // namespace rmpbench
