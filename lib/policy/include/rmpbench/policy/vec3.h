#pragma once
/// Minimal float 3-vectors and symmetric 3×3 matrices for code shared by host and device.
#include <math.h>

#include "rmpbench/core/hd.h"

namespace rmpbench {

struct Vec3f {
  float x = 0.f, y = 0.f, z = 0.f;
};

RMPB_HD Vec3f make3(float x, float y, float z) { return Vec3f{x, y, z}; }
RMPB_HD Vec3f operator+(Vec3f a, Vec3f b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
RMPB_HD Vec3f operator-(Vec3f a, Vec3f b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
RMPB_HD Vec3f operator-(Vec3f a) { return {-a.x, -a.y, -a.z}; }
RMPB_HD Vec3f operator*(float s, Vec3f a) { return {s * a.x, s * a.y, s * a.z}; }
RMPB_HD float dot(Vec3f a, Vec3f b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
RMPB_HD float norm(Vec3f a) { return sqrtf(dot(a, a)); }

/// Symmetric 3×3 matrix stored as its 6 unique entries (xx, xy, xz, yy, yz, zz).
struct Sym3f {
  float xx = 0.f, xy = 0.f, xz = 0.f, yy = 0.f, yz = 0.f, zz = 0.f;
};

RMPB_HD Sym3f outer(Vec3f a) {  ///< a·aᵀ
  return {a.x * a.x, a.x * a.y, a.x * a.z, a.y * a.y, a.y * a.z, a.z * a.z};
}
RMPB_HD Sym3f operator*(float s, Sym3f m) {
  return {s * m.xx, s * m.xy, s * m.xz, s * m.yy, s * m.yz, s * m.zz};
}
RMPB_HD Sym3f operator+(Sym3f a, Sym3f b) {
  return {a.xx + b.xx, a.xy + b.xy, a.xz + b.xz, a.yy + b.yy, a.yz + b.yz, a.zz + b.zz};
}
RMPB_HD Vec3f operator*(Sym3f m, Vec3f v) {
  return {m.xx * v.x + m.xy * v.y + m.xz * v.z, m.xy * v.x + m.yy * v.y + m.yz * v.z,
          m.xz * v.x + m.yz * v.y + m.zz * v.z};
}

}  // namespace rmpbench
