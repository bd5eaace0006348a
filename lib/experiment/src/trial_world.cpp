#include "rmpbench/experiment/trial_world.h"

#include "rmpbench/experiment/experiment.h"
#include "rmpbench/sim/metrics.h"

namespace rmpbench {

PlanningContext TrialWorld::context(const SimSettings& sim, uint64_t seed) const {
  return makePlanningContext(world, map, *checker, sim, seed);
}

std::unique_ptr<TrialWorld> buildTrialWorld(World world, const MapOptions& map,
                                            const std::string& checker) {
  auto tw = std::make_unique<TrialWorld>();
  tw->world = std::move(world);
  MapOptions mo = map;
  mo.threads = 1;
  // Map planners in a dynamic world see the map of the world at t = 0 (docs/method.md §2.8).
  if (tw->world.isDynamic())
    tw->map = buildMap(tw->world.atTime(0.0), mo);
  else
    tw->map = buildMap(tw->world, mo);
  tw->checker = makeCollisionChecker(tw->world, checker);
  return tw;
}

std::unique_ptr<TrialWorld> buildTrialWorld(World world, const ExperimentConfig& config) {
  return buildTrialWorld(std::move(world), config.map, config.checker);
}

Outcome judgeTrial(const TrialWorld& tw, const SimSettings& sim, const PlanResult& r) {
  const auto& path = r.path_m;
  // State i at time i·dt (docs/method.md §5.3); a static world gives the untimed answer.
  if (firstCollidingSegment(*tw.checker, path, sim.robot_radius_m, sim.dt_s) >= 0)
    return Outcome::Collision;
  const bool reached = !path.empty() &&
                       (path.back() - tw.world.goal_m).norm() <= sim.goal_tolerance_m + 1e-9 &&
                       (path.front() - tw.world.start_m).norm() <= 1e-9;
  if (r.outcome == Outcome::Success && !reached) return Outcome::NoSolution;
  return r.outcome;
}

}  // namespace rmpbench
