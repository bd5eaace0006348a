#pragma once
/// Named parameter presets (SPEC §1): `paper` (default), `paper-printed`, `reference`, each for the
/// map policy; `lidar-paper`, `lidar-reference` for LiDAR. Every field is overridable by name.
#include <string>
#include <vector>

#include "rmpbench/core/params.h"
#include "rmpbench/policy/raycast.h"
#include "rmpbench/policy/rmp_math.h"

namespace rmpbench {

/// The preset's parameters; InputError (naming "preset") for an unknown name.
PolicyParams policyPreset(const std::string& name);
std::vector<std::string> policyPresetNames();

/// Declares "preset" plus one optional override per PolicyParams field (alpha, beta, c_attractor,
/// c_obstacle, eta_rep, nu_rep_m, eta_damp, nu_damp_m, eps_damp, radius_m, metric,
/// normalize_by_rays, zero_threshold).
void declarePolicyParams(ParamSchema& schema, const std::string& default_preset = "paper");
/// The preset named by "preset", with every set override applied.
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
