// Swept judging of moving obstacles (docs/method.md §5.3), both checkers: a robot segment over a
// time interval against primitives that move during it.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "rmpbench/collision/fcl_checker.h"
#include "rmpbench/sim/collision.h"
#include "rmpbench/sim/metrics.h"
#include "rmpbench/worlds/generator.h"
#include "rmpbench/worlds/rng.h"
#include "rmpbench/worlds/world.h"

namespace rmpbench {
namespace {

using V = Eigen::Vector3d;

World arenaWith(std::vector<CsgNode> nodes) {
  World w;
  w.bounds = Aabb{V(0, 0, 0), V(10, 10, 10)};
  w.start_m = V(1, 1, 1);
  w.goal_m = V(9, 9, 9);
  w.geometry = CsgNode::combine(CsgOp::Union, std::move(nodes));
  return w;
}

CsgNode moving(CsgNode n, const Motion& m) {
  n.motion = m;
  return n;
}

struct Checkers {
  explicit Checkers(const World& w) : analytic(w), fcl(w) {}
  AnalyticChecker analytic;
  FclChecker fcl;
  std::vector<const CollisionChecker*> all() const { return {&analytic, &fcl}; }
};

TEST(MovingCollision, CrossingObstacleThatStaticChecksMissIsCaught) {
  // Robot (2,5,5) → (8,5,5) over [0, 1]; a ball of radius 0.5 crosses its line at t = 0.5, where
  // the robot is: at both the start and the end positions of the step it is 3 m away.
  const World w =
      arenaWith({moving(CsgNode::sphere(V(5, 2, 5), 0.5), Motion::linear(V(0, 6, 0))),
                 moving(CsgNode::box(V(5, 2, 2), V(1, 1, 1)), Motion::linear(V(0, 0, 0)))});
  const Checkers c(w);
  const V a(2, 5, 5), b(8, 5, 5);
  // The static checks a judge at the step's start or end positions would run.
  EXPECT_FALSE(AnalyticChecker(w.atTime(0.0)).segmentCollides(a, b, 0.0));
  EXPECT_FALSE(AnalyticChecker(w.atTime(1.0)).segmentCollides(a, b, 0.0));
  for (const CollisionChecker* k : c.all()) {
    EXPECT_TRUE(k->segmentCollidesDuring(a, b, 0.0, 1.0, 0.0)) << k->name();
    EXPECT_TRUE(k->segmentCollidesDuring(a, b, 0.0, 1.0, 0.2)) << k->name();
    // Later in time the ball has gone: the same segment over [1, 2] is free.
    EXPECT_FALSE(k->segmentCollidesDuring(a, b, 1.0, 2.0, 0.2)) << k->name();
    // Frozen at t = 0 (the untimed query): free.
    EXPECT_FALSE(k->segmentCollides(a, b, 0.2)) << k->name();
  }
}

TEST(MovingCollision, ObstacleCrossingBehindTheRobotIsFree) {
  // The ball crosses the robot's line at x = 3 at t = 0.5, when the robot is at x = 5: a snapshot
  // of the whole segment at t = 0.5 would collide, the relative motion does not.
  const World w = arenaWith({moving(CsgNode::sphere(V(3, 2, 5), 0.5), Motion::linear(V(0, 6, 0)))});
  const Checkers c(w);
  const V a(2, 5, 5), b(8, 5, 5);
  EXPECT_TRUE(AnalyticChecker(w.atTime(0.5)).segmentCollides(a, b, 0.0));
  for (const CollisionChecker* k : c.all())
    EXPECT_FALSE(k->segmentCollidesDuring(a, b, 0.0, 1.0, 0.3)) << k->name();
}

TEST(MovingCollision, TurnaroundInsideTheStepIsCaught) {
  // Back and forth 3 m along y, period 2: at t = 0.5 and 1.5 the box is 1.5 m out, at t = 1 it is
  // at the far end, where the robot hovers. Interpolating between the step's end positions
  // would miss it; splitting the step at the turnaround does not.
  const World w = arenaWith(
      {moving(CsgNode::box(V(5, 3, 5), V(1, 1, 1)), Motion::backAndForth(V(0, 3, 0), 2.0))});
  const Checkers c(w);
  const V p(5, 6.3, 5);  // inside the box only near t = 1 (box y in [5.5, 6.5] then)
  EXPECT_FALSE(AnalyticChecker(w.atTime(0.5)).segmentCollides(p, p, 0.0));
  EXPECT_FALSE(AnalyticChecker(w.atTime(1.5)).segmentCollides(p, p, 0.0));
  for (const CollisionChecker* k : c.all()) {
    EXPECT_TRUE(k->segmentCollidesDuring(p, p, 0.5, 1.5, 0.0)) << k->name();
    EXPECT_TRUE(k->segmentCollidesDuring(p, p, 0.5, 1.5, 0.3)) << k->name();
    EXPECT_FALSE(k->segmentCollidesDuring(p, p, 1.6, 2.4, 0.0)) << k->name();
  }
}

TEST(MovingCollision, KeyframeCornerInsideTheStepIsCaught) {
  // An L-shaped track: (0,0,0) at t=0, (3,0,0) at t=1, (3,3,0) at t=2. The robot sits near the
  // corner; at t = 0.5 and 1.5 the ball is 1.5 m from the corner.
  const World w = arenaWith(
      {moving(CsgNode::sphere(V(2, 2, 5), 0.4),
              Motion::keyframes({0, 1, 2}, {V(0, 0, 0), V(3, 0, 0), V(3, 3, 0)}, false))});
  const Checkers c(w);
  const V p(5.2, 2, 5);
  for (const CollisionChecker* k : c.all()) {
    EXPECT_TRUE(k->segmentCollidesDuring(p, p, 0.5, 1.5, 0.0)) << k->name();
    EXPECT_FALSE(k->segmentCollidesDuring(p, p, 1.6, 3.0, 0.0)) << k->name();
  }
}

/// Lower and upper evidence of the true minimum clearance between the robot sphere and one
/// moving primitive over the step, from dense time samples: `sampled` is >= the true minimum;
/// sampled − (relative speed bound)·(half the sample gap) is <= it.
struct SampledClearance {
  double sampled, lower;
};
SampledClearance sampledClearance(const CsgNode& prim, const V& a, const V& b, double t0, double t1,
                                  double rho) {
  constexpr int kSamples = 20000;
  double best = 1e300;
  for (int i = 0; i <= kSamples; ++i) {
    const double s = static_cast<double>(i) / kSamples;
    const double t = t0 + s * (t1 - t0);
    best = std::min(best, prim.signedDistance(a + s * (b - a) - prim.motion->offset(t)) - rho);
  }
  const double speed = (b - a).norm() / (t1 - t0) + prim.motion->maxSpeed();
  return {best, best - speed * 0.5 * (t1 - t0) / kSamples};
}

TEST(MovingCollision, BothCheckersAgreeWithDenseSamplingOnRandomSteps) {
  Rng rng(77);
  int hits = 0, frees = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const V centre(rng.uniform(4, 6), rng.uniform(4, 6), rng.uniform(4, 6));
    CsgNode prim = rng.uniform() < 0.5
                       ? CsgNode::sphere(centre, rng.uniform(0.2, 1.0))
                       : CsgNode::box(centre, V(rng.uniform(0.3, 1.5), rng.uniform(0.3, 1.5),
                                                rng.uniform(0.3, 1.5)));
    const V dir(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
    const int kind = static_cast<int>(rng.below(3));
    if (kind == 0) prim.motion = Motion::linear(rng.uniform(0, 4) * dir);
    if (kind == 1) prim.motion = Motion::backAndForth(2.0 * dir, rng.uniform(0.3, 2.0));
    if (kind == 2)
      prim.motion =
          Motion::keyframes({0.0, 0.3, 0.7, 1.2}, {V::Zero(), dir, -dir, V(0.5, 0.5, 0)}, false);
    const World w = arenaWith({prim});
    const Checkers c(w);
    // Segments through the obstacle's neighbourhood, well inside the arena (its boundary is
    // occupied: kept more than 1 m away).
    const V a = centre + V(rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(-2, 2));
    const V b = centre + V(rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(-2, 2));
    const double t0 = rng.uniform(0, 1), t1 = t0 + rng.uniform(0.05, 1.0);
    const double rho = rng.uniform() < 0.5 ? 0.0 : rng.uniform(0.05, 0.4);
    const SampledClearance cl = sampledClearance(prim, a, b, t0, t1, rho);
    for (const CollisionChecker* k : c.all()) {
      const bool hit = k->segmentCollidesDuring(a, b, t0, t1, rho);
      // FCL may report contact within its time tolerance of a touch (fcl_checker.h).
      if (cl.sampled < -1e-6) {
        EXPECT_TRUE(hit) << k->name() << " trial " << trial;
      }
      if (cl.lower > 2e-3 * (b - a).norm() + 1e-5) {
        EXPECT_FALSE(hit) << k->name() << " trial " << trial;
      }
    }
    if (cl.sampled < -1e-6) ++hits;
    if (cl.lower > 1e-3) ++frees;
  }
  EXPECT_GT(hits, 40);  // the sample exercises both answers
  EXPECT_GT(frees, 40);
}

TEST(MovingCollision, StaticWorldTimedQueriesEqualUntimed) {
  GeneratorConfig g;
  g.obstacles = 40;
  g.seed = 3;
  const World w = generateWorld(g);
  const Checkers c(w);
  Rng rng(5);
  for (int i = 0; i < 300; ++i) {
    const V a(rng.uniform(0.5, 9.9), rng.uniform(0.5, 9.9), rng.uniform(0.5, 9.9));
    const V b = a + V(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
    const double rho = i % 2 ? 0.0 : 0.2;
    for (const CollisionChecker* k : c.all())
      EXPECT_EQ(k->segmentCollidesDuring(a, b, 0.3 * i, 0.3 * i + 0.06, rho),
                k->segmentCollides(a, b, rho));
    EXPECT_EQ(c.analytic.segmentCollides(a, b, rho), w.segmentCollides(a, b, rho));
  }
}

TEST(MovingCollision, TimedPathJudgingUsesTheStateTimes) {
  // The ball of the first test crosses at t = 0.5: a path that passes x = 5 at t = 0.5 collides,
  // one that passes there at t = 1.5 does not.
  const World w = arenaWith({moving(CsgNode::sphere(V(5, 2, 5), 0.5), Motion::linear(V(0, 6, 0)))});
  const AnalyticChecker c(w);
  const V a(2, 5, 5), m(5, 5, 5), b(8, 5, 5), a4(4, 5, 5), b6(6, 5, 5);
  EXPECT_EQ(firstCollidingSegment(c, {a, m, b}, 0.0, 0.5), 0);      // at m at t = 0.5
  EXPECT_EQ(firstCollidingSegment(c, {a, a, m, b}, 0.0, 0.5), -1);  // at m at t = 1: gone
  EXPECT_EQ(firstCollidingSegment(c, {a, a, m, b}, 0.0, 0.25), 1);  // at m at t = 0.5 again
  EXPECT_EQ(firstCollidingSegment(c, {a, a, m, b}, 0.0), -1);       // frozen at t = 0
  // Ball at (5, 2, 5) at t = 0 and (5, 8, 5) at t = 1; the arena boundary is 4 m away.
  EXPECT_NEAR(minClearance(w, {a4, b6}, 1.0), std::sqrt(10.0) - 0.5, 1e-12);
}

}  // namespace
}  // namespace rmpbench
