// Moving primitives (docs/method.md §2.8): motions, World::atTime, world files, generators.
#include <gtest/gtest.h>

#include <cmath>

#include "rmpbench/core/error.h"
#include "rmpbench/worlds/generator.h"
#include "rmpbench/worlds/motion.h"
#include "rmpbench/worlds/world.h"
#include "rmpbench/worlds/world_io.h"

namespace rmpbench {
namespace {

using V = Eigen::Vector3d;

void expectNear(const V& a, const V& b, double tol) {
  EXPECT_LE((a - b).norm(), tol) << a.transpose() << " vs " << b.transpose();
}

TEST(Motion, LinearIsVelocityTimesTime) {
  const Motion m = Motion::linear(V(1, -2, 0.5));
  expectNear(m.offset(0.0), V::Zero(), 0.0);
  expectNear(m.offset(2.0), V(2, -4, 1), 1e-15);
  expectNear(m.offset(-1.0), V(-1, 2, -0.5), 1e-15);
  std::vector<double> bp;
  m.breakpoints(0, 10, bp);
  EXPECT_TRUE(bp.empty());
  EXPECT_DOUBLE_EQ(m.maxSpeed(), V(1, -2, 0.5).norm());
}

TEST(Motion, BackAndForthTriangleWave) {
  const Motion m = Motion::backAndForth(V(4, 0, 0), 2.0);  // 4 m out in 1 s, back in 1 s
  expectNear(m.offset(0.0), V::Zero(), 0.0);
  expectNear(m.offset(0.25), V(1, 0, 0), 1e-14);
  expectNear(m.offset(1.0), V(4, 0, 0), 1e-14);
  expectNear(m.offset(1.5), V(2, 0, 0), 1e-14);
  expectNear(m.offset(2.0), V::Zero(), 1e-14);
  expectNear(m.offset(5.25), V(3, 0, 0), 1e-13);   // 2·2 + 1.25
  expectNear(m.offset(-0.25), V(1, 0, 0), 1e-14);  // periodic backwards too
  std::vector<double> bp;
  m.breakpoints(0.5, 3.0, bp);
  ASSERT_EQ(bp.size(), 2u);
  EXPECT_DOUBLE_EQ(bp[0], 1.0);
  EXPECT_DOUBLE_EQ(bp[1], 2.0);
  const Motion s = Motion::backAndForthAtSpeed(V(0, 3, 0), 1.5);  // 2·3/1.5 = 4 s
  EXPECT_DOUBLE_EQ(s.period_s, 4.0);
  EXPECT_DOUBLE_EQ(s.maxSpeed(), 1.5);
}

TEST(Motion, KeyframesHeldAndLooped) {
  const std::vector<double> t{1.0, 2.0, 4.0};
  const std::vector<V> o{V(0, 0, 0), V(2, 0, 0), V(2, 2, 0)};
  const Motion held = Motion::keyframes(t, o, false);
  expectNear(held.offset(0.0), V::Zero(), 0.0);  // before the first key: held
  expectNear(held.offset(1.5), V(1, 0, 0), 1e-15);
  expectNear(held.offset(3.0), V(2, 1, 0), 1e-15);
  expectNear(held.offset(100.0), V(2, 2, 0), 0.0);  // after the last: held
  EXPECT_DOUBLE_EQ(held.maxSpeed(), 2.0);
  std::vector<double> bp;
  held.breakpoints(0.0, 10.0, bp);
  EXPECT_EQ(bp, t);

  const Motion loop =
      Motion::keyframes({0.0, 1.0, 3.0}, {V(0, 0, 0), V(1, 0, 0), V(0, 0, 0)}, true);
  expectNear(loop.offset(0.5), V(0.5, 0, 0), 1e-15);
  expectNear(loop.offset(3.5), V(0.5, 0, 0), 1e-14);  // period 3
  expectNear(loop.offset(7.0), V(1, 0, 0), 1e-14);    // 7 − 2·3 = 1
  bp.clear();
  loop.breakpoints(2.5, 6.5, bp);
  EXPECT_EQ(bp, (std::vector<double>{3.0, 4.0, 6.0}));
}

TEST(Motion, ValidateRejectsBadTracks) {
  EXPECT_THROW(Motion::backAndForth(V(1, 0, 0), 0.0).validate("m"), InputError);
  EXPECT_THROW(Motion::keyframes({1.0, 1.0}, {V::Zero(), V::Zero()}, false).validate("m"),
               InputError);
  EXPECT_THROW(Motion::keyframes({0.0, 1.0}, {V::Zero(), V(1, 0, 0)}, true).validate("m"),
               InputError);
  EXPECT_NO_THROW(Motion::keyframes({0.0}, {V(1, 2, 3)}, false).validate("m"));
}

World movingWorld() {
  World w;
  w.bounds = Aabb{V(0, 0, 0), V(10, 10, 10)};
  w.start_m = V(1, 1, 1);
  w.goal_m = V(9, 9, 9);
  CsgNode s = CsgNode::sphere(V(5, 5, 5), 1.0);
  s.motion = Motion::linear(V(1, 0, 0));
  CsgNode b = CsgNode::box(V(2, 8, 5), V(1, 1, 1));
  b.motion = Motion::backAndForth(V(0, -4, 0), 4.0);
  w.geometry = CsgNode::combine(CsgOp::Union, {s, b, CsgNode::sphere(V(8, 2, 2), 0.5)});
  return w;
}

TEST(WorldAtTime, MovingPrimitiveIsWhereItsMotionSays) {
  const World w = movingWorld();
  EXPECT_TRUE(w.isDynamic());
  const World s = w.atTime(1.5);
  EXPECT_FALSE(s.isDynamic());
  // Sphere at (6.5, 5, 5); box at (2, 5, 5) (half way out at t = 1 of 2, 3/4 at 1.5 → 8 − 3).
  EXPECT_TRUE(s.isOccupied(V(6.5, 5, 5)));
  EXPECT_FALSE(s.isOccupied(V(5, 5, 5) + V(-0.6, 0, 0)));
  EXPECT_NEAR(s.signedDistance(V(6.5, 5, 7)), 1.0, 1e-12);
  EXPECT_TRUE(s.isOccupied(V(2, 5, 5)));
  EXPECT_FALSE(s.isOccupied(V(2, 8, 5)));
  EXPECT_TRUE(s.isOccupied(V(8, 2, 2)));  // static one stays
  // The static queries of the dynamic world answer for the written centres.
  EXPECT_TRUE(w.isOccupied(V(5, 5, 5)));
  EXPECT_TRUE(w.isOccupied(V(2, 8, 5)));
  // The static part drops the moving primitives.
  const World st = w.staticPart();
  EXPECT_FALSE(st.isDynamic());
  EXPECT_FALSE(st.isOccupied(V(5, 5, 5)));
  EXPECT_TRUE(st.isOccupied(V(8, 2, 2)));
}

TEST(WorldAtTime, StaticWorldSnapshotAnswersBitwiseTheSame) {
  GeneratorConfig g;
  g.kind = "csg";
  g.obstacles = 30;
  g.seed = 4;
  const World w = generateWorld(g);
  EXPECT_FALSE(w.isDynamic());
  const World s = w.atTime(3.7);
  EXPECT_EQ(worldToJson(s).dump(), worldToJson(w).dump());
  for (int i = 0; i < 200; ++i) {
    const V p(0.05 * i, 10.4 - 0.05 * i, 0.03 * i);
    EXPECT_EQ(s.signedDistance(p), w.signedDistance(p));
    EXPECT_EQ(s.isOccupied(p), w.isOccupied(p));
  }
}

TEST(WorldIo, MotionRoundTripsAsVersion2) {
  const World w = movingWorld();
  const nlohmann::json j = worldToJson(w);
  EXPECT_EQ(j["format_version"], 2);
  const World r = worldFromJson(j);
  EXPECT_EQ(worldToJson(r).dump(), j.dump());
  EXPECT_TRUE(r.isDynamic());
  for (double t : {0.0, 0.7, 3.1}) {
    const World a = w.atTime(t), b = r.atTime(t);
    EXPECT_EQ(worldToJson(a).dump(), worldToJson(b).dump());
  }
  // Static worlds keep version 1.
  EXPECT_EQ(worldToJson(w.atTime(0))["format_version"], 1);
}

TEST(WorldIo, MotionErrorsNameTheField) {
  auto parse = [](const std::string& motion, int version = 2) {
    const std::string text =
        R"({"format_version": )" + std::to_string(version) +
        R"(, "bounds": {"min": [0,0,0], "max": [4,4,4]}, "start": [1,1,1], "goal": [3,3,3],
        "geometry": {"type": "union", "children": [
          {"type": "sphere", "center": [2,2,2], "radius": 0.5, "motion": )" +
        motion + "}]}}";
    try {
      worldFromJson(nlohmann::json::parse(text), "w.json");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("ok");
  };
  EXPECT_EQ(parse(R"({"type": "linear", "velocity": [1, 0, 0]})"), "ok");
  EXPECT_EQ(parse(R"({"type": "back-and-forth", "displacement": [1, 0, 0], "speed": 2})"), "ok");
  EXPECT_EQ(parse(R"({"type": "keyframes", "times": [0, 1], "offsets": [[0,0,0],[1,0,0]]})"), "ok");
  EXPECT_NE(parse(R"({"type": "linear", "velocity": [1, 0, 0]})", 1).find("format_version"),
            std::string::npos);
  EXPECT_NE(parse(R"({"type": "spin"})").find("motion.type"), std::string::npos);
  EXPECT_NE(parse(R"({"type": "back-and-forth", "displacement": [1, 0, 0]})").find("period"),
            std::string::npos);
  EXPECT_NE(parse(R"({"type": "keyframes", "times": [0, 0], "offsets": [[0,0,0],[1,0,0]]})")
                .find("times[1]"),
            std::string::npos);
  EXPECT_NE(parse(R"({"type": "keyframes", "times": [0, 1], "offsets": [[0,0,0],[1,0,0]],
                      "loop": true})")
                .find("loop"),
            std::string::npos);
  EXPECT_NE(parse(R"({"type": "linear", "velocity": [1, 0, 0], "spin": 1})").find("spin"),
            std::string::npos);
}

TEST(Generator, MovingObstaclesAreSeededAndKeepTheStaticLayout) {
  GeneratorConfig g;
  g.obstacles = 40;
  g.seed = 11;
  const World base = generateWorld(g);
  g.moving_fraction = 0.25;
  GeneratorStats st;
  const World w = generateWorld(g, &st);
  EXPECT_TRUE(w.isDynamic());
  EXPECT_GT(st.moving, 0);
  EXPECT_LE(st.moving, 10);
  EXPECT_EQ(worldToJson(generateWorld(g)).dump(), worldToJson(w).dump());  // deterministic
  // Same geometry as the static world: only motions were added.
  EXPECT_EQ(worldToJson(w.atTime(0.0)).dump(), worldToJson(base).dump());
  int moving = 0;
  for (const CsgNode& c : w.geometry.children) {
    if (!c.motion) continue;
    ++moving;
    EXPECT_GE(c.motion->maxSpeed(), g.moving_speed_min_mps - 1e-12);
    EXPECT_LE(c.motion->maxSpeed(), g.moving_speed_max_mps + 1e-12);
    // Keep-out holds along the whole track.
    for (int k = 0; k <= 100; ++k) {
      const double t = c.motion->period_s * k / 100.0;
      CsgNode at = c;
      at.center_m += c.motion->offset(t);
      EXPECT_GE(at.signedDistance(g.start_m), g.keepout_m - 1e-9);
      EXPECT_GE(at.signedDistance(g.goal_m), g.keepout_m - 1e-9);
    }
  }
  EXPECT_EQ(moving, st.moving);
  g.moving_motion = "spin";
  EXPECT_THROW(generateWorld(g), InputError);
}

}  // namespace
}  // namespace rmpbench
