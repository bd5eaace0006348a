#include "toy/toy_planner.h"

#include <memory>
#include <stdexcept>

namespace rmpbench::test_support {

namespace {

class ToyPlanner final : public Planner {
 public:
  explicit ToyPlanner(const ParamValues& v)
      : mode_(v.getString("mode")), points_(static_cast<int>(v.getInt("points"))) {}

  PlanResult plan(const PlanningContext& ctx) override {
    if (mode_ == "throw") throw std::runtime_error("toy planner: asked to throw");
    PlanResult r;
    r.outcome = Outcome::Success;  // always claimed: the runner must judge
    const double end = mode_ == "short" ? 0.5 : 1.0;
    if (mode_ != "empty")
      for (int i = 0; i < points_; ++i)
        r.path_m.push_back(ctx.start_m + (end * i / (points_ - 1)) * (ctx.goal_m - ctx.start_m));
    r.steps = static_cast<int>(r.path_m.size());
    r.stats["timers"] = {{"toy", 0.25 * points_}};
    return r;
  }

 private:
  std::string mode_;
  int points_;
};

}  // namespace

void registerToyPlanner(PlannerRegistry& registry) {
  PlannerType t;
  t.type = "toy";
  t.doc = "test planner: a straight line (or half of one, or nothing) always claimed as Success";
  t.schema.addChoice("mode", "straight", {"straight", "short", "empty", "throw"},
                     "what it returns");
  t.schema.addInt("points", 11, 2, 100000, "points of the line, start and end included");
  t.make = [](const ParamValues& v) -> std::unique_ptr<Planner> {
    return std::make_unique<ToyPlanner>(v);
  };
  registry.add(std::move(t));
}

}  // namespace rmpbench::test_support
