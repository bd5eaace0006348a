#include "rmpbench/core/error.h"
#include "rmpbench/planners/planner.h"

namespace rmpbench {

PlannerRegistry PlannerRegistry::builtins() {
  PlannerRegistry r;
  registerRmpRayPlanner(r);
  registerEsdfPlanner(r);
  registerChompPlanner(r);
  registerOmplPlanner(r);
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
