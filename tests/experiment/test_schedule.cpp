// CPU scheduling within a world (docs/architecture.md "Scheduling"): a world's trials spread over
// the workers, so an experiment of one world runs on every thread, with the records of a
// one-thread run. The planner here is a test double around esdf whose trials meet: each waits
// until a second trial is planning at the same time. Run one after the other, each wait runs out
// (a deadlock guard, not a timing criterion) and no meeting is seen.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <filesystem>
#include <fstream>
#include <mutex>

#include "helpers.h"
#include "rmpbench/experiment/runner.h"
#include "rmpbench/planners/planner.h"

using namespace rmpbench;
using namespace rmpbench::test_support;
namespace fs = std::filesystem;

namespace {

struct Meeting {
  bool on = false;  ///< the trials wait for each other
  std::mutex mu;
  std::condition_variable cv;
  int inside = 0;      ///< trials planning now
  bool met = false;    ///< two trials were planning at once
  int waited_out = 0;  ///< trials whose wait for a second one ran out
};
Meeting m;
constexpr auto kWait = std::chrono::seconds(5);  // a deadlock guard, not a timing criterion

class MeetingPlanner final : public Planner {
 public:
  explicit MeetingPlanner(std::unique_ptr<Planner> base) : base_(std::move(base)) {}
  PlanResult plan(const PlanningContext& ctx) override {
    if (m.on) {
      std::unique_lock<std::mutex> lock(m.mu);
      ++m.inside;
      m.cv.notify_all();
      if (m.cv.wait_for(lock, kWait, [] { return m.inside >= 2 || m.met; }))
        m.met = true;
      else
        ++m.waited_out;
    }
    PlanResult r = base_->plan(ctx);
    if (m.on) {
      std::lock_guard<std::mutex> lock(m.mu);
      --m.inside;
    }
    return r;
  }

 private:
  std::unique_ptr<Planner> base_;
};

const PlannerRegistry& registry() {
  static const PlannerRegistry r = [] {
    PlannerRegistry reg = PlannerRegistry::builtins();
    reg.add(wrappedCpuType<MeetingPlanner>(reg, "esdf", "esdf-meet"));
    return reg;
  }();
  return r;
}

ExperimentConfig oneWorld() {
  const nlohmann::json doc = nlohmann::json::parse(R"({
    "name": "one-world",
    "world": {"generator": "reference", "obstacles": [20], "seeds": {"first": 4, "count": 1}},
    "map": {"voxel_size": 0.25},
    "sim": {"max_steps": 400},
    "planners": [{"name": "a", "type": "esdf-meet"},
                 {"name": "b", "type": "esdf-meet"}]})");
  return parseExperiment(doc, "exp.json", ".", &registry());
}

std::vector<nlohmann::json> runOn(int threads, nlohmann::json* summary) {
  RunOptions o;
  o.out_dir = tempDir("schedule" + std::to_string(threads));
  o.threads = threads;
  o.progress = false;
  o.device = "cpu";
  runExperiment(oneWorld(), o);
  auto t = readTrials(o.out_dir + "/trials.jsonl");
  std::ifstream in(o.out_dir + "/summary.json");
  *summary = nlohmann::json::parse(in);
  fs::remove_all(o.out_dir);
  return t;
}

}  // namespace

// Kills: a thread count capped at the number of worlds, or a world's trials kept on one worker
// (the runner before this change ran this experiment's two trials one after the other).
TEST(Schedule, OneWorldsTrialsRunOnEveryWorker) {
  nlohmann::json one_summary, two_summary;
  m.on = false;
  const auto one = runOn(1, &one_summary);
  m.on = true;
  m.met = false;
  m.waited_out = 0;
  const auto two = runOn(2, &two_summary);
  m.on = false;
  ASSERT_EQ(one.size(), 2u);
  EXPECT_EQ(two_summary["build"]["threads"], 2) << two_summary["build"].dump();
  EXPECT_TRUE(m.met) << "the two trials of the one world never planned at the same time";
  EXPECT_EQ(m.waited_out, 0);
  EXPECT_EQ(deterministicView(one), deterministicView(two));
}
