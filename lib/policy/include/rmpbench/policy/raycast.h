#pragma once
/// Sphere tracing through a voxel distance field (docs/method.md §4), shared by host and device.
/// Tracing runs in grid coordinates (voxel units): the per-step cost is a multiply-add per axis,
/// the bounds test and one load. The field value (metres) advances the ray parameter t (metres).
#include "rmpbench/core/declare.h"
#include "rmpbench/map/field_view.h"
#include "rmpbench/policy/vec3.h"

namespace rmpbench {

struct RaycastParams {
  float max_length_m = 2.4f;    ///< rays stop here (the policy radius): no hit
  float surface_eps_m = 0.02f;  ///< hit when the field value drops below this (0.1 voxel)
  float min_step_m = 0.01f;     ///< step floor, so tracing never stalls
  int max_steps = 100;          ///< a ray out of steps counts as a hit at its current length
  bool trilinear = false;       ///< nearest-voxel lookup (nvblox, reference) or trilinear
};

/// The declared raycast settings, in voxel units of the map they run on (RaycastParams holds
/// them in metres for one voxel size: toRaycastParams).
struct RaycastSettings {
  bool trilinear = false;        ///< lookup: nearest voxel (nvblox, reference) or trilinear
  double surface_eps_vox = 0.1;  ///< hit when the field is below this
  double min_step_vox = 0.1;     ///< sphere-tracing step floor
  int max_steps = 100;           ///< out of steps counts as a hit
};

/// The one declaration of the raycast parameters (rmp-ray planner, `rmpbench policy`).
template <class V>
void visitParams(V& v, RaycastSettings& r) {
  v.choice("lookup", r.trilinear, {{"nearest", false}, {"trilinear", true}},
           "ESDF lookup during sphere tracing (nvblox and the reference use nearest)");
  v.field("surface_eps_vox", r.surface_eps_vox, Range{0, 10}, "vox",
          "hit when the field is below this");
  v.field("min_step_vox", r.min_step_vox, Range{1e-4, 10}, "vox", "sphere-tracing step floor");
  v.field("max_steps", r.max_steps, Range{1, 100000}, "",
          "sphere-tracing steps; out of steps counts as a hit");
}

/// The settings in metres for a map of voxel size `voxel_size_m`; rays end at max_length_m.
inline RaycastParams toRaycastParams(const RaycastSettings& s, float max_length_m,
                                     double voxel_size_m) {
  RaycastParams r;
  r.max_length_m = max_length_m;
  r.trilinear = s.trilinear;
  r.surface_eps_m = static_cast<float>(s.surface_eps_vox * voxel_size_m);
  r.min_step_m = static_cast<float>(s.min_step_vox * voxel_size_m);
  r.max_steps = s.max_steps;
  return r;
}

/// A ray in grid coordinates: origin (voxel units) and direction scaled to voxels per metre.
struct GridRay {
  float ox, oy, oz, dx, dy, dz;
};

/// The grid ray of a world ray (origin in metres, unit direction).
RMPB_HD GridRay toGridRay(const FieldView& field, Vec3f origin_m, Vec3f dir) {
  float g[3];
  field.toGrid(origin_m.x, origin_m.y, origin_m.z, g);
  const float s = field.inv_voxel_size;
  return GridRay{g[0], g[1], g[2], dir.x * s, dir.y * s, dir.z * s};
}

/// One sphere-tracing step at parameter t (metres): returns true when the ray is finished, with
/// *t_out = hit distance (the field is below ε, or the point left the map) or −1 (no hit within
/// max_length_m); otherwise *t_out is the next parameter.
RMPB_HD bool sphereTraceStep(const FieldView& field, const RaycastParams& rp, const GridRay& ray,
                             float t, float* t_out) {
  const float gx = ray.ox + t * ray.dx, gy = ray.oy + t * ray.dy, gz = ray.oz + t * ray.dz;
  if (!field.insideGridG(gx, gy, gz)) {
    *t_out = t;
    return true;
  }
  const float v = rp.trilinear ? field.trilinearG(gx, gy, gz) : field.nearestG(gx, gy, gz);
  if (v < rp.surface_eps_m) {
    *t_out = t;
    return true;
  }
  const float next = t + (v > rp.min_step_m ? v : rp.min_step_m);
  *t_out = next >= rp.max_length_m ? -1.f : next;
  return next >= rp.max_length_m;
}

/// Distance along unit `dir` from `origin` to the first surface within max_length_m, or a
/// negative value if none. Leaving the map counts as a hit at the exit point; a ray that runs out
/// of steps counts as a hit at its current length (as the reference code does).
RMPB_HD float sphereTrace(const FieldView& field, const RaycastParams& rp, Vec3f origin,
                          Vec3f dir) {
  const GridRay ray = toGridRay(field, origin, dir);
  float t = 0.f;
  for (int step = 0; step < rp.max_steps; ++step) {
    float next;
    if (sphereTraceStep(field, rp, ray, t, &next)) return next;
    t = next;
  }
  return t;
}

}  // namespace rmpbench
