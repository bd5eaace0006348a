#pragma once
/// One LiDAR beam, shared by the host scan and the device (RMPB_HD, docs/method.md §7.2): the
/// exact ray cast of the flattened world from the sensor origin, then the sensor's noise from a
/// counter-based random stream keyed by (seed, scan, beam) — no state, so every beam of every
/// scan draws the same numbers on the CPU and the GPU whatever order they run in.
#include <math.h>

#include <cstdint>

#include "rmpbench/policy/vec3.h"
#include "rmpbench/worlds/flat_raycast.h"

namespace rmpbench::lidar {

/// What a beam needs of the sensor (plain numbers, device-copyable).
struct BeamSetup {
  int channels = 0, columns = 0;
  double min_range_m = 0, max_range_m = 0;
  double range_sigma_m = 0;
  double dropout = 0;
  uint64_t seed = 0;
  double mount_m[3] = {0, 0, 0};  ///< sensor origin in the body frame (t_B_S)
  /// Motion during the sweep: column c is taken sweep_s·(1 − (c+1)/columns) before the scan's
  /// time (the last column at the scan time); 0 = the whole scan at one instant.
  double sweep_s = 0;
};

/// splitmix64's finalizer.
RMPB_HD uint64_t mix64(uint64_t z) {
  z += 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

/// Uniform in (0, 1) of draw `k` of beam `beam` in scan `scan`.
RMPB_HD double beamUniform(uint64_t seed, uint64_t scan, uint32_t beam, uint32_t k) {
  const uint64_t h = mix64(mix64(mix64(seed) ^ scan) ^ ((static_cast<uint64_t>(beam) << 2) | k));
  return (static_cast<double>(h >> 11) + 0.5) * (1.0 / 9007199254740992.0);
}

/// Standard normal of the beam (Box–Muller of draws 1 and 2).
RMPB_HD double beamGaussian(uint64_t seed, uint64_t scan, uint32_t beam) {
  const double u1 = beamUniform(seed, scan, beam, 1), u2 = beamUniform(seed, scan, beam, 2);
  return sqrt(-2.0 * log(u1)) * cos(6.283185307179586 * u2);
}

/// Beam b's origin in the world: the body position x_m (R_W_B = I) plus the mount, moved back
/// along the velocity v_mps to the beam's column time when the sweep has a duration.
RMPB_HD void beamOrigin(const BeamSetup& s, int beam, const double x_m[3], const double v_mps[3],
                        double o[3]) {
  const double back_s =
      s.sweep_s > 0 ? s.sweep_s * (1.0 - static_cast<double>(beam / s.channels + 1) / s.columns)
                    : 0.0;
  for (int k = 0; k < 3; ++k) o[k] = x_m[k] + s.mount_m[k] - v_mps[k] * back_s;
}

/// The measured range of beam `beam` (unit world direction dir[3]) in scan `scan`, or −1 when it
/// returns nothing: no surface within max range, a dropout, or a noisy range outside
/// [min_range, max_range].
RMPB_HD float simulateBeam(const BeamSetup& s, const flat::FlatWorldView& w, const double dir[3],
                           const double x_m[3], const double v_mps[3], uint64_t scan, int beam) {
  double o[3];
  beamOrigin(s, beam, x_m, v_mps, o);
  double r = flat::worldRaycast(w, o, dir, s.max_range_m);
  if (r < 0.0) return -1.f;
  if (s.dropout > 0 && beamUniform(s.seed, scan, static_cast<uint32_t>(beam), 0) < s.dropout)
    return -1.f;
  if (s.range_sigma_m > 0) r += s.range_sigma_m * beamGaussian(s.seed, scan, beam);
  if (r < s.min_range_m || r > s.max_range_m) return -1.f;
  return static_cast<float>(r);
}

/// The observation pair of a returned beam, relative to the body position x_m at the scan: the
/// point o + r·dir seen from x_m (direction, distance). With the sensor at the body origin and
/// no sweep it is (dir, r) itself.
RMPB_HD void beamPair(const BeamSetup& s, int beam, const double dir[3], float r,
                      const double x_m[3], const double v_mps[3], Vec3f* dir_W, float* dist_m) {
  double o[3];
  beamOrigin(s, beam, x_m, v_mps, o);
  const double off[3] = {o[0] - x_m[0], o[1] - x_m[1], o[2] - x_m[2]};
  if (off[0] == 0.0 && off[1] == 0.0 && off[2] == 0.0) {
    *dir_W =
        Vec3f{static_cast<float>(dir[0]), static_cast<float>(dir[1]), static_cast<float>(dir[2])};
    *dist_m = r;
    return;
  }
  const double p[3] = {off[0] + r * dir[0], off[1] + r * dir[1], off[2] + r * dir[2]};
  const double n = sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
  if (!(n > 0.0)) {
    *dir_W =
        Vec3f{static_cast<float>(dir[0]), static_cast<float>(dir[1]), static_cast<float>(dir[2])};
    *dist_m = 0.f;
    return;
  }
  *dir_W = Vec3f{static_cast<float>(p[0] / n), static_cast<float>(p[1] / n),
                 static_cast<float>(p[2] / n)};
  *dist_m = static_cast<float>(n);
}

}  // namespace rmpbench::lidar
