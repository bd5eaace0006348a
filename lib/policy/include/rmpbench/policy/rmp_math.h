#pragma once
/// The RMP policy math of docs/method.md §1, shared by host and device: soft normalization,
/// attractor, per-obstacle-direction policy (repulsion + damping, w_r, metric variants), and the
/// 3×3 pseudo-inverse combination (double precision).
#include <math.h>

#include "rmpbench/policy/vec3.h"

namespace rmpbench {

/// Which vector shapes the obstacle metric: `Damp` = s(f_damp) as the paper prints it,
/// `Full` = s(f_rep + f_damp) as the authors' code does.
enum class MetricKind : int { Damp = 0, Full = 1 };

/// Parameters of one obstacle policy and the attractor (docs/method.md §1). Plain floats:
/// device-copyable.
struct PolicyParams {
  float alpha = 10.f;        ///< attractor gain
  float beta = 15.f;         ///< attractor damping
  float c_attractor = 0.2f;  ///< soft-normalization c of the attractor
  float c_obstacle = 0.2f;   ///< soft-normalization c of the obstacle metric
  float eta_rep = 88.f;      ///< repulsive gain
  float nu_rep_m = 1.4f;     ///< repulsive length scale
  float eta_damp = 140.f;    ///< damping gain
  float nu_damp_m = 1.2f;    ///< damping length scale
  float eps_damp = 0.1f;     ///< ε in η_damp / (d/ν_damp + ε)
  float radius_m = 2.4f;     ///< policy radius r (w_r = 0 beyond; also max ray length)
  MetricKind metric = MetricKind::Full;
  bool normalize_by_rays = true;  ///< divide each A_obs (and its force term) by the ray count
  double zero_threshold = 1e-12;  ///< ΣA with every |entry| ≤ this is treated as zero
};

/// h(z) = z + c·log(1 + exp(−2cz)) for z = ‖v‖ ≥ 0. For exp(−2cz) = e < 1e-3 the series
/// log1p(e) = e − e²/2 (error < e³/3 < 4e-10 relative) replaces the library call.
RMPB_HD float softNormH(float z, float c) {
  const float e = expf(-2.f * c * z);
  return z + c * (e < 1e-3f ? e - 0.5f * e * e : log1pf(e));
}

/// s(v) = v / h(‖v‖).
RMPB_HD Vec3f softNormalize(Vec3f v, float c) { return (1.f / softNormH(norm(v), c)) * v; }

/// w_r(d) = d²/r² − 2d/r + 1 for 0 ≤ d ≤ r, 0 beyond (1 for d < 0).
RMPB_HD float weightWr(float d_m, float r_m) {
  if (d_m >= r_m) return 0.f;
  if (d_m <= 0.f) return 1.f;
  const float q = d_m / r_m;
  return q * q - 2.f * q + 1.f;
}

/// One obstacle RMP for distance d_m along `grad_d` (unit, pointing away from the obstacle).
/// Outputs f (acceleration) and A (metric).
RMPB_HD void obstacleRmp(const PolicyParams& p, Vec3f grad_d, float d_m, Vec3f vel, Vec3f* f_out,
                         Sym3f* A_out) {
  const Vec3f f_rep = (p.eta_rep * expf(-d_m / p.nu_rep_m)) * grad_d;
  const float closing = fmaxf(0.f, -dot(vel, grad_d));
  // Inside an obstacle (signed ESDF < 0) the damping denominator is held at its d = 0 value
  // instead of changing sign; rays always have d ≥ 0.
  const float d_pos = fmaxf(d_m, 0.f);
  const Vec3f f_damp =
      (p.eta_damp / (d_pos / p.nu_damp_m + p.eps_damp) * closing * closing) * grad_d;
  const Vec3f f = f_rep + f_damp;
  const Vec3f g = p.metric == MetricKind::Full ? f : f_damp;
  *f_out = f;
  *A_out = weightWr(d_m, p.radius_m) * outer(softNormalize(g, p.c_obstacle));
}

/// Attractor: f = α·s(x_g − x) − β·ẋ, A = I.
RMPB_HD Vec3f attractorForce(const PolicyParams& p, Vec3f x, Vec3f goal, Vec3f vel) {
  return p.alpha * softNormalize(goal - x, p.c_attractor) - p.beta * vel;
}

/// Accumulator of Σ A_i and Σ A_i f_i in double.
struct RmpSum {
  double A[6] = {0, 0, 0, 0, 0, 0};  ///< xx, xy, xz, yy, yz, zz
  double Af[3] = {0, 0, 0};
  RMPB_HD void add(const Sym3f& a, Vec3f f, float scale = 1.f) {
    const Vec3f af = a * f;
    A[0] += scale * a.xx;
    A[1] += scale * a.xy;
    A[2] += scale * a.xz;
    A[3] += scale * a.yy;
    A[4] += scale * a.yz;
    A[5] += scale * a.zz;
    Af[0] += scale * af.x;
    Af[1] += scale * af.y;
    Af[2] += scale * af.z;
  }
  RMPB_HD void addRaw(const double a6[6], const double af3[3]) {
    for (int i = 0; i < 6; ++i) A[i] += a6[i];
    for (int i = 0; i < 3; ++i) Af[i] += af3[i];
  }
};

/// Pseudo-inverse of a symmetric PSD 3×3 matrix (6 unique entries) applied to b, in double:
/// cyclic Jacobi eigendecomposition, eigenvalues ≤ 1e-12·λ_max dropped.
RMPB_HD void pinvSymApply(const double a6[6], const double b[3], double out[3]) {
  double a[3][3] = {{a6[0], a6[1], a6[2]}, {a6[1], a6[3], a6[4]}, {a6[2], a6[4], a6[5]}};
  double v[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  for (int sweep = 0; sweep < 30; ++sweep) {
    const double off = fabs(a[0][1]) + fabs(a[0][2]) + fabs(a[1][2]);
    const double diag = fabs(a[0][0]) + fabs(a[1][1]) + fabs(a[2][2]);
    if (off <= 1e-300 || off <= 1e-17 * diag) break;
    for (int pi = 0; pi < 2; ++pi) {
      for (int qi = pi + 1; qi < 3; ++qi) {
        if (fabs(a[pi][qi]) <= 1e-300) continue;
        const double theta = (a[qi][qi] - a[pi][pi]) / (2.0 * a[pi][qi]);
        const double t = (theta >= 0 ? 1.0 : -1.0) / (fabs(theta) + sqrt(theta * theta + 1.0));
        const double c = 1.0 / sqrt(t * t + 1.0), s = t * c;
        for (int k = 0; k < 3; ++k) {  // A ← Jᵀ A J
          const double akp = a[k][pi], akq = a[k][qi];
          a[k][pi] = c * akp - s * akq;
          a[k][qi] = s * akp + c * akq;
        }
        for (int k = 0; k < 3; ++k) {
          const double apk = a[pi][k], aqk = a[qi][k];
          a[pi][k] = c * apk - s * aqk;
          a[qi][k] = s * apk + c * aqk;
        }
        for (int k = 0; k < 3; ++k) {
          const double vkp = v[k][pi], vkq = v[k][qi];
          v[k][pi] = c * vkp - s * vkq;
          v[k][qi] = s * vkp + c * vkq;
        }
      }
    }
  }
  double lmax = 0;
  for (int i = 0; i < 3; ++i) lmax = fmax(lmax, fabs(a[i][i]));
  out[0] = out[1] = out[2] = 0;
  for (int i = 0; i < 3; ++i) {
    const double l = a[i][i];
    if (!(l > 1e-12 * lmax) || l <= 0) continue;
    const double proj = (v[0][i] * b[0] + v[1][i] * b[1] + v[2][i] * b[2]) / l;
    for (int k = 0; k < 3; ++k) out[k] += v[k][i] * proj;
  }
}

/// True if every |ΣA| entry is at most `zero_threshold` (the obstacle policy is then (0, 0)).
RMPB_HD bool isZeroMetric(const RmpSum& s, double zero_threshold) {
  bool zero = true;
  for (int i = 0; i < 6; ++i) zero = zero && fabs(s.A[i]) <= zero_threshold;
  return zero;
}

/// Combined RMP from a sum: f = pinv(ΣA)·ΣAf (zero if every |ΣA| entry ≤ zero_threshold).
RMPB_HD void combine(const RmpSum& s, double zero_threshold, double f_out[3]) {
  if (isZeroMetric(s, zero_threshold)) {
    f_out[0] = f_out[1] = f_out[2] = 0;
    return;
  }
  pinvSymApply(s.A, s.Af, f_out);
}

/// Final acceleration: attractor (f_a, I) combined with the obstacle sum (ΣA, ΣAf):
/// f = pinv(I + ΣA)·(f_a + ΣAf); an obstacle sum below the zero threshold is dropped.
RMPB_HD void combineWithAttractor(const RmpSum& obstacles, Vec3f f_attractor, double zero_threshold,
                                  double f_out[3]) {
  RmpSum total;
  if (!isZeroMetric(obstacles, zero_threshold)) total = obstacles;
  total.A[0] += 1.0;
  total.A[3] += 1.0;
  total.A[5] += 1.0;
  total.Af[0] += f_attractor.x;
  total.Af[1] += f_attractor.y;
  total.Af[2] += f_attractor.z;
  pinvSymApply(total.A, total.Af, f_out);
}

}  // namespace rmpbench
