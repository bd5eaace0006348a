#pragma once
/// Closed-loop simulation of a reactive policy from start to goal (docs/method.md §5), and the one
/// reactive policy of the RMP planners: the goal attractor combined with any obstacle source.
#include <Eigen/Core>

#include "rmpbench/sim/obstacle_source.h"
#include "rmpbench/sim/trial.h"

namespace rmpbench {

/// A reactive acceleration policy: the commanded acceleration at time t and state (x, ẋ).
class ReactivePolicy {
 public:
  virtual ~ReactivePolicy() = default;
  /// Acceleration (m/s²) at control time t_s, position x_m, velocity v_mps toward goal_m. Called
  /// once per control step with t_s = step·dt. Must not allocate.
  virtual Eigen::Vector3d acceleration(double t_s, const Eigen::Vector3d& x_m,
                                       const Eigen::Vector3d& v_mps,
                                       const Eigen::Vector3d& goal_m) = 0;
};

/// The RMP reactive policy (docs/method.md §1): attractor (f_a, I) combined with the obstacle sum
/// of `source` by combineWithAttractor (3×3 pseudo-inverse in double). The source observes when
/// the ObservationClock of `observation_period_s` says so (0 = every step) and its held
/// observation is summed at every step.
class ObstacleReactivePolicy final : public ReactivePolicy {
 public:
  /// `source` must outlive the policy; `policy` gives the attractor and the zero threshold.
  ObstacleReactivePolicy(const PolicyParams& policy, ObstacleSource& source,
                         double observation_period_s = 0);
  Eigen::Vector3d acceleration(double t_s, const Eigen::Vector3d& x_m, const Eigen::Vector3d& v_mps,
                               const Eigen::Vector3d& goal_m) override;
  int observations() const { return observations_; }  ///< observe() calls so far

 private:
  PolicyParams policy_;
  ObstacleSource& source_;
  ObservationClock clock_;
  int observations_ = 0;
};

/// Integrates the policy from rest at ctx.start_m, one closed_loop.h step per control step, until
/// the goal (success), a collision judged by ctx.checker on each step's segment, no progress
/// (stuck), the step budget (timeout) or a non-finite state (no_solution). Planning time
/// (docs/method.md §5) = the policy and integration sections; stats["timers"] = {"policy",
/// "integrate", "collision"} seconds, where "collision" is the judging (segment check, goal and
/// stuck tests, path recording), excluded from planning_time_s. No allocation after the path's
/// reserve; three clock reads per step.
PlanResult simulateReactive(ReactivePolicy& policy, const PlanningContext& ctx);

/// The trial outcome of a finished loop's LoopStatus (running counts as timeout).
Outcome loopOutcome(int loop_status);

}  // namespace rmpbench
