// rmpbench map: voxelize a world into occupancy / signed ESDF / TSDF (docs/method.md §3), report
// statistics and timings, optionally export the grids as .npy.
#include <algorithm>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_checks.h"
#include "commands.h"
#include "grid_warning.h"
#include "rmpbench/core/counted.h"
#include "rmpbench/core/error.h"
#include "rmpbench/core/system.h"
#include "rmpbench/experiment/experiment.h"
#include "rmpbench/map/voxel_map.h"
#include "rmpbench/worlds/world_io.h"

namespace rmpbench::cli {

void addMapCommand(CLI::App& sub, Action& action) {
  struct Options {
    std::string world;
    MapOptions map;
    std::string esdf_npy, tsdf_npy, occupancy_npy;
    bool json = false;
  };
  auto opt = std::make_shared<Options>();
  CLI::Option* world = sub.add_option("world", opt->world, "world file (JSON)")->required();
  sub.add_option("--voxel-size", opt->map.voxel_size_m, "voxel edge length [m]")
      ->check(positiveNumber("m"))
      ->required();
  sub.add_option("--robot-radius", opt->map.robot_radius_m,
                 "inflate obstacles by this radius before the EDT [m]")
      ->check(numberIn(0.0, 1e6, "m"))
      ->capture_default_str();
  sub.add_option("--tsdf-truncation", opt->map.tsdf_truncation_vox, "TSDF truncation [voxels]")
      ->check(positiveNumber("voxels"))
      ->capture_default_str();
  sub.add_option("--threads", opt->map.threads, "worker threads (0 = all hardware threads)")
      ->check(integerIn(0, 4096))
      ->capture_default_str();
  // Three outputs of one run: each its own file (once the last written silently won), and none
  // the world read.
  distinctOutputFiles(
      sub,
      {sub.add_option("--esdf-npy", opt->esdf_npy, "write the signed ESDF (float32, metres) here")
           ->check(outputFile()),
       sub.add_option("--tsdf-npy", opt->tsdf_npy, "write the TSDF (float32, metres) here")
           ->check(outputFile()),
       sub.add_option("--occupancy-npy", opt->occupancy_npy, "write the occupancy (uint8) here")
           ->check(outputFile())},
      {world});
  sub.add_flag("--json", opt->json, "print one JSON line instead of the text report");
  action = [opt]() -> int {
    const World world = loadWorld(opt->world);
    warnCoarseGrid(world, opt->map.voxel_size_m);  // a map no run would plan on
    MapOptions mo = opt->map;
    mo.build_tsdf = !opt->tsdf_npy.empty();
    MapTimings t;
    const VoxelMap map = buildMap(world, mo, &t);
    const GridSpec& g = map.grid;
    const auto [lo, hi] = std::minmax_element(map.esdf_m.begin(), map.esdf_m.end());
    const double frac_all = map.occupiedFraction();
    const double frac_interior = map.occupiedFraction(world.interior());
    const double voxels = static_cast<double>(g.count());
    if (!opt->esdf_npy.empty()) writeNpy(opt->esdf_npy, g, map.esdf_m);
    if (!opt->tsdf_npy.empty()) writeNpy(opt->tsdf_npy, g, map.tsdf_m);
    if (!opt->occupancy_npy.empty()) writeNpy(opt->occupancy_npy, g, map.occupied);
    const int threads = mo.threads > 0 ? mo.threads : static_cast<int>(hardwareThreads());
    if (opt->json) {
      nlohmann::json j = {{"world", opt->world},
                          {"voxel_size_m", g.voxel_size_m},
                          {"robot_radius_m", mo.robot_radius_m},
                          {"grid", {g.nx, g.ny, g.nz}},
                          {"voxels", g.count()},
                          {"occupied_fraction", frac_all},
                          {"occupied_fraction_interior", frac_interior},
                          {"esdf_min_m", *lo},
                          {"esdf_max_m", *hi},
                          {"threads", threads},
                          {"occupancy_s", t.occupancy_s},
                          {"esdf_s", t.esdf_s},
                          {"total_s", t.total_s},
                          {"occupancy_ns_per_voxel", 1e9 * t.occupancy_s / voxels},
                          {"edt_ns_per_voxel", 1e9 * t.esdf_s / voxels}};
      // Only a TSDF that was built has a time (once "tsdf_s": 0.0 without one, read as measured).
      if (mo.build_tsdf) j["tsdf_s"] = t.tsdf_s;
      std::printf("%s\n", j.dump().c_str());
      return 0;
    }
    std::printf("map of %s: %d x %d x %d = %s at %g m, %s\n", opt->world.c_str(), g.nx, g.ny, g.nz,
                counted(g.count(), "voxel").c_str(), g.voxel_size_m,
                counted(threads, "thread").c_str());
    std::printf("occupied: %.2f %% of all voxels, %.2f %% of the interior (walls excluded)\n",
                100.0 * frac_all, 100.0 * frac_interior);
    std::printf("esdf: min %.4f m, max %.4f m\n", *lo, *hi);
    char tsdf[64] = "TSDF not built (--tsdf-npy builds it)";
    if (mo.build_tsdf) std::snprintf(tsdf, sizeof tsdf, "TSDF %.2f ms", 1e3 * t.tsdf_s);
    std::printf(
        "timings: occupancy %.2f ms (%.1f ns/voxel), EDT %.2f ms (%.1f ns/voxel), %s, total %.2f "
        "ms\n",
        1e3 * t.occupancy_s, 1e9 * t.occupancy_s / voxels, 1e3 * t.esdf_s, 1e9 * t.esdf_s / voxels,
        tsdf, 1e3 * t.total_s);
    for (const std::string* f : {&opt->esdf_npy, &opt->tsdf_npy, &opt->occupancy_npy})
      if (!f->empty()) std::printf("wrote %s\n", f->c_str());
    return 0;
  };
}

}  // namespace rmpbench::cli
