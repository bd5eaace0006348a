#include "rmpbench/sim/sim_settings.h"

#include <string>

#include "rmpbench/core/error.h"
#include "rmpbench/core/param_archive.h"
#include "rmpbench/core/text.h"

namespace rmpbench {

void declareSimParams(ParamSchema& s) { declareParams(s, SimSettings{}); }

SimSettings simSettingsFrom(const ParamValues& v) {
  SimSettings s = paramsFrom<SimSettings>(v);
  validateVehicle(s);
  return s;
}

void validateVehicle(const SimSettings& s) {
  if (s.vehicle != Vehicle::Multirotor) return;
  const auto num = [](double x) { return gText(x) + " m/s^2"; };
  if (!(s.vehicle_thrust_min_mps2 < s.vehicle_thrust_max_mps2))
    throw InputError("sim.vehicle_thrust_max_mps2: " + num(s.vehicle_thrust_max_mps2) +
                     " must exceed vehicle_thrust_min_mps2 " + num(s.vehicle_thrust_min_mps2));
  if (!(s.gravity_mps2 >= s.vehicle_thrust_min_mps2 && s.gravity_mps2 <= s.vehicle_thrust_max_mps2))
    throw InputError(
        "sim.gravity_mps2: must lie within [vehicle_thrust_min_mps2, "
        "vehicle_thrust_max_mps2] = [" +
        gText(s.vehicle_thrust_min_mps2) + ", " + gText(s.vehicle_thrust_max_mps2) +
        "] m/s^2 (else the vehicle cannot hover), got " + num(s.gravity_mps2));
}

}  // namespace rmpbench
