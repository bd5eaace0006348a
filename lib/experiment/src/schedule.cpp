// Scheduling: worlds in chunks; per world one TrialWorld shared by every planner. A chunk without
// batch trials runs on the worker threads: each builds a world's map and runs its CPU trials,
// and workers without a world left join one with trials left. A chunk with batch
// trials (at most RunOptions::batch_trials worlds, and a bounded map memory) builds its maps
// first; then one batch thread plans the chunk's batches, one planner (and sweep variant) at a
// time, while the workers run the chunk's CPU trials, so the device and the CPU overlap; each
// finished batch is judged and recorded by the workers, ahead of the CPU trials left. Every trial
// is claimed first (stop request, trial limit) and any exception becomes that trial's "error"
// record: one error capture for CPU and device. docs/architecture.md "Scheduling".
#include <algorithm>
#include <cmath>
#include <condition_variable>
#include <deque>
#include <memory>
#include <mutex>
#include <thread>
#include <tuple>

#include "rmpbench/core/error.h"
#include "rmpbench/core/fnv.h"
#include "rmpbench/core/system.h"
#include "run_parts.h"

namespace rmpbench::run {

namespace {

/// The trials left on one world: CPU planners and batch planners (indices into cfg.planners).
struct WorldJob {
  size_t world = 0;
  std::vector<size_t> cpu, batch;
};

/// The results of one batch launch, judged by the workers trial by trial.
struct BatchOut {
  size_t planner = 0;
  std::vector<size_t> owners;  ///< job index of each result
  std::vector<PlanResult> results;
  std::string error;  ///< the launch threw: every trial of it is an error record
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
    // Chunks: consecutive worlds; a chunk with batch trials holds at most batch_trials worlds
    // (so at most that many trials per launch) and kChunkMapBytes of maps, since its maps stay
    // alive until its batches are judged. CPU-only worlds need no chunking.
    const size_t max_worlds = static_cast<size_t>(std::max(1, opt_.batch_trials));
    size_t c0 = 0;
    while (c0 < jobs.size() && !stopped()) {
      size_t c1 = c0, batch_worlds = 0;
      double bytes = 0;
      for (; c1 < jobs.size(); ++c1) {
        const bool batch = !jobs[c1].batch.empty();
        // The one estimate of a map's memory (checkMapFits's, the preflight's).
        const double b =
            mapMemoryBytes(*pre_.worlds[jobs[c1].world], mapFor(cfg_, cfg_.worlds[jobs[c1].world]));
        if (batch && batch_worlds > 0 && (batch_worlds >= max_worlds || bytes + b > kChunkMapBytes))
          break;
        batch_worlds += batch ? 1 : 0;
        bytes += b;
      }
      const std::vector<WorldJob> chunk(jobs.begin() + c0, jobs.begin() + c1);
      if (batch_worlds == 0)
        runCpuChunk(chunk);
      else
        runBatchChunk(chunk);
      c0 = c1;
    }
  }

  /// Map memory of one chunk with batch trials (our choice: 2 GiB, e.g. 1 900 maps of 50³ voxels
  /// at kMapBytesPerVoxel, 9 bytes a voxel).
  static constexpr double kChunkMapBytes = 2.0 * (1 << 30);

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

  const char* batchDevice() const { return pre_.use_gpu ? "gpu" : "cpu"; }

  std::unique_ptr<TrialWorld> build(const WorldJob& job, std::string& error) {
    try {
      const RunTiming::Clock clock(timing_, RunTiming::kMaps);
      // A stop ends the map being built (MapCancelled, no trial of it is claimed after a stop).
      MapOptions map = mapFor(cfg_, cfg_.worlds[job.world]);
      map.cancel = opt_.stop;
      return buildTrialWorld(*pre_.worlds[job.world], map, cfg_.checker);
    } catch (const std::exception& e) {
      error = e.what();
    }
    return nullptr;
  }

  /// Worlds without batch trials. Each worker takes the next world, builds its map (so the map
  /// builds of different worlds run in parallel) and runs the world's trials; a worker that
  /// finds no world left joins the oldest world with trials left and takes its trials too, so an
  /// experiment of one world (or the last worlds of a run) spreads over every thread. A world's
  /// map is dropped when its last trial is recorded; at most one map per worker is alive.
  void runCpuChunk(const std::vector<WorldJob>& jobs) {
    struct Slot {
      std::mutex mu;  // guards built, tw, error
      std::condition_variable cv;
      bool built = false;
      std::shared_ptr<const TrialWorld> tw;
      std::string error;
      std::atomic<size_t> next{0};  // the next of the world's trials to take
      std::atomic<size_t> left{0};  // trials of the world not yet done
    };
    std::vector<Slot> slots(jobs.size());
    for (size_t k = 0; k < jobs.size(); ++k) slots[k].left = jobs[k].cpu.size();
    std::atomic<size_t> next_world{0};
    std::atomic<bool> failed{false};  // a worker threw (e.g. trials.jsonl unwritable): all stop
    const auto halt = [&] { return failed.load() || stopped(); };

    // The trials of world k this worker can take, until none is left (or the run stops).
    const auto runTrialsOf = [&](size_t k, int thread) {
      Slot& slot = slots[k];
      std::shared_ptr<const TrialWorld> tw;
      std::string error;
      {
        std::unique_lock<std::mutex> lock(slot.mu);
        slot.cv.wait(lock, [&] { return slot.built; });
        tw = slot.tw;
        error = slot.error;
      }
      for (size_t t; !halt() && (t = slot.next.fetch_add(1)) < jobs[k].cpu.size();) {
        const size_t pi = jobs[k].cpu[t];
        if (claim())
          record(
              withPoint(cpuTrial(pi, jobs[k].world, tw.get(), error, thread), pi, jobs[k].world));
        if (slot.left.fetch_sub(1) == 1) {
          std::lock_guard<std::mutex> lock(slot.mu);
          slot.tw.reset();  // the world's last trial: its map goes
        }
      }
    };

    parallelFor(static_cast<size_t>(pre_.threads), pre_.threads, [&](size_t, int thread) {
      try {
        for (size_t k; !halt() && (k = next_world.fetch_add(1)) < jobs.size();) {
          Slot& slot = slots[k];
          std::string error;
          std::unique_ptr<TrialWorld> built = build(jobs[k], error);  // no lock held
          {
            std::lock_guard<std::mutex> lock(slot.mu);
            slot.tw = std::move(built);
            slot.error = error;
            slot.built = true;
          }
          slot.cv.notify_all();
          runTrialsOf(k, thread);
        }
        // No world left to build: help with the oldest worlds that still have trials to take
        // (each claimed by a worker, so each is built or being built).
        for (size_t k = 0; k < jobs.size() && !halt(); ++k)
          if (slots[k].next.load() < jobs[k].cpu.size()) runTrialsOf(k, thread);
      } catch (...) {
        failed = true;
        for (auto& slot : slots) {  // a joiner waiting for a build that will not come
          std::lock_guard<std::mutex> lock(slot.mu);
          slot.built = true;
          slot.cv.notify_all();
        }
        throw;
      }
    });
  }

  /// Worlds with batch trials: maps first, then the batch thread and the CPU workers at once.
  void runBatchChunk(const std::vector<WorldJob>& jobs) {
    worlds_.clear();
    worlds_.resize(jobs.size());
    build_error_.assign(jobs.size(), std::string());
    parallelFor(jobs.size(), pre_.threads, [&](size_t k, int) {
      if (!stopped()) worlds_[k] = build(jobs[k], build_error_[k]);
    });
    cpu_tasks_.clear();
    for (size_t k = 0; k < jobs.size(); ++k)
      for (size_t pi : jobs[k].cpu) cpu_tasks_.emplace_back(k, pi);
    next_cpu_ = 0;
    judge_.clear();
    batches_done_ = abort_ = false;

    std::exception_ptr batch_error;
    std::thread batch_thread([&] {
      try {
        runBatches(jobs);
      } catch (...) {
        batch_error = std::current_exception();
      }
      std::lock_guard<std::mutex> lock(mu_);
      batches_done_ = true;
      cv_.notify_all();
    });
    try {
      parallelFor(static_cast<size_t>(pre_.threads), pre_.threads, [&](size_t, int thread) {
        try {
          work(jobs, thread);
        } catch (...) {  // e.g. trials.jsonl unwritable: every worker stops, the batch thread
          std::lock_guard<std::mutex> lock(mu_);  // after its launch in flight
          abort_ = true;
          cv_.notify_all();
          throw;
        }
      });
    } catch (...) {
      batch_thread.join();
      throw;
    }
    batch_thread.join();
    if (batch_error) std::rethrow_exception(batch_error);
    worlds_.clear();
  }

  /// A worker of a batch chunk: judges finished batches first, then takes CPU trials, until the
  /// batch thread is done and nothing is left.
  void work(const std::vector<WorldJob>& jobs, int thread) {
    bool cpu_open = true;  // this worker still takes CPU trials (false once a claim fails)
    for (;;) {
      std::shared_ptr<const BatchOut> out;
      size_t index = 0, cpu = cpu_tasks_.size();
      {
        std::unique_lock<std::mutex> lock(mu_);
        cv_.wait(lock, [&] {
          return abort_ || !judge_.empty() || (cpu_open && next_cpu_ < cpu_tasks_.size()) ||
                 batches_done_;
        });
        if (abort_) return;
        if (!judge_.empty()) {
          std::tie(out, index) = judge_.front();
          judge_.pop_front();
        } else if (cpu_open && next_cpu_ < cpu_tasks_.size()) {
          cpu = next_cpu_++;
        } else {
          return;  // batches done, nothing to judge, no CPU trial left
        }
      }
      if (out) {
        judgeBatchTrial(jobs, *out, index);
      } else if (!claim()) {
        cpu_open = false;
      } else {
        const auto [k, pi] = cpu_tasks_[cpu];
        record(withPoint(cpuTrial(pi, jobs[k].world, worlds_[k].get(), build_error_[k], thread), pi,
                         jobs[k].world));
      }
    }
  }

  /// The batch thread: one launch per planner and sim variant of a sweep (a batch runs under one
  /// SimSettings), in planner order; each launch's trials are handed to the workers to judge.
  void runBatches(const std::vector<WorldJob>& jobs) {
    std::vector<int> envs;
    for (const auto& j : jobs)
      if (!j.batch.empty() &&
          std::find(envs.begin(), envs.end(), cfg_.worlds[j.world].env) == envs.end())
        envs.push_back(cfg_.worlds[j.world].env);
    for (size_t pi = 0; pi < cfg_.planners.size(); ++pi)
      for (int env : envs) {
        {
          std::lock_guard<std::mutex> lock(mu_);
          if (abort_) return;
        }
        batchTrials(pi, env, jobs);
      }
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

  /// Claims and launches the batch of planner `pi` on the chunk's worlds of sim variant `env`.
  void batchTrials(size_t pi, int env, const std::vector<WorldJob>& jobs) {
    const PlannerConfig& pc = cfg_.planners[pi];
    std::vector<PlanningContext> ctxs;
    auto out = std::make_shared<BatchOut>();
    out->planner = pi;
    for (size_t k = 0; k < jobs.size(); ++k) {
      if (cfg_.worlds[jobs[k].world].env != env ||
          std::find(jobs[k].batch.begin(), jobs[k].batch.end(), pi) == jobs[k].batch.end())
        continue;
      if (!claim()) break;
      if (!worlds_[k]) {
        record(
            withPoint(errorRecord(pc, cfg_.worlds[jobs[k].world], build_error_[k], batchDevice()),
                      pi, jobs[k].world));
        continue;
      }
      const WorldSpec& spec = cfg_.worlds[jobs[k].world];
      ctxs.push_back(worlds_[k]->context(simFor(cfg_, spec), trialSeed(pc, spec)));
      out->owners.push_back(k);
    }
    if (ctxs.empty()) return;
    std::vector<const PlanningContext*> ptrs;
    for (const auto& c : ctxs) ptrs.push_back(&c);
    try {
      const RunTiming::Clock clock(timing_, RunTiming::kGpuBatches);
      out->results = pre_.batches[pi]->planBatch(ptrs);
      RMPB_CHECK(out->results.size() == ptrs.size());
    } catch (const std::exception& e) {
      out->error = e.what();
    }
    std::lock_guard<std::mutex> lock(mu_);
    for (size_t i = 0; i < out->owners.size(); ++i) judge_.emplace_back(out, i);
    cv_.notify_all();
  }

  void judgeBatchTrial(const std::vector<WorldJob>& jobs, const BatchOut& out, size_t i) {
    const PlannerConfig& pc = cfg_.planners[out.planner];
    const size_t k = out.owners[i];
    const WorldSpec& spec = cfg_.worlds[jobs[k].world];
    nlohmann::json r;
    {
      const RunTiming::Clock clock(timing_, RunTiming::kJudging);
      r = out.error.empty()
              ? trialRecord(cfg_, pc, spec, *worlds_[k], out.results[i], batchDevice())
              : errorRecord(pc, spec, out.error, batchDevice());
    }
    record(withPoint(std::move(r), out.planner, jobs[k].world));
  }

  const ExperimentConfig& cfg_;
  const Preflight& pre_;
  const RunOptions& opt_;
  Recorder& recorder_;
  RunTiming* timing_;
  std::atomic<long long> budget_;
  std::vector<std::vector<std::unique_ptr<Planner>>> instances_;  // [thread][planner]

  // The chunk with batch trials in progress (runBatchChunk).
  std::vector<std::unique_ptr<TrialWorld>> worlds_;  // per job; null = not built
  std::vector<std::string> build_error_;
  std::vector<std::pair<size_t, size_t>> cpu_tasks_;  // (job, planner), world-major
  std::mutex mu_;                                     // guards the members below
  std::condition_variable cv_;
  size_t next_cpu_ = 0;
  std::deque<std::pair<std::shared_ptr<const BatchOut>, size_t>> judge_;
  bool batches_done_ = false;
  bool abort_ = false;  // a worker threw: everyone stops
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
        const uint64_t h = fnv1a64(t.key);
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
