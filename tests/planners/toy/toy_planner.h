#pragma once
/// "toy": a planner for runner tests that claims Success whatever it returns, so the runner's one
/// verdict is what a test sees. Modes: straight (start→goal line), short (stops halfway),
/// empty (no path), throw (throws std::runtime_error). Registered by a test with one line.
#include "rmpbench/planners/planner.h"

namespace rmpbench::test_support {

/// Adds the "toy" planner type to `registry`.
void registerToyPlanner(PlannerRegistry& registry);

/// The built-in planners plus "toy".
inline PlannerRegistry registryWithToy() {
  PlannerRegistry r = PlannerRegistry::builtins();
  registerToyPlanner(r);
  return r;
}

}  // namespace rmpbench::test_support
