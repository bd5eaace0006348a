#include "chomp/chomp_gpu.h"
#include "chomp/chomp_planner.h"
#include "rmpbench/planners/planner.h"

namespace rmpbench {

void registerChompPlanner(PlannerRegistry& registry) {
  PlannerType type;
  type.type = "chomp";
  type.doc =
      "CHOMP (Zucker et al. 2013): covariant functional-gradient optimization of n waypoints on "
      "the voxel map's trilinear ESDF; success iff the final path is collision-free";
  chomp::declareChompParams(type.schema);
  type.make = [](const ParamValues& values) -> std::unique_ptr<Planner> {
    return std::make_unique<chomp::ChompPlanner>(chomp::chompOptionsFrom(values));
  };
  type.make_batch = chompBatchFactory();  // GPU trial batches (docs/method.md §6.5)
  type.simulated_time = false;            // steps are optimizer iterations
  registry.add(std::move(type));
}

}  // namespace rmpbench
