#include "rmpbench/sim/reactive.h"

#include "rmpbench/core/system.h"
#include "rmpbench/sim/closed_loop.h"
#include "rmpbench/sim/collision.h"

namespace rmpbench {

namespace {

Vec3f toVec3f(const Eigen::Vector3d& v) {
  return Vec3f{static_cast<float>(v.x()), static_cast<float>(v.y()), static_cast<float>(v.z())};
}

}  // namespace

ObstacleReactivePolicy::ObstacleReactivePolicy(const PolicyParams& policy, ObstacleSource& source,
                                               double observation_period_s)
    : policy_(policy), source_(source) {
  clock_.period_s = observation_period_s;
}

Eigen::Vector3d ObstacleReactivePolicy::acceleration(double t_s, const Eigen::Vector3d& x_m,
                                                     const Eigen::Vector3d& v_mps,
                                                     const Eigen::Vector3d& goal_m) {
  const Vec3f x = toVec3f(x_m), v = toVec3f(v_mps);
  if (clock_.due(t_s)) {
    source_.observe(t_s, x);
    ++observations_;
  }
  const RmpSum obstacles = source_.obstacleSum(x, v);
  const Vec3f f_attractor = attractorForce(policy_, x, toVec3f(goal_m), v);
  double f[3];
  combineWithAttractor(obstacles, f_attractor, policy_.zero_threshold, f);
  return Eigen::Vector3d(f[0], f[1], f[2]);
}

Outcome loopOutcome(int loop_status) {
  switch (loop_status) {
    case kLoopSuccess:
      return Outcome::Success;
    case kLoopCollision:
      return Outcome::Collision;
    case kLoopStuck:
      return Outcome::Stuck;
    case kLoopNonFinite:
      return Outcome::NoSolution;
    default:
      return Outcome::Timeout;
  }
}

PlanResult simulateReactive(ReactivePolicy& policy, const PlanningContext& ctx) {
  const SimSettings& sim = ctx.sim;
  PlanResult r;
  r.path_m.reserve(static_cast<size_t>(sim.max_steps > 0 ? sim.max_steps : 0) + 1);
  const double start[3] = {ctx.start_m.x(), ctx.start_m.y(), ctx.start_m.z()};
  const double goal[3] = {ctx.goal_m.x(), ctx.goal_m.y(), ctx.goal_m.z()};
  LoopState s;
  loopStart(sim, start, goal, &s);
  r.path_m.push_back(ctx.start_m);
  double policy_s = 0, integrate_s = 0, collision_s = 0;
  double clock_s = monotonicSeconds();
  while (s.status == kLoopRunning) {
    const Eigen::Vector3d x(s.x_m[0], s.x_m[1], s.x_m[2]);
    const Eigen::Vector3d a = policy.acceleration(
        loopTime(sim, s.step), x, Eigen::Vector3d(s.v_mps[0], s.v_mps[1], s.v_mps[2]), ctx.goal_m);
    const double policy_end_s = monotonicSeconds();
    const double a3[3] = {a.x(), a.y(), a.z()};
    const LoopProposal p = loopIntegrate(sim, s, a3);
    const double integrate_end_s = monotonicSeconds();
    bool collided = false;
    if (p.finite) {
      const Eigen::Vector3d x_next(p.x_m[0], p.x_m[1], p.x_m[2]);
      r.path_m.push_back(x_next);
      // The step spans [t_k, t_k+1]: moving obstacles are judged where they are over it.
      collided = ctx.checker->segmentCollidesDuring(x, x_next, loopTime(sim, s.step),
                                                    loopTime(sim, s.step + 1), sim.robot_radius_m);
    }
    loopJudge(sim, goal, p, collided, &s);
    const double judge_end_s = monotonicSeconds();
    policy_s += policy_end_s - clock_s;
    integrate_s += integrate_end_s - policy_end_s;
    collision_s += judge_end_s - integrate_end_s;
    clock_s = judge_end_s;
  }
  r.outcome = loopOutcome(s.status);
  if (s.status == kLoopNonFinite) r.stats["error"] = "non-finite state";
  r.steps = s.step;
  r.planning_time_s = policy_s + integrate_s;
  r.stats["timers"] = {
      {"policy", policy_s}, {"integrate", integrate_s}, {"collision", collision_s}};
  return r;
}

}  // namespace rmpbench
