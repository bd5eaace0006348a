#pragma once
/// The arithmetic of CHOMP (docs/method.md §6, §6.5) written once for the host and the device:
/// the CPU optimizer (planners/chomp/chomp_optimizer.cpp) and the GPU batch
/// (lib/cuda/src/chomp_kernels.cu) call these functions, so both run the same source lines.
/// Everything is double precision (the ESDF lookups read the float field as FieldView does);
/// host code that includes this builds with -ffp-contract=off and the device with -fmad=false,
/// sqrt and division are IEEE round-to-nearest on both, so one waypoint's terms round alike.
/// Sums over waypoints are left to the caller, always in waypoint order (CostSum).
///
/// Layout: a trajectory is n waypoints of 3 doubles each, contiguous (x y z x y z ..., as an
/// Eigen::Matrix3Xd). The formulas are those of planners/chomp/chomp_optimizer.h.
#include <math.h>

#include "rmpbench/core/hd.h"
#include "rmpbench/map/field_view.h"

namespace rmpbench {
namespace chomp {

/// Initial trajectory. straight: uniform spacing on the start–goal line. quintic: the same line
/// with minimum-jerk timing s(τ) = 10τ³ − 15τ⁴ + 6τ⁵ (waypoints dense near the ends).
enum class InitKind { Straight, Quintic };
/// Obstacle gradient: Zucker's functional gradient (default) or the exact discrete gradient.
enum class GradientKind { Functional, Exact };
/// Why optimize() returned.
enum class StopReason { Converged, MaxIterations, TimeLimit };
/// Cost and gradient: ours (Δt = 1, unscaled) or the paper's authors' (chomp_optimizer.h).
enum class Objective { Ours, Reference };
/// Convergence test: ours (relative to |U|, every update) or the authors' (from update 7).
enum class StopRule { Relative, Reference };
/// How A⁻¹ is applied: tridiagonal Cholesky (factored once) or dense factorization (every update).
enum class Solver { Banded, Dense };
/// How the planner reads the ESDF: trilinear between voxel centres, or the containing voxel.
enum class DistanceLookup { Trilinear, Nearest };

/// Cost parts of one trajectory: unweighted f_smooth and f_obs, and U (weighted sum).
struct ChompCost {
  double smooth = 0.0;
  double obstacle = 0.0;
  double total = 0.0;
};

namespace core {

/// Below this speed (metres per waypoint interval) the motion direction is undefined: the
/// obstacle term of that waypoint is skipped (two coincident neighbours).
constexpr double kMinSpeed_m = 1e-12;

/// The numeric settings of one optimization (ChompOptions without the parts the host keeps).
struct Params {
  int n = 0;  ///< interior waypoints
  double w_smooth = 0.1, w_collision = 40.0, epsilon_m = 0.1, lambda = 1000.0;
  double tolerance = 1e-4, max_step_m = 0.0, robot_radius_m = 0.0, fd_step_m = 0.0;
  int max_iterations = 250;
  double time_limit_s = 10.0;
  InitKind init = InitKind::Straight;
  GradientKind gradient = GradientKind::Functional;
  Objective objective = Objective::Ours;
  StopRule stop_rule = StopRule::Relative;
  Solver solver = Solver::Banded;
  DistanceLookup lookup = DistanceLookup::Trilinear;
};

RMPB_HD double squaredDistance(const double* a, const double* b) {
  const double dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
  return dx * dx + dy * dy + dz * dz;
}

/// The obstacle potential c(D) of docs/method.md §6; writes c'(D) to *dc when non-null.
RMPB_HD double potential(double d, double eps, double* dc) {
  double c = 0.0, slope = 0.0;
  if (d < 0.0) {
    c = -d + 0.5 * eps;
    slope = -1.0;
  } else if (d <= eps) {
    c = (d - eps) * (d - eps) / (2.0 * eps);
    slope = (d - eps) / eps;
  }
  if (dc) *dc = slope;
  return c;
}

/// Initial waypoint i (0-based) of n between start and goal, per `init`.
RMPB_HD void initialWaypoint(InitKind init, int i, int n, const double* start, const double* goal,
                             double* q) {
  const double tau = static_cast<double>(i + 1) / (n + 1);
  double s = tau;
  if (init == InitKind::Quintic) s = tau * tau * tau * (10.0 + tau * (-15.0 + 6.0 * tau));
  for (int k = 0; k < 3; ++k) q[k] = start[k] + s * (goal[k] - start[k]);
}

/// The planner's ESDF distance (metres): the float field read at the point cast to float, by
/// trilinear interpolation (gradient: FieldView's one-voxel central differences) or by the
/// containing voxel (gradient: central differences of the neighbour voxels). Outside the grid
/// the field is clamped to its border.
struct EsdfDistance {
  FieldView field;
  DistanceLookup lookup = DistanceLookup::Trilinear;

  RMPB_HD double value(const double* p) const {
    const float x = static_cast<float>(p[0]), y = static_cast<float>(p[1]),
                z = static_cast<float>(p[2]);
    return lookup == DistanceLookup::Nearest ? static_cast<double>(field.nearest(x, y, z))
                                             : static_cast<double>(field.trilinear(x, y, z));
  }
  /// value(p), and its gradient into g.
  RMPB_HD double valueAndGradient(const double* p, double* g) const {
    const float x = static_cast<float>(p[0]), y = static_cast<float>(p[1]),
                z = static_cast<float>(p[2]);
    if (lookup == DistanceLookup::Nearest) {
      const float h = field.voxel_size_m;
      const double two_h = 2.0 * static_cast<double>(h);
      g[0] = static_cast<double>(field.nearest(x + h, y, z) - field.nearest(x - h, y, z)) / two_h;
      g[1] = static_cast<double>(field.nearest(x, y + h, z) - field.nearest(x, y - h, z)) / two_h;
      g[2] = static_cast<double>(field.nearest(x, y, z + h) - field.nearest(x, y, z - h)) / two_h;
      return static_cast<double>(field.nearest(x, y, z));
    }
    float gf[3];
    field.gradient(x, y, z, gf);
    for (int k = 0; k < 3; ++k) g[k] = static_cast<double>(gf[k]);
    return static_cast<double>(field.trilinear(x, y, z));
  }
};

/// One waypoint's share of the costs: ‖q − prev‖² (before the final scaling) and its f_obs term.
struct Terms {
  double smooth = 0.0;
  double obstacle = 0.0;
};

/// Objective ours at waypoint q (neighbours prev, next; D = d, ∇D = gd): its terms and, if g is
/// non-null, ∇U there (functional gradient, or for gradient exact the local part, with c·q̂̇ into
/// cu for exactCorrection).
RMPB_HD Terms oursWaypoint(const Params& P, const double* prev, const double* q, const double* next,
                           double d, const double* gd, double* g, double* cu) {
  Terms t;
  t.smooth = squaredDistance(q, prev);
  double dc = 0.0;
  const double c = potential(d, P.epsilon_m, &dc);
  double vel[3];
  for (int k = 0; k < 3; ++k) vel[k] = 0.5 * (next[k] - prev[k]);
  const double speed = sqrt(vel[0] * vel[0] + vel[1] * vel[1] + vel[2] * vel[2]);
  t.obstacle = c * speed;
  if (!g) return t;
  const double ws = P.w_smooth, wc = P.w_collision;
  const bool exact = P.gradient == GradientKind::Exact;
  for (int k = 0; k < 3; ++k) g[k] = ws * (2.0 * q[k] - prev[k] - next[k]);  // w_s (Aξ + b)
  if (dc != 0.0 && speed > kMinSpeed_m) {
    double u[3], gc[3];
    for (int k = 0; k < 3; ++k) {
      u[k] = vel[k] / speed;
      gc[k] = dc * gd[k];
    }
    if (exact) {
      const double s = wc * speed;
      for (int k = 0; k < 3; ++k) {
        g[k] += s * gc[k];
        cu[k] = c * u[k];
      }
    } else {
      double acc[3];
      for (int k = 0; k < 3; ++k) acc[k] = next[k] - 2.0 * q[k] + prev[k];
      const double ua = u[0] * acc[0] + u[1] * acc[1] + u[2] * acc[2];
      const double ug = u[0] * gc[0] + u[1] * gc[1] + u[2] * gc[2];
      const double speed2 = speed * speed, s = wc * speed;
      for (int k = 0; k < 3; ++k) {
        const double kappa = (acc[k] - u[k] * ua) / speed2;
        g[k] += s * (gc[k] - u[k] * ug - c * kappa);
      }
    }
  } else if (exact) {
    for (int k = 0; k < 3; ++k) cu[k] = 0.0;
  }
  return t;
}

/// gradient exact, second pass at waypoint i: ∂‖q̇_j‖/∂q_i = +½ q̂̇_j for j = i − 1, −½ q̂̇_j for
/// j = i + 1. cu_prev / cu_next are null at the ends.
RMPB_HD void exactCorrection(const Params& P, const double* cu_prev, const double* cu_next,
                             double* g) {
  const double s = 0.5 * P.w_collision;
  for (int k = 0; k < 3; ++k) {
    double a = 0.0;
    if (cu_prev) a += cu_prev[k];
    if (cu_next) a -= cu_next[k];
    g[k] += s * a;
  }
}

/// Objective reference: the potential c(D(p)) (no gradient).
template <class Dist>
RMPB_HD double referencePotential(const Params& P, const Dist& dist, const double* p) {
  return potential(dist.value(p) - P.robot_radius_m, P.epsilon_m, nullptr);
}

/// Objective reference: central differences of the potential at q with step fd_step_m (all six
/// neighbours, as the authors do) into gc.
template <class Dist>
RMPB_HD void referencePotentialGradient(const Params& P, const Dist& dist, const double* q,
                                        double* gc) {
  const double h = P.fd_step_m;
  for (int k = 0; k < 3; ++k) {
    double a[3], b[3];
    for (int j = 0; j < 3; ++j) {
      a[j] = q[j] + (j == k ? h : 0.0);
      b[j] = q[j] - (j == k ? h : 0.0);
    }
    gc[k] = (referencePotential(P, dist, a) - referencePotential(P, dist, b)) / (2.0 * h);
  }
}

/// Objective reference at waypoint q: its terms from its potential c, the previous point's
/// c_prev (the start's for the first waypoint) and, if g is non-null, ∇U there from the
/// potential gradient gc (chomp_optimizer.h).
RMPB_HD Terms referenceWaypoint(const Params& P, const double* prev, const double* q,
                                const double* next, double c, double c_prev, const double* gc,
                                double* g) {
  const double points = static_cast<double>(P.n + 2);  // N of the authors' code
  Terms t;
  t.smooth = squaredDistance(q, prev);
  double vel[3];  // per interval; the authors' v = N·vel
  for (int k = 0; k < 3; ++k) vel[k] = 0.5 * (next[k] - prev[k]);
  const double speed = sqrt(vel[0] * vel[0] + vel[1] * vel[1] + vel[2] * vel[2]);
  // ½/(N−1)·‖N·vel‖·(c_i + c_{i−1}).
  t.obstacle = 0.5 / (points - 1.0) * points * speed * (c + c_prev);
  if (!g) return t;
  const double wsn = P.w_smooth * (points - 1.0), wc = P.w_collision;
  for (int k = 0; k < 3; ++k) g[k] = wsn * (2.0 * q[k] - prev[k] - next[k]);  // w_s (N−1)(Aξ + b)
  if (speed > kMinSpeed_m) {  // (the authors divide by 0 here: NaN)
    double u[3], acc[3];
    for (int k = 0; k < 3; ++k) {
      u[k] = vel[k] / speed;
      acc[k] = next[k] - 2.0 * q[k] + prev[k];
    }
    const double ua = u[0] * acc[0] + u[1] * acc[1] + u[2] * acc[2];
    const double ug = u[0] * gc[0] + u[1] * gc[1] + u[2] * gc[2];
    const double speed2 = speed * speed, s = wc * speed;
    for (int k = 0; k < 3; ++k) {
      const double kappa = (acc[k] - u[k] * ua) / speed2;
      g[k] += s * (gc[k] - u[k] * ug - c * kappa);
    }
  }
  return t;
}

/// Sums the waypoint terms in waypoint order (the host loop and the device's thread 0 alike).
struct CostSum {
  double smooth = 0.0, obstacle = 0.0;
  RMPB_HD void add(const Terms& t) {
    smooth += t.smooth;
    obstacle += t.obstacle;
  }
  /// Adds the last segment ‖goal − q_n‖², scales f_smooth (½, times N − 1 for objective
  /// reference) and weights: the cost of the trajectory.
  RMPB_HD ChompCost finish(const Params& P, const double* last, const double* goal) const {
    double f_smooth = smooth + squaredDistance(goal, last);
    f_smooth *=
        P.objective == Objective::Reference ? 0.5 * (static_cast<double>(P.n + 2) - 1.0) : 0.5;
    ChompCost cost;
    cost.smooth = f_smooth;
    cost.obstacle = obstacle;
    cost.total = P.w_smooth * f_smooth + P.w_collision * obstacle;
    return cost;
  }
};

/// The step 1/η_it = 1/(λ√it), scaled down so that no waypoint of step (A⁻¹∇U) moves more than
/// max_step_m when that is > 0.
RMPB_HD double stepScale(const Params& P, int it, const double* step, int n) {
  double scale = 1.0 / (P.lambda * sqrt(static_cast<double>(it)));
  if (P.max_step_m > 0.0) {
    double largest2 = 0.0;
    for (int i = 0; i < n; ++i) {
      const double* s = step + 3 * i;
      const double m2 = s[0] * s[0] + s[1] * s[1] + s[2] * s[2];
      if (m2 > largest2) largest2 = m2;
    }
    const double largest_m = scale * sqrt(largest2);
    if (largest_m > P.max_step_m) scale *= P.max_step_m / largest_m;
  }
  return scale;
}

/// Stop rule relative: |U_{k−1} − U_k| < tolerance·|U_{k−1}|.
RMPB_HD bool relativeStops(double previous, double current, double tolerance) {
  return fabs(previous - current) < tolerance * fabs(previous);
}

/// Stop rule reference (the authors'), fed the cost before every update.
struct ReferenceStop {
  double tolerance = 0.0;
  double checked_cost = 0.0;  ///< U of the previous check (U_0 before the first)
  /// U_i = cost before 0-based update i (after i updates); true: stop after applying update i.
  RMPB_HD bool stopAfter(int i, double cost_before) {
    if (i <= 5) return false;  // the authors' minimum of iterations (checked from i = 6)
    // |ΔU|/(U + 1): the authors' guard against U near 0 (U >= 0 here).
    const bool stop = fabs(cost_before - checked_cost) / (checked_cost + 1.0) < tolerance;
    checked_cost = cost_before;
    return stop;
  }
};

// ---------------------------------------------------------------------------------------------
// Solves with A = tridiag(−1, 2, −1), the metric of both objectives (the reference's N − 1
// scales ∇f_smooth, not A).

/// Cholesky factor of tridiag(−1, 2, −1) of size n: inv_diag[i] = 1/L_ii, sub[i] = L_{i+1,i}.
RMPB_HD void secondDifferenceFactor(int n, double* inv_diag, double* sub) {
  double l_prev_inv = 0.0;
  for (int i = 0; i < n; ++i) {
    double pivot = 2.0;
    if (i > 0) {
      sub[i - 1] = -1.0 * l_prev_inv;  // L_{i,i−1} = A_{i,i−1} / L_{i−1,i−1}
      pivot -= sub[i - 1] * sub[i - 1];
    }
    l_prev_inv = 1.0 / sqrt(pivot);
    inv_diag[i] = l_prev_inv;
  }
}

/// A⁻¹ applied in place to axis `axis` of x (n waypoints, stride 3) by the banded factor: the
/// forward and backward sweeps of a tridiagonal Cholesky (Thomas) solve.
RMPB_HD void bandedSolveAxis(int n, const double* inv_diag, const double* sub, double* x,
                             int axis) {
  double* v = x + axis;
  v[0] *= inv_diag[0];
  for (int i = 1; i < n; ++i) v[3 * i] = (v[3 * i] - sub[i - 1] * v[3 * (i - 1)]) * inv_diag[i];
  v[3 * (n - 1)] *= inv_diag[n - 1];
  for (int i = n - 2; i >= 0; --i) v[3 * i] = (v[3 * i] - sub[i] * v[3 * (i + 1)]) * inv_diag[i];
}

/// Dense solve (solver dense on the device): the n×n matrix A is stored as its packed lower
/// triangle, element (i, j ≤ i) at triIndex(i, j), and factored A = LLᵀ by a right-looking
/// Cholesky every update, O(n³), as the authors' dense LDLT costs. The functions below are the
/// phases of one block's work: thread `tid` of `nt` does its share, and the caller separates the
/// phases by a barrier (__syncthreads on the device; nothing on the host, nt = 1). L stores
/// 1/L_kk on its diagonal. On tridiag(−1, 2, −1) every product with a structural zero is an
/// exact zero, so the factor and the solve round exactly as the banded ones above.
RMPB_HD long long triIndex(int i, int j) { return static_cast<long long>(i) * (i + 1) / 2 + j; }

/// Packed lower triangle of tridiag(−1, 2, −1) into L.
RMPB_HD void denseLoadSecondDifference(double* L, int n, int tid, int nt) {
  for (int i = tid; i < n; i += nt) {
    double* row = L + triIndex(i, 0);
    for (int j = 0; j < i - 1; ++j) row[j] = 0.0;
    if (i > 0) row[i - 1] = -1.0;
    row[i] = 2.0;
  }
}

/// Column k, phase 1: L_ik = A_ik / L_kk (as A_ik · (1/L_kk)) for i > k. Reads L_kk (the pivot,
/// not yet inverted); nobody writes it in this phase.
RMPB_HD void denseFactorColumn(double* L, int n, int k, int tid, int nt) {
  const double inv = 1.0 / sqrt(L[triIndex(k, k)]);
  for (int i = k + 1 + tid; i < n; i += nt) L[triIndex(i, k)] *= inv;
}

/// Column k, phase 2: the trailing update A_ij −= L_ik L_jk (k < j ≤ i), and thread 0 stores
/// 1/L_kk on the diagonal (no one reads it in this phase). The (n−1−k)(n−k)/2 elements are dealt
/// out in row order, element e to thread e mod nt (neighbouring threads, neighbouring entries):
/// each element gets its one subtraction per column whatever the split, so the bits do not
/// depend on nt.
RMPB_HD void denseFactorTrailing(double* L, int n, int k, int tid, int nt) {
  if (tid == 0) L[triIndex(k, k)] = 1.0 / sqrt(L[triIndex(k, k)]);
  const int m = n - 1 - k;  // trailing rows k + 1 .. n − 1; local row r has r + 1 entries
  int r = 0, c = tid;
  while (c > r && r < m) {
    c -= r + 1;
    ++r;
  }
  while (r < m) {
    const int i = k + 1 + r, j = k + 1 + c;
    L[triIndex(i, j)] -= L[triIndex(i, k)] * L[triIndex(j, k)];
    c += nt;
    while (c > r && r < m) {
      c -= r + 1;
      ++r;
    }
  }
}

/// Forward substitution L y = b, column j: y_j = b_j / L_jj (each thread computes it), then
/// b_i −= L_ij y_j for i > j; y_{j−1}, held by thread 0 in y_prev, is stored now (no one reads
/// entry j − 1 in this phase). After the last column (j = n) thread 0 stores y_{n−1} only.
RMPB_HD void denseForwardColumn(const double* L, int n, int j, double* x, double* y_prev, int tid,
                                int nt) {
  if (tid == 0 && j > 0)
    for (int a = 0; a < 3; ++a) x[3 * (j - 1) + a] = y_prev[a];
  if (j >= n) return;
  const double inv = L[triIndex(j, j)];
  double y[3];
  for (int a = 0; a < 3; ++a) y[a] = x[3 * j + a] * inv;
  for (int i = j + 1 + tid; i < n; i += nt) {
    const double lij = L[triIndex(i, j)];
    for (int a = 0; a < 3; ++a) x[3 * i + a] -= lij * y[a];
  }
  for (int a = 0; a < 3; ++a) y_prev[a] = y[a];
}

/// Backward substitution Lᵀ x = y, column j (from n − 1 down): x_j = y_j / L_jj, then
/// y_i −= L_ji x_j for i < j; x_{j+1}, held by thread 0, is stored now. j = −1: store x_0 only.
RMPB_HD void denseBackwardColumn(const double* L, int n, int j, double* x, double* x_prev, int tid,
                                 int nt) {
  if (tid == 0 && j < n - 1)
    for (int a = 0; a < 3; ++a) x[3 * (j + 1) + a] = x_prev[a];
  if (j < 0) return;
  const double inv = L[triIndex(j, j)];
  double z[3];
  for (int a = 0; a < 3; ++a) z[a] = x[3 * j + a] * inv;
  const double* row = L + triIndex(j, 0);
  for (int i = tid; i < j; i += nt)
    for (int a = 0; a < 3; ++a) x[3 * i + a] -= row[i] * z[a];
  for (int a = 0; a < 3; ++a) x_prev[a] = z[a];
}

/// The whole dense solve on the host (one "thread", no barriers needed): A⁻¹ applied to x in
/// place, L (n(n+1)/2 doubles) as scratch. The device runs the same phases with barriers.
RMPB_HD void denseSolveSerial(double* L, int n, double* x) {
  denseLoadSecondDifference(L, n, 0, 1);
  for (int k = 0; k < n; ++k) {
    denseFactorColumn(L, n, k, 0, 1);
    denseFactorTrailing(L, n, k, 0, 1);
  }
  double held[3] = {0, 0, 0};
  for (int j = 0; j <= n; ++j) denseForwardColumn(L, n, j, x, held, 0, 1);
  for (int j = n - 1; j >= -1; --j) denseBackwardColumn(L, n, j, x, held, 0, 1);
}

}  // namespace core
}  // namespace chomp
}  // namespace rmpbench
