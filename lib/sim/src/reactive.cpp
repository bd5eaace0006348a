#include "rmpbench/sim/reactive.h"

#include <cmath>

#include "rmpbench/core/system.h"
#include "rmpbench/sim/collision.h"

namespace rmpbench {

PlanResult simulateReactive(ReactivePolicy& policy, const PlanningContext& ctx) {
  const SimSettings& s = ctx.sim;
  PlanResult r;
  r.path_m.reserve(static_cast<size_t>(s.max_steps) + 1);  // the only allocation of the trial
  const double t0 = monotonicSeconds();
  Eigen::Vector3d x = ctx.start_m, v = Eigen::Vector3d::Zero(), a_prev = Eigen::Vector3d::Zero();
  r.path_m.push_back(x);
  double best_goal_dist = (x - ctx.goal_m).norm(), window_start_best = best_goal_dist;
  int window_start_step = 0;
  r.outcome = Outcome::Timeout;
  int step = 0;
  for (; step < s.max_steps; ++step) {
    const Eigen::Vector3d a = policy.acceleration(x, v, ctx.goal_m);
    Eigen::Vector3d v_next, x_next;
    if (s.integrator == Integrator::Trapezoidal) {
      v_next = v + s.dt_s * 0.5 * (a_prev + a);
      x_next = x + s.dt_s * 0.5 * (v + v_next);
    } else {
      v_next = v + s.dt_s * a;
      x_next = x + s.dt_s * v_next;
    }
    if (!x_next.allFinite() || !v_next.allFinite()) {
      r.outcome = Outcome::NoSolution;
      r.stats["error"] = "non-finite state";
      ++step;
      break;
    }
    r.path_m.push_back(x_next);
    if (ctx.checker->segmentCollides(x, x_next, s.robot_radius_m)) {
      r.outcome = Outcome::Collision;
      ++step;
      break;
    }
    x = x_next;
    v = v_next;
    a_prev = a;
    const double goal_dist = (x - ctx.goal_m).norm();
    if (goal_dist <= s.goal_tolerance_m) {
      r.outcome = Outcome::Success;
      ++step;
      break;
    }
    if (goal_dist < best_goal_dist) best_goal_dist = goal_dist;
    if (step + 1 - window_start_step >= s.stuck_window_steps) {
      if (window_start_best - best_goal_dist < s.stuck_progress_m) {
        r.outcome = Outcome::Stuck;
        ++step;
        break;
      }
      window_start_step = step + 1;
      window_start_best = best_goal_dist;
    }
  }
  r.steps = step;
  r.planning_time_s = monotonicSeconds() - t0;
  return r;
}

}  // namespace rmpbench
