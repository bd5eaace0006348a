// FclChecker against the analytic world (World::segmentCollides) and an independent ground truth:
// the exact clearance of the segment's centre line to every convex piece of the world.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <limits>
#include <thread>
#include <vector>

#include "rmpbench/collision/fcl_checker.h"
#include "rmpbench/core/error.h"
#include "rmpbench/core/system.h"
#include "rmpbench/sim/collision.h"
#include "rmpbench/worlds/generator.h"
#include "rmpbench/worlds/rng.h"
#include "rmpbench/worlds/world.h"

namespace rmpbench {
namespace {

using Eigen::Vector3d;

/// One convex piece of a union world: a sphere or a box [lo, hi].
struct Piece {
  bool sphere = false;
  Vector3d c = Vector3d::Zero(), h = Vector3d::Zero();
  double r = 0.0;
};

double boxSdf(const Vector3d& p, const Vector3d& c, const Vector3d& h) {
  const Vector3d q = (p - c).cwiseAbs() - h;
  return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
}

void flatten(const CsgNode& n, std::vector<Piece>* out) {
  if (n.op == CsgOp::Sphere) {
    out->push_back({true, n.center_m, Vector3d::Zero(), n.radius_m});
  } else if (n.op == CsgOp::Box) {
    out->push_back({false, n.center_m, 0.5 * n.size_m, 0.0});
  } else {
    ASSERT_EQ(n.op, CsgOp::Union);
    for (const auto& c : n.children) flatten(c, out);
  }
}

/// Pieces of walls ∪ outside-of-bounds: six slabs from `thickness` inside the bounds to far out.
void addWallPieces(const World& w, std::vector<Piece>* out) {
  const double far_m = 1e3;
  for (int axis = 0; axis < 3; ++axis) {
    for (int side = 0; side < 2; ++side) {
      Vector3d lo = w.bounds.min.array() - far_m, hi = w.bounds.max.array() + far_m;
      if (side == 0)
        hi[axis] = w.bounds.min[axis] + w.wall_thickness_m;
      else
        lo[axis] = w.bounds.max[axis] - w.wall_thickness_m;
      out->push_back({false, 0.5 * (lo + hi), 0.5 * (hi - lo), 0.0});
    }
  }
}

/// Exact minimum over the segment of the signed distance to one convex piece (the signed distance
/// of a convex set is convex, so golden-section search on the box converges to the minimum).
double pieceClearance(const Piece& p, const Vector3d& a, const Vector3d& b) {
  const Vector3d d = b - a;
  if (p.sphere) {
    const double len2 = d.squaredNorm();
    const double t = len2 > 0 ? std::clamp((p.c - a).dot(d) / len2, 0.0, 1.0) : 0.0;
    return (a + t * d - p.c).norm() - p.r;
  }
  auto f = [&](double t) { return boxSdf(a + t * d, p.c, p.h); };
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  double lo = 0, hi = 1, x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo);
  double f1 = f(x1), f2 = f(x2);
  for (int i = 0; i < 80; ++i) {
    if (f1 < f2) {
      hi = x2, x2 = x1, f2 = f1, x1 = hi - g * (hi - lo), f1 = f(x1);
    } else {
      lo = x1, x1 = x2, f1 = f2, x2 = lo + g * (hi - lo), f2 = f(x2);
    }
  }
  return std::min({f(0.0), f(1.0), f1, f2});
}

double segmentClearance(const std::vector<Piece>& pieces, const Vector3d& a, const Vector3d& b) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& p : pieces) best = std::min(best, pieceClearance(p, a, b));
  return best;
}

World handWorld(double walls_m = 0.2) {
  World w;
  w.bounds = Aabb{Vector3d(0, 0, 0), Vector3d(10, 10, 10)};
  w.wall_thickness_m = walls_m;
  w.geometry = CsgNode::combine(CsgOp::Union, {CsgNode::sphere(Vector3d(5, 5, 5), 1.0),
                                               CsgNode::box(Vector3d(2, 5, 5), Vector3d(1, 1, 1))});
  return w;
}

TEST(FclChecker, HandCases) {
  const World w = handWorld();
  const FclChecker fcl(w);
  const AnalyticChecker analytic(w);
  EXPECT_EQ(fcl.name(), "fcl");
  EXPECT_EQ(fcl.objectCount(), 2u + 6u);
  struct Case {
    const char* what;
    Vector3d a, b;
    double r;
    bool collides;
  };
  const std::vector<Case> cases = {
      {"through the sphere", {3.8, 5, 5}, {7, 5, 5}, 0.0, true},
      {"through the sphere, sphere robot", {3.8, 5, 5}, {7, 5, 5}, 0.2, true},
      {"grazing miss 1 mm over the sphere", {5, 3, 6.001}, {5, 7, 6.001}, 0.0, false},
      {"grazing hit 1 mm into the sphere", {5, 3, 5.999}, {5, 7, 5.999}, 0.0, true},
      {"1 mm miss becomes a hit with r = 0.2", {5, 3, 6.001}, {5, 7, 6.001}, 0.2, true},
      {"sphere robot misses by 1 mm", {5, 3, 6.201}, {5, 7, 6.201}, 0.2, false},
      {"inside the box", {1.8, 4.9, 5.1}, {2.2, 5.1, 4.9}, 0.0, true},
      {"zero length inside the box", {2, 5, 5}, {2, 5, 5}, 0.0, true},
      {"zero length in free space", {8, 8, 8}, {8, 8, 8}, 0.0, false},
      {"passes the box edge at 1 mm", {2.501, 3, 5.501}, {2.501, 7, 5.501}, 0.0, false},
      {"ends 1 mm before the box", {0.5, 5, 5}, {1.499, 5, 5}, 0.0, false},
      {"face-on into the box", {0.5, 5, 5}, {1.8, 5, 5}, 0.0, true},
      {"face-on into the box, sphere robot", {0.5, 5.2, 4.9}, {1.4, 5.2, 4.9}, 0.2, true},
      {"head-on through the sphere centre", {5, 5, 3.3}, {5, 5, 8.7}, 0.0, true},
      {"crosses into the x wall", {0.5, 5, 5}, {0.1, 5, 5}, 0.0, true},
      {"stops 5 cm before the wall", {0.5, 5, 5}, {0.25, 5, 5}, 0.0, false},
      {"sphere robot reaches the wall", {0.5, 5, 5}, {0.25, 5, 5}, 0.1, true},
      {"crosses the ceiling", {8, 8, 9.5}, {8, 8, 9.9}, 0.0, true},
      {"leaves the bounds", {8, 8, 9.5}, {8, 8, 10.5}, 0.0, true},
      {"free diagonal", {7, 7, 7}, {9, 9, 9}, 0.2, false},
  };
  for (const auto& c : cases) {
    EXPECT_EQ(fcl.segmentCollides(c.a, c.b, c.r), c.collides) << c.what;
    EXPECT_EQ(fcl.segmentCollides(c.b, c.a, c.r), c.collides) << c.what << " (reversed)";
    EXPECT_EQ(analytic.segmentCollides(c.a, c.b, c.r), c.collides) << c.what << " (analytic)";
  }
}

TEST(FclChecker, NoWallsMeansOutsideIsOccupied) {
  const World w = handWorld(0.0);
  const FclChecker fcl(w);
  EXPECT_FALSE(fcl.segmentCollides({0.05, 5, 8}, {0.05, 6, 8}, 0.0));
  EXPECT_TRUE(fcl.segmentCollides({0.05, 5, 8}, {0.05, 6, 8}, 0.1));  // sphere pokes out
  EXPECT_TRUE(fcl.segmentCollides({0.5, 5, 8}, {-0.5, 5, 8}, 0.0));
  EXPECT_TRUE(fcl.segmentCollides({-1, 5, 8}, {-0.5, 5, 8}, 0.0));
}

TEST(FclChecker, Factory) {
  const World uni = handWorld();
  EXPECT_EQ(makeCollisionChecker(uni, "auto")->name(), "fcl");
  EXPECT_EQ(makeCollisionChecker(uni, "fcl")->name(), "fcl");
  EXPECT_EQ(makeCollisionChecker(uni, "analytic")->name(), "analytic");
  World csg = handWorld();
  csg.geometry.children.push_back(
      CsgNode::combine(CsgOp::Difference, {CsgNode::box(Vector3d(7, 7, 5), Vector3d(2, 2, 2)),
                                           CsgNode::sphere(Vector3d(7, 7, 6), 0.8)}));
  EXPECT_EQ(makeCollisionChecker(csg, "auto")->name(), "analytic");
  EXPECT_THROW(makeCollisionChecker(csg, "fcl"), InputError);
  EXPECT_THROW(FclChecker{csg}, InputError);
  try {
    makeCollisionChecker(uni, "bullet");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bullet"), std::string::npos);
  }
}

struct Segment {
  Vector3d a, b;
};

/// Random segments: start uniform over the bounds (every other one redrawn until it is at least
/// `free_m` clear), direction uniform, length in [0.05, 2] m.
std::vector<Segment> randomSegments(const World& w, uint64_t seed, int count, double free_m = 0.0) {
  Rng rng(seed);
  std::vector<Segment> out;
  while (static_cast<int>(out.size()) < count) {
    Vector3d a, d;
    for (int i = 0; i < 3; ++i) a[i] = rng.uniform(w.bounds.min[i], w.bounds.max[i]);
    if (out.size() % 2 == 1 && w.signedDistance(a) <= free_m) continue;
    for (int i = 0; i < 3; ++i) d[i] = rng.normal(0.0, 1.0);
    if (d.norm() < 1e-9) continue;
    out.push_back({a, a + rng.uniform(0.05, 2.0) * d.normalized()});
  }
  return out;
}

// Agreement on random segments. A disagreement is allowed only inside the tolerance band
// |clearance − r| < 1e-4·L + 1e-5 m: FCL's conservative advancement may report contact at a
// clearance below its fixed time tolerance (1e-4 of the motion), the point robot is a 1 µm sphere
// in FCL, and the analytic sphere tracer has a 1e-6 m tolerance.
TEST(FclChecker, AgreesWithAnalyticOnRandomSegments) {
  struct WorldSpec {
    int obstacles;
    uint64_t seed;
    double walls_m;
  };
  const std::vector<WorldSpec> specs = {
      {20, 1, 0.2}, {50, 2, 0.2}, {100, 3, 0.2}, {200, 4, 0.2}, {100, 5, 0.0}};
  const int per_world = 2000;
  long total = 0, collisions = 0, in_band = 0, disagree_in_band = 0, disagree_out = 0;
  long truth_wrong_fcl = 0, truth_wrong_analytic = 0;
  double t_fcl[2] = {0, 0}, t_analytic[2] = {0, 0};  // per radius
  for (const auto& s : specs) {
    GeneratorConfig cfg;
    cfg.obstacles = s.obstacles;
    cfg.seed = s.seed;
    cfg.wall_thickness_m = s.walls_m;
    const World w = generateWorld(cfg);
    std::vector<Piece> pieces;
    flatten(w.geometry, &pieces);
    addWallPieces(w, &pieces);
    const FclChecker fcl(w);
    const AnalyticChecker analytic(w);
    for (double r : {0.0, 0.2}) {
      const auto segs = randomSegments(w, 1000 * s.seed + (r > 0), per_world, r);
      std::vector<char> f(segs.size()), g(segs.size());
      double t0 = monotonicSeconds();
      for (size_t i = 0; i < segs.size(); ++i) f[i] = fcl.segmentCollides(segs[i].a, segs[i].b, r);
      double t1 = monotonicSeconds();
      for (size_t i = 0; i < segs.size(); ++i)
        g[i] = analytic.segmentCollides(segs[i].a, segs[i].b, r);
      double t2 = monotonicSeconds();
      t_fcl[r > 0] += t1 - t0;
      t_analytic[r > 0] += t2 - t1;
      for (size_t i = 0; i < segs.size(); ++i) {
        const double len = (segs[i].b - segs[i].a).norm();
        const double clearance = segmentClearance(pieces, segs[i].a, segs[i].b);
        const bool band = std::abs(clearance - r) < 1e-4 * len + 1e-5;
        const bool truth = clearance <= r;
        ++total;
        collisions += truth;
        in_band += band;
        if (f[i] != g[i]) {
          if (band) {
            ++disagree_in_band;
          } else {
            ++disagree_out;
            ADD_FAILURE() << "world " << s.seed << " r " << r << " a " << segs[i].a.transpose()
                          << " b " << segs[i].b.transpose() << " fcl " << int(f[i]) << " analytic "
                          << int(g[i]) << " clearance " << clearance;
          }
        }
        if (!band) {
          truth_wrong_fcl += (f[i] != truth);
          truth_wrong_analytic += (g[i] != truth);
        }
      }
    }
  }
  std::printf(
      "segments %ld, colliding %ld, within band %ld, disagreements in band %ld, outside band %ld\n"
      "vs exact clearance outside band: fcl wrong %ld, analytic wrong %ld\n"
      "per segment, r = 0: fcl %.2f us, analytic %.2f us; r = 0.2: fcl %.2f us, analytic %.2f us\n",
      total, collisions, in_band, disagree_in_band, disagree_out, truth_wrong_fcl,
      truth_wrong_analytic, 2e6 * t_fcl[0] / total, 2e6 * t_analytic[0] / total,
      2e6 * t_fcl[1] / total, 2e6 * t_analytic[1] / total);
  EXPECT_EQ(disagree_out, 0);
  EXPECT_EQ(truth_wrong_fcl, 0);
  EXPECT_EQ(truth_wrong_analytic, 0);
  EXPECT_GT(collisions, total / 10);  // the sample exercises both verdicts
  EXPECT_LT(collisions, total - total / 10);
}

// Near-grazing segments: tangent to a sphere at clearances ±δ, outside the band both ways.
TEST(FclChecker, NearGrazingSpheres) {
  const World w = handWorld();
  const FclChecker fcl(w);
  Rng rng(7);
  int checked = 0;
  for (int i = 0; i < 500; ++i) {
    Vector3d n, t;
    for (int k = 0; k < 3; ++k) n[k] = rng.normal(0, 1), t[k] = rng.normal(0, 1);
    n.normalize();
    t = (t - t.dot(n) * n).normalized();
    const double r = (i % 2) ? 0.2 : 0.0;
    const double delta = 1e-3 * (1 + rng.uniform());  // > band for L <= 2 m
    const double half = rng.uniform(0.1, 1.0);
    for (double sign : {1.0, -1.0}) {
      const Vector3d p = Vector3d(5, 5, 5) + (1.0 + r + sign * delta) * n;
      const Vector3d a = p - half * t, b = p + half * t;
      if (!w.interior().contains(a) || !w.interior().contains(b)) continue;
      if ((a - Vector3d(2, 5, 5)).norm() < 2.5 || (b - Vector3d(2, 5, 5)).norm() < 2.5) continue;
      EXPECT_EQ(fcl.segmentCollides(a, b, r), sign < 0) << i << " sign " << sign;
      ++checked;
    }
  }
  EXPECT_GT(checked, 500);
}

TEST(FclChecker, ConcurrentQueriesMatchSerial) {
  GeneratorConfig cfg;
  cfg.obstacles = 100;
  cfg.seed = 11;
  const World w = generateWorld(cfg);
  const FclChecker fcl(w);
  const auto segs = randomSegments(w, 99, 4000);
  std::vector<char> serial(segs.size());
  for (size_t i = 0; i < segs.size(); ++i)
    serial[i] = fcl.segmentCollides(segs[i].a, segs[i].b, 0.1);
  std::atomic<int> mismatches{0};
  std::vector<std::thread> threads;
  for (int k = 0; k < 4; ++k) {
    threads.emplace_back([&, k] {
      for (size_t i = k; i < segs.size() * 2; i += 3) {
        const size_t j = i % segs.size();
        if (fcl.segmentCollides(segs[j].a, segs[j].b, 0.1) != bool(serial[j])) ++mismatches;
      }
    });
  }
  for (auto& t : threads) t.join();
  EXPECT_EQ(mismatches.load(), 0);
}

}  // namespace
}  // namespace rmpbench
