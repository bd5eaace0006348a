// rmpbench world: generate a random world file (docs/method.md §2).
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>

#include "cli_checks.h"
#include "commands.h"
#include "rmpbench/core/counted.h"
#include "rmpbench/core/error.h"
#include "rmpbench/core/system.h"
#include "rmpbench/worlds/generator.h"
#include "rmpbench/worlds/world_io.h"

namespace rmpbench::cli {

namespace {

/// generateWorld, its errors in the options' names: the generator speaks of its fields
/// ("generator: keepout_m: cannot place 5 obstacles: ... (keepout_m must be < 10.2 m)"), the user
/// typed options ("--keepout: cannot place ... (--keepout must be < 10.2 m)"); a field with no
/// option of its own reads "world: FIELD: ...". Only the fields with an underscore are renamed
/// (no English word has one); the generator's check stays the one check.
World generatedNamingOptions(const GeneratorConfig& config, GeneratorStats* stats) {
  static const std::pair<const char*, const char*> kOptionOf[] = {
      {"keepout_m", "--keepout"},
      {"p_sphere", "--p-sphere"},
      {"p_csg", "--p-csg"},
      {"moving_fraction", "--moving-fraction"},
      {"moving_motion", "--moving-motion"},
      {"moving_speed_min_mps", "--moving-speed-min"},
      {"moving_speed_max_mps", "--moving-speed-max"},
      {"moving_range_m", "--moving-range"}};
  try {
    return generateWorld(config, stats);
  } catch (const GeneratorError& e) {
    std::string m = "world: " + e.field() + ": " + e.detail();
    for (const auto& [field, option] : kOptionOf)
      if (e.field() == field) m = std::string(option) + ": " + e.detail();
    for (const auto& [field, option] : kOptionOf)
      for (size_t i; (i = m.find(field)) != std::string::npos;)
        m.replace(i, std::strlen(field), option);
    throw UsageError(m);
  }
}

}  // namespace

void addWorldCommand(CLI::App& sub, Action& action) {
  struct Options {
    GeneratorConfig config;
    bool no_walls = false;
    std::string output;
  };
  auto opt = std::make_shared<Options>();
  GeneratorConfig& c = opt->config;
  sub.add_option("--obstacles,-n", c.obstacles, "number of obstacles (accepted draws)")
      ->check(integerIn(0, 1000000))
      ->capture_default_str();
  sub.add_option("--seed,-s", c.seed, "random seed (the world is a pure function of it)")
      ->check(seedValue())
      ->capture_default_str();
  sub.add_option("--generator,-g", c.kind, "generator: reference (paper protocol) or csg")
      ->check(CLI::IsMember({"reference", "csg"}))
      ->capture_default_str();
  sub.add_option("--keepout", c.keepout_m,
                 "reject obstacles whose surface is closer than this to start/goal [m]")
      ->check(numberIn(0.0, 1e6, "m"))
      ->capture_default_str();
  sub.add_option("--p-sphere", c.p_sphere, "probability an obstacle is a sphere")
      ->check(numberIn(0.0, 1.0))
      ->capture_default_str();
  sub.add_option("--p-csg", c.p_csg, "csg generator: probability an obstacle is a CSG node")
      ->check(numberIn(0.0, 1.0))
      ->capture_default_str();
  sub.add_option("--moving-fraction", c.moving_fraction,
                 "fraction of the primitive obstacles that move (docs/method.md 2.8)")
      ->check(numberIn(0.0, 1.0))
      ->capture_default_str();
  sub.add_option("--moving-motion", c.moving_motion, "motion of moving obstacles")
      ->check(CLI::IsMember({"back-and-forth", "linear"}))
      ->capture_default_str();
  CLI::Option* speed_min = sub.add_option("--moving-speed-min", c.moving_speed_min_mps,
                                          "lowest speed [m/s], <= --moving-speed-max")
                               ->check(numberIn(aboveUpTo(0, 1e6), "m/s"))
                               ->capture_default_str();
  CLI::Option* speed_max =
      sub.add_option("--moving-speed-max", c.moving_speed_max_mps, "highest speed [m/s]")
          ->check(numberIn(aboveUpTo(0, 1e6), "m/s"))
          ->capture_default_str();
  sub.add_option("--moving-range", c.moving_range_m, "back-and-forth track length [m]")
      ->check(numberIn(aboveUpTo(0, 1e6), "m"))
      ->capture_default_str();
  sub.add_flag("--no-walls", opt->no_walls, "no floor, ceiling or walls");
  distinctOutputFiles(sub, {sub.add_option("--output,-o", opt->output, "world file to write (JSON)")
                                ->required()
                                ->check(outputFile())});
  action = [opt, speed_min, speed_max]() -> int {
    GeneratorConfig config = opt->config;
    // The generator checks this too, in its own field names (moving_speed_max_mps): the options
    // are named here, the one given first (once "generator: moving_speed_max_mps: must be >=
    // moving_speed_min_mps" for --moving-speed-min 2 --moving-speed-max 1).
    if (config.moving_speed_min_mps > config.moving_speed_max_mps) {
      const bool max_given = speed_max->count() > 0;
      auto typed = [](const CLI::Option* o, double x) {  // as typed, or the default
        return o->count() > 0 ? o->as<std::string>() : check_detail::fmt(x);
      };
      const std::string lo = typed(speed_min, config.moving_speed_min_mps),
                        hi = typed(speed_max, config.moving_speed_max_mps);
      throw UsageError(max_given
                           ? "--moving-speed-max: " + hi + " m/s is below --moving-speed-min " +
                                 lo + " m/s" + (speed_min->count() > 0 ? "" : " (its default)")
                           : "--moving-speed-min: " + lo + " m/s is above --moving-speed-max " +
                                 hi + " m/s (its default)");
    }
    if (opt->no_walls) config.wall_thickness_m = 0.0;
    GeneratorStats stats;
    const double t0 = monotonicSeconds();
    const World world = generatedNamingOptions(config, &stats);
    const double gen_ms = 1e3 * (monotonicSeconds() - t0);
    saveWorld(opt->output, world);
    std::printf(
        "wrote %s: %s world, seed %llu, %s (%s, %s, %s), %s, %d moving, %s, walls %s, "
        "generated in %.2f ms\n",
        opt->output.c_str(), config.kind.c_str(), static_cast<unsigned long long>(config.seed),
        counted(config.obstacles, "obstacle").c_str(), counted(stats.spheres, "sphere").c_str(),
        counted(stats.boxes, "box", "boxes").c_str(), counted(stats.csg_nodes, "csg node").c_str(),
        counted(world.geometry.primitiveCount(), "primitive").c_str(), stats.moving,
        counted(stats.rejected, "rejected draw").c_str(), world.hasWalls() ? "on" : "off", gen_ms);
    return 0;
  };
}

}  // namespace rmpbench::cli
