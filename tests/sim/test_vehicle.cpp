// The vehicle model of the closed loop (closed_loop.h, docs/method.md §5.1a): point-mass executes
// the command exactly; the multirotor's first-order lag matches its analytic step response, and
// its tilt and thrust limits hold for any command.
#include <gtest/gtest.h>

#include <cmath>

#include "rmpbench/core/error.h"
#include "rmpbench/sim/closed_loop.h"
#include "rmpbench/worlds/rng.h"

using namespace rmpbench;

namespace {

LoopState startAt(const SimSettings& sim) {
  const double start[3] = {0, 0, 0}, goal[3] = {100, 100, 100};
  LoopState s;
  loopStart(sim, start, goal, &s);
  return s;
}

TEST(Vehicle, PointMassIsTheDefaultAndExecutesTheCommandBitForBit) {
  SimSettings sim;
  EXPECT_EQ(sim.vehicle, Vehicle::PointMass);
  sim.max_steps = 100000;
  LoopState s = startAt(sim);
  // The double integrator written out (trapezoidal rule, docs/method.md §5.1).
  double x[3] = {0, 0, 0}, v[3] = {0, 0, 0}, ap[3] = {0, 0, 0};
  Rng rng(3);
  for (int i = 0; i < 200; ++i) {
    const double a[3] = {rng.uniform(-30, 30), rng.uniform(-30, 30), rng.uniform(-30, 30)};
    const LoopProposal p = loopIntegrate(sim, s, a);
    for (int k = 0; k < 3; ++k) {
      const double half_dt = sim.dt_s * 0.5;
      const double vn = v[k] + half_dt * (ap[k] + a[k]);
      x[k] = x[k] + half_dt * (v[k] + vn);
      v[k] = vn;
      ap[k] = a[k];
      EXPECT_EQ(p.a_mps2[k], a[k]);
      EXPECT_EQ(p.x_m[k], x[k]);
      EXPECT_EQ(p.v_mps[k], v[k]);
    }
    const double goal[3] = {1e9, 1e9, 1e9};
    loopJudge(sim, goal, p, false, &s);
  }
}

SimSettings looseMultirotor(double tau_s) {
  SimSettings sim;
  sim.vehicle = Vehicle::Multirotor;
  sim.vehicle_tau_s = tau_s;
  sim.vehicle_thrust_min_mps2 = 0.0;
  sim.vehicle_thrust_max_mps2 = 1000.0;
  sim.vehicle_tilt_max_deg = 89.0;
  sim.max_steps = 100000;
  sim.stuck_window_steps = 100000;
  return sim;
}

TEST(Vehicle, FirstOrderLagMatchesTheAnalyticStepResponse) {
  for (double tau : {0.05, 0.1, 0.5}) {
    const SimSettings sim = looseMultirotor(tau);
    LoopState s = startAt(sim);
    const double a[3] = {1.5, -0.8, 2.0};  // a step command at t = 0, held
    for (int k = 1; k <= 60; ++k) {
      const LoopProposal p = loopIntegrate(sim, s, a);
      // τ·ȧ = a_cmd − a from rest: a(t) = a_cmd·(1 − exp(−t/τ)), sampled at t = k·dt.
      const double r = 1.0 - std::exp(-k * sim.dt_s / tau);
      for (int i = 0; i < 3; ++i) EXPECT_NEAR(p.a_mps2[i], a[i] * r, 1e-12) << tau << " " << k;
      const double goal[3] = {1e9, 1e9, 1e9};
      loopJudge(sim, goal, p, false, &s);
    }
  }
  // τ = 0: no lag at all.
  const SimSettings sim = looseMultirotor(0.0);
  const LoopState s = startAt(sim);
  const double a[3] = {1.5, -0.8, 2.0};
  const LoopProposal p = loopIntegrate(sim, s, a);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(p.a_mps2[i], a[i], 1e-14);
}

TEST(Vehicle, HoverNeedsNoAcceleration) {
  SimSettings sim;
  sim.vehicle = Vehicle::Multirotor;
  const LoopState s = startAt(sim);
  const double zero[3] = {0, 0, 0};
  const LoopProposal p = loopIntegrate(sim, s, zero);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(p.a_mps2[i], 0.0);
}

TEST(Vehicle, TiltAndThrustLimitsHoldForAnyCommand) {
  SimSettings sim;
  sim.vehicle = Vehicle::Multirotor;
  sim.vehicle_tau_s = 0.08;
  sim.max_steps = 100000;
  sim.stuck_window_steps = 100000;
  LoopState s = startAt(sim);
  Rng rng(9);
  const double tan_tilt = std::tan(sim.vehicle_tilt_max_deg * M_PI / 180.0);
  int tilt_active = 0, max_active = 0, min_active = 0;
  for (int i = 0; i < 5000; ++i) {
    const double scale = i % 3 == 0 ? 5.0 : 60.0;
    const double a[3] = {rng.uniform(-scale, scale), rng.uniform(-scale, scale),
                         rng.uniform(-scale, scale)};
    const LoopProposal p = loopIntegrate(sim, s, a);
    const double f[3] = {p.a_mps2[0], p.a_mps2[1], p.a_mps2[2] + sim.gravity_mps2};
    const double h = std::hypot(f[0], f[1]);
    const double n = std::sqrt(h * h + f[2] * f[2]);
    EXPECT_GE(f[2], 0.0);
    EXPECT_LE(h, f[2] * tan_tilt * (1 + 1e-12) + 1e-12) << i;
    EXPECT_LE(n, sim.vehicle_thrust_max_mps2 * (1 + 1e-12)) << i;
    EXPECT_GE(n, sim.vehicle_thrust_min_mps2 * (1 - 1e-12)) << i;
    tilt_active += h > f[2] * tan_tilt * (1 - 1e-9);
    max_active += n > sim.vehicle_thrust_max_mps2 * (1 - 1e-9);
    min_active += n < sim.vehicle_thrust_min_mps2 * (1 + 1e-9);
    const double goal[3] = {1e9, 1e9, 1e9};
    loopJudge(sim, goal, p, false, &s);
  }
  // Each limit was exercised.
  EXPECT_GT(tilt_active, 100);
  EXPECT_GT(max_active, 100);
  EXPECT_GT(min_active, 10);
}

TEST(Vehicle, InconsistentLimitsNameTheField) {
  SimSettings sim;
  sim.vehicle = Vehicle::Multirotor;
  sim.vehicle_thrust_min_mps2 = 12.0;  // above gravity: cannot hover
  try {
    validateVehicle(sim);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("gravity_mps2"), std::string::npos);
  }
  sim.vehicle_thrust_min_mps2 = 30.0;
  try {
    validateVehicle(sim);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("vehicle_thrust_max_mps2"), std::string::npos);
  }
  sim.vehicle = Vehicle::PointMass;  // the multirotor fields do not matter then
  EXPECT_NO_THROW(validateVehicle(sim));
}

}  // namespace
