#pragma once
/// The one declaration of the policy parameters (PolicyParams, docs/method.md §1) and its named
/// presets: `paper` (default), `paper-printed`, `reference`, each for the map policy;
/// `lidar-paper`, `lidar-reference` for LiDAR. Every field is overridable by name; parsed values
/// are fully resolved (the preset's value for every field not given).
#include <string>
#include <vector>

#include "rmpbench/core/declare.h"
#include "rmpbench/core/params.h"
#include "rmpbench/policy/raycast.h"
#include "rmpbench/policy/rmp_math.h"

namespace rmpbench {

/// The one declaration of PolicyParams (the struct stays in rmp_math.h, device-copyable).
template <class V>
void visitParams(V& v, PolicyParams& p) {
  v.field("alpha", p.alpha, Range{0, 1e6}, "m/s^2", "attractor gain α");
  v.field("beta", p.beta, Range{0, 1e6}, "1/s", "attractor damping β");
  v.field("c_attractor", p.c_attractor, Range{1e-6, 1e3}, "",
          "soft-normalization c of the attractor");
  v.field("c_obstacle", p.c_obstacle, Range{1e-6, 1e3}, "",
          "soft-normalization c of the obstacle metric");
  v.field("eta_rep", p.eta_rep, Range{0, 1e6}, "m/s^2", "obstacle repulsive gain η_rep");
  v.field("nu_rep_m", p.nu_rep_m, Range{1e-6, 1e3}, "m", "obstacle repulsive length scale ν_rep");
  v.field("eta_damp", p.eta_damp, Range{0, 1e6}, "1/m", "obstacle damping gain η_damp");
  v.field("nu_damp_m", p.nu_damp_m, Range{1e-6, 1e3}, "m", "obstacle damping length scale ν_damp");
  v.field("eps_damp", p.eps_damp, Range{1e-9, 1e3}, "", "ε of the damping denominator");
  v.field("radius_m", p.radius_m, Range{1e-3, 100}, "m",
          "policy radius r; also the max ray length");
  v.choice("metric", p.metric, {{"damp", MetricKind::Damp}, {"full", MetricKind::Full}},
           "obstacle metric vector: damp = s(f_damp) (printed), full = s(f_rep+f_damp) (code)");
  v.flag("normalize_by_rays", p.normalize_by_rays, "divide each A_obs by N");
  v.field("zero_threshold", p.zero_threshold, Range{0, 1}, "",
          "ΣA entries all below this → zero policy");
}

/// The preset's parameters; InputError (naming "preset") for an unknown name.
PolicyParams policyPreset(const std::string& name);
std::vector<std::string> policyPresetNames();

/// Declares "preset" (a preset choice whose presets give every field) plus one parameter per
/// PolicyParams field (alpha, beta, c_attractor, c_obstacle, eta_rep, nu_rep_m, eta_damp,
/// nu_damp_m, eps_damp, radius_m, metric, normalize_by_rays, zero_threshold), defaults = the
/// default preset's values.
void declarePolicyParams(ParamSchema& schema, const std::string& default_preset = "paper");
/// The preset named by "preset", with every set field applied.
PolicyParams policyParamsFrom(const ParamValues& values);
/// Declares the raycast settings (lookup, surface_eps_vox, min_step_vox, max_steps).
void declareRaycastParams(ParamSchema& schema);
/// The declared default raycast settings for a map of the given voxel size (max length =
/// policy radius): what a planner without raycast overrides uses.
RaycastParams defaultRaycastParams(const PolicyParams& policy, double voxel_size_m);
/// Raycast settings for a map of the given voxel size; max length = policy radius.
RaycastParams raycastParamsFrom(const ParamValues& values, const PolicyParams& policy,
                                double voxel_size_m);

}  // namespace rmpbench
