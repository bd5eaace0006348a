// The esdf planner's presets and forms (docs/method.md §1.8): hand-computed pairs and forces on a
// known distance field, the presets' definitions, and why the metres form cannot finish in the
// empty walled arena.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "esdf/esdf_form.h"
#include "rmpbench/core/error.h"
#include "rmpbench/map/voxel_map.h"
#include "rmpbench/planners/planner.h"
#include "rmpbench/policy/observation.h"
#include "rmpbench/sim/collision.h"
#include "rmpbench/worlds/world.h"

using namespace rmpbench;

namespace {

/// A 10³ grid of 0.2 m voxels (origin 0) whose only occupied voxel is (5, 5, 5): the signed
/// ESDF of our EDT, +0.2·√(di²+dj²+dk²) m in free voxels and −0.2 m (one voxel to the nearest
/// free centre) in the occupied one.
struct OneVoxelField {
  std::vector<float> data;
  FieldView view;
  OneVoxelField() : data(1000) {
    for (int i = 0; i < 10; ++i)
      for (int j = 0; j < 10; ++j)
        for (int k = 0; k < 10; ++k) {
          const int s = (i - 5) * (i - 5) + (j - 5) * (j - 5) + (k - 5) * (k - 5);
          data[(i * 10 + j) * 10 + k] = s == 0 ? -0.2f : 0.2f * std::sqrt(static_cast<float>(s));
        }
    view.data = data.data();
    view.nx = view.ny = view.nz = 10;
    view.voxel_size_m = 0.2f;
    view.inv_voxel_size = 5.0f;
  }
};

const esdf::Preset& preset(const char* name) { return esdf::preset(name); }

}  // namespace

TEST(EsdfForm, NearestSiteIsTheOtherClassClosestVoxelFirstInScanOrder) {
  const OneVoxelField f;
  int s[3];
  ASSERT_TRUE(esdf::nearestSite(f.view, 7, 5, 5, s));
  EXPECT_EQ(s[0], 5);
  EXPECT_EQ(s[1], 5);
  EXPECT_EQ(s[2], 5);
  // The occupied voxel: six free neighbours at one voxel; the first in (di, dj, dk) order wins.
  ASSERT_TRUE(esdf::nearestSite(f.view, 5, 5, 5, s));
  EXPECT_EQ(s[0], 4);
  EXPECT_EQ(s[1], 5);
  EXPECT_EQ(s[2], 5);
}

TEST(EsdfForm, ReferencePairIsTheVoxelDistanceAndTheSiteDirection) {
  const OneVoxelField f;
  const esdf::Preset& ref = preset("reference");
  Vec3f dir;
  float d = -1;
  // x = (7.3, 5.6, 5.2) voxels lies in voxel (7, 5, 5): d = 2 voxels, toward the site = −x.
  ASSERT_TRUE(
      esdfObservation(f.view, ref.policy, ref.options, Vec3f{1.46f, 1.12f, 1.04f}, &dir, &d));
  EXPECT_NEAR(d, 2.0f, 1e-6f);
  EXPECT_FLOAT_EQ(dir.x, -1.f);
  EXPECT_FLOAT_EQ(dir.y, 0.f);
  EXPECT_FLOAT_EQ(dir.z, 0.f);
  // Voxel (6, 6, 5): √2 voxels, toward (−1, −1, 0)/√2, wherever x lies in the voxel.
  ASSERT_TRUE(
      esdfObservation(f.view, ref.policy, ref.options, Vec3f{1.39f, 1.21f, 1.19f}, &dir, &d));
  EXPECT_NEAR(d, std::sqrt(2.0f), 1e-6f);
  EXPECT_NEAR(dir.x, -std::sqrt(0.5f), 1e-7f);
  EXPECT_NEAR(dir.y, -std::sqrt(0.5f), 1e-7f);
  EXPECT_FLOAT_EQ(dir.z, 0.f);
  // Unsigned inside: the occupied voxel reads +1 voxel, pointing to its first free neighbour.
  ASSERT_TRUE(esdfObservation(f.view, ref.policy, ref.options, Vec3f{1.1f, 1.1f, 1.1f}, &dir, &d));
  EXPECT_NEAR(d, 1.0f, 1e-6f);
  EXPECT_FLOAT_EQ(dir.x, -1.f);
  // Voxel (8, 5, 5) is 3 voxels away, beyond r = 2.4 voxels: no pair.
  EXPECT_FALSE(esdfObservation(f.view, ref.policy, ref.options, Vec3f{1.7f, 1.1f, 1.1f}, &dir, &d));
  // Off the grid: no pair.
  EXPECT_FALSE(esdfObservation(f.view, ref.policy, ref.options, Vec3f{2.1f, 1.1f, 1.1f}, &dir, &d));
}

TEST(EsdfForm, ReferenceAndPaperForcesMatchHandComputedValues) {
  // d = 2 voxels, closing at 0.5 m/s (v = (−0.5, 0.1, 0) toward the obstacle along −x).
  // reference (ν_rep = ν_damp = 1.2, η_rep 88, η_damp 140, ε 0.1, r 2.4, c 0.2), by hand:
  //   f_rep  = 88·e^(−2/1.2)              = 16.62105305
  //   f_damp = 140/(2/1.2 + 0.1)·0.5²     = 19.81132075
  //   w      = (1 − 2/2.4)²               = 1/36
  //   a      = w·(f/h(f))², f = 36.43237380, h(f) = f + 0.2·ln(1 + e^(−0.4 f)) → 0.0277777776
  //   ΣA = a e_x e_xᵀ, ΣAf = a·f·e_x (∇d = +x) = 1.01201038 e_x.
  // paper: ν_rep = 1.4: f_rep = 21.08929121, f = 40.90061196, ΣAf = 1.13612811 e_x.
  const OneVoxelField f;
  struct Case {
    const char* name;
    double a, af;
  };
  for (const Case c : {Case{"reference", 0.027777777634783618, 1.0120103782465617},
                       Case{"paper", 0.027777777756454042, 1.1361281091721032}}) {
    SCOPED_TRACE(c.name);
    const esdf::Preset& p = preset(c.name);
    esdf::EsdfSource source(p.policy, p.options, f.view);
    source.observe(0.0, Vec3f{1.46f, 1.12f, 1.04f});
    const RmpSum s = source.obstacleSum(Vec3f{1.46f, 1.12f, 1.04f}, Vec3f{-0.5f, 0.1f, 0.f});
    EXPECT_NEAR(s.A[0], c.a, 1e-6 * c.a);  // float policy arithmetic: relative 1e-6
    for (int k = 1; k < 6; ++k) EXPECT_EQ(s.A[k], 0.0) << k;
    EXPECT_NEAR(s.Af[0], c.af, 1e-6 * c.af);
    EXPECT_EQ(s.Af[1], 0.0);
    EXPECT_EQ(s.Af[2], 0.0);
  }
}

TEST(EsdfForm, VoxelUnitsAreMetresWithLengthScalesTimesTheVoxelSize) {
  // units=voxels with ν, r is units=metres with ν·voxel, r·voxel (the damping's ε and the
  // velocity are unit-free / m/s in both): the published form read in metres, ν = 0.24 m.
  const OneVoxelField f;
  const esdf::Preset& ref = preset("reference");
  esdf::EsdfOptions metres_opt = ref.options;
  metres_opt.units = esdf::Units::Metres;
  PolicyParams metres_pol = ref.policy;
  metres_pol.nu_rep_m *= 0.2f;
  metres_pol.nu_damp_m *= 0.2f;
  metres_pol.radius_m *= 0.2f;
  for (const Vec3f x : {Vec3f{1.46f, 1.12f, 1.04f}, Vec3f{1.39f, 1.21f, 1.19f}}) {
    esdf::EsdfSource vox(ref.policy, ref.options, f.view), met(metres_pol, metres_opt, f.view);
    vox.observe(0, x);
    met.observe(0, x);
    const Vec3f v{-0.3f, -0.2f, 0.1f};
    const RmpSum a = vox.obstacleSum(x, v), b = met.obstacleSum(x, v);
    for (int k = 0; k < 6; ++k) EXPECT_NEAR(a.A[k], b.A[k], 1e-5 * (1e-3 + std::fabs(a.A[k])));
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(a.Af[k], b.Af[k], 1e-5 * (1e-3 + std::fabs(a.Af[k])));
  }
}

TEST(EsdfForm, MetresFormIsTheOldEsdfPairBitForBit) {
  const OneVoxelField f;
  const esdf::Preset& m = preset("metres");
  for (const Vec3f x : {Vec3f{1.46f, 1.12f, 1.04f}, Vec3f{1.39f, 1.21f, 1.19f},
                        Vec3f{1.1f, 1.1f, 1.1f}, Vec3f{0.3f, 1.9f, 0.7f}}) {
    Vec3f d1, d2;
    float r1 = 0, r2 = 0;
    const bool a = esdfObservation(f.view, m.policy, m.options, x, &d1, &r1);
    const bool b = esdfPair(f.view, m.policy, true, x, &d2, &r2);
    ASSERT_EQ(a, b);
    if (!a) continue;
    EXPECT_EQ(r1, r2);
    EXPECT_EQ(d1.x, d2.x);
    EXPECT_EQ(d1.y, d2.y);
    EXPECT_EQ(d1.z, d2.z);
  }
}

TEST(EsdfPresets, RegistryResolvesEachPresetToItsDefinition) {
  const PlannerType& t = PlannerRegistry::instance().get("esdf");
  auto parse = [&](const nlohmann::json& j) { return t.schema.parse(JsonIn(j, "esdf")); };
  const ParamValues def = parse(nlohmann::json::object());
  EXPECT_EQ(def.getString("preset"), "reference");
  EXPECT_EQ(def.getString("units"), "voxels");
  EXPECT_EQ(def.getString("lookup"), "nearest");
  EXPECT_EQ(def.getString("gradient"), "site");
  EXPECT_EQ(def.getString("distance"), "unsigned");
  EXPECT_NEAR(def.json()["nu_rep_m"].get<double>(), 1.2, 1e-6);
  EXPECT_NEAR(def.json()["nu_damp_m"].get<double>(), 1.2, 1e-6);
  EXPECT_NEAR(def.json()["radius_m"].get<double>(), 2.4, 1e-6);
  EXPECT_NEAR(def.json()["eta_rep"].get<double>(), 88, 1e-6);
  EXPECT_NEAR(def.json()["eta_damp"].get<double>(), 140, 1e-6);
  EXPECT_EQ(def.json()["zero_threshold"].get<double>(), 0.0);
  const ParamValues paper = parse({{"preset", "paper"}});
  EXPECT_NEAR(paper.json()["nu_rep_m"].get<double>(), 1.4, 1e-6);
  EXPECT_NEAR(paper.json()["nu_damp_m"].get<double>(), 1.2, 1e-6);
  EXPECT_EQ(paper.getString("units"), "voxels");
  const ParamValues metres = parse({{"preset", "metres"}});
  EXPECT_EQ(metres.getString("units"), "metres");
  EXPECT_EQ(metres.getString("lookup"), "trilinear");
  EXPECT_EQ(metres.getString("gradient"), "central");
  EXPECT_EQ(metres.getString("distance"), "signed");
  EXPECT_NEAR(metres.json()["nu_rep_m"].get<double>(), 1.4, 1e-6);
  EXPECT_NEAR(metres.json()["zero_threshold"].get<double>(), 1e-12, 1e-18);
  // A field given overrides the preset.
  EXPECT_EQ(parse({{"preset", "metres"}, {"lookup", "nearest"}}).getString("lookup"), "nearest");
  EXPECT_THROW(parse({{"preset", "nope"}}), InputError);
}

namespace {

/// The paper arena without obstacles: walls 0.2 m thick, start (1, 1, 1), goal (9, 9, 9).
World wallsOnly() {
  World w;
  w.bounds = {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(10.4, 10.4, 10.4)};
  w.wall_thickness_m = 0.2;
  w.geometry = CsgNode::combine(CsgOp::Union, {});
  return w;
}

PlanResult planWallsOnly(const nlohmann::json& params, const VoxelMap& map, const World& w) {
  const PlannerType& t = PlannerRegistry::instance().get("esdf");
  auto planner = t.make(t.schema.parse(JsonIn(params, "esdf")));
  AnalyticChecker checker(w);
  PlanningContext ctx = makePlanningContext(w, map, checker);
  ctx.sim.stop_on_stuck = false;  // the budget decides (docs/method.md §5.2)
  return planner->plan(ctx);
}

/// The ESDF policy's acceleration at (x, v) toward `goal` (attractor combined with the pair).
Eigen::Vector3d esdfAcceleration(const esdf::Preset& p, const FieldView& f, Vec3f x, Vec3f v,
                                 Vec3f goal) {
  esdf::EsdfSource source(p.policy, p.options, f);
  source.observe(0, x);
  double a[3];
  combineWithAttractor(source.obstacleSum(x, v), attractorForce(p.policy, x, goal, v),
                       p.policy.zero_threshold, a);
  return Eigen::Vector3d(a[0], a[1], a[2]);
}

}  // namespace

TEST(EsdfPresets, MetresCannotFinishTheEmptyArenaTheWallsHoldItOffTheGoal) {
  // docs/method.md §1.8: the goal is 1.2 m from three walls, inside r = 2.4 m; in metres their
  // one pair pushes back along the diagonal and balances the attractor 0.17 m from the goal,
  // outside the 0.05 m tolerance. The robot comes to rest there (an equilibrium, not a
  // divergence): the whole budget runs out. In voxel units (r = 0.48 m) the walls are out of
  // reach at the goal and the reference form arrives.
  const World w = wallsOnly();
  const VoxelMap map = buildMap(w, MapOptions{});
  const PlanResult metres = planWallsOnly({{"preset", "metres"}}, map, w);
  EXPECT_EQ(metres.outcome, Outcome::Timeout) << outcomeName(metres.outcome);
  EXPECT_EQ(metres.steps, 2000);
  const double miss = (metres.path_m.back() - w.goal_m).norm();
  EXPECT_GT(miss, 0.1);
  EXPECT_LT(miss, 0.3);
  const size_t n = metres.path_m.size();
  EXPECT_LT((metres.path_m[n - 1] - metres.path_m[n - 2]).norm() / 0.06, 1e-3);  // at rest
  // At rest there, the combined acceleration vanishes: attractor and wall repulsion balance.
  const esdf::Preset& m = esdf::preset("metres");
  const Eigen::Vector3d& x = metres.path_m.back();
  const Vec3f xf{static_cast<float>(x.x()), static_cast<float>(x.y()), static_cast<float>(x.z())};
  EXPECT_LT(esdfAcceleration(m, map.esdfView(), xf, Vec3f{0, 0, 0}, Vec3f{9, 9, 9}).norm(), 1e-2);
  // The attractor alone pulls with more than 5 m/s² there: it is balanced, not weak.
  const Vec3f fa = attractorForce(m.policy, xf, Vec3f{9, 9, 9}, Vec3f{0, 0, 0});
  EXPECT_GT(std::sqrt(dot(fa, fa)), 5.0f);

  for (const char* name : {"reference", "paper"}) {
    const PlanResult r = planWallsOnly({{"preset", name}}, map, w);
    EXPECT_EQ(r.outcome, Outcome::Success) << name << ": " << outcomeName(r.outcome);
  }
}

TEST(EsdfPresets, MetresDampingIsTooStiffForTheExplicitStepNearASurface) {
  // 0.4 m above the floor's nearest occupied centre (ESDF 0.4 m = 2 voxels), closing at 1 m/s.
  // metres: f_damp = 140/(0.4/1.2 + 0.1)·1² = 323 m/s², f_rep = 88·e^(−0.4/1.4) = 66 m/s²,
  // w = (1 − 0.4/2.4)² = 0.69: the combined z acceleration ≈ w·389/(1 + w) ≈ 160 m/s², so one
  // 0.06 s step changes v_z by ≈ 9.6 m/s — it turns a 1 m/s approach into a fast retreat (the
  // explicit step overshoots; the measured collisions of `metres` leave the arena in 7–44 steps).
  // reference (2 voxels, r = 2.4 voxels): w = 1/36, the same state changes v_z by ≈ 0.16 m/s.
  const World w = wallsOnly();
  const VoxelMap map = buildMap(w, MapOptions{});
  const Vec3f x{5.1f, 5.1f, 0.5f}, v{0, 0, -1}, goal{9, 9, 9};
  const double dt = 0.06;
  // The change of v_z in one step that the wall adds to the attractor's own (its damping
  // β·1 m/s = 15 m/s² is the same in both forms).
  auto wall_dv = [&](const char* name) {
    const esdf::Preset& p = esdf::preset(name);
    return (esdfAcceleration(p, map.esdfView(), x, v, goal).z() -
            attractorForce(p.policy, x, goal, v).z) *
           dt;
  };
  EXPECT_GT(wall_dv("metres"), 7.0);  // ≈ 9.6 − 0.9: the approach reverses into a retreat
  EXPECT_LT(wall_dv("metres"), 10.0);
  EXPECT_GT(wall_dv("reference"), 0.0);  // still pushed away from the floor ...
  EXPECT_LT(wall_dv("reference"), 1.0);  // ... by less than the approach speed
}
