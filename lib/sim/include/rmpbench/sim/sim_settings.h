#pragma once
/// Simulation settings of reactive trials (SPEC §5), declared once for CLI/experiment/results.
#include "rmpbench/core/params.h"

namespace rmpbench {

/// "trapezoidal": v' = v + dt·(a_{k−1}+a_k)/2, x' = x + dt·(v+v')/2 (reference code, default);
/// "euler": semi-implicit Euler v' = v + dt·a_k, x' = x + dt·v'.
enum class Integrator { Trapezoidal, Euler };

struct SimSettings {
  Integrator integrator = Integrator::Trapezoidal;
  double dt_s = 0.06;
  int max_steps = 2000;
  double goal_tolerance_m = 0.05;
  double robot_radius_m = 0.0;     ///< 0 = point robot (as the paper)
  int stuck_window_steps = 300;    ///< stuck if the best goal distance improves less than
  double stuck_progress_m = 0.05;  ///< this within the window
};

/// Declares the simulation parameters (integrator, dt_s, max_steps, ...).
void declareSimParams(ParamSchema& schema);
/// Reads them back from validated values.
SimSettings simSettingsFrom(const ParamValues& values);

}  // namespace rmpbench
