// Analytic checks of CSG contains / signedDistance / rayIntervals, and interval CSG against
// fine sampling of contains() along random rays.
#include <gtest/gtest.h>

#include <cmath>

#include "rmpbench/worlds/csg.h"
#include "rmpbench/worlds/rng.h"

namespace rmpbench {
namespace {

using V = Eigen::Vector3d;
using Iv = std::vector<std::pair<double, double>>;
constexpr double kTol = 1e-12;

void expectIntervals(const Iv& got, const Iv& want) {
  ASSERT_EQ(got.size(), want.size());
  for (size_t i = 0; i < want.size(); ++i) {
    EXPECT_NEAR(got[i].first, want[i].first, kTol) << "interval " << i;
    EXPECT_NEAR(got[i].second, want[i].second, kTol) << "interval " << i;
  }
}

TEST(Csg, SphereAnalytic) {
  const CsgNode s = CsgNode::sphere(V(0, 0, 0), 1.0);
  EXPECT_TRUE(s.contains(V(1, 0, 0)));  // surface counts as inside
  EXPECT_FALSE(s.contains(V(1 + 1e-12, 0, 0)));
  EXPECT_DOUBLE_EQ(s.signedDistance(V(3, 0, 0)), 2.0);
  EXPECT_DOUBLE_EQ(s.signedDistance(V(0, 0, 0)), -1.0);
  EXPECT_DOUBLE_EQ(s.signedDistance(V(0, 0.5, 0)), -0.5);
  expectIntervals(s.rayIntervals(V(-5, 0, 0), V(1, 0, 0), 100), {{4, 6}});
  expectIntervals(s.rayIntervals(V(0, 0, 0), V(1, 0, 0), 100), {{0, 1}});
  expectIntervals(s.rayIntervals(V(-5, 0, 0), V(1, 0, 0), 4.5), {{4, 4.5}});
  expectIntervals(s.rayIntervals(V(-5, 2, 0), V(1, 0, 0), 100), {});
  expectIntervals(s.rayIntervals(V(-5, 1, 0), V(1, 0, 0), 100), {{5, 5}});  // tangent
  expectIntervals(s.rayIntervals(V(5, 0, 0), V(1, 0, 0), 100), {});         // behind origin
  EXPECT_EQ(s.primitiveCount(), 1u);
  EXPECT_TRUE(s.isUnionOfPrimitives());
  EXPECT_EQ(s.bounds().min, V(-1, -1, -1));
  EXPECT_EQ(s.bounds().max, V(1, 1, 1));
}

TEST(Csg, BoxAnalytic) {
  const CsgNode b = CsgNode::box(V(0, 0, 0), V(2, 4, 6));  // half extents 1, 2, 3
  EXPECT_TRUE(b.contains(V(1, 2, 3)));                     // corner
  EXPECT_FALSE(b.contains(V(1.0001, 0, 0)));
  EXPECT_FALSE(b.contains(V(0, 0, -3.0001)));
  EXPECT_DOUBLE_EQ(b.signedDistance(V(3, 0, 0)), 2.0);
  EXPECT_DOUBLE_EQ(b.signedDistance(V(2, 3, 4)), std::sqrt(3.0));  // corner region
  EXPECT_DOUBLE_EQ(b.signedDistance(V(2, 3, 0)), std::sqrt(2.0));  // edge region
  EXPECT_DOUBLE_EQ(b.signedDistance(V(0, 0, 0)), -1.0);
  EXPECT_DOUBLE_EQ(b.signedDistance(V(0.5, 0, 0)), -0.5);
  EXPECT_DOUBLE_EQ(b.signedDistance(V(0, 0, 2.5)), -0.5);
  expectIntervals(b.rayIntervals(V(-5, 0, 0), V(1, 0, 0), 100), {{4, 6}});
  expectIntervals(b.rayIntervals(V(-5, 2.5, 0), V(1, 0, 0), 100), {});      // parallel, outside
  expectIntervals(b.rayIntervals(V(-5, 2, 0), V(1, 0, 0), 100), {{4, 6}});  // on the face
  const V diag = V(1, 1, 1).normalized();
  // Along the diagonal from (-5,-5,-5): enter when x >= -1 (coord 4), leave when x > 1 (coord 6).
  expectIntervals(b.rayIntervals(V(-5, -5, -5), diag, 100),
                  {{4 * std::sqrt(3.0), 6 * std::sqrt(3.0)}});
  EXPECT_EQ(b.bounds().min, V(-1, -2, -3));
  EXPECT_EQ(b.bounds().max, V(1, 2, 3));
}

TEST(Csg, DifferenceAnalytic) {
  // Unit-half box minus a sphere bitten out of its +x face.
  const CsgNode d = CsgNode::combine(
      CsgOp::Difference, {CsgNode::box(V(0, 0, 0), V(2, 2, 2)), CsgNode::sphere(V(1, 0, 0), 0.5)});
  EXPECT_FALSE(d.contains(V(0.9, 0, 0)));  // carved out
  EXPECT_TRUE(d.contains(V(0.5, 0, 0)));   // on the carved surface: closed set
  EXPECT_TRUE(d.contains(V(0, 0, 0)));
  EXPECT_TRUE(d.contains(V(1, 0.9, 0)));
  expectIntervals(d.rayIntervals(V(-5, 0, 0), V(1, 0, 0), 100), {{4, 5.5}});
  expectIntervals(d.rayIntervals(V(-5, 0.9, 0), V(1, 0, 0), 100), {{4, 6}});  // misses the bite
  EXPECT_DOUBLE_EQ(d.signedDistance(V(-3, 0, 0)), 2.0);
  EXPECT_NEAR(d.signedDistance(V(0.9, 0, 0)), 0.4, kTol);  // to the bite's surface, exact here
  EXPECT_NEAR(d.signedDistance(V(0, 0, 0)), -0.5, kTol);   // -min(1 to faces, 0.5 to bite)
  EXPECT_FALSE(d.isUnionOfPrimitives());
  EXPECT_EQ(d.primitiveCount(), 2u);
  EXPECT_EQ(d.bounds().max, V(1, 1, 1));  // bounds of the first child

  // A hollow: big box minus a ball in its middle gives two intervals.
  const CsgNode h = CsgNode::combine(
      CsgOp::Difference, {CsgNode::box(V(0, 0, 0), V(4, 4, 4)), CsgNode::sphere(V(0, 0, 0), 1)});
  EXPECT_FALSE(h.contains(V(0, 0, 0)));
  expectIntervals(h.rayIntervals(V(-5, 0, 0), V(1, 0, 0), 100), {{3, 4}, {6, 7}});
  expectIntervals(h.rayIntervals(V(0, 0, 0), V(1, 0, 0), 100), {{1, 2}});
  // Subtracting two overlapping carvers: box minus (sphere ∪ sphere).
  const CsgNode two = CsgNode::combine(
      CsgOp::Difference, {CsgNode::box(V(0, 0, 0), V(10, 2, 2)), CsgNode::sphere(V(-1, 0, 0), 1.5),
                          CsgNode::sphere(V(1, 0, 0), 1.5)});
  expectIntervals(two.rayIntervals(V(-10, 0, 0), V(1, 0, 0), 100), {{5, 7.5}, {12.5, 15}});
}

TEST(Csg, IntersectionAndUnionAnalytic) {
  const CsgNode i = CsgNode::combine(
      CsgOp::Intersection, {CsgNode::sphere(V(0, 0, 0), 1), CsgNode::box(V(1, 0, 0), V(2, 2, 2))});
  EXPECT_TRUE(i.contains(V(0.5, 0, 0)));
  EXPECT_FALSE(i.contains(V(-0.5, 0, 0)));
  EXPECT_TRUE(i.contains(V(0, 0, 0)));  // on the box face, inside the sphere
  expectIntervals(i.rayIntervals(V(-5, 0, 0), V(1, 0, 0), 100), {{5, 6}});
  EXPECT_DOUBLE_EQ(i.signedDistance(V(-2, 0, 0)), 2.0);
  EXPECT_DOUBLE_EQ(i.signedDistance(V(0.5, 0, 0)), -0.5);  // inside: exact (min to both)
  EXPECT_EQ(i.bounds().min, V(0, -1, -1));
  EXPECT_EQ(i.bounds().max, V(1, 1, 1));

  const CsgNode u = CsgNode::combine(
      CsgOp::Union, {CsgNode::sphere(V(0, 0, 0), 1), CsgNode::sphere(V(1.5, 0, 0), 1)});
  expectIntervals(u.rayIntervals(V(-5, 0, 0), V(1, 0, 0), 100), {{4, 7.5}});
  EXPECT_DOUBLE_EQ(u.signedDistance(V(5, 0, 0)), 2.5);
  EXPECT_TRUE(u.isUnionOfPrimitives());
  const CsgNode empty = CsgNode::combine(CsgOp::Union, {});
  EXPECT_FALSE(empty.contains(V(0, 0, 0)));
  EXPECT_TRUE(empty.rayIntervals(V(0, 0, 0), V(1, 0, 0), 10).empty());
  EXPECT_GT(empty.signedDistance(V(0, 0, 0)), 1e300);
}

/// A random primitive in [-2, 2]^3.
CsgNode randomPrimitive(Rng& rng) {
  const V c(rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(-2, 2));
  if (rng.uniform() < 0.5) return CsgNode::sphere(c, rng.uniform(0.3, 1.5));
  return CsgNode::box(c, V(rng.uniform(0.3, 2.5), rng.uniform(0.3, 2.5), rng.uniform(0.3, 2.5)));
}

/// A random tree of depth <= 2 mixing all operations.
CsgNode randomTree(Rng& rng, int depth) {
  if (depth == 0 || rng.uniform() < 0.25) return randomPrimitive(rng);
  const CsgOp ops[] = {CsgOp::Union, CsgOp::Intersection, CsgOp::Difference};
  const CsgOp op = ops[rng.below(3)];
  std::vector<CsgNode> kids;
  const int n = 2 + static_cast<int>(rng.below(2));
  for (int k = 0; k < n; ++k) kids.push_back(randomTree(rng, depth - 1));
  return CsgNode::combine(op, std::move(kids));
}

TEST(Csg, RayIntervalsMatchSampledContains) {
  // 3000 random rays through random trees; contains() sampled every 1e-3 m must agree with the
  // intervals at every sample farther than 1e-9 m from an interval end (ends are measure zero).
  Rng rng(42);
  const double step = 1e-3, margin = 1e-9, t_max = 6.0;
  long long checked = 0, inside = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const CsgNode tree = randomTree(rng, 2);
    const V o(rng.uniform(-4, 4), rng.uniform(-4, 4), rng.uniform(-4, 4));
    V d(rng.normal(0, 1), rng.normal(0, 1), rng.normal(0, 1));
    d.normalize();
    const Iv iv = tree.rayIntervals(o, d, t_max);
    for (size_t i = 0; i < iv.size(); ++i) {
      ASSERT_GE(iv[i].first, 0.0);
      ASSERT_LE(iv[i].second, t_max);
      ASSERT_LE(iv[i].first, iv[i].second);
      if (i > 0) {
        ASSERT_LT(iv[i - 1].second, iv[i].first) << "not sorted and disjoint";
      }
    }
    for (double t = 0.0; t <= t_max; t += step) {
      bool in = false, near_end = false;
      for (const auto& [a, b] : iv) {
        in = in || (t >= a && t <= b);
        near_end = near_end || std::abs(t - a) < margin || std::abs(t - b) < margin;
      }
      if (near_end) continue;
      ASSERT_EQ(tree.contains(o + t * d), in) << "trial " << trial << " t " << t;
      ++checked;
      inside += in;
    }
  }
  EXPECT_GT(checked, 1000000);
  EXPECT_GT(inside, 50000);  // the test is not vacuous (random trees are often thin)
}

TEST(Csg, SignedDistanceSignMatchesContainsAndIsBound) {
  // Sign agrees with contains(); and |d| never exceeds the distance to a point of the other
  // side found by sampling the segment towards random points (bound property).
  Rng rng(7);
  int disagreements = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const CsgNode tree = randomTree(rng, 2);
    for (int k = 0; k < 200; ++k) {
      const V p(rng.uniform(-3, 3), rng.uniform(-3, 3), rng.uniform(-3, 3));
      const double d = tree.signedDistance(p);
      if (std::abs(d) > 1e-9) disagreements += (d < 0) != tree.contains(p);
      // Any point q on the other side is at least |d| away.
      const V q(rng.uniform(-3, 3), rng.uniform(-3, 3), rng.uniform(-3, 3));
      if (tree.contains(q) != tree.contains(p) && std::abs(d) > 1e-9) {
        ASSERT_LE(std::abs(d), (q - p).norm() + 1e-9);
      }
    }
  }
  EXPECT_EQ(disagreements, 0);
}

}  // namespace
}  // namespace rmpbench
