#pragma once
/// The ESDF baseline's observation (docs/method.md §1.8): one (direction, distance) pair per
/// control step from the distance field at x, in one of the forms the presets name:
///   units     voxels | metres          the distance fed to the policy (and so the unit in which
///                                      ν_rep, ν_damp and r act)
///   lookup    nearest | trilinear      the voxel containing x, or trilinear between centres
///   gradient  site | central           away from the nearest site of the voxel containing x, or
///                                      the central-difference gradient of the trilinear field
///   distance  unsigned | signed        |ESDF| (the published code's field), or the signed ESDF
/// Presets: `reference` (default: voxels, nearest, site, unsigned, the published code's values),
/// `paper` (the same with the paper table's ν_rep = 1.4), `metres` (metres, trilinear, central,
/// signed with the `paper` values: the form rmpbench had before the presets).
#include <string>
#include <utility>
#include <vector>

#include "rmpbench/core/declare.h"
#include "rmpbench/map/field_view.h"
#include "rmpbench/policy/rmp_math.h"
#include "rmpbench/sim/obstacle_source.h"

namespace rmpbench {
namespace esdf {

enum class Units { Voxels, Metres };
enum class Gradient { Site, Central };

/// esdf's own parameters (the policy ones are PolicyParams, presets.h).
struct EsdfOptions {
  Units units = Units::Voxels;
  bool trilinear = false;
  Gradient gradient = Gradient::Site;
  bool signed_distance = false;
  double observation_period_s = 0.0;
};

template <class V>
void visitParams(V& v, EsdfOptions& o) {
  v.choice("units", o.units, {{"voxels", Units::Voxels}, {"metres", Units::Metres}},
           "distance unit fed to the policy (nu_rep_m, nu_damp_m, radius_m act in it)");
  v.choice("lookup", o.trilinear, {{"nearest", false}, {"trilinear", true}},
           "ESDF distance lookup: the voxel containing x, or trilinear between voxel centres");
  v.choice("gradient", o.gradient, {{"site", Gradient::Site}, {"central", Gradient::Central}},
           "direction: away from the nearest site of x's voxel, or trilinear central differences");
  v.choice("distance", o.signed_distance, {{"unsigned", false}, {"signed", true}},
           "unsigned |ESDF| (published code) or the signed ESDF");
  v.field("observation_period_s", o.observation_period_s, Range{0, 1e3}, "s",
          "time between observations (the last ESDF pair is held in between); 0 = observe every "
          "control step");
}

/// One preset: the policy values and the form.
struct Preset {
  std::string name;
  PolicyParams policy;
  EsdfOptions options;
};
/// `reference` (first: the default), `paper`, `metres`.
const std::vector<Preset>& presets();
/// The named preset; InputError naming "preset" if unknown.
const Preset& preset(const std::string& name);

/// The nearest site of voxel (i, j, k): the closest voxel centre of the other class (occupied if
/// the voxel is free, free if occupied; classes by the sign of the signed ESDF), searched in the
/// cube of half-width ⌈|ESDF|/voxel⌉ around it; ties go to the first in (di, dj, dk) ascending
/// order. False if no site lies in that cube (a field with one class only).
bool nearestSite(const FieldView& esdf, int i, int j, int k, int site[3]);

/// The pair of the form `o` at x_m: *distance in o.units, *dir_W the unit vector toward the
/// obstacle (= −∇d). False (no pair) off the grid, for distance ≥ p.radius_m, a vanishing
/// gradient or no site. Metres + trilinear + central + signed is esdfPair() exactly.
bool esdfObservation(const FieldView& esdf, const PolicyParams& p, const EsdfOptions& o, Vec3f x_m,
                     Vec3f* dir_W, float* distance);

/// The ESDF pair of the form `o` as an ObstacleSource (one pair per observation, scale 1).
class EsdfSource final : public ObstacleSource {
 public:
  /// The field must outlive the source.
  EsdfSource(const PolicyParams& policy, const EsdfOptions& options, FieldView esdf)
      : policy_(policy), options_(options), esdf_(esdf) {}
  void observe(double t_s, Vec3f x_m) override;
  RmpSum obstacleSum(Vec3f x_m, Vec3f v_mps) override;
  void copyObservation(Observation& out) const override;

 private:
  PolicyParams policy_;
  EsdfOptions options_;
  FieldView esdf_;
  Vec3f dir_W_;
  float distance_ = 0.f;
  int count_ = 0;
};

}  // namespace esdf
}  // namespace rmpbench
