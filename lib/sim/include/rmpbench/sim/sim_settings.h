#pragma once
/// Simulation settings of reactive trials (docs/method.md §5), declared once (visitParams) for
/// the CLI, experiment files, result files and sweeps. A plain struct the device can copy: this
/// header has no JSON (nvcc may include it).
#include "rmpbench/core/declare.h"

namespace rmpbench {

class ParamSchema;
class ParamValues;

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
  bool stop_on_stuck = true;       ///< end a stuck trial early (false: the budget decides)
};

/// The one declaration of the simulation parameters (experiment "sim" block, `--sim`).
template <class V>
void visitParams(V& v, SimSettings& s) {
  v.choice("integrator", s.integrator,
           {{"trapezoidal", Integrator::Trapezoidal}, {"euler", Integrator::Euler}},
           "trapezoidal (reference code, default) or semi-implicit Euler");
  v.field("dt_s", s.dt_s, Range{1e-5, 10}, "s", "integration step");
  v.field("max_steps", s.max_steps, Range{1, 1e7}, "", "step budget; exhausted = timeout");
  v.field("goal_tolerance_m", s.goal_tolerance_m, Range{1e-6, 100}, "m",
          "success radius around the goal");
  v.field("robot_radius_m", s.robot_radius_m, Range{0, 10}, "m",
          "robot sphere radius; 0 = point robot");
  v.field("stuck_window_steps", s.stuck_window_steps, Range{1, 1e7}, "",
          "stuck if the best goal distance improves less than stuck_progress_m in this many "
          "steps");
  v.field("stuck_progress_m", s.stuck_progress_m, Range{0, 100}, "m",
          "progress required per stuck window");
  v.flag("stop_on_stuck", s.stop_on_stuck,
         "end a trial as stuck at a window without progress; false = the step budget decides "
         "(paper protocol) and stuck is a label of timeouts");
}

/// Declares the simulation parameters (integrator, dt_s, max_steps, ...) into `schema`.
void declareSimParams(ParamSchema& schema);
/// Reads them back from validated values (unset ones keep the defaults).
SimSettings simSettingsFrom(const ParamValues& values);

}  // namespace rmpbench
