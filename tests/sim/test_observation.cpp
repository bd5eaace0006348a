// Observations and their sources: the observation clock's exact rule, held observations between
// observations, the ESDF pair on a plane field against hand-derived forces, and the field-ray
// source against the accumulator.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "rmpbench/map/voxel_map.h"
#include "rmpbench/policy/observation.h"
#include "rmpbench/policy/presets.h"
#include "rmpbench/sim/collision.h"
#include "rmpbench/sim/field_sources.h"
#include "rmpbench/sim/reactive.h"
#include "rmpbench/worlds/world.h"

using namespace rmpbench;

namespace {

/// Steps k in [0, steps) at which the clock of period P observes with control step dt.
std::vector<int> dueSteps(double period_s, double dt_s, int steps) {
  ObservationClock clock;
  clock.period_s = period_s;
  std::vector<int> out;
  for (int k = 0; k < steps; ++k)
    if (clock.due(static_cast<double>(k) * dt_s)) out.push_back(k);
  return out;
}

}  // namespace

TEST(ObservationClock, ZeroPeriodObservesEveryStep) {
  EXPECT_EQ(dueSteps(0, 0.06, 50).size(), 50u);
}

TEST(ObservationClock, PeriodBelowTheStepObservesEveryStep) {
  EXPECT_EQ(dueSteps(0.004, 0.01, 300).size(), 300u);
  EXPECT_EQ(dueSteps(0.01, 0.01, 300).size(), 300u);  // P = dt exactly
}

TEST(ObservationClock, WholeMultipleOfTheStepObservesEveryMthStep) {
  // P = 5·dt: k = 0, 5, 10, … (ceil(K/5) observations), although k·0.01/0.05 rounds below an
  // integer for some k.
  const std::vector<int> due = dueSteps(0.05, 0.01, 1000);
  ASSERT_EQ(due.size(), 200u);
  for (size_t i = 0; i < due.size(); ++i) EXPECT_EQ(due[i], static_cast<int>(5 * i));
  // 100 Hz control, 20 Hz and 10 Hz sensors (the LiDAR case).
  EXPECT_EQ(dueSteps(0.05, 0.01, 1001).size(), 201u);
  EXPECT_EQ(dueSteps(0.1, 0.01, 999).size(), 100u);
}

TEST(ObservationClock, FractionalRatioFollowsTheTickRule) {
  // dt = 0.06 s, P = 0.1 s: tick(k) = floor(0.6·k), computed exactly in integers; an observation
  // at every step where the tick changes (k = 0, 2, 4, 5, 7, 9, 10, …). 0.3/0.1 rounds to
  // 2.9999999999999996: without the 1e-9 the observation of k = 5 would come a step late.
  const std::vector<int> due = dueSteps(0.1, 0.06, 100);
  std::vector<int> expected;
  for (int k = 0; k < 100; ++k)
    if (k == 0 || (6 * k) / 10 > (6 * (k - 1)) / 10) expected.push_back(k);
  EXPECT_EQ(due, expected);
  // floor((K − 1)·dt/P + 1e-9) + 1.
  EXPECT_EQ(due.size(), static_cast<size_t>(std::floor(99 * 0.06 / 0.1 + 1e-9) + 1));
  EXPECT_EQ(due.size(), 60u);
}

namespace {

/// A source that counts its calls and remembers which observation each sum was taken from.
class RecordingSource final : public ObstacleSource {
 public:
  void observe(double t_s, Vec3f x_m) override {
    observed_t.push_back(t_s);
    observed_x.push_back(x_m.x);
  }
  RmpSum obstacleSum(Vec3f, Vec3f) override {
    held_index.push_back(static_cast<int>(observed_t.size()) - 1);
    return RmpSum{};
  }
  void copyObservation(Observation& out) const override { out = Observation{}; }
  std::vector<double> observed_t;
  std::vector<float> observed_x;
  std::vector<int> held_index;  ///< per obstacleSum call: index of the held observation
};

class FreeChecker final : public CollisionChecker {
 public:
  bool segmentCollides(const Eigen::Vector3d&, const Eigen::Vector3d&, double) const override {
    return false;
  }
  std::string name() const override { return "free"; }
};

}  // namespace

TEST(ObstacleReactivePolicy, ObservesAtTheSensorRateAndHoldsInBetween) {
  // dt = 0.06 s, P = 0.3 s = 5 steps over 200 steps: observations at k = 0, 5, …, 195 (40 =
  // floor(199·0.06/0.3 + 1e-9) + 1), taken at t = k·dt from the state of that step, and every
  // step's sum comes from the latest one.
  SimSettings sim;
  sim.max_steps = 200;
  sim.stuck_window_steps = 1000;
  FreeChecker checker;
  PlanningContext ctx;
  ctx.checker = &checker;
  ctx.start_m = Eigen::Vector3d(1, 1, 1);
  ctx.goal_m = Eigen::Vector3d(30, 1, 1);
  ctx.sim = sim;
  RecordingSource source;
  ObstacleReactivePolicy policy(PolicyParams{}, source, 0.3);
  const PlanResult r = simulateReactive(policy, ctx);
  ASSERT_EQ(r.steps, 200);
  ASSERT_EQ(policy.observations(), 40);
  ASSERT_EQ(source.observed_t.size(), 40u);
  for (int j = 0; j < 40; ++j) {
    EXPECT_EQ(source.observed_t[j], static_cast<double>(5 * j) * sim.dt_s);
    EXPECT_EQ(source.observed_x[j], static_cast<float>(r.path_m[5 * j].x()));
  }
  ASSERT_EQ(source.held_index.size(), 200u);
  for (int k = 0; k < 200; ++k) EXPECT_EQ(source.held_index[k], k / 5) << "step " << k;

  RecordingSource every;
  ObstacleReactivePolicy each_step(PolicyParams{}, every, 0.0);
  simulateReactive(each_step, ctx);
  EXPECT_EQ(each_step.observations(), 200);
}

namespace {

/// A plane obstacle filling x < 1 m: d(x) = x − 1 at the voxel centres of a 40×10×10 grid of
/// 0.1 m voxels (a linear field, so trilinear lookups and central differences are exact up to
/// float rounding: ∇d = (1, 0, 0)).
struct PlaneField {
  std::vector<float> data;
  FieldView view;
  PlaneField() {
    GridSpec g;
    g.nx = 40;
    g.ny = 10;
    g.nz = 10;
    g.voxel_size_m = 0.1;
    data.resize(g.count());
    for (int i = 0; i < g.nx; ++i)
      for (int j = 0; j < g.ny; ++j)
        for (int k = 0; k < g.nz; ++k)
          data[(static_cast<size_t>(i) * g.ny + j) * g.nz + k] =
              static_cast<float>((i + 0.5) * 0.1 - 1.0);
    view = makeFieldView(g, data.data());
  }
};

PolicyParams planeParams() {
  PolicyParams p;  // the paper's map values, stated here so the hand derivation is self-contained
  p.alpha = 10;
  p.beta = 15;
  p.c_attractor = 0.2f;
  p.c_obstacle = 0.2f;
  p.eta_rep = 88;
  p.nu_rep_m = 1.4f;
  p.eta_damp = 140;
  p.nu_damp_m = 1.2f;
  p.eps_damp = 0.1f;
  p.radius_m = 2.4f;
  p.metric = MetricKind::Full;
  return p;
}

/// The obstacle RMP of a plane at distance d (∇d = +x) for the robot moving with v, derived by
/// hand from docs/method.md §1: f = (η_rep·e^{−d/ν_rep} + η_damp/(max(d,0)/ν_damp + ε)·c²)·x̂
/// with closing speed c = max(0, −v_x); metric A = w_r(d)·s(f)s(f)ᵀ = w_r·(|f|/h(|f|))²·x̂x̂ᵀ.
/// Returns A_xx and (A·f)_x (all other entries are zero).
void planeRmp(const PolicyParams& p, double d, double v_x, double* a_xx, double* af_x) {
  const double f_rep = p.eta_rep * std::exp(-d / p.nu_rep_m);
  const double closing = std::max(0.0, -v_x);
  const double f_damp =
      p.eta_damp / (std::max(d, 0.0) / p.nu_damp_m + p.eps_damp) * closing * closing;
  const double f = f_rep + f_damp;
  const double c = p.c_obstacle;
  const double h = f + c * std::log1p(std::exp(-2 * c * f));
  const double q = d / p.radius_m;
  const double w = d >= p.radius_m ? 0.0 : (d <= 0 ? 1.0 : q * q - 2 * q + 1);
  *a_xx = w * (f / h) * (f / h);
  *af_x = *a_xx * f;
}

}  // namespace

TEST(EsdfPair, PlaneFieldGivesTheHandDerivedObstacleTerm) {
  const PlaneField plane;
  const PolicyParams p = planeParams();
  struct Case {
    float x;    // robot x (m); d = x − 1
    float v_x;  // velocity toward (−) or away from (+) the plane
  };
  for (const Case c :
       {Case{1.83f, -0.6f}, Case{1.43f, 0.5f}, Case{2.87f, -1.5f}, Case{0.85f, -0.2f}}) {
    SCOPED_TRACE("x = " + std::to_string(c.x) + ", v_x = " + std::to_string(c.v_x));
    for (const bool trilinear : {true, false}) {
      EsdfPairSource source(p, trilinear, plane.view);
      const Vec3f x{c.x, 0.52f, 0.47f}, v{c.v_x, 0.3f, -0.1f};
      source.observe(0.0, x);
      Observation obs;
      source.copyObservation(obs);
      ASSERT_EQ(obs.dir_W.size(), 1u);
      // Toward the obstacle: −∇d̂ = −x̂.
      EXPECT_EQ(obs.dir_W[0].x, -1.f);
      EXPECT_EQ(obs.dir_W[0].y, 0.f);
      EXPECT_EQ(obs.dir_W[0].z, 0.f);
      const double d = obs.distance_m[0];
      // The voxel centre's value (nearest) or the exact plane distance (trilinear).
      const double d_expected = trilinear ? c.x - 1.0 : (std::floor(c.x / 0.1) + 0.5) * 0.1 - 1.0;
      EXPECT_NEAR(d, d_expected, 1e-6);
      double a_xx, af_x;
      planeRmp(p, d, c.v_x, &a_xx, &af_x);
      const RmpSum s = source.obstacleSum(x, v);
      EXPECT_NEAR(s.A[0], a_xx, 1e-5 * a_xx);
      EXPECT_NEAR(s.Af[0], af_x, 1e-5 * std::abs(af_x));
      EXPECT_GT(s.Af[0], 0.0);  // pushes away from the plane (+x)
      for (int k : {1, 2, 3, 4, 5}) EXPECT_EQ(s.A[k], 0.0) << k;
      EXPECT_EQ(s.Af[1], 0.0);
      EXPECT_EQ(s.Af[2], 0.0);
      // As the planner combines it: f = (I + A)⁺(f_a + A·f); only x is coupled.
      const Eigen::Vector3d goal(3.2, 0.52, 0.47);
      ObstacleReactivePolicy policy(p, source, 0.0);
      const Eigen::Vector3d xd(c.x, 0.52, 0.47), vd(c.v_x, 0.3, -0.1);
      const Eigen::Vector3d acc = policy.acceleration(0.0, xd, vd, goal);
      const Eigen::Vector3d to_goal = goal - xd;
      const double ca = p.c_attractor, n = to_goal.norm();
      const Eigen::Vector3d fa =
          p.alpha * to_goal / (n + ca * std::log1p(std::exp(-2 * ca * n))) - p.beta * vd;
      EXPECT_NEAR(acc.x(), (fa.x() + af_x) / (1 + a_xx), 1e-4 * (1 + std::abs(acc.x())));
      EXPECT_NEAR(acc.y(), fa.y(), 1e-4);
      EXPECT_NEAR(acc.z(), fa.z(), 1e-4);
    }
  }
}

TEST(EsdfPair, BeyondTheRadiusThereIsNoPair) {
  const PlaneField plane;
  EsdfPairSource source(planeParams(), true, plane.view);
  source.observe(0.0, Vec3f{3.5f, 0.5f, 0.5f});  // d = 2.5 ≥ r = 2.4
  Observation obs;
  source.copyObservation(obs);
  EXPECT_TRUE(obs.dir_W.empty());
  const RmpSum s = source.obstacleSum(Vec3f{3.5f, 0.5f, 0.5f}, Vec3f{-1, 0, 0});
  for (double a : s.A) EXPECT_EQ(a, 0.0);
  for (double af : s.Af) EXPECT_EQ(af, 0.0);
}

TEST(EsdfPair, HeldPairIsUsedUntilTheNextObservation) {
  const PlaneField plane;
  const PolicyParams p = planeParams();
  EsdfPairSource source(p, true, plane.view);
  source.observe(0.0, Vec3f{1.5f, 0.5f, 0.5f});
  const RmpSum held = source.obstacleSum(Vec3f{2.5f, 0.5f, 0.5f}, Vec3f{-0.4f, 0, 0});
  double a_xx, af_x;
  planeRmp(p, 0.5, -0.4, &a_xx, &af_x);  // d of the observation, v of now
  EXPECT_NEAR(held.A[0], a_xx, 1e-5 * a_xx);
  EXPECT_NEAR(held.Af[0], af_x, 1e-5 * af_x);
}

namespace {

World oneSphereWorld() {
  World w;
  w.bounds = {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(6.4, 6.4, 6.4)};
  w.wall_thickness_m = 0.2;
  w.geometry = CsgNode::combine(CsgOp::Union, {CsgNode::sphere({3.2, 3.0, 3.1}, 1.0)});
  return w;
}

}  // namespace

TEST(FieldRaySource, HeldObservationIsTracedFromItsOrigin) {
  const World w = oneSphereWorld();
  const VoxelMap map = buildMap(w, MapOptions{});
  const PolicyParams p = policyPreset("paper");
  const RayPolicyCpu rays(1024, p, defaultRaycastParams(p, 0.2));
  FieldRaySource source(rays, map.esdfView());
  const Vec3f x0{1.6f, 2.9f, 3.0f}, x1{1.9f, 3.1f, 2.8f}, v{0.7f, 0.1f, -0.2f};
  source.observe(0.0, x0);
  const RmpSum held = source.obstacleSum(x1, v);
  const RmpSum at_x0 = rays.evaluate(map.esdfView(), x0, v).obstacles;
  const RmpSum at_x1 = rays.evaluate(map.esdfView(), x1, v).obstacles;
  for (int k = 0; k < 6; ++k) EXPECT_EQ(held.A[k], at_x0.A[k]) << k;  // bit for bit
  for (int k = 0; k < 3; ++k) EXPECT_EQ(held.Af[k], at_x0.Af[k]) << k;
  EXPECT_NE(held.A[0], at_x1.A[0]);  // not the current position's

  // The pairs of the observation, summed by the one accumulator, give the same sum: the same
  // float operations except the SIMD path's own e^x and ln(1 + x) (an ulp or two per term), the
  // double sums in another order; 1e-6 of the sums' size.
  Observation obs;
  source.copyObservation(obs);
  ASSERT_EQ(static_cast<int>(obs.dir_W.size()), source.raysHit());
  ASSERT_GT(obs.dir_W.size(), 100u);
  EXPECT_EQ(obs.scale, 1.f / 1024);
  RmpSum acc;
  accumulateObservation(p, obs.view(), v, &acc);
  const double a_size = std::abs(held.A[0]) + std::abs(held.A[3]) + std::abs(held.A[5]);
  const double f_size = std::abs(held.Af[0]) + std::abs(held.Af[1]) + std::abs(held.Af[2]);
  for (int k = 0; k < 6; ++k) EXPECT_NEAR(acc.A[k], held.A[k], 1e-6 * a_size) << k;
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(acc.Af[k], held.Af[k], 1e-6 * f_size) << k;
  for (size_t i = 0; i < obs.dir_W.size(); ++i) {
    EXPECT_GE(obs.distance_m[i], 0.f);
    EXPECT_LT(obs.distance_m[i], p.radius_m);
  }
}

TEST(FieldRaySource, NothingObservedYetIsZero) {
  const World w = oneSphereWorld();
  const VoxelMap map = buildMap(w, MapOptions{});
  const PolicyParams p = policyPreset("paper");
  const RayPolicyCpu rays(64, p, defaultRaycastParams(p, 0.2));
  FieldRaySource source(rays, map.esdfView());
  const RmpSum s = source.obstacleSum(Vec3f{1.6f, 2.9f, 3.0f}, Vec3f{1, 0, 0});
  for (double a : s.A) EXPECT_EQ(a, 0.0);
}
