#pragma once
/// The planner interface every planner implements (rmp-ray, esdf, chomp, ompl), the optional
/// batch capability (many trials at once on a device), and the registry that maps a type name to
/// its declared parameters and factories. A new planner is one folder with a registration
/// function plus one line in registry.cpp; the runner knows no planner type.
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "rmpbench/core/params.h"
#include "rmpbench/sim/trial.h"

namespace rmpbench {

/// Where trials run.
enum class Device { Cpu, Gpu };

/// Plans one trial. An instance is used by one thread at a time and may keep scratch buffers.
///
/// Contract of the context (docs/method.md §5): world, map and checker are never null (the runner
/// always provides them). A planner may use the checker inside its loop (a reactive planner stops
/// at a collision) but never re-judges its final path: the runner judges every returned path once
/// (collision along it, reaching the goal, starting at the start).
class Planner {
 public:
  Planner() = default;
  virtual ~Planner() = default;
  Planner(const Planner&) = delete;  // NOTE: planners own scratch buffers and device handles.
  Planner& operator=(const Planner&) = delete;
  /// Produces a path from ctx.start_m to ctx.goal_m and the planner's own verdict.
  virtual PlanResult plan(const PlanningContext& ctx) = 0;
};

/// Plans many trials at once on a device (e.g. rmp-ray as GPU trial batches).
class BatchPlanner {
 public:
  virtual ~BatchPlanner() = default;
  /// Plans every context (all valid during the call); results in the same order.
  virtual std::vector<PlanResult> planBatch(const std::vector<const PlanningContext*>& ctxs) = 0;
};

/// A planner type: its name, what it is, its parameters and factories from validated values.
struct PlannerType {
  std::string type;  ///< e.g. "rmp-ray"
  std::string doc;
  ParamSchema schema;
  std::function<std::unique_ptr<Planner>(const ParamValues&)> make;
  /// Optional. Null, or returns nullptr, when the type cannot batch on that device.
  std::function<std::unique_ptr<BatchPlanner>(const ParamValues&, Device)> make_batch;
  /// Its steps are simulated time steps of dt_s (a reactive planner flying the robot), so a
  /// trial's `sim_time_s` is steps × dt_s; false for planners whose steps are iterations or
  /// vertices (CHOMP, OMPL): `sim_time_s` is null (docs/formats.md, trials.jsonl).
  bool simulated_time = true;
  /// Optional: the rules across the type's parameters (lidar: min_range_m < max_range_m), the
  /// first broken one or nothing; checked as an experiment or the command line is read.
  std::function<std::optional<ParamConflict>(const ParamValues&)> check;
};

/// Planner types by name. The built-in set is explicit (registry.cpp), one line per planner;
/// tests build their own registry from it and add toy planners.
class PlannerRegistry {
 public:
  /// The process-wide registry of the built-in planners (the default everywhere).
  static const PlannerRegistry& instance();
  /// A fresh registry holding the built-in planners (tests add their own types to it).
  static PlannerRegistry builtins();
  /// Adds a type; its name must be new.
  void add(PlannerType type);
  /// The type, or InputError listing the known types.
  const PlannerType& get(const std::string& type) const;
  /// Every registered type, in registration order.
  const std::vector<PlannerType>& types() const { return types_; }

 private:
  std::vector<PlannerType> types_;
};

}  // namespace rmpbench
