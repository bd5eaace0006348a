#pragma once
/// Closed-loop simulation of a reactive policy from start to goal (SPEC §5).
#include "rmpbench/sim/trial.h"

namespace rmpbench {

/// A reactive acceleration policy: the combined RMP acceleration at state (x, ẋ).
class ReactivePolicy {
 public:
  virtual ~ReactivePolicy() = default;
  /// Acceleration (m/s²) at position x_m, velocity v_mps toward goal_m. Must not allocate.
  virtual Eigen::Vector3d acceleration(const Eigen::Vector3d& x_m, const Eigen::Vector3d& v_mps,
                                       const Eigen::Vector3d& goal_m) = 0;
};

/// Integrates the policy from rest at ctx.start_m until the goal (success), a collision judged by
/// ctx.checker on each segment, no progress (stuck), or the step budget (timeout).
PlanResult simulateReactive(ReactivePolicy& policy, const PlanningContext& ctx);

}  // namespace rmpbench
