#include "rmpbench/policy/presets.h"

#include "rmpbench/core/error.h"
#include "rmpbench/core/param_archive.h"

namespace rmpbench {

namespace {

struct Preset {
  const char* name;
  PolicyParams params;
};

std::vector<Preset> makePresets() {
  PolicyParams paper;  // the table's static-map parameters, metric `full`, divided by N
  PolicyParams printed = paper;
  printed.metric = MetricKind::Damp;
  PolicyParams reference = paper;  // what ethz-asl/reactive_avoidance does for maps
  reference.nu_rep_m = 1.2f;
  reference.nu_damp_m = 1.2f;
  reference.zero_threshold = 1e-3;

  PolicyParams lidar;  // the table's LiDAR column; LiDAR kernels do not divide by N
  lidar.alpha = 0.8f;
  lidar.beta = 1.6f;
  lidar.c_attractor = 1.0f;
  lidar.c_obstacle = 1.0f;
  lidar.eta_rep = 1.2f;
  lidar.nu_rep_m = 1.5f;
  lidar.eta_damp = 3.0f;
  lidar.nu_damp_m = 1.0f;
  lidar.radius_m = 1.3f;
  lidar.normalize_by_rays = false;
  // What ethz-asl/reactive_avoidance's LiDAR node runs: its dynamic-reconfigure defaults
  // (LidarPlanner.cfg), which its config callback applies at start over the constructor's values
  // (docs/method.md §1.10).
  PolicyParams lidar_ref = lidar;
  lidar_ref.nu_rep_m = 1.4f;
  lidar_ref.c_attractor = 0.35f;
  lidar_ref.c_obstacle = 1.0f;
  lidar_ref.eps_damp = 0.1f;
  lidar_ref.zero_threshold = 1e-3;
  return {{"paper", paper},
          {"paper-printed", printed},
          {"reference", reference},
          {"lidar-paper", lidar},
          {"lidar-reference", lidar_ref}};
}

const std::vector<Preset>& presets() {
  static const std::vector<Preset> list = makePresets();
  return list;
}

}  // namespace

PolicyParams policyPreset(const std::string& name) {
  for (const auto& p : presets())
    if (name == p.name) return p.params;
  std::string known;
  for (const auto& p : presets()) known += (known.empty() ? "" : ", ") + std::string(p.name);
  throw InputError("preset: unknown preset '" + name + "' (known: " + known + ")");
}

std::vector<std::string> policyPresetNames() {
  std::vector<std::string> names;
  for (const auto& p : presets()) names.push_back(p.name);
  return names;
}

void declarePolicyParams(ParamSchema& s, const std::string& default_preset) {
  std::vector<std::pair<std::string, nlohmann::json>> table;
  for (const auto& p : presets()) table.emplace_back(p.name, toJson(p.params));
  s.addPresets("preset", default_preset, std::move(table),
               "parameter preset: gives every field below; a field given overrides it");
  declareParams(s, policyPreset(default_preset));
}

PolicyParams policyParamsFrom(const ParamValues& v) {
  const PolicyParams base =
      v.isSet("preset") ? policyPreset(v.getString("preset")) : PolicyParams{};
  return paramsFrom(v, base);
}

void declareRaycastParams(ParamSchema& s) { declareParams(s, RaycastSettings{}); }

RaycastParams defaultRaycastParams(const PolicyParams& policy, double voxel_size_m) {
  return toRaycastParams(RaycastSettings{}, policy.radius_m, voxel_size_m);
}

RaycastParams raycastParamsFrom(const ParamValues& v, const PolicyParams& policy,
                                double voxel_size_m) {
  return toRaycastParams(paramsFrom<RaycastSettings>(v), policy.radius_m, voxel_size_m);
}

}  // namespace rmpbench
