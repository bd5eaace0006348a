#include "rmpbench/policy/presets.h"

#include "rmpbench/core/error.h"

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
  PolicyParams lidar_ref = lidar;
  lidar_ref.nu_rep_m = 1.4f;
  lidar_ref.c_attractor = 0.35f;
  lidar_ref.c_obstacle = 1.0f;
  lidar_ref.eps_damp = 0.001f;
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
  const nlohmann::json unset;  // null: take the preset's value
  s.addChoice("preset", default_preset, policyPresetNames(),
              "parameter preset; every field below overrides it");
  s.addDouble("alpha", unset, 0, 1e6, "attractor gain α");
  s.addDouble("beta", unset, 0, 1e6, "attractor damping β");
  s.addDouble("c_attractor", unset, 1e-6, 1e3, "soft-normalization c of the attractor");
  s.addDouble("c_obstacle", unset, 1e-6, 1e3, "soft-normalization c of the obstacle metric");
  s.addDouble("eta_rep", unset, 0, 1e6, "obstacle repulsive gain η_rep");
  s.addDouble("nu_rep_m", unset, 1e-6, 1e3, "obstacle repulsive length scale ν_rep (m)");
  s.addDouble("eta_damp", unset, 0, 1e6, "obstacle damping gain η_damp");
  s.addDouble("nu_damp_m", unset, 1e-6, 1e3, "obstacle damping length scale ν_damp (m)");
  s.addDouble("eps_damp", unset, 1e-9, 1e3, "ε of the damping denominator");
  s.addDouble("radius_m", unset, 1e-3, 100, "policy radius r (m); also the max ray length");
  s.add({"metric",
         ParamType::Choice,
         unset,
         0,
         0,
         {"damp", "full"},
         "obstacle metric vector: damp = s(f_damp) (printed), full = s(f_rep+f_damp) (code)"});
  s.add({"normalize_by_rays", ParamType::Bool, unset, 0, 1, {}, "divide each A_obs by N"});
  s.addDouble("zero_threshold", unset, 0, 1, "ΣA entries all below this → zero policy");
}

PolicyParams policyParamsFrom(const ParamValues& v) {
  PolicyParams p = policyPreset(v.getString("preset"));
  auto setf = [&](const char* name, float& field) {
    if (v.isSet(name)) field = static_cast<float>(v.getDouble(name));
  };
  setf("alpha", p.alpha);
  setf("beta", p.beta);
  setf("c_attractor", p.c_attractor);
  setf("c_obstacle", p.c_obstacle);
  setf("eta_rep", p.eta_rep);
  setf("nu_rep_m", p.nu_rep_m);
  setf("eta_damp", p.eta_damp);
  setf("nu_damp_m", p.nu_damp_m);
  setf("eps_damp", p.eps_damp);
  setf("radius_m", p.radius_m);
  if (v.isSet("metric"))
    p.metric = v.getString("metric") == "damp" ? MetricKind::Damp : MetricKind::Full;
  if (v.isSet("normalize_by_rays")) p.normalize_by_rays = v.getBool("normalize_by_rays");
  if (v.isSet("zero_threshold")) p.zero_threshold = v.getDouble("zero_threshold");
  return p;
}

void declareRaycastParams(ParamSchema& s) {
  s.addChoice("lookup", "nearest", {"nearest", "trilinear"},
              "ESDF lookup during sphere tracing (nvblox and the reference use nearest)");
  s.addDouble("surface_eps_vox", 0.1, 0, 10, "hit when the field is below this (voxels)");
  s.addDouble("min_step_vox", 0.1, 1e-4, 10, "sphere-tracing step floor (voxels)");
  s.addInt("max_steps", 100, 1, 100000, "sphere-tracing steps; out of steps counts as a hit");
}

RaycastParams defaultRaycastParams(const PolicyParams& policy, double voxel_size_m) {
  ParamSchema schema;
  declareRaycastParams(schema);
  const nlohmann::json none = nlohmann::json::object();
  return raycastParamsFrom(schema.parse(JsonIn(none, "raycast")), policy, voxel_size_m);
}

RaycastParams raycastParamsFrom(const ParamValues& v, const PolicyParams& policy,
                                double voxel_size_m) {
  RaycastParams r;
  r.max_length_m = policy.radius_m;
  r.trilinear = v.getString("lookup") == "trilinear";
  r.surface_eps_m = static_cast<float>(v.getDouble("surface_eps_vox") * voxel_size_m);
  r.min_step_m = static_cast<float>(v.getDouble("min_step_vox") * voxel_size_m);
  r.max_steps = static_cast<int>(v.getInt("max_steps"));
  return r;
}

}  // namespace rmpbench
