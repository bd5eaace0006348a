// rmpbench: batch simulation and benchmarking of RMP raycasting obstacle avoidance.
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "commands.h"
#include "rmpbench/core/error.h"
#include "rmpbench/core/system.h"

namespace {

struct Entry {
  const char* name;
  const char* help;
  void (*add)(CLI::App&, rmpbench::cli::Action&);
};

const std::vector<Entry>& entries() {
  using namespace rmpbench::cli;
  static const std::vector<Entry> list = {
      {"world", "generate a random CSG world file", addWorldCommand},
      {"map", "voxelize a world into occupancy / ESDF / TSDF", addMapCommand},
      {"policy", "evaluate the ray policy once at a state", addPolicyCommand},
      {"run", "run an experiment (trials of every planner)", addRunCommand},
      {"planners", "list planners and their parameters", addPlannersCommand},
      {"bench", "measure policy evaluation rates and map build times", addBenchCommand},
      {"compare", "did a run get significantly worse than a baseline?", addCompareCommand},
      {"export", "export a run as OMPL benchmark logs or a CSV table", addExportCommand},
      {"reproduce", "run the paper's protocol and write REPORT.md", addReproduceCommand},
      {"merge", "combine shards / resumed runs of one experiment into one run", addMergeCommand},
      {"lidar", "one LiDAR-planner trial in a built-in scenario", addLidarCommand},
#ifdef RMPBENCH_WITH_RENDER
      {"render", "render a world and trajectories to PNG (off-screen)", addRenderCommand},
#endif
  };
  return list;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"rmpbench " + rmpbench::buildVersion() +
               ": reactive obstacle avoidance with raycasting RMPs"};
  app.require_subcommand(1);
  app.set_version_flag("--version", rmpbench::buildVersion());
  std::vector<rmpbench::cli::Action> actions(entries().size());
  std::vector<CLI::App*> subs;
  for (size_t i = 0; i < entries().size(); ++i) {
    subs.push_back(app.add_subcommand(entries()[i].name, entries()[i].help));
    entries()[i].add(*subs.back(), actions[i]);
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    for (size_t i = 0; i < subs.size(); ++i)
      if (subs[i]->parsed() && actions[i]) return actions[i]();
    return 0;
  } catch (const rmpbench::InputError& e) {
    std::fprintf(stderr, "rmpbench: error: %s\n", e.what());
    return 2;
  } catch (const rmpbench::ResourceError& e) {
    std::fprintf(stderr, "rmpbench: error: %s\n", e.what());
    return 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rmpbench: error: %s\n", e.what());
    return 4;
  }
}
