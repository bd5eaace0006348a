// rmpb_bench_cuda: `rmpbench bench` as a small stand-alone program (no planners, renderer or
// OMPL), so the device machine needs few shared libraries (gpu_run.sh prepare copies them, Google
// Benchmark's among them). Same options.
#include <cstdio>
#include <exception>

#include "../../apps/rmpbench/commands.h"
#include "rmpbench/core/error.h"

int main(int argc, char** argv) {
  CLI::App app{"rmpb_bench_cuda: policy evaluation rates and map build times (rmpbench bench)"};
  rmpbench::cli::Action action;
  rmpbench::cli::addBenchCommand(app, action);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    return action();
  } catch (const rmpbench::InputError& e) {
    std::fprintf(stderr, "rmpb_bench_cuda: error: %s\n", e.what());
    return 2;
  } catch (const rmpbench::ResourceError& e) {
    std::fprintf(stderr, "rmpb_bench_cuda: error: %s\n", e.what());
    return 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rmpb_bench_cuda: error: %s\n", e.what());
    return 4;
  }
}
