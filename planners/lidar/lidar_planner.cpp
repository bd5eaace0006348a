// lidar: the paper's LiDAR planner (docs/method.md §7). Scans of the true world by exact ray
// casting (LidarScanSource + CpuLidarScanner) at the sensor's rate, one obstacle RMP per returned
// beam, combined with the goal attractor (ObstacleReactivePolicy) and integrated in closed loop
// (simulateReactive) at the simulation step (100 Hz with dt_s = 0.01).
#include <algorithm>
#include <memory>
#include <vector>

#include "lidar/lidar_gpu.h"
#include "lidar/lidar_planner.h"
#include "rmpbench/core/param_archive.h"
#include "rmpbench/core/system.h"
#include "rmpbench/lidar/sensor.h"
#include "rmpbench/planners/planner.h"
#include "rmpbench/policy/presets.h"
#include "rmpbench/sim/lidar_source.h"
#include "rmpbench/sim/reactive.h"

namespace rmpbench {

namespace {

/// Times each policy call without the scan simulation inside it (sensing, not the robot's
/// compute): per-step evaluation times go into a buffer reserved once.
class TimedScanPolicy final : public ReactivePolicy {
 public:
  TimedScanPolicy(ReactivePolicy& inner, const double& scan_s, int max_steps)
      : inner_(inner), scan_s_(scan_s) {
    eval_s_.reserve(static_cast<size_t>(std::max(1, max_steps)));
  }
  Eigen::Vector3d acceleration(double t_s, const Eigen::Vector3d& x, const Eigen::Vector3d& v,
                               const Eigen::Vector3d& g) override {
    const double scan_before = scan_s_;
    const double t0 = monotonicSeconds();
    const Eigen::Vector3d a = inner_.acceleration(t_s, x, v, g);
    const double dt = monotonicSeconds() - t0 - (scan_s_ - scan_before);
    if (eval_s_.size() < eval_s_.capacity()) eval_s_.push_back(dt);
    return a;
  }
  std::vector<double>& evalSeconds() { return eval_s_; }

 private:
  ReactivePolicy& inner_;
  const double& scan_s_;
  std::vector<double> eval_s_;
};

/// Scanner decorator that adds up the seconds spent simulating scans.
class TimedScanner final : public LidarScanner {
 public:
  explicit TimedScanner(LidarScanner& inner) : inner_(inner) {}
  void scan(double t_s, const double x[3], const double v[3], uint64_t n, float* r) override {
    const double t0 = monotonicSeconds();
    inner_.scan(t_s, x, v, n, r);
    seconds += monotonicSeconds() - t0;
  }
  double seconds = 0;

 private:
  LidarScanner& inner_;
};

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const size_t i = static_cast<size_t>(pos);
  const double frac = pos - static_cast<double>(i);
  return i + 1 < v.size() ? v[i] + frac * (v[i + 1] - v[i]) : v[i];
}

class LidarPlanner final : public Planner {
 public:
  explicit LidarPlanner(const ParamValues& v)
      : policy_(policyParamsFrom(v)),
        model_(lidarSensorParamsFrom(v)),
        options_(paramsFrom<LidarPlannerOptions>(v)) {}

  PlanResult plan(const PlanningContext& ctx) override {
    CpuLidarScanner cpu(model_, *ctx.world, ctx.seed);
    TimedScanner scanner(cpu);
    LidarScanSource source(model_, scanner, policy_, options_.observation_period_s);
    ObstacleReactivePolicy reactive(policy_, source, 0.0);  // the source runs the sensor clock
    TimedScanPolicy timed(reactive, scanner.seconds, ctx.sim.max_steps);
    PlanResult r = simulateReactive(timed, ctx);
    // Planning time is the robot's compute; simulating the sensor is the simulator's.
    r.planning_time_s -= scanner.seconds;
    r.stats["timers"]["policy"] = r.stats["timers"]["policy"].get<double>() - scanner.seconds;
    r.stats["timers"]["scan"] = scanner.seconds;
    r.stats["beams"] = model_.beams();
    r.stats["scans"] = source.scans();
    r.stats["scans_seen"] = source.delivered();
    r.stats["policy_eval_s"] = {{"median", quantile(timed.evalSeconds(), 0.5)},
                                {"p90", quantile(timed.evalSeconds(), 0.9)}};
    return r;
  }

 private:
  PolicyParams policy_;
  LidarModel model_;
  LidarPlannerOptions options_;
};

}  // namespace

void registerLidarPlanner(PlannerRegistry& registry) {
  PlannerType t;
  t.type = "lidar";
  t.doc = "LiDAR RMP planner (paper §III-E): one obstacle RMP per beam of a simulated scan, no map";
  declareParams(t.schema, LidarPlannerOptions{});
  declareLidarSensorParams(t.schema);
  declarePolicyParams(t.schema, "lidar-paper");
  // The policy table's words are the map ray planner's; here the rays are the sensor's beams.
  t.schema
      .redescribe("radius_m",
                  "policy radius r: a beam's return at r or beyond gives no obstacle policy (the "
                  "beams reach max_range_m)",
                  "m")
      .redescribe("normalize_by_rays", "divide each A_obs by the beam count (channels × columns)",
                  "");
  t.make = [](const ParamValues& v) { return std::make_unique<LidarPlanner>(v); };
  t.make_batch = lidarBatchFactory();
  t.check = [](const ParamValues& v) {
    return lidarSensorConflict(lidarSensorParamsFrom(v), v.given());
  };  // whole trials on the GPU (lidar_gpu.cpp)
  registry.add(std::move(t));
}

}  // namespace rmpbench
