// Batch planners beside CPU planners (docs/architecture.md "Scheduling"): the batches of a chunk
// run on their own thread while the workers take the CPU trials; records equal those of an all-CPU
// run whatever the batch size; a stop during a batch finishes it and resume completes the run;
// a batch that throws is an error record per trial. The batch planner here is a test double that
// batches on the CPU (make_batch(Device::Cpu)), so no GPU is needed.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <filesystem>
#include <mutex>
#include <stdexcept>

#include "helpers.h"
#include "rmpbench/core/error.h"
#include "rmpbench/experiment/runner.h"
#include "rmpbench/planners/planner.h"

using namespace rmpbench;
using namespace rmpbench::test_support;
namespace fs = std::filesystem;

namespace {

/// What the test doubles do; set by each test before it runs.
struct Control {
  bool batching = true;                ///< make_batch(Cpu) gives a batch (false: CPU trials)
  bool gate = false;                   ///< the overlap handshake below
  bool batch_throws = false;           ///< planBatch throws
  std::atomic<bool>* stop = nullptr;   ///< set from inside the first planBatch
  std::atomic<int> launches{0};        ///< planBatch calls
  std::atomic<int> batch_contexts{0};  ///< contexts over all launches
  std::atomic<int> first_launch{0};    ///< contexts of the first launch

  // The handshake: a gated CPU trial waits until a batch has started; a gated batch waits until
  // a CPU trial has finished while it runs. Both hold only if the batch and the CPU trials run at
  // the same time: run one after the other, each wait runs out (kWait) and the flags stay false.
  std::mutex mu;
  std::condition_variable cv;
  bool batch_started = false, batch_running = false;
  int cpu_finished_during_batch = 0;
  bool overlap_seen = false;    ///< a batch saw a CPU trial finish while it ran
  bool cpu_waited_out = false;  ///< a CPU trial's wait for a batch ran out
};
Control g;
constexpr auto kWait = std::chrono::seconds(5);  // a deadlock guard, not a timing criterion

/// A CPU planner that, gated, waits for a batch to start and reports finishing during one.
class GatedPlanner final : public Planner {
 public:
  explicit GatedPlanner(std::unique_ptr<Planner> base) : base_(std::move(base)) {}
  PlanResult plan(const PlanningContext& ctx) override {
    if (g.gate) {
      std::unique_lock<std::mutex> lock(g.mu);
      if (!g.cv.wait_for(lock, kWait, [] { return g.batch_started; })) g.cpu_waited_out = true;
    }
    PlanResult r = base_->plan(ctx);
    if (g.gate) {
      std::lock_guard<std::mutex> lock(g.mu);
      if (g.batch_running) ++g.cpu_finished_during_batch;
      g.cv.notify_all();
    }
    return r;
  }

 private:
  std::unique_ptr<Planner> base_;
};

/// A batch on the CPU: the base planner on every context in turn, the same results as CPU trials.
class CpuBatch final : public BatchPlanner {
 public:
  explicit CpuBatch(std::unique_ptr<Planner> base) : base_(std::move(base)) {}
  std::vector<PlanResult> planBatch(const std::vector<const PlanningContext*>& ctxs) override {
    const int launch = g.launches.fetch_add(1);
    g.batch_contexts += static_cast<int>(ctxs.size());
    if (launch == 0) g.first_launch = static_cast<int>(ctxs.size());
    if (g.stop != nullptr) g.stop->store(true);  // Ctrl-C while the batch is in flight
    if (g.gate) {
      std::unique_lock<std::mutex> lock(g.mu);
      g.batch_started = g.batch_running = true;
      g.cv.notify_all();
      if (g.cv.wait_for(lock, kWait, [] { return g.cpu_finished_during_batch > 0; }))
        g.overlap_seen = true;
    }
    if (g.batch_throws) throw std::runtime_error("toy batch: device lost");
    std::vector<PlanResult> out;
    for (const PlanningContext* c : ctxs) out.push_back(base_->plan(*c));
    if (g.gate) {
      std::lock_guard<std::mutex> lock(g.mu);
      g.batch_running = false;
    }
    return out;
  }

 private:
  std::unique_ptr<Planner> base_;
};

/// The built-ins plus "rmp-ray-b" (rmp-ray with a CPU batch) and "esdf-g" (gated esdf).
const PlannerRegistry& registry() {
  static const PlannerRegistry r = [] {
    PlannerRegistry reg = PlannerRegistry::builtins();
    PlannerType b = reg.get("rmp-ray");
    b.type = "rmp-ray-b";
    const auto make = b.make;
    b.make_batch = [make](const ParamValues& v, Device d) -> std::unique_ptr<BatchPlanner> {
      if (d != Device::Cpu || !g.batching) return nullptr;
      return std::make_unique<CpuBatch>(make(v));
    };
    reg.add(b);
    reg.add(wrappedCpuType<GatedPlanner>(reg, "esdf", "esdf-g"));
    return reg;
  }();
  return r;
}

ExperimentConfig experiment() {
  const nlohmann::json doc = nlohmann::json::parse(R"({
    "name": "overlap",
    "world": {"generator": "reference", "obstacles": [10, 30], "seeds": {"first": 0, "count": 3}},
    "map": {"voxel_size": 0.25},
    "sim": {"max_steps": 400},
    "planners": [{"name": "rmp-b", "type": "rmp-ray-b", "rays": 64},
                 {"name": "esdf", "type": "esdf-g"},
                 {"name": "rmp-b16", "type": "rmp-ray-b", "rays": 16}]})");
  return parseExperiment(doc, "exp.json", ".", &registry());
}

void reset() {
  g.batching = true;
  g.gate = g.batch_throws = false;
  g.stop = nullptr;
  g.launches = g.batch_contexts = g.first_launch = 0;
  g.batch_started = g.batch_running = g.overlap_seen = g.cpu_waited_out = false;
  g.cpu_finished_during_batch = 0;
}

RunOptions options(const std::string& name) {
  RunOptions o;
  o.out_dir = tempDir(name);
  o.threads = 2;
  o.progress = false;
  o.device = "cpu";
  return o;
}

std::vector<nlohmann::json> runTrials(const ExperimentConfig& cfg, const RunOptions& o) {
  runExperiment(cfg, o);
  auto t = readTrials(o.out_dir + "/trials.jsonl");
  fs::remove_all(o.out_dir);
  return t;
}

}  // namespace

// Kills: the batches of a chunk run before or after its CPU trials on the same thread (today's
// runner before this change: a CPU trial waits for a batch that has not started, the batch waits
// for a CPU trial that cannot finish during it).
TEST(Overlap, BatchRunsWhileCpuTrialsFinish) {
  reset();
  g.gate = true;
  for (int threads : {1, 2}) {
    RunOptions o = options("overlap_gate");
    o.threads = threads;
    const auto t = runTrials(experiment(), o);
    EXPECT_EQ(t.size(), 18u);
    EXPECT_TRUE(g.overlap_seen) << threads << " threads";
    EXPECT_FALSE(g.cpu_waited_out) << threads << " threads";
    EXPECT_EQ(g.launches, 2) << "one launch per batch planner for the whole chunk";
    g.batch_started = g.overlap_seen = false;
    g.cpu_finished_during_batch = 0;
    g.launches = 0;
  }
}

// Kills: batch records that depend on the batch size or on running as a batch at all (a context
// pointing at the wrong world, a result given to the wrong trial), and chunks that lose or repeat
// trials.
TEST(Overlap, RecordsEqualAnAllCpuRunForEveryBatchSize) {
  reset();
  const ExperimentConfig cfg = experiment();
  g.batching = false;
  const auto cpu = runTrials(cfg, options("overlap_cpu"));
  EXPECT_EQ(g.launches, 0);
  ASSERT_EQ(cpu.size(), 18u);
  g.batching = true;
  for (int n : {1024, 4, 1}) {
    g.launches = g.batch_contexts = 0;
    RunOptions o = options("overlap_b" + std::to_string(n));
    o.batch_trials = n;
    const auto b = runTrials(cfg, o);
    EXPECT_EQ(g.batch_contexts, 12) << n;
    EXPECT_EQ(g.launches, 2 * ((6 + n - 1) / n)) << n;  // ceil(6 worlds / n) chunks x 2 planners
    EXPECT_EQ(deterministicView(b), deterministicView(cpu)) << "batch_trials " << n;
  }
  RunOptions bad = options("overlap_bad");
  bad.batch_trials = 0;
  EXPECT_THROW(runExperiment(cfg, bad), InputError);
}

// Kills: a stop request that drops the trials of the batch in flight, or records trials it never
// claimed; and a resume after it that differs from an uninterrupted run.
TEST(Overlap, StopDuringABatchFinishesItAndResumeCompletes) {
  reset();
  const ExperimentConfig cfg = experiment();
  const auto full = runTrials(cfg, options("overlap_full"));
  ASSERT_EQ(full.size(), 18u);

  std::atomic<bool> stop{false};
  RunOptions o = options("overlap_stop");
  o.batch_trials = 4;
  o.stop = &stop;
  reset();
  g.stop = &stop;  // set inside the first launch
  const nlohmann::json s = runExperiment(cfg, o);
  EXPECT_TRUE(s["interrupted"].get<bool>());
  EXPECT_EQ(g.launches, 1);  // no batch launched after the stop
  const auto part = readTrials(o.out_dir + "/trials.jsonl");
  EXPECT_EQ(s["trials_saved"].get<size_t>(), part.size());
  int batch_records = 0;
  for (const auto& t : part) batch_records += t["planner"] == "rmp-b" ? 1 : 0;
  EXPECT_EQ(batch_records, g.first_launch.load());  // the batch in flight was finished
  EXPECT_EQ(g.first_launch, 4);
  EXPECT_LT(part.size(), 18u);

  g.stop = nullptr;
  stop = false;
  o.resume = true;
  EXPECT_TRUE(runExperiment(cfg, o)["complete"].get<bool>());
  EXPECT_EQ(deterministicView(readTrials(o.out_dir + "/trials.jsonl")), deterministicView(full));
  fs::remove_all(o.out_dir);

  // The trial limit (a kill after N trials) with batches in flight, then resume.
  RunOptions l = options("overlap_limit");
  l.batch_trials = 4;
  l.limit_trials = 7;
  runExperiment(cfg, l);
  EXPECT_EQ(readTrials(l.out_dir + "/trials.jsonl").size(), 7u);
  l.limit_trials = -1;
  l.resume = true;
  runExperiment(cfg, l);
  EXPECT_EQ(deterministicView(readTrials(l.out_dir + "/trials.jsonl")), deterministicView(full));
  fs::remove_all(l.out_dir);
}

// Kills: a throwing batch that loses its trials, stops the run or spoils the CPU trials.
TEST(Overlap, ThrowingBatchIsAnErrorRecordPerTrial) {
  reset();
  g.batch_throws = true;
  const auto t = runTrials(experiment(), options("overlap_throw"));
  ASSERT_EQ(t.size(), 18u);
  for (const auto& r : t) {
    if (r["planner"] == "esdf") {
      EXPECT_NE(r["outcome"], "error") << r.dump();
    } else {
      EXPECT_EQ(r["outcome"], "error") << r.dump();
      EXPECT_EQ(r["error"], "toy batch: device lost");
      EXPECT_EQ(r["device"], "cpu");
    }
  }
}
