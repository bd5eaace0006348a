// ompl: sampling-based baselines from OMPL 1.5 (RRTConnect, RRT*, Informed RRT*, PRM) in the
// world's free interior. States are checked against the true world, motions exactly with the
// trial's collision checker (no sampling along motions), and every random stream is seeded from
// the trial seed per planner instance (RNG::setLocalSeed), so no process-wide OMPL seed is needed.
#include <ompl/base/MotionValidator.h>
#include <ompl/base/PlannerData.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/geometric/planners/rrt/InformedRRTstar.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>

#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <utility>

#include "rmpbench/core/error.h"
#include "rmpbench/core/param_archive.h"
#include "rmpbench/core/system.h"
#include "rmpbench/planners/planner.h"
#include "rmpbench/sim/collision.h"
#include "rmpbench/worlds/rng.h"
#include "rmpbench/worlds/world.h"

namespace rmpbench {

namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;

/// Goal threshold: the planners connect to the goal state itself, so this only absorbs rounding.
constexpr double kGoalThreshold_m = 1e-9;
/// Bisection stops when the unresolved part of a motion is shorter than this.
constexpr double kLastValidResolution_m = 1e-6;

Eigen::Vector3d toVector(const ob::State* s) {
  const double* v = s->as<ob::RealVectorStateSpace::StateType>()->values;
  return Eigen::Vector3d(v[0], v[1], v[2]);
}

/// A seed for OMPL's RNG (std::uint_fast32_t) from the trial seed and a stream index.
std::uint_fast32_t streamSeed(uint64_t trial_seed, uint64_t stream) {
  const auto s = static_cast<std::uint_fast32_t>(Rng::derive(trial_seed, stream) & 0xffffffffu);
  return s == 0 ? 1 : s;
}

/// An OMPL planner (or simplifier) whose own RNG is seeded per instance.
template <class Base>
class Seeded final : public Base {
 public:
  template <class... Args>
  explicit Seeded(std::uint_fast32_t seed, Args&&... args) : Base(std::forward<Args>(args)...) {
    this->rng_.setLocalSeed(seed);
  }
};

/// Uniform sampler of the box with a per-instance seed.
class SeededSampler final : public ob::RealVectorStateSampler {
 public:
  SeededSampler(const ob::StateSpace* space, std::uint_fast32_t seed)
      : ob::RealVectorStateSampler(space) {
    rng_.setLocalSeed(seed);
  }
};

/// Valid iff the robot sphere at the state is clear of the true world (a point robot: not
/// inside). Thread-safe (World queries are const).
class WorldValidityChecker final : public ob::StateValidityChecker {
 public:
  WorldValidityChecker(const ob::SpaceInformationPtr& si, const World& world, double radius_m)
      : ob::StateValidityChecker(si), world_(world.queries()), radius_m_(radius_m) {
    specs_.clearanceComputationType = world.geometry.isUnionOfPrimitives()
                                          ? ob::StateValidityCheckerSpecs::EXACT
                                          : ob::StateValidityCheckerSpecs::BOUNDED_APPROXIMATE;
  }
  bool isValid(const ob::State* s) const override {
    const Eigen::Vector3d p = toVector(s);
    return radius_m_ > 0 ? world_.signedDistance(p) > radius_m_ : !world_.isOccupied(p);
  }
  double clearance(const ob::State* s) const override {
    return world_.signedDistance(toVector(s)) - radius_m_;
  }

 private:
  const WorldQueries world_;  // checked once, not per state
  double radius_m_;
};

/// Checks whole motions with the trial's collision checker: exact, no resolution. Thread-safe.
class CheckerMotionValidator final : public ob::MotionValidator {
 public:
  CheckerMotionValidator(const ob::SpaceInformationPtr& si, const CollisionChecker& checker,
                         double radius_m)
      : ob::MotionValidator(si), checker_(checker), radius_m_(radius_m) {}

  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    return !collides(toVector(s1), toVector(s2));
  }

  /// On a collision, bisects for the longest free prefix (a free prefix stays free when
  /// shortened, so the predicate is monotone).
  bool checkMotion(const ob::State* s1, const ob::State* s2,
                   std::pair<ob::State*, double>& last_valid) const override {
    const Eigen::Vector3d a = toVector(s1), b = toVector(s2);
    if (!collides(a, b)) return true;
    const double length_m = (b - a).norm();
    double lo = 0.0, hi = 1.0;
    while ((hi - lo) * length_m > kLastValidResolution_m) {
      const double mid = 0.5 * (lo + hi);
      (collides(a, a + mid * (b - a)) ? hi : lo) = mid;
    }
    if (last_valid.first != nullptr)
      si_->getStateSpace()->interpolate(s1, s2, lo, last_valid.first);
    last_valid.second = lo;
    return false;
  }

  long checks() const { return checks_.load(); }

 private:
  bool collides(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const {
    ++checks_;
    return checker_.segmentCollides(a, b, radius_m_);
  }

  const CollisionChecker& checker_;
  double radius_m_;
  mutable std::atomic<long> checks_{0};  // PRM checks from two threads
};

enum class Algorithm { RRTConnect, RRTstar, InformedRRTstar, PRM };

/// The ompl planner's parameters, declared once (the algorithm list lives only here).
struct OmplOptions {
  Algorithm algorithm = Algorithm::RRTConnect;
  double time_limit_s = 1.0;
  bool simplify = false;
  double range_m = 0.0;
  double resolution = 0.01;
};

template <class V>
void visitParams(V& v, OmplOptions& o) {
  v.choice("algorithm", o.algorithm,
           {{"RRTConnect", Algorithm::RRTConnect},
            {"RRTstar", Algorithm::RRTstar},
            {"InformedRRTstar", Algorithm::InformedRRTstar},
            {"PRM", Algorithm::PRM}},
           "OMPL planner. RRTConnect stops at its first solution (deterministic for a seed); "
           "RRTstar, InformedRRTstar and PRM refine until time_limit_s");
  v.field("time_limit_s", o.time_limit_s, Range{1e-3, 3600.0}, "s",
          "wall-time budget of solve(), and separately of the simplifier");
  v.flag("simplify", o.simplify, "shorten and smooth an exact solution with OMPL's PathSimplifier");
  v.field("range_m", o.range_m, Range{0.0, 1e3}, "m",
          "longest tree extension (RRT family; PRM ignores it); 0 = OMPL's default, 0.2 of the "
          "space's maximum extent");
  v.field("resolution", o.resolution, Range{1e-6, 1.0}, "",
          "OMPL state-validity-checking resolution, a fraction of the space's maximum extent "
          "(OMPL's default 0.01). Motions are checked exactly, so this only tunes OMPL internals "
          "that count segments along a motion");
}

class OmplPlanner final : public Planner {
 public:
  explicit OmplPlanner(const ParamValues& v) : OmplPlanner(paramsFrom<OmplOptions>(v)) {}
  explicit OmplPlanner(const OmplOptions& o)
      : algorithm_name_(toJson(o).at("algorithm").get<std::string>()),
        algorithm_(o.algorithm),
        time_limit_s_(o.time_limit_s),
        simplify_(o.simplify),
        range_m_(o.range_m),
        resolution_(o.resolution) {
    static std::once_flag quiet;  // OMPL's log level is process-wide
    std::call_once(quiet, [] { ompl::msg::setLogLevel(ompl::msg::LOG_NONE); });
  }

  PlanResult plan(const PlanningContext& ctx) override {
    RMPB_CHECK(ctx.world != nullptr);
    const World& world = *ctx.world;
    RMPB_CHECK(ctx.checker != nullptr);  // the runner always provides it (planner.h)
    const CollisionChecker* checker = ctx.checker;
    const double radius_m = ctx.sim.robot_radius_m;

    PlanResult result;
    result.stats["algorithm"] = algorithm_name_;
    const Aabb interior = world.interior();
    if (!((interior.max.array() > interior.min.array()).all())) {
      result.stats["status"] = "empty interior";
      result.stats["exact_solution"] = false;
      return result;
    }

    // Space, validity, and seeded sampling (one stream per sampler the planner allocates).
    auto space = std::make_shared<ob::RealVectorStateSpace>(3);
    ob::RealVectorBounds bounds(3);
    for (int i = 0; i < 3; ++i) {
      bounds.setLow(i, interior.min[i]);
      bounds.setHigh(i, interior.max[i]);
    }
    space->setBounds(bounds);
    const uint64_t seed = ctx.seed;
    auto sampler_count = std::make_shared<std::atomic<uint64_t>>(0);
    space->setStateSamplerAllocator([seed, sampler_count](const ob::StateSpace* s) {
      return std::make_shared<SeededSampler>(s, streamSeed(seed, 16 + (*sampler_count)++));
    });
    auto si = std::make_shared<ob::SpaceInformation>(space);
    si->setStateValidityChecker(std::make_shared<WorldValidityChecker>(si, world, radius_m));
    auto motion_validator = std::make_shared<CheckerMotionValidator>(si, *checker, radius_m);
    si->setMotionValidator(motion_validator);
    si->setStateValidityCheckingResolution(resolution_);
    si->setup();

    auto pdef = std::make_shared<ob::ProblemDefinition>(si);
    ob::ScopedState<ob::RealVectorStateSpace> start(space), goal(space);
    for (int i = 0; i < 3; ++i) {
      start[i] = ctx.start_m[i];
      goal[i] = ctx.goal_m[i];
    }
    pdef->setStartAndGoalStates(start, goal, kGoalThreshold_m);
    auto objective = std::make_shared<ob::PathLengthOptimizationObjective>(si);
    pdef->setOptimizationObjective(objective);

    ob::PlannerPtr planner = makePlanner(si, streamSeed(seed, 0));
    planner->setProblemDefinition(pdef);

    planner->setup();
    const double t0 = monotonicSeconds();  // planning time = solve + simplify (docs/method.md §5)
    const ob::PlannerStatus status = planner->solve(time_limit_s_);
    const double t1 = monotonicSeconds();
    const bool exact = status == ob::PlannerStatus::EXACT_SOLUTION;

    double simplify_s = 0.0;
    if (status == ob::PlannerStatus::EXACT_SOLUTION ||
        status == ob::PlannerStatus::APPROXIMATE_SOLUTION) {
      auto& path = *pdef->getSolutionPath()->as<og::PathGeometric>();
      if (simplify_ && exact) {
        Seeded<og::PathSimplifier> simplifier(streamSeed(seed, 1), si, pdef->getGoal(), objective);
        simplifier.simplify(path, time_limit_s_);
        simplify_s = monotonicSeconds() - t1;
      }
      for (std::size_t i = 0; i < path.getStateCount(); ++i)
        result.path_m.push_back(toVector(path.getState(i)));
    }
    result.planning_time_s = (t1 - t0) + simplify_s;

    // Own verdict: OMPL found an exact solution. The runner judges the path once (collisions,
    // start, goal); planning_time_s is solve + simplify only (docs/method.md §5).
    result.outcome = exact ? Outcome::Success : Outcome::NoSolution;

    ob::PlannerData data(si);
    planner->getPlannerData(data);
    result.steps = static_cast<int>(data.numVertices());
    double length_m = 0.0;
    for (std::size_t i = 1; i < result.path_m.size(); ++i)
      length_m += (result.path_m[i] - result.path_m[i - 1]).norm();
    result.stats["status"] = status.asString();
    result.stats["exact_solution"] = exact;
    result.stats["states"] = data.numVertices();
    result.stats["motion_checks"] = motion_validator->checks();
    result.stats["solve_time_s"] = t1 - t0;
    result.stats["simplify_time_s"] = simplify_s;
    // The stages of planning_time_s, as the summary's timers_s takes them (docs/formats.md).
    result.stats["timers"] = {{"ompl/solve", t1 - t0}, {"ompl/simplify", simplify_s}};
    result.stats["waypoints"] = result.path_m.size();
    result.stats["path_length_m"] = length_m;
    return result;
  }

 private:
  ob::PlannerPtr makePlanner(const ob::SpaceInformationPtr& si, std::uint_fast32_t seed) const {
    switch (algorithm_) {
      case Algorithm::RRTConnect: {
        auto p = std::make_shared<Seeded<og::RRTConnect>>(seed, si);
        if (range_m_ > 0) p->setRange(range_m_);
        return p;
      }
      case Algorithm::RRTstar: {
        auto p = std::make_shared<Seeded<og::RRTstar>>(seed, si);
        if (range_m_ > 0) p->setRange(range_m_);
        return p;
      }
      case Algorithm::InformedRRTstar: {
        auto p = std::make_shared<Seeded<og::InformedRRTstar>>(seed, si);
        if (range_m_ > 0) p->setRange(range_m_);
        return p;
      }
      case Algorithm::PRM:
        return std::make_shared<Seeded<og::PRM>>(seed, si);
    }
    RMPB_CHECK(false);
    return nullptr;
  }

  std::string algorithm_name_;
  Algorithm algorithm_;
  double time_limit_s_;
  bool simplify_;
  double range_m_;
  double resolution_;
};

}  // namespace

void registerOmplPlanner(PlannerRegistry& registry) {
  PlannerType t;
  t.type = "ompl";
  t.doc =
      "OMPL 1.5 sampling-based planners in the free interior; states checked against the true "
      "world, motions exactly by the trial's collision checker";
  declareParams(t.schema, OmplOptions{});
  t.make = [](const ParamValues& v) -> std::unique_ptr<Planner> {
    return std::make_unique<OmplPlanner>(v);
  };
  t.simulated_time = false;  // steps are path vertices
  registry.add(std::move(t));
}

}  // namespace rmpbench
