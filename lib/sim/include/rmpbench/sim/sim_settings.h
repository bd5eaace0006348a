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

/// How the vehicle executes the commanded acceleration (docs/method.md §5.1a): "point-mass":
/// exactly (double integrator, default); "multirotor": a first-order response of the
/// acceleration (vehicle_tau_s), then the collective-thrust and tilt limits.
enum class Vehicle { PointMass, Multirotor };

struct SimSettings {
  Integrator integrator = Integrator::Trapezoidal;
  double dt_s = 0.06;
  int max_steps = 2000;
  double goal_tolerance_m = 0.05;
  double robot_radius_m = 0.0;     ///< 0 = point robot (as the paper)
  int stuck_window_steps = 300;    ///< stuck if the best goal distance improves less than
  double stuck_progress_m = 0.05;  ///< this within the window
  bool stop_on_stuck = true;       ///< end a stuck trial early (false: the budget decides)
  // Vehicle model (docs/method.md §5.1a; the multirotor numbers are our choice).
  Vehicle vehicle = Vehicle::PointMass;
  double vehicle_tau_s = 0.1;             ///< multirotor: time constant of the acceleration
  double vehicle_thrust_min_mps2 = 2.0;   ///< multirotor: collective thrust / mass, lower limit
  double vehicle_thrust_max_mps2 = 20.0;  ///< multirotor: upper limit (thrust-to-weight ≈ 2)
  double vehicle_tilt_max_deg = 35.0;     ///< multirotor: largest tilt of the thrust from +z
  double gravity_mps2 = 9.81;             ///< multirotor: gravity along −z, compensated by thrust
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
  v.choice("vehicle", s.vehicle,
           {{"point-mass", Vehicle::PointMass}, {"multirotor", Vehicle::Multirotor}},
           "point-mass (executes the commanded acceleration, default) or multirotor (lag, "
           "thrust and tilt limits)");
  v.field("vehicle_tau_s", s.vehicle_tau_s, Range{0, 10}, "s",
          "multirotor: first-order time constant of the acceleration; 0 = no lag");
  v.field("vehicle_thrust_min_mps2", s.vehicle_thrust_min_mps2, Range{0, 1000}, "m/s^2",
          "multirotor: lowest collective thrust per mass");
  v.field("vehicle_thrust_max_mps2", s.vehicle_thrust_max_mps2, Range::above(0, 1000), "m/s^2",
          "multirotor: highest collective thrust per mass (> vehicle_thrust_min_mps2)");
  v.field("vehicle_tilt_max_deg", s.vehicle_tilt_max_deg, Range{0, 89}, "deg",
          "multirotor: largest angle between the thrust and +z");
  v.field("gravity_mps2", s.gravity_mps2, Range{0, 100}, "m/s^2",
          "multirotor: gravity along -z (the thrust carries it; the planner commands the "
          "acceleration without it)");
}

/// Declares the simulation parameters (integrator, dt_s, max_steps, ...) into `schema`.
void declareSimParams(ParamSchema& schema);
/// Reads them back from validated values (unset ones keep the defaults); InputError naming the
/// field when the multirotor limits contradict each other (min > max thrust, or gravity outside
/// [min, max]: the vehicle could not hover).
SimSettings simSettingsFrom(const ParamValues& values);
/// The cross-field checks of simSettingsFrom.
void validateVehicle(const SimSettings& sim);

}  // namespace rmpbench
