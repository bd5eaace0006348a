#pragma once
/// Halton ray directions (paper eq. 7): φ_i = acos(1 − 2H(i,2)), θ_i = 2π·H(i,3),
/// r̂_i = (sinφ cosθ, sinφ sinθ, cosφ); i = 0 gives (0, 0, 1).
#include "rmpbench/policy/vec3.h"

namespace rmpbench {

/// Radical inverse of i in `base` (van der Corput), in [0, 1). Computed in double.
RMPB_HD double radicalInverse(unsigned i, unsigned base) {
  const double inv_base = 1.0 / base;
  double inv = inv_base, result = 0.0;
  while (i > 0) {
    result += (i % base) * inv;
    i /= base;
    inv *= inv_base;
  }
  return result;
}

/// Unit direction of Halton ray i.
RMPB_HD Vec3f haltonDirection(unsigned i) {
  const double h2 = radicalInverse(i, 2), h3 = radicalInverse(i, 3);
  const double phi = acos(1.0 - 2.0 * h2);
  const double theta = 2.0 * 3.14159265358979323846 * h3;
  const double s = sin(phi);
  return Vec3f{static_cast<float>(s * cos(theta)), static_cast<float>(s * sin(theta)),
               static_cast<float>(cos(phi))};
}

}  // namespace rmpbench
