// rmpbench: batch simulation and benchmarking of RMP raycasting obstacle avoidance.
#include <cstdio>
#include <exception>
#include <new>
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

/// One line: newlines of a message (CLI11's, or a nested one) become "; ".
std::string oneLine(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  for (size_t i; (i = s.find('\n')) != std::string::npos;) s.replace(i, 1, "; ");
  return s;
}

int fail(int code, const std::string& message) {
  std::fprintf(stderr, "rmpbench: error: %s\n", oneLine(message).c_str());
  return code;
}

/// Exit codes (docs/architecture.md): 2 for every command-line and input error, whatever CLI11's
/// own code for it; 3 a missing resource; 4 anything else.
int usageError(const std::string& message, const char* sub) {
  const std::string help = sub ? std::string("rmpbench ") + sub + " --help" : "rmpbench --help";
  return fail(2, message + " (see '" + help + "')");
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
  // The subcommand is the first argument: name an unknown one (CLI11 says only that a
  // subcommand is required) and say which --help to read.
  const char* sub = nullptr;
  std::string list;
  for (const Entry& e : entries()) {
    list += std::string(list.empty() ? "" : ", ") + e.name;
    if (argc > 1 && std::string(argv[1]) == e.name) sub = e.name;
  }
  if (argc == 1) return usageError("no command given (commands: " + list + ")", nullptr);
  if (argv[1][0] != '-' && sub == nullptr)
    return usageError(std::string("unknown command '") + argv[1] + "' (commands: " + list + ")",
                      nullptr);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    if (sub == nullptr)  // an option before any command: CLI11 would say a command is required
      return usageError(std::string("unknown option '") + argv[1] + "' (commands: " + list + ")",
                        nullptr);
    return usageError(e.what(), sub);
  }
  try {
    for (size_t i = 0; i < subs.size(); ++i)
      if (subs[i]->parsed() && actions[i]) return actions[i]();
    return 0;
  } catch (const rmpbench::UsageError& e) {
    // A command-line error the command finds itself (a combination of options, a filter that
    // matches no case, --shard 0/4): it ends with the --help to read, as the parser's own errors
    // do. Any other input error (a file's, a field's) does not.
    return usageError(e.what(), sub);
  } catch (const rmpbench::InputError& e) {
    return fail(2, e.what());
  } catch (const rmpbench::ResourceError& e) {
    return fail(3, e.what());
  } catch (const std::bad_alloc&) {
    return fail(3, "out of memory");
  } catch (const std::exception& e) {
    return fail(4, e.what());
  }
}
