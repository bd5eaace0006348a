#include "rmpbench/experiment/runner.h"

#include <unistd.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <mutex>
#include <set>
#include <thread>

#include "rmpbench/core/atomic_file.h"
#include "rmpbench/core/error.h"
#include "rmpbench/core/system.h"
#include "rmpbench/planners/planner.h"
#include "rmpbench/policy/presets.h"
#include "rmpbench/sim/collision.h"
#include "rmpbench/sim/metrics.h"
#include "rmpbench/worlds/rng.h"

#ifdef RMPBENCH_WITH_CUDA
#include "rmpbench/cuda/gpu.h"
#include "rmpbench/cuda/gpu_trials.h"
#endif

namespace rmpbench {

namespace {

std::string trialKey(const std::string& planner, const std::string& world_id) {
  return planner + "|" + world_id;
}

uint64_t nameHash(const std::string& s) {  // FNV-1a: trial seeds independent of planner order
  uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : s) h = (h ^ c) * 1099511628211ULL;
  return h;
}

double finiteOrNull(double x) { return std::isfinite(x) ? x : -1.0; }

/// Progress on stderr: done/total, rate, ETA; redrawn in place on a terminal, else every 10 s.
class Progress {
 public:
  Progress(size_t total, bool enabled)
      : total_(total), enabled_(enabled), tty_(::isatty(2)), t0_(monotonicSeconds()) {}
  void tick(size_t n = 1) {
    std::lock_guard<std::mutex> lock(mu_);
    done_ += n;
    const double now = monotonicSeconds();
    if (!enabled_ || (now - last_ < (tty_ ? 0.25 : 10.0) && done_ < total_)) return;
    last_ = now;
    const double rate = done_ / std::max(1e-9, now - t0_);
    const double eta = rate > 0 ? (total_ - done_) / rate : 0;
    std::fprintf(stderr, "%s[run] %zu/%zu trials  %.1f trials/s  elapsed %.0fs  ETA %.0fs%s",
                 tty_ ? "\r" : "", done_, total_, rate, now - t0_, eta, tty_ ? "  " : "\n");
    if (tty_ && done_ >= total_) std::fprintf(stderr, "\n");
  }

 private:
  std::mutex mu_;
  size_t total_, done_ = 0;
  bool enabled_, tty_;
  double t0_, last_ = -1e9;
};

nlohmann::json trialRecord(const ExperimentConfig& cfg, const PlannerConfig& pc,
                           const WorldSpec& spec, const World& world,
                           const CollisionChecker& checker, const PlanResult& r) {
  const auto& path = r.path_m;
  const int bad_segment = firstCollidingSegment(checker, path, cfg.sim.robot_radius_m);
  const bool reached = !path.empty() &&
                       (path.back() - world.goal_m).norm() <= cfg.sim.goal_tolerance_m + 1e-9 &&
                       (path.front() - world.start_m).norm() <= 1e-9;
  Outcome outcome = r.outcome;
  if (bad_segment >= 0)
    outcome = Outcome::Collision;
  else if (outcome == Outcome::Success && !reached)
    outcome = Outcome::NoSolution;
  const bool success = outcome == Outcome::Success;
  nlohmann::json j;
  j["planner"] = pc.name;
  j["type"] = pc.type;
  j["world"] = spec.id;
  j["obstacles"] = spec.obstacles;
  j["seed"] = spec.seed;
  j["success"] = success;
  j["outcome"] = outcomeName(outcome);
  j["planner_outcome"] = outcomeName(r.outcome);
  j["steps"] = r.steps;
  j["smoothness"] = smoothness(path);
  j["path_length_m"] = pathLength(path);
  j["straight_line_m"] = (world.goal_m - world.start_m).norm();
  j["min_clearance_m"] = finiteOrNull(minClearance(world, path));
  j["planning_time_s"] = r.planning_time_s;
  j["time_per_step_s"] = r.steps > 0 ? r.planning_time_s / r.steps : 0.0;
  j["sim_time_s"] = r.steps * cfg.sim.dt_s;
  j["checker"] = checker.name();
  j["final_goal_distance_m"] = path.empty() ? -1.0 : (path.back() - world.goal_m).norm();
  j["stats"] = r.stats;
  return j;
}

}  // namespace

std::vector<nlohmann::json> readTrials(const std::string& path) {
  std::vector<nlohmann::json> out;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    auto j = nlohmann::json::parse(line, nullptr, /*allow_exceptions=*/false);
    if (j.is_discarded() || !j.is_object() || !j.contains("planner") || !j.contains("world"))
      continue;
    out.push_back(std::move(j));
  }
  return out;
}

nlohmann::json runExperiment(const ExperimentConfig& cfg, const RunOptions& opt) {
  if (opt.device != "cpu" && opt.device != "auto" && opt.device != "gpu")
    throw InputError("--device: expected cpu|gpu|auto, got '" + opt.device + "'");
  bool use_gpu = false;
#ifdef RMPBENCH_WITH_CUDA
  if (opt.device == "gpu") requireGpu("--device gpu");
  use_gpu = opt.device == "gpu" || (opt.device == "auto" && gpuAvailable());
#else
  if (opt.device == "gpu")
    throw ResourceError(
        "--device gpu: this build has no CUDA backend (configure with RMPBENCH_CUDA=ON)");
#endif
  // rmp-ray trials run as whole-trial batches on the GPU; every other planner on CPU threads.
  std::vector<bool> on_gpu(cfg.planners.size(), false);
  for (size_t i = 0; i < cfg.planners.size(); ++i)
    on_gpu[i] = use_gpu && cfg.planners[i].type == "rmp-ray";
  makeDirectories(opt.out_dir);
  const std::string trials_path = opt.out_dir + "/trials.jsonl";
  std::vector<nlohmann::json> previous;
  if (std::filesystem::exists(trials_path)) {
    if (opt.resume) {
      previous = readTrials(trials_path);
      std::string text;  // drop a line cut off by a kill before appending
      for (const auto& t : previous) text += t.dump() + "\n";
      writeFileAtomic(trials_path, text);
    } else if (opt.force) {
      std::filesystem::remove(trials_path);
    } else {
      throw InputError(trials_path +
                       ": exists (use --resume to continue it or --force to overwrite)");
    }
  }
  std::set<std::string> done;
  for (const auto& t : previous)
    done.insert(trialKey(t["planner"].get<std::string>(), t["world"].get<std::string>()));
  writeFileAtomic(opt.out_dir + "/experiment.json", cfg.document.dump(2) + "\n");

  size_t todo = 0;
  for (const auto& w : cfg.worlds)
    for (const auto& p : cfg.planners) todo += done.count(trialKey(p.name, w.id)) ? 0 : 1;
  const int threads = std::max(1, std::min<int>(opt.threads > 0 ? opt.threads : hardwareThreads(),
                                                static_cast<int>(cfg.worlds.size())));
  if (opt.progress)
    std::fprintf(
        stderr, "[run] %s: %zu worlds x %zu planners, %zu trials to run (%zu done), %d threads%s\n",
        cfg.name.c_str(), cfg.worlds.size(), cfg.planners.size(), todo, previous.size(), threads,
        use_gpu ? ", rmp-ray on the GPU" : "");

  LineAppender out(trials_path);
  std::mutex out_mu;
  std::vector<nlohmann::json> records = previous;
  Progress progress(todo, opt.progress);
  std::atomic<size_t> next_world{0};
  std::atomic<long long> budget{opt.limit_trials < 0 ? (1LL << 62) : opt.limit_trials};
  std::mutex err_mu;
  std::string first_error;
  bool error_is_input = true;

#ifdef RMPBENCH_WITH_CUDA
  if (use_gpu) {
    // Chunks of worlds: maps built on CPU threads, all rmp-ray trials of the chunk in one GPU
    // batch, then every path re-checked on the host by the world's collision checker.
    const size_t kChunk = 64;
    for (size_t c0 = 0; c0 < cfg.worlds.size() && budget.load() > 0; c0 += kChunk) {
      const size_t c1 = std::min(cfg.worlds.size(), c0 + kChunk);
      struct Item {
        World world;
        VoxelMap map;
        std::unique_ptr<CollisionChecker> checker;
      };
      std::vector<Item> items(c1 - c0);
      std::atomic<size_t> next{c0};
      auto build = [&]() {
        try {
          for (size_t w; (w = next.fetch_add(1)) < c1;) {
            Item& it = items[w - c0];
            it.world = materializeWorld(cfg, cfg.worlds[w]);
            MapOptions mo = cfg.map;
            mo.threads = 1;
            it.map = buildMap(it.world, mo);
            it.checker = makeCollisionChecker(it.world, cfg.checker);
          }
        } catch (const std::exception& e) {
          std::lock_guard<std::mutex> lock(err_mu);
          if (first_error.empty()) {
            first_error = e.what();
            error_is_input = dynamic_cast<const InputError*>(&e) != nullptr;
          }
          next.store(c1);
        }
      };
      {
        std::vector<std::thread> ts;
        for (int t = 0; t < threads; ++t) ts.emplace_back(build);
        for (auto& t : ts) t.join();
      }
      if (!first_error.empty()) {
        if (error_is_input) throw InputError(first_error);
        throw ResourceError(first_error);
      }
      std::vector<GpuTrialWorld> gworlds;
      for (auto& it : items) gworlds.push_back({&it.world, &it.map, nullptr});
      std::vector<GpuTrialSpec> specs;
      std::vector<std::pair<size_t, size_t>> owners;  // (world index, planner index)
      for (size_t w = c0; w < c1; ++w)
        for (size_t pi = 0; pi < cfg.planners.size(); ++pi) {
          const PlannerConfig& pc = cfg.planners[pi];
          if (!on_gpu[pi] || done.count(trialKey(pc.name, cfg.worlds[w].id))) continue;
          if (budget.fetch_sub(1) <= 0) break;
          GpuTrialSpec spec;
          spec.num_rays = static_cast<int>(pc.params.getInt("rays"));
          spec.policy = policyParamsFrom(pc.params);
          spec.raycast = raycastParamsFrom(pc.params, spec.policy, cfg.map.voxel_size_m);
          spec.start_m = items[w - c0].world.start_m;
          spec.goal_m = items[w - c0].world.goal_m;
          spec.world = static_cast<int>(w - c0);
          specs.push_back(spec);
          owners.push_back({w, pi});
        }
      if (specs.empty()) continue;
      const std::vector<PlanResult> results = runTrialsGpuMulti(gworlds, specs, cfg.sim);
      std::atomic<size_t> next_rec{0};
      auto record = [&]() {
        for (size_t k; (k = next_rec.fetch_add(1)) < results.size();) {
          const auto [w, pi] = owners[k];
          const Item& it = items[w - c0];
          nlohmann::json rec =
              trialRecord(cfg, cfg.planners[pi], cfg.worlds[w], it.world, *it.checker, results[k]);
          rec["device"] = "gpu";
          std::lock_guard<std::mutex> lock(out_mu);
          out.append(rec.dump());
          records.push_back(std::move(rec));
          progress.tick();
        }
      };
      std::vector<std::thread> ts;
      for (int t = 0; t < threads; ++t) ts.emplace_back(record);
      for (auto& t : ts) t.join();
    }
  }
#endif

  auto worker = [&]() {
    std::vector<std::unique_ptr<Planner>> planners(cfg.planners.size());
    for (;;) {
      const size_t wi = next_world.fetch_add(1);
      if (wi >= cfg.worlds.size() || budget.load() <= 0) return;
      const WorldSpec& spec = cfg.worlds[wi];
      bool any = false;
      for (size_t pi = 0; pi < cfg.planners.size(); ++pi)
        any = any || (!on_gpu[pi] && !done.count(trialKey(cfg.planners[pi].name, spec.id)));
      if (!any) continue;
      try {
        const World world = materializeWorld(cfg, spec);
        MapOptions mo = cfg.map;
        mo.threads = 1;  // parallel over worlds instead
        const VoxelMap map = buildMap(world, mo);
        const auto checker = makeCollisionChecker(world, cfg.checker);
        for (size_t pi = 0; pi < cfg.planners.size(); ++pi) {
          const PlannerConfig& pc = cfg.planners[pi];
          if (on_gpu[pi] || done.count(trialKey(pc.name, spec.id))) continue;
          if (budget.fetch_sub(1) <= 0) return;
          if (!planners[pi])
            planners[pi] = PlannerRegistry::instance().get(pc.type).make(pc.params);
          const PlanningContext ctx =
              makePlanningContext(world, map, *checker, cfg.sim,
                                  Rng::derive(spec.seed ^ nameHash(pc.name),
                                              static_cast<uint64_t>(spec.obstacles + 1)));
          const PlanResult r = planners[pi]->plan(ctx);
          nlohmann::json rec = trialRecord(cfg, pc, spec, world, *checker, r);
          rec["device"] = "cpu";
          {
            std::lock_guard<std::mutex> lock(out_mu);
            out.append(rec.dump());
            records.push_back(std::move(rec));
          }
          progress.tick();
        }
      } catch (const std::exception& e) {
        std::lock_guard<std::mutex> lock(err_mu);
        if (first_error.empty()) {
          first_error = e.what();
          error_is_input = dynamic_cast<const InputError*>(&e) != nullptr;
        }
        budget.store(0);
        return;
      }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  if (!first_error.empty()) {
    if (error_is_input) throw InputError(first_error);
    throw ResourceError(first_error);
  }

  nlohmann::json summary = summarizeTrials(records);
  std::vector<std::string> order;
  for (const auto& p : cfg.planners) order.push_back(p.name);
  summary["planner_order"] = order;
  summary["complete"] = records.size() == cfg.worlds.size() * cfg.planners.size();
  summary["experiment"] = cfg.document;
  summary["sim"] = cfg.sim_values;
  nlohmann::json planners = nlohmann::json::array();
  for (const auto& p : cfg.planners)
    planners.push_back({{"name", p.name}, {"type", p.type}, {"params", p.params.json()}});
  summary["planners"] = planners;
  summary["build"] = {{"version", buildVersion()},
                      {"host", hostName()},
                      {"date", utcNowIso8601()},
                      {"threads", threads},
                      {"device", use_gpu ? "gpu" : "cpu"}};
#ifdef RMPBENCH_WITH_CUDA
  if (use_gpu) {
    const GpuInfo info = gpuInfo();
    summary["build"]["gpu"] = {{"name", info.name},
                               {"driver", info.nvidia_driver},
                               {"cuda_driver_api", info.driver_version}};
  }
#endif
  writeFileAtomic(opt.out_dir + "/summary.json", summary.dump(2) + "\n");
  return summary;
}

}  // namespace rmpbench
