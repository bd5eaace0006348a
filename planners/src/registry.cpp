#include "rmpbench/core/error.h"
#include "rmpbench/planners/planner.h"

// The built-in planners: one entry per planner folder, whose register<Name>Planner(registry)
// adds its type. A new planner is its folder plus one entry here; nothing else names it.
#define RMPB_BUILTIN_PLANNERS(X) X(RmpRay) X(Esdf) X(Chomp) X(Ompl) X(Lidar)

namespace rmpbench {

#define RMPB_DECLARE_REGISTER(Name) void register##Name##Planner(PlannerRegistry& registry);
RMPB_BUILTIN_PLANNERS(RMPB_DECLARE_REGISTER)
#undef RMPB_DECLARE_REGISTER

PlannerRegistry PlannerRegistry::builtins() {
  PlannerRegistry r;
#define RMPB_CALL_REGISTER(Name) register##Name##Planner(r);
  RMPB_BUILTIN_PLANNERS(RMPB_CALL_REGISTER)
#undef RMPB_CALL_REGISTER
  return r;
}

const PlannerRegistry& PlannerRegistry::instance() {
  static const PlannerRegistry registry = builtins();
  return registry;
}

void PlannerRegistry::add(PlannerType type) {
  for (const auto& t : types_) RMPB_CHECK(t.type != type.type);
  RMPB_CHECK(static_cast<bool>(type.make));
  types_.push_back(std::move(type));
}

const PlannerType& PlannerRegistry::get(const std::string& type) const {
  for (const auto& t : types_)
    if (t.type == type) return t;
  std::string known;
  for (const auto& t : types_) known += (known.empty() ? "" : ", ") + t.type;
  throw InputError("unknown planner type '" + type + "' (known: " + known + ")");
}

}  // namespace rmpbench
