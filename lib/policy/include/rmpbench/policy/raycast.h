#pragma once
/// Sphere tracing through a voxel distance field (SPEC §4), shared by host and device.
#include "rmpbench/map/field_view.h"
#include "rmpbench/policy/vec3.h"

namespace rmpbench {

struct RaycastParams {
  float max_length_m = 2.4f;      ///< rays stop here (the policy radius): no hit
  float surface_eps_m = 0.02f;    ///< hit when the field value drops below this (0.1 voxel)
  float min_step_m = 0.01f;       ///< step floor, so tracing never stalls
  int max_steps = 100;            ///< a ray out of steps counts as a hit at its current length
  bool trilinear = false;         ///< nearest-voxel lookup (nvblox, reference) or trilinear
};

/// Distance along unit `dir` from `origin` to the first surface within max_length_m, or a
/// negative value if none. Leaving the map counts as a hit at the exit point.
RMPB_HD float sphereTrace(const FieldView& field, const RaycastParams& rp, Vec3f origin, Vec3f dir) {
  float t = 0.f;
  for (int step = 0; step < rp.max_steps; ++step) {
    const float px = origin.x + t * dir.x, py = origin.y + t * dir.y, pz = origin.z + t * dir.z;
    if (!field.insideGrid(px, py, pz)) return t;
    const float v = rp.trilinear ? field.trilinear(px, py, pz) : field.nearest(px, py, pz);
    if (v < rp.surface_eps_m) return t;
    t += v > rp.min_step_m ? v : rp.min_step_m;
    if (t >= rp.max_length_m) return -1.f;
  }
  return t;
}

}  // namespace rmpbench
