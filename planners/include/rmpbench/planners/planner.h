#pragma once
/// The planner interface every planner implements (rmp-ray, esdf, chomp, ompl, lidar), and the
/// registry that maps a type name to its declared parameters and factory.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "rmpbench/core/params.h"
#include "rmpbench/sim/trial.h"

namespace rmpbench {

/// Plans one trial. An instance is used by one thread at a time and may keep scratch buffers.
class Planner {
 public:
  Planner() = default;
  virtual ~Planner() = default;
  Planner(const Planner&) = delete;  // NOTE: planners own scratch buffers and device handles.
  Planner& operator=(const Planner&) = delete;
  /// Produces a path from ctx.start_m to ctx.goal_m and the planner's verdict.
  virtual PlanResult plan(const PlanningContext& ctx) = 0;
};

/// A planner type: its name, what it is, its parameters and a factory from validated values.
struct PlannerType {
  std::string type;  ///< e.g. "rmp-ray"
  std::string doc;
  ParamSchema schema;
  std::function<std::unique_ptr<Planner>(const ParamValues&)> make;
};

/// All planner types of this build. Registration is explicit (registry.cpp), one line each.
class PlannerRegistry {
 public:
  static const PlannerRegistry& instance();
  void add(PlannerType type);
  /// The type, or InputError listing the known types.
  const PlannerType& get(const std::string& type) const;
  const std::vector<PlannerType>& types() const { return types_; }

 private:
  std::vector<PlannerType> types_;
};

/// Registration functions of the built-in planners (one per planner folder).
void registerRmpRayPlanner(PlannerRegistry& registry);
void registerEsdfPlanner(PlannerRegistry& registry);
void registerChompPlanner(PlannerRegistry& registry);
void registerOmplPlanner(PlannerRegistry& registry);

}  // namespace rmpbench
