#pragma once
/// One step of the closed loop of a reactive trial (docs/method.md §5), shared by the host
/// (simulateReactive) and the device (lib/cuda trial kernels): the same source lines integrate
/// the commanded acceleration per SimSettings, detect a non-finite state and keep the goal /
/// stuck / timeout bookkeeping on both. A step is
///   a = policy(t_k, x, v)  →  p = loopIntegrate(a)  →  [caller: record p.x, judge x → p.x]
///   →  loopJudge(p, collided),
/// where the policy and loopIntegrate are the planner's compute (planning time) and the judging
/// is the simulator's.
///
/// Exact float semantics: every product and sum below is rounded on its own. Host translation
/// units that include this header compile with -ffp-contract=off (rmpb_sim, tests/sim), device
/// code with -fmad=false (lib/cuda), so host and device round alike.
#include <math.h>

#include "rmpbench/core/hd.h"
#include "rmpbench/sim/sim_settings.h"

namespace rmpbench {

/// How a loop stands: running, or how it ended.
enum LoopStatus : int {
  kLoopRunning = 0,
  kLoopSuccess = 1,    ///< within goal_tolerance_m of the goal
  kLoopCollision = 2,  ///< the caller judged the step's segment colliding
  kLoopStuck = 3,      ///< too little progress within a stuck window
  kLoopTimeout = 4,    ///< max_steps taken
  kLoopNonFinite = 5   ///< the integrated state is not finite
};

/// State of one loop (plain numbers: device-copyable).
struct LoopState {
  double x_m[3];
  double v_mps[3];
  double a_prev_mps2[3];       ///< the previous step's acceleration (trapezoidal rule)
  double a_lag_mps2[3];        ///< multirotor: the lagged command (first-order state)
  double best_goal_dist_m;     ///< best goal distance so far
  double window_start_best_m;  ///< best goal distance when the current stuck window began
  int window_start_step;       ///< step count when the current stuck window began
  int step;                    ///< steps taken
  int status;                  ///< LoopStatus
};

/// The integrated next state of one step, before it is judged.
struct LoopProposal {
  double x_m[3];
  double v_mps[3];
  double a_mps2[3];      ///< the acceleration it integrated (the vehicle's, not the command)
  double a_lag_mps2[3];  ///< multirotor: the new first-order state
  bool finite;           ///< every component of x and v is finite
};

/// ‖x − goal‖, summed x, y, z in that order.
RMPB_HD double loopGoalDistance(const double x_m[3], const double goal_m[3]) {
  const double dx = x_m[0] - goal_m[0], dy = x_m[1] - goal_m[1], dz = x_m[2] - goal_m[2];
  return sqrt(dx * dx + dy * dy + dz * dz);
}

/// At rest at start_m, no step taken; running unless the budget is empty.
RMPB_HD void loopStart(const SimSettings& sim, const double start_m[3], const double goal_m[3],
                       LoopState* s) {
  for (int k = 0; k < 3; ++k) {
    s->x_m[k] = start_m[k];
    s->v_mps[k] = 0.0;
    s->a_prev_mps2[k] = 0.0;
    s->a_lag_mps2[k] = 0.0;
  }
  s->best_goal_dist_m = loopGoalDistance(start_m, goal_m);
  s->window_start_best_m = s->best_goal_dist_m;
  s->window_start_step = 0;
  s->step = 0;
  s->status = sim.max_steps > 0 ? kLoopRunning : kLoopTimeout;
}

/// Control time of step k (s): k·dt, a product (a running sum would drift).
RMPB_HD double loopTime(const SimSettings& sim, int step) {
  return static_cast<double>(step) * sim.dt_s;
}

/// The multirotor (docs/method.md §5.1a): the commanded acceleration a_cmd passes a first-order
/// lag, exact for a command held over the step, a_lag' = a_cmd + (a_lag − a_cmd)·exp(−dt/τ);
/// the thrust per mass it needs, f = a_lag + g·ẑ, is limited to the tilt cone (the horizontal
/// part shrunk to f_z·tan(tilt_max), f_z >= 0) and then to [thrust_min, thrust_max] in
/// magnitude (scaled along itself; zero becomes thrust_min·ẑ); the vehicle accelerates by
/// f − g·ẑ. (exp and tan are libm calls: host and device may differ in the last bit here.)
RMPB_HD void multirotorResponse(const SimSettings& sim, const double a_lag_prev[3],
                                const double a_cmd[3], double a_lag[3], double a_exec[3]) {
  const double e = sim.vehicle_tau_s > 0.0 ? exp(-sim.dt_s / sim.vehicle_tau_s) : 0.0;
  for (int k = 0; k < 3; ++k) a_lag[k] = a_cmd[k] + (a_lag_prev[k] - a_cmd[k]) * e;
  double f[3] = {a_lag[0], a_lag[1], a_lag[2] + sim.gravity_mps2};
  if (f[2] < 0.0) f[2] = 0.0;
  const double h = sqrt(f[0] * f[0] + f[1] * f[1]);
  const double h_max = f[2] * tan(sim.vehicle_tilt_max_deg * (M_PI / 180.0));
  if (h > h_max) {
    const double r = h_max / h;
    f[0] = f[0] * r;
    f[1] = f[1] * r;
  }
  const double n = sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
  if (n > sim.vehicle_thrust_max_mps2) {
    const double r = sim.vehicle_thrust_max_mps2 / n;
    for (int k = 0; k < 3; ++k) f[k] = f[k] * r;
  } else if (n < sim.vehicle_thrust_min_mps2) {
    if (n > 0.0) {
      const double r = sim.vehicle_thrust_min_mps2 / n;
      for (int k = 0; k < 3; ++k) f[k] = f[k] * r;
    } else {
      f[2] = sim.vehicle_thrust_min_mps2;
    }
  }
  a_exec[0] = f[0];
  a_exec[1] = f[1];
  a_exec[2] = f[2] - sim.gravity_mps2;
}

/// Integrates the commanded acceleration a (m/s²) over one step from s, as the vehicle executes
/// it (point-mass: a itself; multirotor: multirotorResponse). Trapezoidal (docs/method.md §5):
/// v' = v + (dt/2)·(a_prev + a), x' = x + (dt/2)·(v + v'); Euler (semi-implicit):
/// v' = v + dt·a, x' = x + dt·v'.
RMPB_HD LoopProposal loopIntegrate(const SimSettings& sim, const LoopState& s,
                                   const double a_cmd_mps2[3]) {
  LoopProposal p;
  p.finite = true;
  const double half_dt = sim.dt_s * 0.5;
  double a_exec[3];
  const double* a_mps2 = a_cmd_mps2;
  if (sim.vehicle == Vehicle::Multirotor) {
    multirotorResponse(sim, s.a_lag_mps2, a_cmd_mps2, p.a_lag_mps2, a_exec);
    a_mps2 = a_exec;
  } else {
    for (int k = 0; k < 3; ++k) p.a_lag_mps2[k] = 0.0;
  }
  for (int k = 0; k < 3; ++k) {
    if (sim.integrator == Integrator::Trapezoidal) {
      p.v_mps[k] = s.v_mps[k] + half_dt * (s.a_prev_mps2[k] + a_mps2[k]);
      p.x_m[k] = s.x_m[k] + half_dt * (s.v_mps[k] + p.v_mps[k]);
    } else {
      p.v_mps[k] = s.v_mps[k] + sim.dt_s * a_mps2[k];
      p.x_m[k] = s.x_m[k] + sim.dt_s * p.v_mps[k];
    }
    p.a_mps2[k] = a_mps2[k];
    p.finite = p.finite && isfinite(p.x_m[k]) && isfinite(p.v_mps[k]);
  }
  return p;
}

/// Judges proposal p and advances s by one step. A non-finite proposal ends the loop
/// (kLoopNonFinite; the caller records and checks nothing for it). Otherwise the caller has
/// recorded p.x_m and judged the segment s.x_m → p.x_m: `collided` ends the loop
/// (kLoopCollision, the state stays before the segment); else the state moves to p and the goal,
/// stuck (only with sim.stop_on_stuck) and timeout tests run, in that order.
RMPB_HD void loopJudge(const SimSettings& sim, const double goal_m[3], const LoopProposal& p,
                       bool collided, LoopState* s) {
  s->step += 1;
  if (!p.finite) {
    s->status = kLoopNonFinite;
    return;
  }
  if (collided) {
    s->status = kLoopCollision;
    return;
  }
  for (int k = 0; k < 3; ++k) {
    s->x_m[k] = p.x_m[k];
    s->v_mps[k] = p.v_mps[k];
    s->a_prev_mps2[k] = p.a_mps2[k];
    s->a_lag_mps2[k] = p.a_lag_mps2[k];
  }
  const double goal_dist = loopGoalDistance(s->x_m, goal_m);
  if (goal_dist <= sim.goal_tolerance_m) {
    s->status = kLoopSuccess;
    return;
  }
  if (goal_dist < s->best_goal_dist_m) s->best_goal_dist_m = goal_dist;
  if (s->step - s->window_start_step >= sim.stuck_window_steps) {
    if (sim.stop_on_stuck && s->window_start_best_m - s->best_goal_dist_m < sim.stuck_progress_m) {
      s->status = kLoopStuck;
      return;
    }
    s->window_start_step = s->step;
    s->window_start_best_m = s->best_goal_dist_m;
  }
  if (s->step >= sim.max_steps) s->status = kLoopTimeout;
}

}  // namespace rmpbench
