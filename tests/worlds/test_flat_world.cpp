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
#include "world_test_helpers.h"

namespace rmpbench {
namespace {

using V = Eigen::Vector3d;

using test_support::makeWorld;
using test_support::randomPoint;

/// x moved by up to `ulps` representable doubles either way.
double nudge(Rng& rng, double x, int ulps) {
  const int k = static_cast<int>(rng.below(2 * ulps + 1)) - ulps;
  for (int i = 0; i < std::abs(k); ++i) x = std::nextafter(x, k > 0 ? 1e300 : -1e300);
  return x;
}

TEST(FlatWorld, DevicePathEqualsHostIsOccupied) {
  // The device runs the whole program, the host only the leaves its grid or BVH does not cull.
  // Random points, and points within 2 ulps of every primitive's surface and of the walls'
  // faces, where two implementations that round differently disagree. Mutants: a culling that
  // drops a leaf containing p; a host inside test of its own (e.g. Eigen's norm() <= r, or a
  // closed interior box for the walls).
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
      std::vector<V> surface;
      for (const flat::FlatNode& n : f.nodes) {
        if (n.op != flat::FlatOp::Sphere && n.op != flat::FlatOp::Box) continue;
        for (int r = 0; r < 20; ++r) {
          V p;
          if (n.op == flat::FlatOp::Sphere) {
            V d(rng.normal(0, 1), rng.normal(0, 1), rng.normal(0, 1));
            p = V(n.c[0], n.c[1], n.c[2]) + n.h[0] * d.normalized();
          } else {  // a corner, an edge or a face point
            for (int a = 0; a < 3; ++a) {
              const double u = rng.uniform(0, 1);
              p[a] = u < 0.3 ? n.c[a] - n.h[a] : u < 0.6 ? n.c[a] + n.h[a] : n.c[a];
            }
          }
          for (int a = 0; a < 3; ++a) p[a] = nudge(rng, p[a], 2);
          surface.push_back(p);
        }
      }
      for (int r = 0; r < 2000; ++r) {
        V p = randomPoint(rng, w.bounds);
        const int a = static_cast<int>(rng.below(3));
        p[a] = nudge(rng, rng.uniform(0, 1) < 0.5 ? view.in_lo[a] : view.in_hi[a], 2);
        surface.push_back(p);
      }
      int surface_occupied = 0;
      for (const V& p : surface) {
        const bool occ = w.isOccupied(p);
        ASSERT_EQ(flat::worldOccupied(view, p.data()), occ) << kind << " " << p.transpose();
        surface_occupied += occ;
      }
      // Both answers occur near the surfaces (the points are where the decision is close).
      EXPECT_GT(surface_occupied, static_cast<int>(surface.size()) / 5) << kind;
      EXPECT_LT(surface_occupied, static_cast<int>(surface.size()) * 4 / 5) << kind;
    }
  }
}

TEST(FlatWorld, DevicePathEqualsHostSegmentTestOfUnions) {
  // Point robot, union of primitives: the device loops over every primitive, the host over
  // those its BVH keeps; the answers must be the same. Mutant: a culling that drops a primitive
  // the segment touches (a traversal that skips a child, a culling box missing the segment's
  // extent). A host test of its own that is exact too (the old interval raycast) differs only on
  // grazing segments, which random segments do not find: the shared code is what rules it out.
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
