// Scheduling: worlds in chunks; per world one TrialWorld shared by every planner; CPU planners
// run on worker threads (one planner instance per thread and type), then each batch planner
// plans the chunk's trials at once. Every trial is claimed first (stop request, trial limit)
// and any exception becomes that trial's "error" record: one error capture for CPU and device.
#include "rmpbench/core/error.h"
#include "rmpbench/core/system.h"
#include "run_parts.h"

namespace rmpbench::run {

namespace {

/// The trials left on one world: CPU planners and batch planners (indices into cfg.planners).
struct WorldJob {
  size_t world = 0;
  std::vector<size_t> cpu, batch;
};

class Scheduler {
 public:
  Scheduler(const ExperimentConfig& cfg, const Preflight& pre, const RunOptions& opt,
            Recorder& recorder, RunTiming* timing)
      : cfg_(cfg),
        pre_(pre),
        opt_(opt),
        recorder_(recorder),
        timing_(timing),
        budget_(opt.limit_trials < 0 ? (1LL << 62) : opt.limit_trials),
        instances_(pre.threads) {
    for (auto& v : instances_) v.resize(cfg.planners.size());
  }

  void run(const std::vector<WorldJob>& jobs) {
    bool any_batch = false;
    for (const auto& j : jobs) any_batch = any_batch || !j.batch.empty();
    // Batches keep a chunk's worlds and maps alive; CPU-only runs need no chunking.
    const size_t chunk = any_batch ? 64 : std::max<size_t>(1, jobs.size());
    for (size_t c0 = 0; c0 < jobs.size() && !stopped(); c0 += chunk)
      runChunk(std::vector<WorldJob>(jobs.begin() + c0,
                                     jobs.begin() + std::min(jobs.size(), c0 + chunk)));
  }

 private:
  bool stopped() const {
    return (opt_.stop != nullptr && opt_.stop->load()) || budget_.load() <= 0;
  }
  /// Appends a record (timed as output).
  void record(nlohmann::json r) {
    const RunTiming::Clock clock(timing_, RunTiming::kOutput);
    recorder_.add(std::move(r));
  }

  /// Takes one trial from the budget; false once stopped.
  bool claim() { return !(opt_.stop != nullptr && opt_.stop->load()) && budget_.fetch_sub(1) > 0; }

  void runChunk(const std::vector<WorldJob>& jobs) {
    std::vector<std::unique_ptr<TrialWorld>> kept(jobs.size());
    std::vector<std::string> build_error(jobs.size());
    parallelFor(jobs.size(), pre_.threads, [&](size_t k, int thread) {
      const WorldJob& job = jobs[k];
      if (stopped()) return;
      std::unique_ptr<TrialWorld> tw;
      try {
        const RunTiming::Clock clock(timing_, RunTiming::kMaps);
        tw = buildTrialWorld(pre_.worlds[job.world], mapFor(cfg_, cfg_.worlds[job.world]),
                             cfg_.checker);
      } catch (const std::exception& e) {
        build_error[k] = e.what();
      }
      for (size_t pi : job.cpu) {
        if (!claim()) break;
        record(withPoint(cpuTrial(pi, job.world, tw.get(), build_error[k], thread), pi, job.world));
      }
      if (!job.batch.empty()) kept[k] = std::move(tw);
    });
    // One batch per planner and sim variant of a sweep (a batch runs under one SimSettings).
    std::vector<int> envs;
    for (const auto& j : jobs)
      if (std::find(envs.begin(), envs.end(), cfg_.worlds[j.world].env) == envs.end())
        envs.push_back(cfg_.worlds[j.world].env);
    for (size_t pi = 0; pi < cfg_.planners.size(); ++pi)
      for (int env : envs) batchTrials(pi, env, jobs, kept, build_error);
  }

  /// Stamps a record with its sweep point (records outside sweeps stay as they were).
  nlohmann::json withPoint(nlohmann::json record, size_t pi, size_t wi) const {
    nlohmann::json point = trialPoint(cfg_, cfg_.planners[pi], cfg_.worlds[wi]);
    if (!point.is_null()) record["point"] = std::move(point);
    return record;
  }

  nlohmann::json cpuTrial(size_t pi, size_t wi, const TrialWorld* tw,
                          const std::string& build_error, int thread) {
    const PlannerConfig& pc = cfg_.planners[pi];
    const WorldSpec& spec = cfg_.worlds[wi];
    if (tw == nullptr) return errorRecord(pc, spec, build_error, "cpu");
    try {
      auto& planner = instances_[thread][pi];
      const double t0 = monotonicSeconds();
      if (!planner) planner = pre_.types[pi]->make(pc.params);
      const PlanResult r = planner->plan(tw->context(simFor(cfg_, spec), trialSeed(pc, spec)));
      if (timing_ != nullptr) timing_->addPlanner(pi, monotonicSeconds() - t0);
      const RunTiming::Clock clock(timing_, RunTiming::kJudging);
      return trialRecord(cfg_, pc, spec, *tw, r, "cpu");
    } catch (const std::exception& e) {
      instances_[thread][pi].reset();  // its scratch state is suspect after a throw
      return errorRecord(pc, spec, e.what(), "cpu");
    }
  }

  void batchTrials(size_t pi, int env, const std::vector<WorldJob>& jobs,
                   const std::vector<std::unique_ptr<TrialWorld>>& worlds,
                   const std::vector<std::string>& build_error) {
    const PlannerConfig& pc = cfg_.planners[pi];
    std::vector<PlanningContext> ctxs;
    std::vector<size_t> owners;  // job index of each context
    for (size_t k = 0; k < jobs.size(); ++k) {
      if (cfg_.worlds[jobs[k].world].env != env ||
          std::find(jobs[k].batch.begin(), jobs[k].batch.end(), pi) == jobs[k].batch.end())
        continue;
      if (!claim()) break;
      if (!worlds[k]) {
        record(withPoint(errorRecord(pc, cfg_.worlds[jobs[k].world], build_error[k], "gpu"), pi,
                         jobs[k].world));
        continue;
      }
      const WorldSpec& spec = cfg_.worlds[jobs[k].world];
      ctxs.push_back(worlds[k]->context(simFor(cfg_, spec), trialSeed(pc, spec)));
      owners.push_back(k);
    }
    if (ctxs.empty()) return;
    std::vector<const PlanningContext*> ptrs;
    for (const auto& c : ctxs) ptrs.push_back(&c);
    std::vector<PlanResult> results;
    std::string error;
    try {
      const RunTiming::Clock clock(timing_, RunTiming::kGpuBatches);
      results = pre_.batches[pi]->planBatch(ptrs);
      RMPB_CHECK(results.size() == ptrs.size());
    } catch (const std::exception& e) {
      error = e.what();
    }
    parallelFor(owners.size(), pre_.threads, [&](size_t i, int) {
      const size_t k = owners[i];
      const WorldSpec& spec = cfg_.worlds[jobs[k].world];
      nlohmann::json r;
      {
        const RunTiming::Clock clock(timing_, RunTiming::kJudging);
        r = error.empty() ? trialRecord(cfg_, pc, spec, *worlds[k], results[i], "gpu")
                          : errorRecord(pc, spec, error, "gpu");
      }
      record(withPoint(std::move(r), pi, jobs[k].world));
    });
  }

  const ExperimentConfig& cfg_;
  const Preflight& pre_;
  const RunOptions& opt_;
  Recorder& recorder_;
  RunTiming* timing_;
  std::atomic<long long> budget_;
  std::vector<std::vector<std::unique_ptr<Planner>>> instances_;  // [thread][planner]
};

}  // namespace

std::string trialKeyOf(const ExperimentConfig& cfg, const PlannerConfig& pc,
                       const WorldSpec& spec) {
  const nlohmann::json point = trialPoint(cfg, pc, spec);
  return trialKey(pc.name, spec.id) + (point.is_null() ? "" : "|" + point.dump());
}

std::string recordKey(const nlohmann::json& r) {
  const auto point = r.find("point");
  return trialKey(r["planner"].get<std::string>(), r["world"].get<std::string>()) +
         (point == r.end() || point->is_null() ? "" : "|" + point->dump());
}

std::vector<PlannedTrial> plannedTrials(const ExperimentConfig& cfg, int shard, int shards) {
  RMPB_CHECK(shards >= 1 && shard >= 1 && shard <= shards);
  std::vector<PlannedTrial> out;
  for (size_t w = 0; w < cfg.worlds.size(); ++w)
    for (size_t pi = 0; pi < cfg.planners.size(); ++pi) {
      if (!runsOn(cfg, cfg.planners[pi], cfg.worlds[w])) continue;
      PlannedTrial t{w, pi, trialKeyOf(cfg, cfg.planners[pi], cfg.worlds[w])};
      if (shards > 1) {
        uint64_t h = 1469598103934665603ULL;  // FNV-1a 64 of the key
        for (unsigned char c : t.key) h = (h ^ c) * 1099511628211ULL;
        if (static_cast<int>(h % static_cast<uint64_t>(shards)) != shard - 1) continue;
      }
      out.push_back(std::move(t));
    }
  return out;
}

void runTrials(const ExperimentConfig& cfg, const Preflight& pre, const std::set<std::string>& done,
               const RunOptions& opt, Recorder& recorder, RunTiming* timing) {
  std::vector<WorldJob> jobs;
  for (const PlannedTrial& t : plannedTrials(cfg, pre.shard, pre.shards)) {
    if (done.count(t.key)) continue;
    if (jobs.empty() || jobs.back().world != t.world) jobs.push_back(WorldJob{t.world, {}, {}});
    (pre.batches[t.planner] ? jobs.back().batch : jobs.back().cpu).push_back(t.planner);
  }
  Scheduler(cfg, pre, opt, recorder, timing).run(jobs);
}

}  // namespace rmpbench::run
