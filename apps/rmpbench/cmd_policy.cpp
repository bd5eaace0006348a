// rmpbench policy WORLD.json --voxel-size V --rays N --position X Y Z --velocity VX VY VZ:
// one evaluation of the ray policy (obstacle part, attractor, combined).
#include <cmath>
#include <cstdio>
#include <memory>

#include "cli_checks.h"
#include "commands.h"
#include "grid_warning.h"
#include "rmpbench/core/error.h"
#include "rmpbench/core/text.h"
#include "rmpbench/map/voxel_map.h"
#include "rmpbench/policy/presets.h"
#include "rmpbench/policy/ray_policy.h"
#include "rmpbench/worlds/world_io.h"

namespace rmpbench::cli {

namespace {
struct PolicyArgs {
  std::string world;
  double voxel_m = 0.2;
  int rays = 1024;
  std::vector<double> position, velocity = {0, 0, 0};
  std::string preset = "paper";
  std::vector<std::string> overrides;
  bool json = false;
};

/// Why an occupied position (within the bounds) is occupied, for the warning: inside a wall, on
/// the bounds' surface of a world without walls (it counts as occupied: docs/method.md §2.1), or
/// inside an obstacle (once "inside an obstacle" for (0, 0, 0) of a world without walls).
std::string occupiedBecause(const World& world, const Eigen::Vector3d& p) {
  static const char* const kAxis[] = {"x", "y", "z"};
  for (int i = 0; i < 3; ++i) {
    const double lo = world.bounds.min[i], hi = world.bounds.max[i];
    const double w = world.wall_thickness_m;
    const std::string at = std::string(kAxis[i]) + " = " + gText(p[i]) + " m";
    if (world.hasWalls() && (p[i] <= lo + w || p[i] >= hi - w))
      return "is inside a wall (" + at + "; the walls are " + gText(w) + " m thick inside " +
             "the bounds " + gText(lo) + " to " + gText(hi) + " m)";
    if (p[i] <= lo || p[i] >= hi)
      return "is on the arena's boundary (" + at + "), which counts as occupied (a world " +
             "without walls is closed at its bounds)";
  }
  return "is inside an obstacle";
}

nlohmann::json rmpJson(const double f[3], const double A[6]) {
  return {{"f", {f[0], f[1], f[2]}},
          {"A", {{A[0], A[1], A[2]}, {A[1], A[3], A[4]}, {A[2], A[4], A[5]}}}};
}
}  // namespace

void addPolicyCommand(CLI::App& sub, Action& action) {
  auto a = std::make_shared<PolicyArgs>();
  sub.add_option("world", a->world, "world JSON file")->required();
  sub.add_option("--voxel-size", a->voxel_m, "voxel size (m; default 0.2)")
      ->check(positiveNumber("m"));
  sub.add_option("--rays", a->rays, "number of Halton rays (default 1024)")
      ->check(integerIn(1, 1 << 24));
  sub.add_option("--position", a->position, "robot position X Y Z (m)")
      ->expected(3)
      ->required()
      ->check(finiteNumber());
  sub.add_option("--velocity", a->velocity, "robot velocity VX VY VZ (m/s; default 0 0 0)")
      ->expected(3)
      ->check(numberIn(-1e3, 1e3, "m/s"));  // our bound, far above any MAV (float policy)
  sub.add_option("--preset", a->preset,
                 "parameter preset (default paper; rmpbench planners lists them)");
  sub.add_option("--set", a->overrides, "override a policy field: name=value (repeatable)");
  sub.add_flag("--json", a->json, "print JSON");
  action = [a]() {
    const World world = loadWorld(a->world);
    const Eigen::Vector3d pos(a->position[0], a->position[1], a->position[2]);
    if (!world.bounds.contains(pos)) {
      const auto v = [](const Eigen::Vector3d& q) {
        char buf[96];
        std::snprintf(buf, sizeof buf, "(%g, %g, %g)", q.x(), q.y(), q.z());
        return std::string(buf);
      };
      throw UsageError("--position: " + v(pos) + " is outside the arena of " + a->world +
                       " (bounds " + v(world.bounds.min) + " to " + v(world.bounds.max) + ")");
    }
    warnCoarseGrid(world, a->voxel_m);  // a map no run would plan on
    MapOptions mo;
    mo.voxel_size_m = a->voxel_m;
    const VoxelMap map = buildMap(world, mo);
    ParamSchema schema;
    declarePolicyParams(schema);
    declareRaycastParams(schema);
    const nlohmann::json empty = nlohmann::json::object();
    const ParamValues preset = overrideFromOption(schema, schema.parse(JsonIn(empty, "policy")),
                                                  "preset", a->preset, "--preset");
    const ParamValues values = overrideNamingOption(schema, preset, a->overrides, "--set");
    const PolicyParams p = policyParamsFrom(values);
    const RayPolicyCpu rays(a->rays, p, raycastParamsFrom(values, p, a->voxel_m));
    const Vec3f x{static_cast<float>(a->position[0]), static_cast<float>(a->position[1]),
                  static_cast<float>(a->position[2])};
    const Vec3f v{static_cast<float>(a->velocity[0]), static_cast<float>(a->velocity[1]),
                  static_cast<float>(a->velocity[2])};
    if (world.isOccupied(pos))
      std::fprintf(stderr, "rmpbench: warning: the position %s\n",
                   occupiedBecause(world, pos).c_str());
    const RayPolicyEval e = rays.evaluate(map.esdfView(), x, v);
    double f_obs[3];
    combine(e.obstacles, p.zero_threshold, f_obs);
    const Vec3f g{static_cast<float>(world.goal_m.x()), static_cast<float>(world.goal_m.y()),
                  static_cast<float>(world.goal_m.z())};
    const Vec3f fa = attractorForce(p, x, g, v);
    const double f_att[3] = {fa.x, fa.y, fa.z}, A_att[6] = {1, 0, 0, 1, 0, 1};
    double f_c[3];
    combineWithAttractor(e.obstacles, fa, p.zero_threshold, f_c);
    const bool zero = isZeroMetric(e.obstacles, p.zero_threshold);
    double A_c[6];
    for (int i = 0; i < 6; ++i) A_c[i] = (zero ? 0.0 : e.obstacles.A[i]) + A_att[i];
    const nlohmann::json out = {{"obstacle", rmpJson(f_obs, e.obstacles.A)},
                                {"attractor", rmpJson(f_att, A_att)},
                                {"combined", rmpJson(f_c, A_c)},
                                {"rays_hit", e.rays_hit},
                                {"rays", a->rays},
                                {"goal", {world.goal_m.x(), world.goal_m.y(), world.goal_m.z()}}};
    if (a->json) {
      std::printf("%s\n", out.dump().c_str());
    } else {
      std::printf("rays hit %d / %d\n", e.rays_hit, a->rays);
      std::printf("obstacle  f = [% .6g % .6g % .6g] m/s^2\n", f_obs[0], f_obs[1], f_obs[2]);
      std::printf("attractor f = [% .6g % .6g % .6g] m/s^2\n", f_att[0], f_att[1], f_att[2]);
      std::printf("combined  f = [% .6g % .6g % .6g] m/s^2 (the commanded acceleration)\n", f_c[0],
                  f_c[1], f_c[2]);
      std::printf("obstacle  A = %s (metric, dimensionless)\n",
                  out["obstacle"]["A"].dump().c_str());
    }
    return 0;
  };
}

}  // namespace rmpbench::cli
