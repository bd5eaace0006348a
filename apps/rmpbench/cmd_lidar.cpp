// rmpbench lidar --scenario NAME [--sensor S] [--seed N] [--json] [--trajectory-out F]: one
// closed-loop trial of the LiDAR planner in a built-in scenario (docs/method.md §7.5).
#include <cmath>
#include <cstdio>
#include <memory>
#include <sstream>

#include "commands.h"
#include "rmpbench/core/atomic_file.h"
#include "rmpbench/core/error.h"
#include "rmpbench/map/voxel_map.h"
#include "rmpbench/planners/planner.h"
#include "rmpbench/sim/collision.h"
#include "rmpbench/sim/metrics.h"
#include "rmpbench/worlds/scenarios.h"
#include "rmpbench/worlds/world_io.h"

namespace rmpbench::cli {

namespace {
struct LidarArgs {
  std::string scenario, world_file, sensor = "os1-64", preset = "lidar-paper";
  std::vector<std::string> overrides;
  uint64_t seed = 0;
  double dt_s = 0.01, max_time_s = 60, robot_radius_m = 0;
  bool json = false;
  std::string trajectory_out, world_out;
};
}  // namespace

void addLidarCommand(CLI::App& sub, Action& action) {
  auto a = std::make_shared<LidarArgs>();
  sub.add_option("--scenario", a->scenario,
                 "built-in scenario: garage | office | moving-obstacle | crossing");
  sub.add_option("--world", a->world_file, "a world file instead of a scenario");
  sub.add_option("--sensor", a->sensor, "LiDAR model: os1-64 | os0-128 | generic");
  sub.add_option("--preset", a->preset, "policy preset (default lidar-paper)");
  sub.add_option("--set", a->overrides,
                 "override a planner field (policy, sensor): name=value (repeatable)");
  sub.add_option("--seed", a->seed, "noise seed");
  sub.add_option("--dt", a->dt_s, "control period (s); 0.01 = 100 Hz")
      ->check(CLI::Range(1e-5, 10.0));
  sub.add_option("--max-time", a->max_time_s, "time budget (s)")->check(CLI::Range(1e-3, 1e5));
  sub.add_option("--robot-radius", a->robot_radius_m, "robot sphere radius (m)")
      ->check(CLI::Range(0.0, 10.0));
  sub.add_flag("--json", a->json, "print JSON");
  sub.add_option("--trajectory-out", a->trajectory_out, "write the path as CSV (t_s,x,y,z)");
  sub.add_option("--world-out", a->world_out, "write the scenario's world file and exit");
  action = [a]() {
    if (a->scenario.empty() == a->world_file.empty())
      throw InputError("--scenario: give exactly one of --scenario and --world");
    Scenario sc;
    if (!a->scenario.empty()) {
      sc = builtinScenario(a->scenario);
    } else {
      sc.name = a->world_file;
      sc.world = loadWorld(a->world_file);
    }
    if (!a->world_out.empty()) {
      saveWorld(a->world_out, sc.world);
      return 0;
    }
    const World& world = sc.world;
    const PlannerType& type = PlannerRegistry::instance().get("lidar");
    const nlohmann::json base = {{"sensor", a->sensor}, {"preset", a->preset}};
    const ParamValues values =
        type.schema.override(type.schema.parse(JsonIn(base, "lidar")), a->overrides);
    SimSettings sim;
    sim.dt_s = a->dt_s;
    sim.max_steps = static_cast<int>(std::ceil(a->max_time_s / a->dt_s));
    sim.robot_radius_m = a->robot_radius_m;
    sim.stuck_window_steps = static_cast<int>(std::ceil(5.0 / a->dt_s));  // 5 s
    if (sc.hold_s > 0) {  // hold the position: never "arrive", never "stuck"
      sim.max_steps = static_cast<int>(std::ceil(sc.hold_s / a->dt_s));
      sim.goal_tolerance_m = -1;  // the goal test of the loop never passes
      sim.stuck_window_steps = sim.max_steps + 1;
    }
    MapOptions mo;  // the planner reads no map; the trial contract still carries one
    mo.voxel_size_m = 0.5;
    mo.build_tsdf = false;
    mo.threads = 1;
    const VoxelMap map = buildMap(world, mo);
    const auto checker = makeCollisionChecker(world, "analytic");
    const PlanningContext ctx = makePlanningContext(world, map, *checker, sim, a->seed);
    const auto planner = type.make(values);
    PlanResult r = planner->plan(ctx);
    const int first_hit = firstCollidingSegment(*checker, r.path_m, sim.robot_radius_m, sim.dt_s);
    const double final_goal_m = (r.path_m.back() - world.goal_m).norm();
    const bool reached = sc.hold_s > 0 ? first_hit < 0 && final_goal_m <= 0.1
                                       : first_hit < 0 && final_goal_m <= sim.goal_tolerance_m;
    const nlohmann::json out = {{"scenario", sc.name},
                                {"sensor", a->sensor},
                                {"preset", a->preset},
                                {"seed", a->seed},
                                {"beams", r.stats["beams"]},
                                {"outcome", outcomeName(r.outcome)},
                                {"reached_goal", reached},
                                {"collisions", first_hit < 0 ? 0 : 1},
                                {"min_clearance_m", minClearance(world, r.path_m, sim.dt_s)},
                                {"final_goal_distance_m", final_goal_m},
                                {"steps", r.steps},
                                {"duration_s", r.steps * sim.dt_s},
                                {"path_length_m", pathLength(r.path_m)},
                                {"planning_time_s", r.planning_time_s},
                                {"policy_eval_s", r.stats["policy_eval_s"]},
                                {"scans", r.stats["scans"]},
                                {"timers", r.stats["timers"]}};
    if (!a->trajectory_out.empty()) {
      std::ostringstream csv;
      csv.precision(17);
      csv << "t_s,x_m,y_m,z_m\n";
      for (size_t i = 0; i < r.path_m.size(); ++i)
        csv << static_cast<double>(i) * sim.dt_s << ',' << r.path_m[i].x() << ',' << r.path_m[i].y()
            << ',' << r.path_m[i].z() << '\n';
      writeFileAtomic(a->trajectory_out, csv.str());
    }
    if (a->json) {
      std::printf("%s\n", out.dump().c_str());
    } else {
      std::printf("%s, %s (%d beams): %s after %d steps (%.2f s), min clearance %.3f m\n",
                  sc.name.c_str(), a->sensor.c_str(), out["beams"].get<int>(),
                  outcomeName(r.outcome), r.steps, r.steps * sim.dt_s,
                  out["min_clearance_m"].get<double>());
      std::printf("scans %d, policy evaluation median %.1f us, p90 %.1f us\n",
                  out["scans"].get<int>(), 1e6 * out["policy_eval_s"]["median"].get<double>(),
                  1e6 * out["policy_eval_s"]["p90"].get<double>());
    }
    return 0;
  };
}

}  // namespace rmpbench::cli
