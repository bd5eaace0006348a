// One JSON line per trial: the runner's verdict and the common metrics of the path, or the error
// of a trial that threw; stamped with format_version and the experiment hash.
#include <unistd.h>

#include <cmath>
#include <cstdio>

#include "rmpbench/core/counted.h"
#include "rmpbench/core/fnv.h"
#include "rmpbench/core/system.h"
#include "rmpbench/experiment/path_store.h"
#include "rmpbench/planners/planner.h"
#include "rmpbench/sim/metrics.h"
#include "rmpbench/worlds/rng.h"
#include "run_parts.h"

namespace rmpbench::run {

namespace {

/// JSON null for an undefined figure (e.g. the clearance of an empty path), never a sentinel.
nlohmann::json finiteOrNull(double x) {
  return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr);
}

uint64_t nameHash(const std::string& s) {  // FNV-1a: trial seeds independent of planner order
  return fnv1a64(s);
}

nlohmann::json identity(const PlannerConfig& pc, const WorldSpec& spec, const char* device) {
  return {{"planner", pc.name},          {"type", pc.type},   {"world", spec.id},
          {"obstacles", spec.obstacles}, {"seed", spec.seed}, {"device", device}};
}

}  // namespace

std::string trialKey(const std::string& planner, const std::string& world_id) {
  return planner + "|" + world_id;
}

uint64_t trialSeed(const PlannerConfig& planner, const WorldSpec& world) {
  return Rng::derive(world.seed ^ nameHash(planner.name),
                     static_cast<uint64_t>(world.obstacles + 1));
}

namespace {

/// Whether the planner's type counts simulated time steps (PlannerType::simulated_time); a type
/// not in the registry (none after parsing) counts as reactive.
bool hasSimulatedTime(const ExperimentConfig& cfg, const PlannerConfig& pc) {
  const PlannerRegistry& reg = cfg.registry ? *cfg.registry : PlannerRegistry::instance();
  for (const auto& t : reg.types())
    if (t.type == pc.type) return t.simulated_time;
  return true;
}

}  // namespace

nlohmann::json trialRecord(const ExperimentConfig& cfg, const PlannerConfig& pc,
                           const WorldSpec& spec, const TrialWorld& tw, const PlanResult& r,
                           const char* device) {
  const auto& path = r.path_m;
  const Outcome outcome = judgeTrial(tw, simFor(cfg, spec), r);
  nlohmann::json j = identity(pc, spec, device);
  j["success"] = outcome == Outcome::Success;
  j["outcome"] = outcomeName(outcome);
  j["planner_outcome"] = outcomeName(r.outcome);
  // stuck: stopped early as stuck, or (paper protocol, stop_on_stuck off) out of budget with no
  // progress in the last window: a label from the path, docs/method.md §5.2.
  j["stuck"] =
      outcome == Outcome::Stuck ||
      (outcome == Outcome::Timeout &&
       stuckAtEnd(path, tw.world.goal_m, cfg.sim.stuck_window_steps, cfg.sim.stuck_progress_m));
  j["steps"] = r.steps;
  j["smoothness"] = smoothness(path);
  j["path_length_m"] = pathLength(path);
  j["straight_line_m"] = (tw.world.goal_m - tw.world.start_m).norm();
  j["min_clearance_m"] = finiteOrNull(minClearance(tw.world, path, cfg.sim.dt_s));
  j["planning_time_s"] = r.planning_time_s;
  j["time_per_step_s"] = r.steps > 0 ? r.planning_time_s / r.steps : 0.0;
  // Simulated time only where steps are dt steps (reactive planners); null for CHOMP's
  // iterations and OMPL's vertices, where steps × dt_s would mean nothing (docs/formats.md).
  j["sim_time_s"] = hasSimulatedTime(cfg, pc) ? nlohmann::json(r.steps * simFor(cfg, spec).dt_s)
                                              : nlohmann::json(nullptr);
  j["checker"] = tw.checker->name();
  j["final_goal_distance_m"] = path.empty()
                                   ? nlohmann::json(nullptr)
                                   : nlohmann::json((path.back() - tw.world.goal_m).norm());
  j["stats"] = r.stats;
  if (cfg.keep_paths) j["path"] = encodePath(path);  // opt-in (docs/formats.md "Stored paths")
  return j;
}

nlohmann::json errorRecord(const PlannerConfig& pc, const WorldSpec& spec, const std::string& what,
                           const char* device) {
  nlohmann::json j = identity(pc, spec, device);
  j["success"] = false;
  j["outcome"] = outcomeName(Outcome::Error);
  j["error"] = what;
  return j;
}

Progress::Progress(size_t total, bool enabled)
    : total_(total), enabled_(enabled), tty_(::isatty(2)), t0_(monotonicSeconds()) {}

void Progress::tick() {
  std::lock_guard<std::mutex> lock(mu_);
  ++done_;
  const double now = monotonicSeconds();
  if (!enabled_ || (now - last_ < (tty_ ? 0.25 : 10.0) && done_ < total_)) return;
  last_ = now;
  const double rate = done_ / std::max(1e-9, now - t0_);
  const double eta = rate > 0 ? (total_ - std::min(total_, done_)) / rate : 0;
  std::fprintf(stderr, "%s[run] %zu/%s  %.1f trials/s  elapsed %.0fs  ETA %.0fs%s",
               tty_ ? "\r" : "", done_, counted(total_, "trial").c_str(), rate, now - t0_, eta,
               tty_ ? "  " : "\n");
  if (tty_ && done_ >= total_) std::fprintf(stderr, "\n");
}

Recorder::Recorder(const std::string& trials_path, std::string hash,
                   std::vector<nlohmann::json> kept, size_t todo, bool progress)
    : hash_(std::move(hash)),
      out_(std::make_unique<LineAppender>(trials_path)),
      records_(std::move(kept)),
      progress_(todo, progress) {}

void Recorder::add(nlohmann::json record) {
  record["format_version"] = kFormatVersion;
  record["experiment_hash"] = hash_;
  {
    std::lock_guard<std::mutex> lock(mu_);
    out_->append(record.dump());
    records_.push_back(std::move(record));
    ++added_;
  }
  progress_.tick();
}

void Recorder::sync() {
  std::lock_guard<std::mutex> lock(mu_);
  out_->sync();
}

std::vector<nlohmann::json> Recorder::records() const {
  std::lock_guard<std::mutex> lock(mu_);
  return records_;
}

size_t Recorder::added() const {
  std::lock_guard<std::mutex> lock(mu_);
  return added_;
}

}  // namespace rmpbench::run
