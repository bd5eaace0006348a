#include "rmpbench/sim/trial.h"

#include "rmpbench/worlds/world.h"

namespace rmpbench {

PlanningContext makePlanningContext(const World& world, const VoxelMap& map,
                                    const CollisionChecker& checker, const SimSettings& sim,
                                    uint64_t seed) {
  PlanningContext ctx;
  ctx.world = &world;
  ctx.map = &map;
  ctx.checker = &checker;
  ctx.start_m = world.start_m;
  ctx.goal_m = world.goal_m;
  ctx.seed = seed;
  ctx.sim = sim;
  return ctx;
}

const char* outcomeName(Outcome o) {
  switch (o) {
    case Outcome::Success:
      return "success";
    case Outcome::Collision:
      return "collision";
    case Outcome::Stuck:
      return "stuck";
    case Outcome::Timeout:
      return "timeout";
    case Outcome::NoSolution:
      return "no_solution";
    case Outcome::Error:
      return "error";
  }
  return "unknown";
}

}  // namespace rmpbench
