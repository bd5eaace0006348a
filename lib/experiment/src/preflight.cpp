// Preflight: the device, every world (generated or loaded, start and goal checked) and every
// planner's factory, before anything is written, so a bad experiment fails at once.
#include <algorithm>
#include <cmath>
#include <set>
#include <thread>

#include "rmpbench/core/counted.h"
#include "rmpbench/core/error.h"
#include "rmpbench/core/json_check.h"
#include "rmpbench/core/system.h"
#include "rmpbench/core/text.h"
#include "run_parts.h"

#ifdef RMPBENCH_WITH_CUDA
#include "rmpbench/cuda/gpu.h"
#endif

namespace rmpbench::run {

namespace {

/// "SOURCE: ", how the preflight's errors and warnings name the experiment file ("" without one).
std::string inFile(const ExperimentConfig& cfg) {
  return cfg.source.empty() ? "" : cfg.source + ": ";
}

bool gpuRequested(const std::string& device, std::string* why_not) {
  if (device != "cpu" && device != "auto" && device != "gpu")
    throw UsageError("--device: expected cpu|gpu|auto, got '" + device + "'");
#ifdef RMPBENCH_WITH_CUDA
  if (device == "gpu") requireGpu("--device gpu");
  return device == "gpu" || (device == "auto" && gpuAvailable(why_not));
#else
  if (device == "auto") *why_not = "this build has no CUDA backend";
  if (device == "gpu")
    throw ResourceError(
        "--device gpu: no CUDA GPU available (this build has no CUDA backend; configure with "
        "RMPBENCH_CUDA=ON)");
  return false;
#endif
}

/// "SOURCE: map.voxel_size" (or "sweep.map.voxel_size" where a sweep sets it for this world copy):
/// how the map errors of the preflight name the value.
std::string voxelField(const ExperimentConfig& cfg, const WorldSpec& spec) {
  const bool swept =
      spec.env >= 0 && cfg.envs[static_cast<size_t>(spec.env)].values.contains("map.voxel_size");
  return inFile(cfg) + (swept ? "sweep." : "") + "map.voxel_size";
}

/// The map of a world: at least kMinVoxelsAcross voxels across every axis of the arena
/// (InputError), and memory for it (ResourceError), both naming the voxel size's field.
void checkWorldMap(const ExperimentConfig& cfg, const WorldSpec& spec, const World& world) {
  const MapOptions& map = mapFor(cfg, spec);
  const double extent = world.bounds.extent().minCoeff();
  const double across = voxelsAcrossArena(world, map.voxel_size_m);
  if (across < kMinVoxelsAcross)
    throw InputError(voxelField(cfg, spec) + ": " + gText(map.voxel_size_m) + " m leaves " +
                     counted(static_cast<long long>(across), "voxel") +
                     " across the arena of world " + spec.id + " (" + gText(extent) +
                     " m on its shortest axis); at least " + std::to_string(kMinVoxelsAcross) +
                     " are needed, a voxel size <= " +
                     gText(largestVoxelSize(world, kMinVoxelsAcross)) + " m (docs/formats.md)");
  try {
    checkMapFits(world, map);
  } catch (const ResourceError& e) {
    throw ResourceError(voxelField(cfg, spec) + ": " + e.what());
  }
}

/// The judge of a world: FCL takes unions of spheres and boxes only (fcl_checker.h), so an
/// experiment that names it for a CSG world would error in every trial of that world; refused
/// here (InputError) once the world is built.
void checkWorldChecker(const ExperimentConfig& cfg, const WorldSpec& spec, const World& world) {
  if (cfg.checker != "fcl" || world.geometry.isUnionOfPrimitives()) return;
  throw InputError(inFile(cfg) + "checker: 'fcl' needs union-only worlds; world " + spec.id +
                   " has intersection/difference nodes (use 'analytic' or 'auto')");
}

/// A planner's `gpu_math` (the GPU's ray arithmetic) where none of that planner's trials runs as
/// a GPU batch (docs/formats.md "Warnings"), once per planner: swept (its points run the same
/// trials), else declared other than `exact` (the CPU ray policy has the exact arithmetic only).
void noteGpuMathWithoutEffect(const ExperimentConfig& cfg, Preflight& pre) {
  const std::string param = ".gpu_math";
  auto declared = [&](const std::string& name) {
    return std::any_of(cfg.planners.begin(), cfg.planners.end(),
                       [&](const PlannerConfig& p) { return p.name == name; });
  };
  auto onGpu = [&](const std::string& name) {
    for (size_t i = 0; i < cfg.planners.size(); ++i)
      if (cfg.planners[i].name == name && pre.use_gpu && pre.batches[i] != nullptr) return true;
    return false;
  };
  std::set<std::string> noted;  // planners warned of, or whose gpu_math is swept
  if (cfg.sweep.is_object())
    for (const auto& k : cfg.sweep["keys"]) {
      const std::string key = k.get<std::string>();
      if (key.size() <= param.size() || key.compare(key.size() - param.size(), param.size(), param))
        continue;
      const std::string name = key.substr(0, key.size() - param.size());
      noted.insert(name);
      if (declared(name) && !onGpu(name))
        pre.warnings.push_back(inFile(cfg) + "sweep." + key +
                               ": has no effect on the CPU, where every trial of " + name +
                               " runs (gpu_math sets the GPU's ray arithmetic); its sweep points "
                               "run the same trials");
    }
  for (const PlannerConfig& p : cfg.planners) {
    const nlohmann::json& given = p.point < 0 ? p.params.given() : p.declared;
    if (noted.count(p.name) || !given.is_object() || !given.contains("gpu_math") ||
        !given["gpu_math"].is_string() || given["gpu_math"] == "exact" || onGpu(p.name))
      continue;
    noted.insert(p.name);
    pre.warnings.push_back(inFile(cfg) + p.name + ".gpu_math: '" +
                           given["gpu_math"].get<std::string>() +
                           "' has no effect on the CPU, where every trial of " + p.name +
                           " runs with the exact arithmetic (gpu_math sets the GPU's)");
  }
}

}  // namespace

void parallelFor(size_t n, int threads, const std::function<void(size_t, int)>& body) {
  std::atomic<size_t> next{0};
  std::mutex mu;
  std::exception_ptr first;
  auto work = [&](int t) {
    try {
      for (size_t i; (i = next.fetch_add(1)) < n;) body(i, t);
    } catch (...) {
      std::lock_guard<std::mutex> lock(mu);
      if (!first) first = std::current_exception();
      next.store(n);
    }
  };
  const int k = std::max(1, std::min<int>(threads, static_cast<int>(n)));
  std::vector<std::thread> pool;
  for (int t = 1; t < k; ++t) pool.emplace_back(work, t);
  work(0);
  for (auto& t : pool) t.join();
  if (first) std::rethrow_exception(first);
}

Preflight preflight(const ExperimentConfig& cfg, const RunOptions& opt, RunTiming* timing) {
  RMPB_CHECK(cfg.registry != nullptr);
  Preflight pre;
  if (opt.shards < 1 || opt.shard < 1 || opt.shard > opt.shards)
    throw UsageError("--shard: expected K/N with 1 <= K <= N, got " + std::to_string(opt.shard) +
                     "/" + std::to_string(opt.shards));
  pre.shard = opt.shard;
  pre.shards = opt.shards;
  std::string why_not;
  pre.use_gpu = gpuRequested(opt.device, &why_not);
  if (opt.batch_trials < 1)
    throw UsageError("--batch-trials: expected >= 1, got " + std::to_string(opt.batch_trials));
  // At most one worker per trial (the runner lowers it to the trials left): a world's trials
  // spread over the workers (schedule.cpp).
  const size_t trials_max = cfg.worlds.size() * cfg.planners.size();
  pre.threads = static_cast<int>(std::max<size_t>(
      1, std::min<size_t>(opt.threads > 0 ? static_cast<size_t>(opt.threads) : hardwareThreads(),
                          trials_max)));
  for (const auto& pc : cfg.planners) {
    const PlannerType& type = cfg.registry->get(pc.type);
    pre.types.push_back(&type);
    (void)type.make(pc.params);  // a factory that rejects its values fails here, not mid-run
    // The device's batches; on the CPU only a type that batches on the CPU (the runner tests'
    // toy batch planners; the built-in types batch on the GPU only).
#ifdef RMPBENCH_WITH_CUDA
    const bool could_batch = static_cast<bool>(type.make_batch);  // a GPU form exists
#else
    const bool could_batch = true;  // no CUDA backend: said for every experiment
#endif
    if (opt.device == "auto" && !pre.use_gpu && could_batch && pre.gpu_note.empty())
      pre.gpu_note = "--device auto: " + why_not + "; every trial runs on the CPU";
    pre.batches.push_back(type.make_batch
                              ? type.make_batch(pc.params, pre.use_gpu ? Device::Gpu : Device::Cpu)
                              : nullptr);
  }
  noteGpuMathWithoutEffect(cfg, pre);
  // Every world, in parallel; the first failing world in experiment order is reported.
  pre.worlds.resize(cfg.worlds.size());
  std::vector<std::string> errors(cfg.worlds.size());
  std::vector<char> is_input(cfg.worlds.size(), 1);
  parallelFor(cfg.worlds.size(), pre.threads, [&](size_t i, int) {
    const RunTiming::Clock clock(timing, RunTiming::kWorlds);
    try {
      pre.worlds[i] = sharedWorld(cfg, cfg.worlds[i]);
      checkWorldChecker(cfg, cfg.worlds[i], *pre.worlds[i]);
      // An absurd voxel size (of the world's sweep variant) fails here, not per trial.
      checkWorldMap(cfg, cfg.worlds[i], *pre.worlds[i]);
    } catch (const ReadStopped&) {
      throw;  // a stop while the world file was read: no error of the world's
    } catch (const std::exception& e) {
      errors[i] = e.what();
      is_input[i] = dynamic_cast<const InputError*>(&e) != nullptr;
    }
  });
  for (size_t i = 0; i < errors.size(); ++i) {
    if (errors[i].empty()) continue;
    if (is_input[i]) throw InputError(errors[i]);
    throw ResourceError(errors[i]);
  }
  pre.resolved = resolvedExperiment(cfg);
  return pre;
}

}  // namespace rmpbench::run
