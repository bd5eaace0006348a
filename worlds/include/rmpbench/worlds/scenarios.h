#pragma once
/// Built-in LiDAR scenarios (docs/method.md §7.5): hand-built worlds named on the command line
/// (`rmpbench lidar --scenario NAME`) and in experiment files (`"worlds": {"scenarios": [...]}`).
#include <string>
#include <vector>

#include "rmpbench/worlds/world.h"

namespace rmpbench {

struct Scenario {
  std::string name;
  std::string doc;
  World world;
  /// 0: fly from start to goal. > 0: hold the position `goal` for this long (start = goal) while
  /// obstacles move through it; success (`held`) = no collision for the whole time and back within
  /// 0.1 m of the held point at the end (docs/method.md §7.5).
  double hold_s = 0;
};

/// The scenario of that name; InputError ("scenario: unknown ... (known: ...)") otherwise.
Scenario builtinScenario(const std::string& name);
/// Every built-in scenario name, in a fixed order.
std::vector<std::string> builtinScenarioNames();

}  // namespace rmpbench
