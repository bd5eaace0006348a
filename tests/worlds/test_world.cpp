// World queries (walls + geometry) against brute force: the BVH-accelerated queries must equal
// the naive definitions, and raycast / signedDistance / segmentCollides must agree with dense
// sampling of isOccupied().
#include <gtest/gtest.h>

#include <cmath>
#include <thread>
#include <vector>

#include "rmpbench/worlds/generator.h"
#include "rmpbench/worlds/rng.h"
#include "rmpbench/worlds/world.h"
#include "world_test_helpers.h"

namespace rmpbench {
namespace {

using V = Eigen::Vector3d;

using test_support::makeWorld;
using test_support::randomPoint;
V randomDir(Rng& rng) {
  V d(rng.normal(0, 1), rng.normal(0, 1), rng.normal(0, 1));
  return d.normalized();
}

/// Naive definitions straight from docs/method.md §2 (no acceleration).
bool naiveOccupied(const World& w, const V& p) {
  const Aabb in = w.interior();
  const bool free_box = (p.array() > in.min.array()).all() && (p.array() < in.max.array()).all();
  return !free_box || w.geometry.contains(p);
}
double naiveDistance(const World& w, const V& p) {
  const Aabb in = w.interior();
  const V c = 0.5 * (in.min + in.max), h = 0.5 * (in.max - in.min);
  const V q = (p - c).cwiseAbs() - h;
  const double walls = -(q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0));
  return std::min(walls, w.geometry.signedDistance(p));
}

TEST(World, WallsAndInterior) {
  World w;
  w.bounds = Aabb{V(0, 0, 0), V(10.4, 10.4, 10.4)};
  w.wall_thickness_m = 0.2;
  w.geometry = CsgNode::combine(CsgOp::Union, {});
  EXPECT_TRUE(w.interior().min.isApprox(V(0.2, 0.2, 0.2), 1e-15));
  EXPECT_TRUE(w.interior().max.isApprox(V(10.2, 10.2, 10.2), 1e-15));
  EXPECT_TRUE(w.isOccupied(V(0.1, 5, 5)));  // inside a wall
  EXPECT_TRUE(w.isOccupied(V(0.2, 5, 5)));  // wall surface
  EXPECT_TRUE(w.isOccupied(V(-3, 5, 5)));   // outside the bounds
  EXPECT_FALSE(w.isOccupied(V(5, 5, 5)));
  EXPECT_NEAR(w.signedDistance(V(5, 5, 5)), 4.8, 1e-12);  // to the 10.2 m planes
  EXPECT_NEAR(w.signedDistance(V(5, 5, 9.9)), 0.3, 1e-12);
  EXPECT_NEAR(w.signedDistance(V(1, 5, 5)), 0.8, 1e-12);
  EXPECT_NEAR(w.signedDistance(V(0.1, 5, 5)), -0.1, 1e-12);
  EXPECT_NEAR(*w.raycast(V(5, 5, 5), V(1, 0, 0), 100), 5.2, 1e-12);
  EXPECT_NEAR(*w.raycast(V(5, 5, 5), V(0, 0, -1), 100), 4.8, 1e-12);
  EXPECT_FALSE(w.raycast(V(5, 5, 5), V(1, 0, 0), 4.9).has_value());
  EXPECT_EQ(*w.raycast(V(0.1, 5, 5), V(1, 0, 0), 100), 0.0);  // origin occupied
  w.wall_thickness_m = 0.0;  // an edit after queries; no walls: outside the bounds is occupied
  EXPECT_FALSE(w.isOccupied(V(0.1, 5, 5)));
  EXPECT_NEAR(*w.raycast(V(5, 5, 5), V(1, 0, 0), 100), 5.4, 1e-12);
}

TEST(World, AcceleratedQueriesEqualNaiveDefinitions) {
  // Exact equality: the BVH may only skip work, never change a result.
  Rng rng(1);
  for (const char* kind : {"reference", "csg"}) {
    const World w = makeWorld(kind, 120, 3);
    Aabb region{w.bounds.min.array() - 1.0, w.bounds.max.array() + 1.0};
    int occupied = 0;
    for (int i = 0; i < 100000; ++i) {
      const V p = randomPoint(rng, region);
      const bool occ = w.isOccupied(p);
      ASSERT_EQ(occ, naiveOccupied(w, p)) << kind << " " << p.transpose();
      occupied += occ;
      if (w.geometry.isUnionOfPrimitives()) {
        ASSERT_EQ(w.signedDistance(p), naiveDistance(w, p)) << p.transpose();
      } else {
        // CSG leaves may be tightened by their bounding box: never looser than the naive bound.
        ASSERT_GE(w.signedDistance(p), naiveDistance(w, p)) << p.transpose();
      }
    }
    EXPECT_GT(occupied, 20000) << kind;  // non-trivial world
    EXPECT_LT(occupied, 90000) << kind;
  }
}

TEST(World, LazyQueryGridGivesTheBvhValues) {
  // The query grid is built by the 32 768-th isOccupied/signedDistance call of a world (the
  // earlier ones take the BVH): the same points must give the same bits before and after, also
  // when two threads query while one of them builds the grid.
  for (const char* kind : {"reference", "csg"}) {
    const World w = makeWorld(kind, 150, 7);
    Rng rng(3);
    Aabb region{w.bounds.min.array() - 0.5, w.bounds.max.array() + 0.5};
    std::vector<V> pts;
    for (int i = 0; i < 15000; ++i) pts.push_back(randomPoint(rng, region));
    std::vector<double> sd(pts.size());
    std::vector<char> occ(pts.size());
    {
      const World fresh = makeWorld(kind, 150, 7);  // 30 000 queries: below the grid's count
      for (size_t i = 0; i < pts.size(); ++i) {
        sd[i] = fresh.signedDistance(pts[i]);
        occ[i] = fresh.isOccupied(pts[i]);
      }
      for (int i = 0; i < 20000; ++i) (void)fresh.signedDistance(randomPoint(rng, region));
      int grid_differs = 0;  // the grid answers now
      for (size_t i = 0; i < pts.size(); ++i)
        grid_differs += fresh.signedDistance(pts[i]) != sd[i] || fresh.isOccupied(pts[i]) != occ[i];
      EXPECT_EQ(grid_differs, 0) << kind;
    }
    const World shared = makeWorld(kind, 150, 7);
    int differs[2] = {0, 0};
    auto worker = [&](int t) {
      for (int rep = 0; rep < 2; ++rep)
        for (size_t i = t; i < pts.size(); i += 2)
          differs[t] +=
              shared.signedDistance(pts[i]) != sd[i] || shared.isOccupied(pts[i]) != occ[i];
    };
    std::thread a(worker, 0), b(worker, 1);
    a.join();
    b.join();
    EXPECT_EQ(differs[0] + differs[1], 0) << kind;
  }
}

TEST(World, RaycastMatchesDenseSampling) {
  // 1500 rays per world; isOccupied sampled every 2 mm. Every sample before the hit (minus 1e-9)
  // must be free, and the hit point must lie on a surface (|signedDistance| < 1e-9); a miss
  // means all samples up to max length are free.
  Rng rng(5);
  const double step = 2e-3;
  int hits = 0, misses = 0;
  for (const char* kind : {"reference", "csg"}) {
    const World w = makeWorld(kind, 60, 11);
    for (int r = 0; r < 1500; ++r) {
      V o = randomPoint(rng, w.interior());
      const V d = randomDir(rng);
      const double max_len = rng.uniform(0.5, 12.0);
      const auto t = w.raycast(o, d, max_len);
      if (w.isOccupied(o)) {
        ASSERT_TRUE(t.has_value());
        ASSERT_EQ(*t, 0.0);
        continue;
      }
      const double end = t ? *t - 1e-9 : max_len;
      for (double s = 0; s < end; s += step) {
        ASSERT_FALSE(w.isOccupied(o + s * d)) << kind << r;
      }
      ASSERT_FALSE(w.isOccupied(o + std::max(0.0, end) * d)) << kind << r;
      if (t) {
        ++hits;
        ASSERT_LE(*t, max_len);
        ASSERT_LT(std::abs(w.signedDistance(o + *t * d)), 1e-9) << kind << r;
        ASSERT_TRUE(w.isOccupied(o + (*t + 1e-9) * d) || w.isOccupied(o + *t * d)) << kind << r;
      } else {
        ++misses;
      }
    }
  }
  EXPECT_GT(hits, 1000);
  EXPECT_GT(misses, 100);
}

/// Dense samples of every primitive surface (spacing ~ 2 cm).
std::vector<V> surfaceSamples(const World& w) {
  std::vector<V> out;
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  auto addBox = [&](const V& c, const V& h, double spacing) {
    for (int axis = 0; axis < 3; ++axis)
      for (double sign : {-1.0, 1.0}) {
        const int a = (axis + 1) % 3, b = (axis + 2) % 3;
        const int na = static_cast<int>(std::ceil(2 * h[a] / spacing)),
                  nb = static_cast<int>(std::ceil(2 * h[b] / spacing));
        for (int i = 0; i <= na; ++i)
          for (int j = 0; j <= nb; ++j) {
            V p = c;
            p[axis] += sign * h[axis];
            p[a] += -h[a] + 2 * h[a] * i / na;
            p[b] += -h[b] + 2 * h[b] * j / nb;
            out.push_back(p);
          }
      }
  };
  for (const CsgNode& n : w.geometry.children) {
    if (n.op == CsgOp::Sphere) {
      const int count = static_cast<int>(4 * M_PI * n.radius_m * n.radius_m / 4e-4);  // ~2 cm
      for (int i = 0; i < count; ++i) {
        const double z = 1.0 - 2.0 * (i + 0.5) / count, rad = std::sqrt(1 - z * z);
        const double phi = golden * i;
        out.push_back(n.center_m + n.radius_m * V(rad * std::cos(phi), rad * std::sin(phi), z));
      }
    } else {
      addBox(n.center_m, 0.5 * n.size_m, 0.02);
    }
  }
  return out;
}

TEST(World, SignedDistanceOfUnionMatchesSurfaceSampling) {
  // For free points the exact distance d is <= the distance to any surface sample, and the
  // nearest sample is within the sampling resolution of d (2 cm face grids: < 0.0142 m; 2 cm
  // Fibonacci spheres: < 0.02 m). Walls enter through the six plane distances.
  const World w = makeWorld("reference", 25, 21);
  ASSERT_TRUE(w.geometry.isUnionOfPrimitives());
  const std::vector<V> samples = surfaceSamples(w);
  Rng rng(9);
  int tested = 0;
  for (int q = 0; q < 200; ++q) {
    const V p = randomPoint(rng, w.interior());
    const double d = w.signedDistance(p);
    if (d <= 0) {
      EXPECT_TRUE(w.isOccupied(p));
      continue;
    }
    EXPECT_FALSE(w.isOccupied(p));
    const Aabb in = w.interior();
    double brute = std::min((p - in.min).minCoeff(), (in.max - p).minCoeff());
    for (const V& s : samples) brute = std::min(brute, (s - p).norm());
    ASSERT_LE(d, brute + 1e-12) << p.transpose();
    ASSERT_GE(d, brute - 0.02) << p.transpose();
    ++tested;
  }
  EXPECT_GT(tested, 100);
}

TEST(World, SignedDistanceIsASafeBoundForCsg) {
  // For every world kind: a free point's distance never exceeds the raycast distance in any
  // direction (the ball of radius d is free), and the sign matches isOccupied.
  Rng rng(13);
  for (const char* kind : {"reference", "csg"}) {
    const World w = makeWorld(kind, 80, 17);
    for (int q = 0; q < 2000; ++q) {
      const V p = randomPoint(rng, w.bounds);
      const double d = w.signedDistance(p);
      if (std::abs(d) < 1e-9) continue;
      ASSERT_EQ(d < 0, w.isOccupied(p)) << kind << " " << p.transpose();
      if (d < 0) continue;
      for (int k = 0; k < 20; ++k) {
        const auto t = w.raycast(p, randomDir(rng), 100.0);
        ASSERT_TRUE(t.has_value());  // walls enclose everything
        ASSERT_GE(*t, d - 1e-9) << kind;
      }
    }
  }
}

TEST(World, SegmentCollidesMatchesDenseSampling) {
  // Point robot: exact; must flag every segment on which a 1 mm sample is occupied, and every
  // flagged segment must have an occupied point (checked at the raycast hit).
  // Sphere robot (radius 0.3): sampled clearance below the radius => collision; a collision
  // => sampled clearance < radius + 1e-6 + half the step (signedDistance is 1-Lipschitz).
  const World w = makeWorld("reference", 60, 23);
  Rng rng(29);
  const double step = 1e-3, radius = 0.3;
  int point_hits = 0, sphere_hits = 0, sphere_free = 0;
  for (int s = 0; s < 800; ++s) {
    const V a = randomPoint(rng, w.interior());
    const V b = a + rng.uniform(0.05, 3.0) * randomDir(rng);
    const double len = (b - a).norm();
    const int n = static_cast<int>(std::ceil(len / step));
    bool dense = false;
    double min_clear = 1e300;
    for (int i = 0; i <= n; ++i) {
      const V p = a + (b - a) * (static_cast<double>(i) / n);
      dense = dense || w.isOccupied(p);
      min_clear = std::min(min_clear, w.signedDistance(p));
    }
    const bool hit = w.segmentCollides(a, b);
    if (dense) {
      ASSERT_TRUE(hit) << s;
    }
    if (hit && !dense) {
      const auto t = w.raycast(a, (b - a) / len, len);
      ASSERT_TRUE(t.has_value());
      ASSERT_LT(std::abs(w.signedDistance(a + *t * (b - a) / len)), 1e-9);
    }
    point_hits += hit;
    const bool hit_r = w.segmentCollides(a, b, radius);
    if (min_clear < radius) {
      ASSERT_TRUE(hit_r) << s;
    }
    if (hit_r) {
      ASSERT_LT(min_clear, radius + 1e-6 + step) << s;
    }
    sphere_hits += hit_r;
    sphere_free += !hit_r;
  }
  EXPECT_GT(point_hits, 100);
  EXPECT_GT(sphere_hits, point_hits);
  EXPECT_GT(sphere_free, 100);
  // Degenerate segment = point test.
  EXPECT_EQ(w.segmentCollides(w.start_m, w.start_m), w.isOccupied(w.start_m));
}

TEST(World, ConcurrentFirstQueriesAgree) {
  const World w = makeWorld("csg", 100, 31);
  Rng rng(37);
  std::vector<V> pts;
  for (int i = 0; i < 20000; ++i) pts.push_back(randomPoint(rng, w.bounds));
  std::vector<std::vector<double>> out(4);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&, t] {
      for (const V& p : pts) out[t].push_back(w.signedDistance(p) + (w.isOccupied(p) ? 1e6 : 0));
    });
  for (auto& th : threads) th.join();
  for (int t = 1; t < 4; ++t) EXPECT_EQ(out[t], out[0]);
}

TEST(World, CopiesRebuildTheirQueryStructure) {
  World w = makeWorld("reference", 10, 41);
  const V p(5.2, 5.2, 5.2);
  const bool before = w.isOccupied(p);
  World copy = w;
  copy.geometry.children.push_back(CsgNode::sphere(p, 0.5));
  EXPECT_TRUE(copy.isOccupied(p));
  EXPECT_EQ(w.isOccupied(p), before);
}

/// A union world whose root holds a sphere, a box and a nested union (sphere inside), so that an
/// edit changes neither the bounds, the walls, the root op nor the root's child count (today's
/// fingerprint before the fix).
World editableWorld() {
  World w;
  w.bounds = Aabb{V(0, 0, 0), V(10, 10, 10)};
  w.wall_thickness_m = 0.2;
  w.geometry = CsgNode::combine(
      CsgOp::Union, {CsgNode::sphere(V(3, 3, 3), 0.5), CsgNode::box(V(7, 3, 3), V(1, 1, 1)),
                     CsgNode::combine(CsgOp::Union, {CsgNode::sphere(V(5, 7, 5), 0.5)})});
  return w;
}

TEST(WorldQueryCache, EditsAfterAQueryGiveTheNewAnswers) {
  // Each edit keeps bounds, walls, root op and root child count: a cache keyed by those alone
  // answers from the old geometry (the mutant these checks kill).
  World w = editableWorld();
  const V near_sphere(3.9, 3, 3), near_box(7.9, 3, 3), near_nested(5, 7, 5.9);
  for (const V& p : {near_sphere, near_box, near_nested}) {
    ASSERT_FALSE(w.isOccupied(p));
    ASSERT_GT(w.signedDistance(p), 0.3);
    ASSERT_FALSE(w.segmentCollides(p - V(0.01, 0, 0), p + V(0.01, 0, 0)));
  }
  ASSERT_FALSE(w.raycast(V(3, 3, 4.5), V(0, 0, -1), 0.9).has_value());

  w.geometry.children[0].radius_m = 1.0;  // a sphere's radius
  EXPECT_TRUE(w.isOccupied(near_sphere));
  EXPECT_NEAR(w.signedDistance(near_sphere), -0.1, 1e-12);
  EXPECT_TRUE(w.segmentCollides(near_sphere - V(0.01, 0, 0), near_sphere + V(0.01, 0, 0)));
  EXPECT_NEAR(*w.raycast(V(3, 3, 4.5), V(0, 0, -1), 0.9), 0.5, 1e-12);

  w.geometry.children[1].size_m = V(2, 1, 1);  // a box's size
  EXPECT_TRUE(w.isOccupied(near_box));
  EXPECT_NEAR(w.signedDistance(near_box), -0.1, 1e-12);
  EXPECT_TRUE(w.segmentCollides(near_box, near_box + V(0, 0.01, 0)));

  w.geometry.children[2].children[0].center_m = V(5, 7, 5.5);  // a nested child
  EXPECT_TRUE(w.isOccupied(near_nested));
  EXPECT_NEAR(w.signedDistance(near_nested), -0.1, 1e-12);

  // And back: the old answers return (a cache that only ever grows stale would fail here too).
  w.geometry.children[0].radius_m = 0.5;
  EXPECT_FALSE(w.isOccupied(near_sphere));
  // A primitive turned into another kind, and walls thickened, are edits as well.
  w.geometry.children[1] = CsgNode::sphere(V(7, 3, 3), 0.95);
  EXPECT_TRUE(w.isOccupied(V(7.9, 3, 3)));
  EXPECT_FALSE(w.isOccupied(V(7.9, 3.45, 3.45)));  // in the old box, outside the sphere
  w.wall_thickness_m = 0.5;
  EXPECT_TRUE(w.isOccupied(V(0.4, 5, 5)));
}

TEST(WorldQueryCache, SnapshotsKeepTheWorldTheyWereTakenFrom) {
  // WorldQueries answers for the world at the time it was taken; the World itself follows edits.
  World w = editableWorld();
  const V p(3.9, 3, 3);
  const WorldQueries before = w.queries();
  w.geometry.children[0].radius_m = 1.0;
  EXPECT_TRUE(w.isOccupied(p));
  const WorldQueries after = w.queries();
  w.geometry.children[0].radius_m = 2.0;
  EXPECT_TRUE(w.isOccupied(V(3, 3, 4.9)));  // two rebuilds: `before` must still be alive
  EXPECT_FALSE(before.isOccupied(p));
  EXPECT_TRUE(after.isOccupied(p));
  EXPECT_FALSE(after.isOccupied(V(3, 3, 4.9)));
  // Same answers as the World's methods on an unedited world.
  const World g = makeWorld("csg", 60, 43);
  const WorldQueries q = g.queries();
  Rng rng(47);
  for (int i = 0; i < 2000; ++i) {
    const V a = randomPoint(rng, g.bounds), d = randomDir(rng);
    ASSERT_EQ(q.isOccupied(a), g.isOccupied(a));
    ASSERT_EQ(q.signedDistance(a), g.signedDistance(a));
    ASSERT_EQ(q.raycast(a, d, 2.0), g.raycast(a, d, 2.0));
    ASSERT_EQ(q.segmentCollides(a, a + d, 0.1), g.segmentCollides(a, a + d, 0.1));
  }
}

}  // namespace
}  // namespace rmpbench
