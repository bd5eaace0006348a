// The reactive closed loop in a world with a moving obstacle (docs/method.md §5.3): each step is
// judged against the obstacle over the step's time span, so a hovering robot is hit at the step
// the obstacle reaches it.
#include <gtest/gtest.h>

#include <cmath>

#include "rmpbench/sim/collision.h"
#include "rmpbench/sim/reactive.h"
#include "rmpbench/worlds/world.h"

using namespace rmpbench;

namespace {

class Hover final : public ReactivePolicy {
 public:
  Eigen::Vector3d acceleration(double, const Eigen::Vector3d&, const Eigen::Vector3d&,
                               const Eigen::Vector3d&) override {
    return Eigen::Vector3d::Zero();
  }
};

World ballWorld(double x_offset_m) {
  World w;
  w.bounds = Aabb{Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(10, 10, 10)};
  w.start_m = Eigen::Vector3d(5, 5, 5);
  w.goal_m = Eigen::Vector3d(9, 9, 9);
  CsgNode ball = CsgNode::sphere(Eigen::Vector3d(5 + x_offset_m, 1, 5), 0.5);
  ball.motion = Motion::linear(Eigen::Vector3d(0, 1, 0));  // reaches y = 4.5 at t = 3.5 s
  w.geometry = CsgNode::combine(CsgOp::Union, {ball});
  return w;
}

PlanResult hoverIn(const World& w, const SimSettings& sim) {
  const AnalyticChecker checker(w);
  PlanningContext ctx;
  ctx.world = &w;
  ctx.checker = &checker;
  ctx.start_m = w.start_m;
  ctx.goal_m = w.goal_m;
  ctx.sim = sim;
  Hover policy;
  return simulateReactive(policy, ctx);
}

TEST(MovingClosedLoop, HoveringRobotIsHitWhenTheObstacleArrives) {
  SimSettings sim;
  sim.dt_s = 0.06;
  sim.max_steps = 200;
  sim.stuck_window_steps = 100000;
  const PlanResult r = hoverIn(ballWorld(0.0), sim);
  EXPECT_EQ(r.outcome, Outcome::Collision);
  // Contact at t = 3.5 s lies in step k = 58, [3.48, 3.54]: 59 steps taken.
  EXPECT_EQ(r.steps, static_cast<int>(std::floor(3.5 / sim.dt_s)) + 1);
  // Beside the ball's track (1 m off, radius 0.5) nothing happens.
  const PlanResult free = hoverIn(ballWorld(1.0), sim);
  EXPECT_EQ(free.outcome, Outcome::Timeout);
  EXPECT_EQ(free.steps, 200);
}

}  // namespace
