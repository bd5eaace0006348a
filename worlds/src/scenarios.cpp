#include "rmpbench/worlds/scenarios.h"

#include "rmpbench/core/error.h"

namespace rmpbench {

namespace {

using V = Eigen::Vector3d;

CsgNode box(double cx, double cy, double cz, double sx, double sy, double sz) {
  return CsgNode::box(V(cx, cy, cz), V(sx, sy, sz));
}

/// A parking hall 16 × 14 × 4 m: three rows of 0.6 m pillars (the middle row 0.35 m beside the
/// straight line start → goal) and four parked vans, the drive 6.8 m wide between them; the goal
/// behind the last pillar (docs/method.md §7.5).
Scenario garage() {
  Scenario s;
  s.name = "garage";
  s.doc = "a hall with pillars and parked vans, the goal behind them";
  World& w = s.world;
  w.bounds = Aabb{V(0, 0, 0), V(16, 14, 4)};
  w.wall_thickness_m = 0.2;
  w.start_m = V(1.5, 7.0, 1.5);
  w.goal_m = V(14.5, 7.0, 1.5);
  std::vector<CsgNode> parts;
  for (double x : {4.5, 8.5, 12.5})
    for (double y : {1.0, 7.35, 13.0}) parts.push_back(box(x, y, 2.0, 0.6, 0.6, 4.0));
  for (double x : {6.5, 10.5})  // vans parked in the bays between the pillars, both sides
    for (double y : {2.6, 11.4}) parts.push_back(box(x, y, 1.2, 3.0, 2.0, 2.4));
  w.geometry = CsgNode::combine(CsgOp::Union, std::move(parts));
  return s;
}

/// A 12 × 10 × 3 m office: a partition wall at x = 6 with a 2.4 m doorway (lintel at 2.5 m),
/// desks, cabinets and a table; start and goal in the two rooms, the doorway between them.
Scenario office() {
  Scenario s;
  s.name = "office";
  s.doc = "a room with furniture-sized boxes and a doorway into the next";
  World& w = s.world;
  w.bounds = Aabb{V(0, 0, 0), V(12, 10, 3)};
  w.wall_thickness_m = 0.2;
  w.start_m = V(1.5, 2.0, 1.2);
  w.goal_m = V(10.5, 8.0, 1.2);
  std::vector<CsgNode> parts;
  // Partition (x = 6, 0.15 m thick) with a double doorway at y ∈ [3.8, 6.2], z < 2.5.
  parts.push_back(box(6.0, 1.9, 1.5, 0.15, 3.8, 3.0));
  parts.push_back(box(6.0, 8.1, 1.5, 0.15, 3.8, 3.0));
  parts.push_back(box(6.0, 5.0, 2.75, 0.15, 2.4, 0.5));
  // Desks (0.75 m high), cabinets (2 m), a meeting table, a pillar-like plant stand.
  parts.push_back(box(2.0, 4.5, 0.375, 1.6, 0.8, 0.75));
  parts.push_back(box(4.0, 1.0, 0.375, 1.6, 0.8, 0.75));
  parts.push_back(box(3.5, 7.5, 1.0, 0.5, 1.2, 2.0));
  parts.push_back(box(2.5, 8.6, 1.0, 1.2, 0.5, 2.0));
  parts.push_back(box(9.0, 5.5, 0.375, 2.0, 1.0, 0.75));
  parts.push_back(box(8.2, 2.0, 1.0, 0.5, 1.2, 2.0));
  parts.push_back(box(9.3, 7.0, 1.0, 0.6, 0.6, 2.0));
  w.geometry = CsgNode::combine(CsgOp::Union, std::move(parts));
  return s;
}

/// Hold (6, 6, 1.5) in a 12 × 12 × 4 m room for 30 s while a 0.7 m sphere is pulled through it
/// along +x at 0.4 m/s, 0.3 m beside the held point (from x = 1.5 to 10.5, then it stays).
Scenario movingObstacle() {
  Scenario s;
  s.name = "moving-obstacle";
  s.doc = "hold a position while a large sphere is pulled through it";
  s.hold_s = 30;
  World& w = s.world;
  w.bounds = Aabb{V(0, 0, 0), V(12, 12, 4)};
  w.wall_thickness_m = 0.2;
  w.start_m = V(6, 6, 1.5);
  w.goal_m = w.start_m;
  CsgNode ball = CsgNode::sphere(V(1.5, 6.3, 1.5), 0.7);
  ball.motion = Motion::keyframes({0.0, 22.5}, {V(0, 0, 0), V(9, 0, 0)}, false);
  w.geometry = CsgNode::combine(CsgOp::Union, {ball});
  return s;
}

/// A 20 × 10 × 4 m hall, start (1.5, 5, 1.5), goal (18.5, 5, 1.5); three spheres (r 0.5 m) cross
/// the straight path back and forth between y = 1.5 and 8.5 at x = 6, 10, 14 and 0.3, 0.6,
/// 0.9 m/s.
Scenario crossing() {
  Scenario s;
  s.name = "crossing";
  s.doc = "obstacles crossing the straight path at different speeds";
  World& w = s.world;
  w.bounds = Aabb{V(0, 0, 0), V(20, 10, 4)};
  w.wall_thickness_m = 0.2;
  w.start_m = V(1.5, 5, 1.5);
  w.goal_m = V(18.5, 5, 1.5);
  std::vector<CsgNode> parts;
  const double xs[3] = {6, 10, 14}, speeds[3] = {0.3, 0.6, 0.9};
  for (int i = 0; i < 3; ++i) {
    CsgNode ball = CsgNode::sphere(V(xs[i], 1.5, 1.5), 0.5);
    ball.motion = Motion::backAndForthAtSpeed(V(0, 7, 0), speeds[i]);
    parts.push_back(ball);
  }
  w.geometry = CsgNode::combine(CsgOp::Union, std::move(parts));
  return s;
}

using Maker = Scenario (*)();
struct Entry {
  const char* name;
  Maker make;
};
const std::vector<Entry>& entries() {
  static const std::vector<Entry> list = {{"garage", garage},
                                          {"office", office},
                                          {"moving-obstacle", movingObstacle},
                                          {"crossing", crossing}};
  return list;
}

}  // namespace

Scenario builtinScenario(const std::string& name) {
  for (const auto& e : entries())
    if (name == e.name) return e.make();
  std::string known;
  for (const auto& e : entries()) known += (known.empty() ? "" : ", ") + std::string(e.name);
  throw InputError("scenario: unknown scenario '" + name + "' (known: " + known + ")");
}

std::vector<std::string> builtinScenarioNames() {
  std::vector<std::string> names;
  for (const auto& e : entries()) names.push_back(e.name);
  return names;
}

}  // namespace rmpbench
