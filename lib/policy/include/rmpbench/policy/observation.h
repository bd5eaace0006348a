#pragma once
/// What an obstacle policy sees (docs/method.md §1, §4, §7), shared by host and device: an
/// observation is N (direction_W, distance_m) pairs, and one accumulator turns any observation
/// into the obstacle sum (ΣA, ΣAf). Sources of observations: rays sphere-traced through a
/// distance field (rmp-ray), the single ESDF pair (esdf baseline: direction = −∇d̂, distance d)
/// and the beams of a LiDAR scan (no map).
#include "rmpbench/map/field_view.h"
#include "rmpbench/policy/rmp_math.h"

namespace rmpbench {

/// A view of one observation: `count` pairs of a unit direction in the world frame, pointing from
/// the robot toward the obstacle, and the distance along it (metres; a signed field gives d < 0
/// inside an obstacle). A source lists only the pairs it observed an obstacle on (a ray without a
/// hit within the policy radius, a dropped beam: no pair). `scale` weighs every pair (1/N for a
/// source of N rays normalized by the ray count, else 1).
struct ObservationView {
  const Vec3f* dir_W = nullptr;
  const float* distance_m = nullptr;
  int count = 0;
  float scale = 1.f;
};

/// The obstacle RMP of one pair (direction `dir` toward the obstacle, distance d_m), weighted by
/// `scale`, added to *sum. It is obstacleRmp with ∇d = −dir in scalar form: ∇d is a unit vector,
/// so f = f_mag·∇d and g = g_mag·∇d (g_mag ≥ 0), s(g)s(g)ᵀ = (g_mag / h(g_mag))²·dir dirᵀ and
/// A·f = −a·f_mag·dir. The CPU SIMD and GPU ray kernels perform exactly these float operations.
RMPB_HD void accumulateRay(const PolicyParams& p, Vec3f dir, float d_m, Vec3f vel, float scale,
                           RmpSum* sum) {
  const float f_rep = p.eta_rep * expf(-d_m / p.nu_rep_m);
  const float closing = fmaxf(0.f, dot(vel, dir));  // = max(0, −ẋᵀ∇d)
  const float d_pos = fmaxf(d_m, 0.f);
  const float f_damp = p.eta_damp / (d_pos / p.nu_damp_m + p.eps_damp) * closing * closing;
  const float f_mag = f_rep + f_damp;
  const float g = p.metric == MetricKind::Full ? f_mag : f_damp;
  const float q = g / softNormH(g, p.c_obstacle);
  const float a = weightWr(d_m, p.radius_m) * q * q * scale;
  const float ax = a * dir.x, ay = a * dir.y, az = a * dir.z;
  sum->A[0] += ax * dir.x;
  sum->A[1] += ax * dir.y;
  sum->A[2] += ax * dir.z;
  sum->A[3] += ay * dir.y;
  sum->A[4] += ay * dir.z;
  sum->A[5] += az * dir.z;
  sum->Af[0] -= f_mag * ax;
  sum->Af[1] -= f_mag * ay;
  sum->Af[2] -= f_mag * az;
}

/// The one accumulator: adds every pair of `obs` at velocity vel_mps to *sum, in pair order.
RMPB_HD void accumulateObservation(const PolicyParams& p, const ObservationView& obs, Vec3f vel_mps,
                                   RmpSum* sum) {
  for (int i = 0; i < obs.count; ++i)
    accumulateRay(p, obs.dir_W[i], obs.distance_m[i], vel_mps, obs.scale, sum);
}

/// When observations arrive while control runs every dt (docs/method.md §5). Period P = 0: at
/// every control step (the map case). P > 0: the sensor ticks at t = j·P (j = 0, 1, …) and the
/// policy observes at the first control step whose time is at or after a tick it has not used
/// (sample and hold); ticks within one step give one observation. Tick of time t: floor(t/P +
/// 1e-9), the 1e-9 absorbing the rounding of t = k·dt (so P = m·dt observes exactly every m-th
/// step). Over control steps k = 0 … K−1 there are K observations when P ≤ dt, else
/// floor((K−1)·dt/P + 1e-9) + 1 (= ceil(K/m) for P = m·dt).
struct ObservationClock {
  double period_s = 0;    ///< P; 0 = every step
  double last_tick = -1;  ///< tick of the last observation (−1: none yet)
  /// True if an observation is due at control time t_s ≥ 0 (then it counts as taken).
  RMPB_HD bool due(double t_s) {
    if (!(period_s > 0)) return true;
    const double tick = floor(t_s / period_s + 1e-9);
    if (tick <= last_tick) return false;
    last_tick = tick;
    return true;
  }
};

/// The ESDF pair at x_m (esdf baseline, docs/method.md §1): d = ESDF(x) (metres, signed;
/// nearest-voxel or trilinear lookup) and direction = −∇d̂, the normalized ESDF gradient negated
/// (toward the nearest obstacle). False (no pair) off the grid, for d ≥ the policy radius or a
/// vanishing gradient.
RMPB_HD bool esdfPair(const FieldView& esdf, const PolicyParams& p, bool trilinear, Vec3f x_m,
                      Vec3f* dir_W, float* distance_m) {
  if (!esdf.insideGrid(x_m.x, x_m.y, x_m.z)) return false;
  const float d =
      trilinear ? esdf.trilinear(x_m.x, x_m.y, x_m.z) : esdf.nearest(x_m.x, x_m.y, x_m.z);
  if (d >= p.radius_m) return false;
  float g[3];
  esdf.gradient(x_m.x, x_m.y, x_m.z, g);
  const float gn = sqrtf(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
  if (!(gn > 1e-9f)) return false;
  *dir_W = Vec3f{-(g[0] / gn), -(g[1] / gn), -(g[2] / gn)};
  *distance_m = d;
  return true;
}

}  // namespace rmpbench
