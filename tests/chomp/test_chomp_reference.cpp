// Tests of the reference objective, stop rule and dense solve of the CHOMP optimizer (the paper
// authors' optimizer, docs/method.md §6), and of the `preset` parameter.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "chomp/chomp_optimizer.h"
#include "chomp/chomp_params.h"
#include "chomp/chomp_planner.h"
#include "distance_fields.h"
#include "rmpbench/core/error.h"
#include "rmpbench/core/param_archive.h"
#include "rmpbench/map/voxel_map.h"
#include "rmpbench/planners/planner.h"
#include "rmpbench/sim/collision.h"
#include "rmpbench/worlds/generator.h"

namespace rmpbench {
namespace chomp {
namespace {

/// d(p) = p.z: a plane at z = 0, free above. On the ramp 0 <= d <= ε the potential is quadratic,
/// so the authors' central differences are exact there.
DistanceFn planeDistance() {
  return [](const Eigen::Vector3d& p, Eigen::Vector3d* grad) {
    if (grad) *grad = Eigen::Vector3d::UnitZ();
    return p.z();
  };
}

using test_support::emptyDistance;
using test_support::sphereDistance;

ChompOptions referenceOptions(int waypoints, double fd_step_m) {
  ChompOptions o = chompPreset("reference");
  o.waypoints = waypoints;
  o.fd_step_m = fd_step_m;
  return o;
}

/// The tiny problem: N = 4 points, start q0 = (0, 0, 0.05), q1 = (1, 0, 0.02), q2 = (2, 0.5, 0.08),
/// goal q3 = (3, 0, 0.05), plane distance, ε = 0.1, w_s = 0.1, w_c = 40, λ = 1000, h = 0.01.
struct TinyProblem {
  Eigen::Vector3d start{0, 0, 0.05}, goal{3, 0, 0.05};
  Eigen::Matrix3Xd xi{3, 2};
  TinyProblem() { xi << 1, 2, 0, 0.5, 0.02, 0.08; }
};

TEST(ChompReference, TinyPathCostAndGradientMatchTheHandDerivation) {
  // By hand, with the authors' formulas (N = 4):
  // - segments² 1.0009, 1.2536, 1.2509 (sum 3.5054): f_smooth = (N−1)·½·3.5054 = 5.2581.
  // - c(d) = (d − 0.1)²/0.2: c0 = 0.0125, c1 = 0.032, c2 = 0.002. v1 = 4·(q2 − q0)/2 =
  //   (4, 1, 0.06), v2 = (4, 0, 0.06): f_obs = ½/3·(√17.0036·(c1 + c0) + √16.0036·(c2 + c1))
  //   = 0.0532522 (the goal's potential never enters).
  // - ∂U/∂q1_z: smooth 0.1·3·(2·0.02 − 0.05 − 0.08) = −0.027; obstacle: g = (0, 0, −0.8),
  //   a1 = 16·(0, 0.5, 0.09), P g = (…, −0.799831), P a1/‖v1‖² = (−0.111875, 0.442520, 0.083010),
  //   (1/4)·√17.0036·(−0.799831 − 0.032·0.083010) = −0.827272, ×40 − 0.027 = −33.1179.
  // The 17-digit values below are the same formulas in double precision (an independent script
  // written from the authors' code with N, not from the optimizer's N-free form). Tolerance
  // 1e-12 relative: the two differ only by rounding.
  TinyProblem p;
  ChompOptimizer opt(referenceOptions(2, 0.01));
  opt.setTrajectory(p.start, p.goal, p.xi);
  Eigen::Matrix3Xd grad;
  const ChompCost cost = opt.costAndGradient(planeDistance(), &grad);
  EXPECT_NEAR(cost.smooth, 5.2581, 1e-12);
  EXPECT_NEAR(cost.obstacle, 0.05325215425910638, 1e-14);
  EXPECT_NEAR(cost.total, 2.655896170364255, 1e-12);
  Eigen::Matrix3Xd expected(3, 2);
  expected << 0.6132420485453641, 0.119878538717449, -0.6175149569749274, 0.3799910015184654,
      -33.117887286775485, -7.964902581163266;
  EXPECT_LE((grad - expected).cwiseAbs().maxCoeff(), 1e-12 * 33.1) << grad;
  EXPECT_NEAR(grad(2, 0), -33.1179, 1e-4);  // the hand value above
}

TEST(ChompReference, OneIterationMatchesTheHandDerivation) {
  // ξ1 = ξ0 − (1/λ)/√1 · A⁻¹∇U with A = [[2, −1], [−1, 2]], A⁻¹ = [[2, 1], [1, 2]]/3; U(ξ1) by the
  // same independent script. Both solvers. Tolerance 1e-12 (rounding only).
  for (Solver solver : {Solver::Dense, Solver::Banded}) {
    TinyProblem p;
    ChompOptions o = referenceOptions(2, 0.01);
    o.solver = solver;
    o.max_iterations = 1;
    ChompOptimizer opt(o);
    opt.setTrajectory(p.start, p.goal, p.xi);
    const ChompSummary s = opt.optimize(planeDistance());
    ASSERT_EQ(s.iterations, 1);
    EXPECT_EQ(s.stop_reason, StopReason::MaxIterations);
    Eigen::Matrix3Xd expected(3, 2);
    expected << 9.9955121245473055e-01, 1.9997156669580065e+00, 2.8501297081046318e-04,
        4.9995251098464599e-01, 4.4733559051571413e-02, 9.6349230816367343e-02;
    EXPECT_LE((opt.waypoints() - expected).cwiseAbs().maxCoeff(), 1e-12) << solverName(solver);
    ASSERT_EQ(opt.costHistory().size(), 2u);
    EXPECT_NEAR(opt.costHistory()[0], 2.655896170364255, 1e-12);
    EXPECT_NEAR(opt.costHistory()[1], 1.6982529600822116, 1e-12);
    EXPECT_NEAR(s.final_cost.smooth, 5.256691014770608, 1e-12);
    EXPECT_NEAR(s.final_cost.obstacle, 0.029314596465128767, 1e-14);
  }
}

TEST(ChompReference, SmoothnessIsOursTimesNMinusOne) {
  // No obstacle cost: the reference f_smooth and its gradient are (N−1) = (n+1) times ours, for
  // every n (a factor n, n+2 or a constant 199 fails at some n). Tolerance 1e-12 relative.
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  for (int n : {1, 5, 198}) {
    Eigen::Matrix3Xd xi(3, n);
    for (int i = 0; i < n; ++i)
      xi.col(i) = Eigen::Vector3d(i + 1, 0, 0) + 0.3 * Eigen::Vector3d(uni(rng), uni(rng), 0);
    const Eigen::Vector3d a(0, 0, 0), b(n + 1, 1, 0);
    ChompOptions ours;
    ours.waypoints = n;
    ChompOptimizer opt_ours(ours), opt_ref(referenceOptions(n, 0.2));
    opt_ours.setTrajectory(a, b, xi);
    opt_ref.setTrajectory(a, b, xi);
    Eigen::Matrix3Xd g_ours, g_ref;
    const ChompCost c_ours = opt_ours.costAndGradient(emptyDistance(), &g_ours);
    const ChompCost c_ref = opt_ref.costAndGradient(emptyDistance(), &g_ref);
    ASSERT_GT(c_ours.smooth, 0.0);
    EXPECT_EQ(c_ref.obstacle, 0.0);
    EXPECT_NEAR(c_ref.smooth / c_ours.smooth, n + 1.0, 1e-12 * (n + 1)) << "n = " << n;
    EXPECT_LE((g_ref - (n + 1.0) * g_ours).cwiseAbs().maxCoeff(),
              1e-12 * (n + 1) * g_ours.cwiseAbs().maxCoeff())
        << "n = " << n;
  }
}

TEST(ChompReference, StopRuleNeverFiresBeforeUpdateSeven) {
  // A constant cost would stop any relative test at once; the authors check from 0-based
  // update 6 only, comparing it with U_0 at the first check.
  ReferenceStopRule constant(1e-4, 5.0);
  for (int i = 0; i <= 5; ++i) EXPECT_FALSE(constant.stopAfter(i, 5.0)) << "update " << i;
  EXPECT_TRUE(constant.stopAfter(6, 5.0));

  // U_1..U_6 equal but U_0 differs: the first check compares U_6 with U_0 (no stop), the
  // second U_7 with U_6 (stop). A rule comparing neighbours would stop at update 6.
  ReferenceStopRule quirk(1e-4, 9.0);
  for (int i = 0; i <= 5; ++i) EXPECT_FALSE(quirk.stopAfter(i, 5.0));
  EXPECT_FALSE(quirk.stopAfter(6, 5.0));
  EXPECT_TRUE(quirk.stopAfter(7, 5.0));

  // The denominator is U + 1, not |U|: from U = 0 a change of 0.5e-4 is below 1e-4.
  ReferenceStopRule near_zero(1e-4, 0.0);
  for (int i = 0; i <= 5; ++i) near_zero.stopAfter(i, 0.0);
  EXPECT_TRUE(near_zero.stopAfter(6, 0.5e-4));
  ReferenceStopRule above(1e-4, 0.0);
  EXPECT_FALSE(above.stopAfter(6, 2e-4));
}

TEST(ChompReference, EmptyWorldRunsSevenUpdatesWhereOursStopsAfterOne) {
  // The straight line is optimal: U never changes. Ours converges after update 1; the
  // reference stop rule first tests at 0-based update 6, i.e. after 7 updates.
  const Eigen::Vector3d a(1, 1, 1), b(9, 9, 9);
  ChompOptimizer ours;
  ours.initialize(a, b);
  EXPECT_EQ(ours.optimize(emptyDistance()).iterations, 1);
  ChompOptimizer ref(referenceOptions(198, 0.2));
  ref.initialize(a, b);
  const ChompSummary s = ref.optimize(emptyDistance());
  EXPECT_EQ(s.iterations, 7);
  EXPECT_EQ(s.stop_reason, StopReason::Converged);
  EXPECT_EQ(s.solver, Solver::Dense);
  EXPECT_GT(s.iteration_time_total_s, 0.0);
  EXPECT_LE(s.iteration_time_median_s, s.iteration_time_total_s);
  EXPECT_LE(s.iteration_time_total_s, s.wall_time_s);
}

TEST(ChompReference, DenseAndBandedRunsAgree) {
  // A random SPD-driven run: the dense LDLT of A (re-factored every update) and the tridiagonal
  // Cholesky solve the same systems A x = ∇U for 60 updates of a curved path past a sphere.
  // Backward-stable solves of a system with cond(A) ~ 1.6e4 differ by ~1e-12 per update;
  // bound 1e-8 m after 60 updates, identical iteration counts.
  std::mt19937_64 rng(11);
  std::normal_distribution<double> normal(0.0, 0.2);
  const int n = 60;
  const Eigen::Vector3d a(0, 0, 0), b(6, 0, 0);
  Eigen::Matrix3Xd xi(3, n);
  for (int i = 0; i < n; ++i)
    xi.col(i) =
        a + (b - a) * (i + 1.0) / (n + 1) + Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
  const DistanceFn dist = sphereDistance(Eigen::Vector3d(3.0, 0.2, 0.1), 0.8);
  Eigen::Matrix3Xd result[2];
  int iterations[2];
  for (int k = 0; k < 2; ++k) {
    ChompOptions o = referenceOptions(n, 0.05);
    o.solver = k == 0 ? Solver::Dense : Solver::Banded;
    o.max_iterations = 60;
    o.tolerance = 0.0;
    ChompOptimizer opt(o);
    opt.setTrajectory(a, b, xi);
    const ChompSummary s = opt.optimize(dist);
    EXPECT_GT(s.initial_cost.obstacle, 0.0);
    iterations[k] = s.iterations;
    result[k] = opt.waypoints();
  }
  EXPECT_EQ(iterations[0], iterations[1]);
  EXPECT_GT((result[0] - xi).cwiseAbs().maxCoeff(), 0.01);  // the run moved the path
  EXPECT_LE((result[0] - result[1]).cwiseAbs().maxCoeff(), 1e-8);
}

TEST(ChompReference, OptionsAreValidated) {
  ChompOptions o = chompPreset("reference");  // fd_step_m 0: only the planner may resolve it
  EXPECT_THROW(ChompOptimizer{o}, InputError);
  o.fd_step_m = 0.2;
  EXPECT_NO_THROW(ChompOptimizer{o});
  o.gradient = GradientKind::Exact;
  EXPECT_THROW(ChompOptimizer{o}, InputError);
  EXPECT_THROW(chompPreset("paper"), InputError);
}

// ---------------------------------------------------------------------------------------------
// Through the planner registry.

ParamValues chompValues(const std::vector<std::string>& overrides) {
  const PlannerType& type = PlannerRegistry::instance().get("chomp");
  const nlohmann::json empty = nlohmann::json::object();
  return type.schema.override(type.schema.parse(JsonIn(empty, "chomp")), overrides);
}

TEST(ChompPreset, PlainChompIsTheReferencePreset) {
  // The default preset is the authors' optimizer (docs/method.md §6.3a): a plain {"type":
  // "chomp"} is chompPreset("reference") in every field.
  const ChompOptions plain = chompOptionsFrom(chompValues({}));
  const ChompOptions ref = chompPreset("reference");
  EXPECT_EQ(toJson(plain), toJson(ref));
  EXPECT_EQ(plain.objective, Objective::Reference);
  EXPECT_EQ(plain.solver, Solver::Dense);
}

TEST(ChompPreset, PresetOursIsThePrePresetOptimizer) {
  // Every field of {"type": "chomp", "preset": "ours"} equals the pre-preset defaults.
  const ChompOptions o = chompOptionsFrom(chompValues({"preset=ours"}));
  const ChompOptions before;
  EXPECT_EQ(o.waypoints, 200);
  EXPECT_EQ(o.objective, Objective::Ours);
  EXPECT_EQ(o.stop_rule, StopRule::Relative);
  EXPECT_EQ(o.solver, Solver::Banded);
  EXPECT_EQ(o.lookup, DistanceLookup::Trilinear);
  EXPECT_EQ(o.w_smooth, before.w_smooth);
  EXPECT_EQ(o.w_collision, before.w_collision);
  EXPECT_EQ(o.epsilon_m, before.epsilon_m);
  EXPECT_EQ(o.lambda, before.lambda);
  EXPECT_EQ(o.max_iterations, before.max_iterations);
  EXPECT_EQ(o.tolerance, before.tolerance);
  EXPECT_EQ(o.gradient, GradientKind::Functional);
}

TEST(ChompPreset, ReferenceSetsItsFieldsAndFieldsOverrideIt) {
  ChompOptions o = chompOptionsFrom(chompValues({"preset=reference"}));
  EXPECT_EQ(o.waypoints, 198);  // N = 200 points with start and goal (chomp.yml)
  EXPECT_EQ(o.objective, Objective::Reference);
  EXPECT_EQ(o.stop_rule, StopRule::Reference);
  EXPECT_EQ(o.solver, Solver::Dense);
  EXPECT_EQ(o.lookup, DistanceLookup::Nearest);
  EXPECT_EQ(o.max_iterations, 250);
  o = chompOptionsFrom(chompValues({"preset=reference", "solver=banded", "waypoints=50"}));
  EXPECT_EQ(o.solver, Solver::Banded);
  EXPECT_EQ(o.waypoints, 50);
  EXPECT_EQ(o.objective, Objective::Reference);
  o = chompOptionsFrom(chompValues({"preset=ours", "stop_rule=reference"}));
  EXPECT_EQ(o.stop_rule, StopRule::Reference);
  EXPECT_EQ(o.objective, Objective::Ours);
}

TEST(ChompPreset, NearestLookupReadsTheContainingVoxel) {
  // 3×3×3 voxels of 0.5 m at origin (1, 2, 3), value = 100i + 10j + k.
  std::vector<float> data(27);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) data[(i * 3 + j) * 3 + k] = 100.f * i + 10.f * j + k;
  GridSpec grid;
  grid.nx = grid.ny = grid.nz = 3;
  grid.voxel_size_m = 0.5;
  grid.origin_m = Eigen::Vector3d(1, 2, 3);
  const FieldView view = makeFieldView(grid, data.data());
  const DistanceFn nearest = esdfDistance(view, DistanceLookup::Nearest);
  Eigen::Vector3d g;
  // Voxel (1, 1, 1) spans [1.5, 2) × [2.5, 3) × [3.5, 4); any point in it reads 111.
  EXPECT_EQ(nearest(Eigen::Vector3d(1.51, 2.99, 3.6), &g), 111.0);
  EXPECT_EQ(nearest(Eigen::Vector3d(1.99, 2.51, 3.99), nullptr), 111.0);
  // Gradient: neighbour voxels ±1 per axis, over 2 voxels.
  EXPECT_NEAR(g.x(), 200.0 / 1.0, 1e-4);
  EXPECT_NEAR(g.y(), 20.0 / 1.0, 1e-4);
  EXPECT_NEAR(g.z(), 2.0 / 1.0, 1e-4);
  // The trilinear lookup at the same point differs (it interpolates between centres).
  const DistanceFn trilinear = esdfDistance(view, DistanceLookup::Trilinear);
  EXPECT_NE(trilinear(Eigen::Vector3d(1.51, 2.99, 3.6), nullptr), 111.0);
}

PlanResult planOn(const World& world, const std::vector<std::string>& overrides) {
  MapOptions mo;
  mo.voxel_size_m = 0.2;
  mo.build_tsdf = false;
  const VoxelMap map = buildMap(world, mo);
  const AnalyticChecker checker(world);
  const PlanningContext ctx = makePlanningContext(world, map, checker);
  const PlannerType& type = PlannerRegistry::instance().get("chomp");
  return type.make(chompValues(overrides))->plan(ctx);
}

TEST(ChompPreset, ReferenceIteratesWhereOursStopsEarly) {
  // 25-obstacle reference worlds, 0.2 m voxels. Measured (seeds 0 and 7): ours converges after 2
  // and 4 updates, the reference after 247 and 78 (dense and banded alike). Bounds: ours < 10,
  // reference > 10, and the two reference solvers take the same number of updates.
  for (uint64_t seed : {0u, 7u}) {
    GeneratorConfig gc;
    gc.obstacles = 25;
    gc.seed = seed;
    const World world = generateWorld(gc);
    const PlanResult ours = planOn(world, {"preset=ours"});
    const PlanResult dense = planOn(world, {"preset=reference"});
    const PlanResult banded = planOn(world, {"preset=reference", "solver=banded"});
    EXPECT_LT(ours.steps, 10) << "seed " << seed;
    EXPECT_GT(dense.steps, 10) << "seed " << seed;
    EXPECT_EQ(banded.steps, dense.steps) << "seed " << seed;
    EXPECT_EQ(ours.stats.at("solver"), "banded");
    EXPECT_EQ(dense.stats.at("solver"), "dense");
    for (const PlanResult* r : {&ours, &dense, &banded}) {
      EXPECT_EQ(r->stats.at("iterations").get<int>(), r->steps);
      EXPECT_GT(r->stats.at("iteration_time_median_s").get<double>(), 0.0);
      EXPECT_LE(r->stats.at("iteration_time_total_s").get<double>(), r->planning_time_s);
      EXPECT_EQ(r->stats.at("timers").at("chomp/iteration"), r->stats.at("iteration_time_total_s"));
    }
  }
}

}  // namespace
}  // namespace chomp
}  // namespace rmpbench
