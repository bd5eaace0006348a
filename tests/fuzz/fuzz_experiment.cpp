// libFuzzer target: the experiment-file reader (docs/formats.md, experiment file) with the real
// planner registry; world files named by the input are looked up in a scratch folder holding one
// valid world, "w.json". Bad input must be an InputError.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>

#include "rmpbench/core/error.h"
#include "rmpbench/core/json_check.h"
#include "rmpbench/experiment/experiment.h"
#include "rmpbench/worlds/world_io.h"

namespace {

/// Removed at exit (libFuzzer ends with exit(), which runs static destructors).
struct ScratchDir {
  std::string path;
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
};

std::string scratchDir() {
  static const ScratchDir dir{[] {
    const auto d = std::filesystem::temp_directory_path() /
                   ("rmpbench_fuzz_experiment_" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    rmpbench::World w;
    w.bounds = {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(4, 4, 4)};
    w.start_m = {1, 1, 1};
    w.goal_m = {3, 3, 3};
    w.geometry = rmpbench::CsgNode::combine(rmpbench::CsgOp::Union,
                                            {rmpbench::CsgNode::sphere({2, 2, 2}, 0.5)});
    rmpbench::saveWorld((d / "w.json").string(), w);
    return d.string();
  }()};
  return dir.path;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace rmpbench;
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const ExperimentConfig cfg =
        parseExperiment(parseJson(text, "fuzz.json"), "fuzz.json", scratchDir());
    RMPB_CHECK(!cfg.planners.empty() && !cfg.worlds.empty());
  } catch (const InputError&) {
  }
  return 0;
}
