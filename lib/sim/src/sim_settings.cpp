#include "rmpbench/sim/sim_settings.h"

#include "rmpbench/core/param_archive.h"

namespace rmpbench {

void declareSimParams(ParamSchema& s) { declareParams(s, SimSettings{}); }

SimSettings simSettingsFrom(const ParamValues& v) { return paramsFrom<SimSettings>(v); }

}  // namespace rmpbench
