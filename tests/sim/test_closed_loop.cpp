// The closed loop (closed_loop.h, simulateReactive) against hand-derived answers: integrators vs
// closed-form positions, the stuck / collision / non-finite / timeout verdicts, planning time vs
// judging time, and the step function's host results vs an independent Eigen formulation (the
// device compiles the same header; see tests/cuda for the device itself).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "rmpbench/core/system.h"
#include "rmpbench/sim/closed_loop.h"
#include "rmpbench/sim/collision.h"
#include "rmpbench/sim/metrics.h"
#include "rmpbench/sim/reactive.h"

using namespace rmpbench;

namespace {

/// A checker that never sees an obstacle, optionally spinning `spin_s` per call (a stand-in for a
/// slow judge), counting its calls.
class FreeChecker final : public CollisionChecker {
 public:
  explicit FreeChecker(double spin_s = 0) : spin_s_(spin_s) {}
  bool segmentCollides(const Eigen::Vector3d&, const Eigen::Vector3d&, double) const override {
    ++calls;
    const double t0 = monotonicSeconds();
    while (monotonicSeconds() - t0 < spin_s_) {
    }
    return false;
  }
  std::string name() const override { return "free"; }
  mutable int calls = 0;

 private:
  double spin_s_;
};

/// A checker whose obstacle is the half-space x ≥ wall_x_m.
class WallChecker final : public CollisionChecker {
 public:
  explicit WallChecker(double wall_x_m) : wall_x_m_(wall_x_m) {}
  bool segmentCollides(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double) const override {
    return a.x() >= wall_x_m_ || b.x() >= wall_x_m_;
  }
  std::string name() const override { return "wall"; }

 private:
  double wall_x_m_;
};

/// a(t) = a0 whatever the state; records the times it was asked at.
class ConstantPolicy final : public ReactivePolicy {
 public:
  explicit ConstantPolicy(Eigen::Vector3d a0) : a0_(a0) {}
  Eigen::Vector3d acceleration(double t_s, const Eigen::Vector3d&, const Eigen::Vector3d&,
                               const Eigen::Vector3d&) override {
    last_t_s = t_s;
    ++calls;
    return a0_;
  }
  double last_t_s = -1;
  int calls = 0;

 private:
  Eigen::Vector3d a0_;
};

PlanningContext context(const CollisionChecker& checker, const SimSettings& sim,
                        Eigen::Vector3d start = {1, 2, 3}, Eigen::Vector3d goal = {100, 100, 100}) {
  PlanningContext ctx;
  ctx.checker = &checker;
  ctx.start_m = start;
  ctx.goal_m = goal;
  ctx.sim = sim;
  return ctx;
}

}  // namespace

TEST(ClosedLoop, TrapezoidalConstantAccelerationMatchesClosedForm) {
  // From rest with a_prev = 0 (the reference code's start): v_k = (k − 1/2)·dt·a for k ≥ 1 and
  // x_k = x_0 + dt²·a·(1/4 + k(k − 1)/2). Euler instead gives dt²·a·k(k+1)/2; dropping a_prev
  // gives v_k = k·dt·a/2.
  const Eigen::Vector3d a0(0.5, -0.25, 1.0);
  SimSettings sim;
  sim.dt_s = 0.05;
  sim.max_steps = 60;
  FreeChecker checker;
  ConstantPolicy policy(a0);
  const PlanningContext ctx = context(checker, sim);
  const PlanResult r = simulateReactive(policy, ctx);
  ASSERT_EQ(r.outcome, Outcome::Timeout);
  ASSERT_EQ(r.path_m.size(), 61u);
  for (int k = 0; k <= 60; ++k) {
    const double c = k == 0 ? 0.0 : 0.25 + 0.5 * k * (k - 1.0);
    const Eigen::Vector3d expected = ctx.start_m + sim.dt_s * sim.dt_s * c * a0;
    EXPECT_LT((r.path_m[k] - expected).norm(), 1e-12 * (1 + expected.norm())) << "step " << k;
  }
}

TEST(ClosedLoop, EulerConstantAccelerationMatchesClosedForm) {
  // Semi-implicit Euler: v_k = k·dt·a, x_k = x_0 + dt²·a·k(k+1)/2.
  const Eigen::Vector3d a0(-1.0, 0.75, 0.1);
  SimSettings sim;
  sim.integrator = Integrator::Euler;
  sim.dt_s = 0.02;
  sim.max_steps = 80;
  FreeChecker checker;
  ConstantPolicy policy(a0);
  const PlanningContext ctx = context(checker, sim);
  const PlanResult r = simulateReactive(policy, ctx);
  ASSERT_EQ(r.path_m.size(), 81u);
  for (int k = 0; k <= 80; ++k) {
    const Eigen::Vector3d expected = ctx.start_m + sim.dt_s * sim.dt_s * (0.5 * k * (k + 1.0)) * a0;
    EXPECT_LT((r.path_m[k] - expected).norm(), 1e-12 * (1 + expected.norm())) << "step " << k;
  }
}

TEST(ClosedLoop, PolicySeesControlTimeOfEachStep) {
  SimSettings sim;
  sim.dt_s = 0.01;
  sim.max_steps = 37;
  FreeChecker checker;
  ConstantPolicy policy(Eigen::Vector3d::Zero());
  const PlanResult r = simulateReactive(policy, context(checker, sim));
  EXPECT_EQ(policy.calls, 37);
  EXPECT_EQ(policy.last_t_s, 36 * 0.01);  // k·dt as a product, not a running sum
  EXPECT_EQ(checker.calls, 37);
  EXPECT_EQ(r.steps, 37);
}

TEST(ClosedLoop, NoProgressIsStuckAtTheEndOfTheFirstWindow) {
  // At rest with zero acceleration the best goal distance never improves: stuck exactly when
  // the first window of stuck_window_steps closes.
  SimSettings sim;
  sim.stuck_window_steps = 120;
  sim.max_steps = 1000;
  FreeChecker checker;
  ConstantPolicy policy(Eigen::Vector3d::Zero());
  const PlanResult r = simulateReactive(policy, context(checker, sim));
  EXPECT_EQ(r.outcome, Outcome::Stuck);
  EXPECT_EQ(r.steps, 120);
}

TEST(ClosedLoop, WithoutStopOnStuckTheBudgetDecidesAndTheLabelSaysStuck) {
  // docs/method.md §5.2: stop_on_stuck false runs the no-progress loop to its budget (timeout);
  // stuckAtEnd labels the path afterwards. Same start, same policy as the test above.
  SimSettings sim;
  sim.stuck_window_steps = 120;
  sim.max_steps = 1000;
  sim.stop_on_stuck = false;
  FreeChecker checker;
  ConstantPolicy policy(Eigen::Vector3d::Zero());
  const PlanningContext ctx = context(checker, sim);
  const PlanResult r = simulateReactive(policy, ctx);
  EXPECT_EQ(r.outcome, Outcome::Timeout);
  EXPECT_EQ(r.steps, 1000);
  EXPECT_TRUE(stuckAtEnd(r.path_m, ctx.goal_m, sim.stuck_window_steps, sim.stuck_progress_m));
  // A slow but steady approach (0.071 m per 100-step window, see below) is not stuck at its end.
  sim.stuck_window_steps = 100;
  sim.max_steps = 400;
  ConstantPolicy slow(Eigen::Vector3d(0.004, 0, 0));
  const PlanningContext far =
      context(checker, sim, Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1000, 0, 0));
  const PlanResult s = simulateReactive(slow, far);
  EXPECT_EQ(s.outcome, Outcome::Timeout);
  EXPECT_FALSE(stuckAtEnd(s.path_m, far.goal_m, sim.stuck_window_steps, sim.stuck_progress_m));
}

TEST(Metrics, StuckAtEndComparesTheLastWindowWithTheBestBefore) {
  // Goal at the origin; goal distances of the 6 points: 5, 4, 3, 3.5, 2.96, 3.2. Window 2: the
  // best before the last two steps is 3 (points 0–3), the best overall 2.96: 0.04 of progress.
  const Eigen::Vector3d g(0, 0, 0);
  std::vector<Eigen::Vector3d> path;
  for (double d : {5.0, 4.0, 3.0, 3.5, 2.96, 3.2}) path.emplace_back(d, 0, 0);
  EXPECT_TRUE(stuckAtEnd(path, g, 2, 0.05));    // 0.04 < 0.05
  EXPECT_FALSE(stuckAtEnd(path, g, 2, 0.035));  // 0.04 ≥ 0.035
  EXPECT_TRUE(stuckAtEnd(path, g, 3, 0.05));    // best before = 3 (points 0–2): still 0.04
  EXPECT_FALSE(stuckAtEnd(path, g, 4, 0.05));   // best before = 4 (points 0–1): 1.04 of progress
  EXPECT_FALSE(stuckAtEnd(path, g, 5, 0.05));   // window 5 = all 5 steps: 2.04
  EXPECT_FALSE(stuckAtEnd(path, g, 6, 0.05));   // no full window
}

TEST(ClosedLoop, SlowProgressIsStuckOnlyBelowTheRequiredProgress) {
  // A tiny constant acceleration toward a far goal: x_k = dt²·a·(1/4 + k(k−1)/2) with dt = 0.06 s,
  // so the first window of 100 steps gains 17.82·a m: stuck below a = 0.05/17.82.
  SimSettings sim;
  sim.stuck_window_steps = 100;
  sim.max_steps = 400;
  FreeChecker checker;
  for (const double a : {0.002, 0.004}) {  // 0.036 m (< 0.05: stuck) and 0.071 m (not stuck)
    ConstantPolicy policy(Eigen::Vector3d(a, 0, 0));
    const PlanResult r = simulateReactive(
        policy, context(checker, sim, Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1000, 0, 0)));
    if (a < 0.003) {
      EXPECT_EQ(r.outcome, Outcome::Stuck) << a;
      EXPECT_EQ(r.steps, 100);
    } else {
      EXPECT_EQ(r.outcome, Outcome::Timeout) << a;
      EXPECT_EQ(r.steps, 400);
    }
  }
}

TEST(ClosedLoop, CollisionEndsTheTrialAsCollision) {
  // Accelerating along +x into the half-space x ≥ 2: the first segment reaching it ends the
  // trial as a collision, with that segment as the path's last (never success, even though the
  // goal lies beyond the wall).
  SimSettings sim;
  sim.dt_s = 0.1;
  WallChecker checker(2.0);
  ConstantPolicy policy(Eigen::Vector3d(1, 0, 0));
  const PlanResult r = simulateReactive(
      policy, context(checker, sim, Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(2.5, 0, 0)));
  EXPECT_EQ(r.outcome, Outcome::Collision);
  ASSERT_GE(r.path_m.size(), 2u);
  EXPECT_EQ(firstCollidingSegment(checker, r.path_m, 0.0), static_cast<int>(r.path_m.size()) - 2);
  EXPECT_EQ(static_cast<int>(r.path_m.size()), r.steps + 1);
  // x_k = 0.01·(1/4 + k(k−1)/2) first reaches 2 at k = 20 (x_19 = 1.7125, x_20 = 1.9025 < 2,
  // x_21 = 2.1025).
  EXPECT_EQ(r.steps, 21);
}

TEST(ClosedLoop, GoalWithinToleranceIsSuccess) {
  SimSettings sim;
  sim.dt_s = 0.1;
  sim.goal_tolerance_m = 0.2;
  FreeChecker checker;
  ConstantPolicy policy(Eigen::Vector3d(1, 0, 0));
  const PlanResult r = simulateReactive(
      policy, context(checker, sim, Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(2.0, 0, 0)));
  EXPECT_EQ(r.outcome, Outcome::Success);
  EXPECT_EQ(r.steps, 20);  // x_20 = 1.9025 is the first within 0.2 m of x = 2
}

TEST(ClosedLoop, NonFiniteStateIsNoSolutionAndNotRecorded) {
  class NanAfter final : public ReactivePolicy {
   public:
    Eigen::Vector3d acceleration(double t_s, const Eigen::Vector3d&, const Eigen::Vector3d&,
                                 const Eigen::Vector3d&) override {
      return t_s < 0.5 - 1e-9 ? Eigen::Vector3d(1, 0, 0)
                              : Eigen::Vector3d(std::numeric_limits<double>::quiet_NaN(), 0, 0);
    }
  } policy;
  SimSettings sim;
  sim.dt_s = 0.1;
  FreeChecker checker;
  const PlanResult r = simulateReactive(policy, context(checker, sim));
  EXPECT_EQ(r.outcome, Outcome::NoSolution);
  EXPECT_EQ(r.steps, 6);           // steps 0–4 finite, step 5 (t = 0.5) not
  EXPECT_EQ(r.path_m.size(), 6u);  // start + 5 finite points
  EXPECT_EQ(checker.calls, 5);     // the non-finite step is not judged
  EXPECT_EQ(r.stats.at("error"), "non-finite state");
}

TEST(ClosedLoop, PlanningTimeExcludesTheJudging) {
  // The checker spins 200 µs per call: all of it must land in timers.collision, none in
  // planning_time_s = timers.policy + timers.integrate.
  SimSettings sim;
  sim.max_steps = 20;
  FreeChecker checker(200e-6);
  ConstantPolicy policy(Eigen::Vector3d::Zero());
  const PlanResult r = simulateReactive(policy, context(checker, sim));
  const nlohmann::json& tm = r.stats.at("timers");
  EXPECT_EQ(r.planning_time_s, tm.at("policy").get<double>() + tm.at("integrate").get<double>());
  EXPECT_GE(tm.at("collision").get<double>(), 20 * 200e-6);
  EXPECT_GE(tm.at("policy").get<double>(), 0.0);
  EXPECT_GE(tm.at("integrate").get<double>(), 0.0);
}

TEST(ClosedLoop, ZeroBudgetIsTimeoutWithoutSteps) {
  SimSettings sim;
  sim.max_steps = 0;
  FreeChecker checker;
  ConstantPolicy policy(Eigen::Vector3d(1, 0, 0));
  const PlanResult r = simulateReactive(policy, context(checker, sim));
  EXPECT_EQ(r.outcome, Outcome::Timeout);
  EXPECT_EQ(r.steps, 0);
  EXPECT_EQ(r.path_m.size(), 1u);
  EXPECT_EQ(policy.calls, 0);
}

namespace {

/// The loop as simulateReactive computed it before the shared header, with Eigen vectors
/// (independent formulation): one step from (x, v, a_prev) with acceleration a.
void eigenStep(const SimSettings& s, const Eigen::Vector3d& x, const Eigen::Vector3d& v,
               const Eigen::Vector3d& a_prev, const Eigen::Vector3d& a, Eigen::Vector3d* x_next,
               Eigen::Vector3d* v_next) {
  if (s.integrator == Integrator::Trapezoidal) {
    *v_next = v + s.dt_s * 0.5 * (a_prev + a);
    *x_next = x + s.dt_s * 0.5 * (v + *v_next);
  } else {
    *v_next = v + s.dt_s * a;
    *x_next = x + s.dt_s * *v_next;
  }
}

}  // namespace

TEST(ClosedLoop, StepFunctionEqualsEigenFormulationBitwise) {
  // The device runs loopIntegrate / loopGoalDistance from the same header (-fmad=false); the host
  // side (-ffp-contract=off) must give the bits of the Eigen formulation the committed results
  // were produced with, for both integrators, on random states.
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-20.0, 20.0);
  for (const Integrator integ : {Integrator::Trapezoidal, Integrator::Euler}) {
    SimSettings sim;
    sim.integrator = integ;
    for (int trial = 0; trial < 2000; ++trial) {
      sim.dt_s = 0.001 + std::abs(u(rng)) * 0.01;
      LoopState s{};
      Eigen::Vector3d x, v, ap, a, goal;
      for (int k = 0; k < 3; ++k) {
        x[k] = s.x_m[k] = u(rng);
        v[k] = s.v_mps[k] = u(rng);
        ap[k] = s.a_prev_mps2[k] = u(rng);
        a[k] = u(rng);
        goal[k] = u(rng);
      }
      const double a3[3] = {a[0], a[1], a[2]};
      const LoopProposal p = loopIntegrate(sim, s, a3);
      Eigen::Vector3d xn, vn;
      eigenStep(sim, x, v, ap, a, &xn, &vn);
      for (int k = 0; k < 3; ++k) {
        ASSERT_EQ(p.x_m[k], xn[k]) << "trial " << trial << " axis " << k;
        ASSERT_EQ(p.v_mps[k], vn[k]) << "trial " << trial << " axis " << k;
      }
      const double g3[3] = {goal[0], goal[1], goal[2]};
      ASSERT_EQ(loopGoalDistance(p.x_m, g3), (xn - goal).norm());
    }
  }
}

TEST(ClosedLoop, DeviceStyleDriverReproducesSimulateReactive) {
  // A driver written as the device kernel is (LoopState, loopIntegrate, loopJudge, a path
  // array), with the same policy and checker, gives simulateReactive's path, steps and outcome
  // bit for bit: simulateReactive adds no arithmetic of its own around the shared step.
  class Spring final : public ReactivePolicy {  // a = −k(x − c) − b·v, toward a goal at c
   public:
    Eigen::Vector3d acceleration(double, const Eigen::Vector3d& x, const Eigen::Vector3d& v,
                                 const Eigen::Vector3d& goal) override {
      return -1.7 * (x - goal) - 0.9 * v;
    }
  };
  SimSettings sim;
  sim.max_steps = 500;
  sim.goal_tolerance_m = 1e-3;
  WallChecker checker(4.0);
  for (const Integrator integ : {Integrator::Trapezoidal, Integrator::Euler}) {
    for (const double goal_x : {3.0, 5.0}) {  // reached, and behind the wall
      sim.integrator = integ;
      const PlanningContext ctx =
          context(checker, sim, Eigen::Vector3d(0.5, 0.2, -0.3), Eigen::Vector3d(goal_x, 1, 2));
      Spring policy;
      const PlanResult r = simulateReactive(policy, ctx);

      const double start[3] = {0.5, 0.2, -0.3}, goal[3] = {goal_x, 1, 2};
      LoopState s;
      loopStart(sim, start, goal, &s);
      std::vector<Eigen::Vector3d> path{ctx.start_m};
      Spring device_policy;
      while (s.status == kLoopRunning) {
        const Eigen::Vector3d x(s.x_m[0], s.x_m[1], s.x_m[2]);
        const Eigen::Vector3d a = device_policy.acceleration(
            loopTime(sim, s.step), x, Eigen::Vector3d(s.v_mps[0], s.v_mps[1], s.v_mps[2]),
            ctx.goal_m);
        const double a3[3] = {a[0], a[1], a[2]};
        const LoopProposal p = loopIntegrate(sim, s, a3);
        bool hit = false;
        if (p.finite) {
          path.emplace_back(p.x_m[0], p.x_m[1], p.x_m[2]);
          hit = checker.segmentCollides(x, path.back(), 0);
        }
        loopJudge(sim, goal, p, hit, &s);
      }
      EXPECT_EQ(loopOutcome(s.status), r.outcome);
      EXPECT_EQ(s.step, r.steps);
      ASSERT_EQ(path.size(), r.path_m.size());
      for (size_t i = 0; i < path.size(); ++i) ASSERT_EQ(path[i], r.path_m[i]) << i;
      EXPECT_EQ(r.outcome, goal_x < 4 ? Outcome::Success : Outcome::Collision);
    }
  }
}
