#include "rmpbench/sim/sim_settings.h"

namespace rmpbench {

void declareSimParams(ParamSchema& s) {
  s.addChoice("integrator", "trapezoidal", {"trapezoidal", "euler"},
              "trapezoidal (reference code, default) or semi-implicit Euler");
  s.addDouble("dt_s", 0.06, 1e-5, 10, "integration step (s)");
  s.addInt("max_steps", 2000, 1, 10000000, "step budget; exhausted = timeout");
  s.addDouble("goal_tolerance_m", 0.05, 1e-6, 100, "success radius around the goal (m)");
  s.addDouble("robot_radius_m", 0.0, 0, 10, "robot sphere radius (m); 0 = point robot");
  s.addInt(
      "stuck_window_steps", 300, 1, 10000000,
      "stuck if the best goal distance improves less than stuck_progress_m in this many steps");
  s.addDouble("stuck_progress_m", 0.05, 0, 100, "progress required per stuck window (m)");
}

SimSettings simSettingsFrom(const ParamValues& v) {
  SimSettings s;
  s.integrator = v.getString("integrator") == "euler" ? Integrator::Euler : Integrator::Trapezoidal;
  s.dt_s = v.getDouble("dt_s");
  s.max_steps = static_cast<int>(v.getInt("max_steps"));
  s.goal_tolerance_m = v.getDouble("goal_tolerance_m");
  s.robot_radius_m = v.getDouble("robot_radius_m");
  s.stuck_window_steps = static_cast<int>(v.getInt("stuck_window_steps"));
  s.stuck_progress_m = v.getDouble("stuck_progress_m");
  return s;
}

}  // namespace rmpbench
