#include "chomp/chomp_optimizer.h"

#include <algorithm>
#include <cmath>

#include "chomp/chomp_params.h"
#include "rmpbench/core/error.h"
#include "rmpbench/core/param_archive.h"
#include "rmpbench/core/system.h"

namespace rmpbench {
namespace chomp {

namespace {

/// Below this speed (metres per waypoint interval) the motion direction is undefined: the
/// obstacle term of that waypoint is skipped (two coincident neighbours).
constexpr double kMinSpeed_m = 1e-12;

void requireRange(bool ok, const char* field, double value, const char* what) {
  if (!ok)
    throw InputError(std::string("chomp: ") + field + " = " + std::to_string(value) + " " + what);
}

/// The obstacle potential c(D) of docs/method.md §6; writes c'(D) to *dc when non-null.
double potential(double d, double eps, double* dc = nullptr) {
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

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + mid, v.end());
  if (v.size() % 2 == 1) return v[mid];
  return 0.5 * (v[mid] + *std::max_element(v.begin(), v.begin() + mid));
}

}  // namespace

const char* solverName(Solver s) { return s == Solver::Dense ? "dense" : "banded"; }

ChompOptions chompPreset(const std::string& name) {
  ChompOptions o;
  if (name == "ours") return o;
  if (name != "reference")
    throw InputError("chomp: preset '" + name + "' unknown (known: ours, reference)");
  // rmp_dl chomp.yml: N = 200 points with start and goal; the other values equal ours.
  o.waypoints = 198;
  o.objective = Objective::Reference;
  o.stop_rule = StopRule::Reference;
  o.lookup = DistanceLookup::Nearest;
  o.solver = Solver::Dense;
  return o;
}

nlohmann::json iterationStats(const ChompSummary& s) {
  return {{"solver", solverName(s.solver)},
          {"iteration_time_median_s", s.iteration_time_median_s},
          {"iteration_time_total_s", s.iteration_time_total_s},
          {"timers", {{"chomp/iteration", s.iteration_time_total_s}}}};
}

ReferenceStopRule::ReferenceStopRule(double tolerance, double initial_cost)
    : tolerance_(tolerance), checked_cost_(initial_cost) {}

bool ReferenceStopRule::stopAfter(int i, double cost_before) {
  if (i <= 5) return false;  // the authors' minimum of iterations (checked from i = 6)
  // |ΔU|/(U + 1): the authors' guard against U near 0 (U >= 0 here).
  const bool stop = std::abs(cost_before - checked_cost_) / (checked_cost_ + 1.0) < tolerance_;
  checked_cost_ = cost_before;
  return stop;
}

const char* stopReasonName(StopReason r) {
  switch (r) {
    case StopReason::Converged:
      return "converged";
    case StopReason::MaxIterations:
      return "max_iterations";
    case StopReason::TimeLimit:
      return "time_limit";
  }
  return "unknown";
}

// ---------------------------------------------------------------------------------------------
// TridiagonalCholesky

void TridiagonalCholesky::factor(const Eigen::VectorXd& diag, const Eigen::VectorXd& off) {
  const Eigen::Index n = diag.size();
  RMPB_CHECK(n >= 1 && off.size() == n - 1);
  inv_diag_.resize(n);
  sub_.resize(std::max<Eigen::Index>(n - 1, 0));
  double l_prev_inv = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    double pivot = diag[i];
    if (i > 0) {
      sub_[i - 1] = off[i - 1] * l_prev_inv;  // L_{i,i−1} = A_{i,i−1} / L_{i−1,i−1}
      pivot -= sub_[i - 1] * sub_[i - 1];
    }
    RMPB_CHECK(pivot > 0.0);  // not positive definite
    l_prev_inv = 1.0 / std::sqrt(pivot);
    inv_diag_[i] = l_prev_inv;
  }
}

void TridiagonalCholesky::factorSecondDifference(int n) {
  RMPB_CHECK(n >= 1);
  factor(Eigen::VectorXd::Constant(n, 2.0), Eigen::VectorXd::Constant(n - 1, -1.0));
}

void TridiagonalCholesky::solveInPlace(Eigen::Matrix3Xd& x) const {
  const Eigen::Index n = inv_diag_.size();
  RMPB_CHECK(x.cols() == n);
  // Forward: L y = b.
  x.col(0) *= inv_diag_[0];
  for (Eigen::Index i = 1; i < n; ++i)
    x.col(i) = (x.col(i) - sub_[i - 1] * x.col(i - 1)) * inv_diag_[i];
  // Backward: Lᵀ x = y.
  x.col(n - 1) *= inv_diag_[n - 1];
  for (Eigen::Index i = n - 2; i >= 0; --i)
    x.col(i) = (x.col(i) - sub_[i] * x.col(i + 1)) * inv_diag_[i];
}

// ---------------------------------------------------------------------------------------------
// ChompOptimizer

ChompOptimizer::ChompOptimizer(const ChompOptions& options) { setOptions(options); }

void ChompOptimizer::setOptions(const ChompOptions& o) {
  validateParams(o, "chomp.");  // the declared ranges (chomp_params.h), as the schema
  requireRange(o.robot_radius_m >= 0.0, "robot_radius_m", o.robot_radius_m, "must be >= 0");
  if (o.objective == Objective::Reference) {
    requireRange(o.fd_step_m > 0.0, "fd_step_m", o.fd_step_m,
                 "must be > 0 for objective=reference (the planner uses the voxel size for 0)");
    if (o.gradient != GradientKind::Functional)
      throw InputError("chomp: gradient=exact needs objective=ours (reference has its own)");
  }
  const bool resized = o.waypoints != options_.waypoints || xi_.cols() != o.waypoints ||
                       (o.solver == Solver::Dense) != (dense_a_.rows() == o.waypoints);
  options_ = o;
  if (resized) resize(o.waypoints);
}

void ChompOptimizer::resize(int n) {
  metric_.factorSecondDifference(n);
  xi_.setZero(3, n);
  grad_d_.setZero(3, n);
  d_.setZero(n);
  cu_.setZero(3, n);
  step_.setZero(3, n);
  if (options_.solver == Solver::Dense) {
    dense_a_.setZero(n, n);
    for (int i = 0; i < n; ++i) {
      dense_a_(i, i) = 2.0;
      if (i + 1 < n) dense_a_(i, i + 1) = dense_a_(i + 1, i) = -1.0;
    }
    dense_rhs_.setZero(n, 3);
    // NOTE: no `dense_ldlt_ = LDLT(n)`: Eigen 3.4's LDLT leaves m_info unset, and assigning it
    // reads that (UBSan: invalid enum load). The first compute() sizes it; later ones reuse it.
    dense_ldlt_.compute(dense_a_);
  } else {
    dense_a_.resize(0, 0);
    dense_rhs_.resize(0, 0);
  }
}

void ChompOptimizer::initialize(const Eigen::Vector3d& start_m, const Eigen::Vector3d& goal_m) {
  start_m_ = start_m;
  goal_m_ = goal_m;
  const int n = options_.waypoints;
  for (int i = 0; i < n; ++i) {
    const double tau = static_cast<double>(i + 1) / (n + 1);
    double s = tau;
    if (options_.init == InitKind::Quintic)
      s = tau * tau * tau * (10.0 + tau * (-15.0 + 6.0 * tau));
    xi_.col(i) = start_m + s * (goal_m - start_m);
  }
}

void ChompOptimizer::setTrajectory(const Eigen::Vector3d& start_m, const Eigen::Vector3d& goal_m,
                                   const Eigen::Matrix3Xd& waypoints_m) {
  if (waypoints_m.cols() != options_.waypoints)
    throw InputError("chomp: trajectory has " + std::to_string(waypoints_m.cols()) +
                     " waypoints, options say " + std::to_string(options_.waypoints));
  start_m_ = start_m;
  goal_m_ = goal_m;
  xi_ = waypoints_m;
}

void ChompOptimizer::sampleDistances(const DistanceFn& distance) {
  const Eigen::Index n = xi_.cols();
  Eigen::Vector3d g;
  for (Eigen::Index i = 0; i < n; ++i) {
    g.setZero();
    d_[i] = distance(xi_.col(i), &g) - options_.robot_radius_m;
    grad_d_.col(i) = g;
  }
}

ChompCost ChompOptimizer::evaluate(Eigen::Matrix3Xd* grad) {
  const Eigen::Index n = xi_.cols();
  const double eps = options_.epsilon_m;
  const double ws = options_.w_smooth, wc = options_.w_collision;
  const bool exact = options_.gradient == GradientKind::Exact;
  double f_smooth = 0.0, f_obs = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Vector3d q = xi_.col(i);
    const Eigen::Vector3d prev = i == 0 ? start_m_ : Eigen::Vector3d(xi_.col(i - 1));
    const Eigen::Vector3d next = i == n - 1 ? goal_m_ : Eigen::Vector3d(xi_.col(i + 1));
    f_smooth += (q - prev).squaredNorm();

    // Obstacle cost c(D) and its derivative c'(D).
    const double d = d_[i];
    double dc = 0.0;
    const double c = potential(d, eps, &dc);
    const Eigen::Vector3d vel = 0.5 * (next - prev);
    const double speed = vel.norm();
    f_obs += c * speed;
    if (!grad) continue;

    Eigen::Vector3d g = ws * (2.0 * q - prev - next);  // w_s (Aξ + b)
    if (dc != 0.0 && speed > kMinSpeed_m) {
      const Eigen::Vector3d u = vel / speed;
      const Eigen::Vector3d gc = dc * grad_d_.col(i);
      if (exact) {
        g += wc * speed * gc;
        cu_.col(i) = c * u;
      } else {
        const Eigen::Vector3d acc = next - 2.0 * q + prev;
        const Eigen::Vector3d kappa = (acc - u * u.dot(acc)) / (speed * speed);
        g += wc * speed * (gc - u * u.dot(gc) - c * kappa);
      }
    } else if (exact) {
      cu_.col(i).setZero();
    }
    grad->col(i) = g;
  }
  f_smooth += (goal_m_ - xi_.col(n - 1)).squaredNorm();
  f_smooth *= 0.5;

  if (grad && exact) {
    // ∂‖q̇_j‖/∂q_i = +½ q̂̇_j for j = i − 1 (q_i is its "next"), −½ q̂̇_j for j = i + 1.
    for (Eigen::Index i = 0; i < n; ++i) {
      Eigen::Vector3d g = Eigen::Vector3d::Zero();
      if (i > 0) g += cu_.col(i - 1);
      if (i < n - 1) g -= cu_.col(i + 1);
      grad->col(i) += 0.5 * wc * g;
    }
  }
  ChompCost cost;
  cost.smooth = f_smooth;
  cost.obstacle = f_obs;
  cost.total = ws * f_smooth + wc * f_obs;
  return cost;
}

ChompCost ChompOptimizer::evaluateReference(const DistanceFn& distance, Eigen::Matrix3Xd* grad) {
  const Eigen::Index n = xi_.cols();
  const double points = static_cast<double>(n + 2);  // N of the authors' code
  const double eps = options_.epsilon_m, h = options_.fd_step_m;
  const double ws = options_.w_smooth, wc = options_.w_collision;
  auto c_at = [&](const Eigen::Vector3d& p) {
    return potential(distance(p, nullptr) - options_.robot_radius_m, eps);
  };
  double f_smooth = 0.0, f_obs = 0.0;
  double c_prev = c_at(start_m_);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Vector3d q = xi_.col(i);
    const Eigen::Vector3d prev = i == 0 ? start_m_ : Eigen::Vector3d(xi_.col(i - 1));
    const Eigen::Vector3d next = i == n - 1 ? goal_m_ : Eigen::Vector3d(xi_.col(i + 1));
    f_smooth += (q - prev).squaredNorm();
    const double c = c_at(q);
    const Eigen::Vector3d vel = 0.5 * (next - prev);  // per interval; the authors' v = N·vel
    const double speed = vel.norm();
    // ½/(N−1)·‖N·vel‖·(c_i + c_{i−1}).
    f_obs += 0.5 / (points - 1.0) * points * speed * (c + c_prev);
    c_prev = c;
    if (!grad) continue;

    Eigen::Vector3d g = ws * (points - 1.0) * (2.0 * q - prev - next);  // w_s (N−1)(Aξ + b)
    // Central differences of the potential (all six neighbours, as the authors do).
    Eigen::Vector3d gc;
    for (int k = 0; k < 3; ++k) {
      Eigen::Vector3d e = Eigen::Vector3d::Zero();
      e[k] = h;
      gc[k] = (c_at(q + e) - c_at(q - e)) / (2.0 * h);
    }
    if (speed > kMinSpeed_m) {  // (the authors divide by 0 here: NaN)
      const Eigen::Vector3d u = vel / speed;
      const Eigen::Vector3d acc = next - 2.0 * q + prev;
      const Eigen::Vector3d kappa = (acc - u * u.dot(acc)) / (speed * speed);
      g += wc * speed * (gc - u * u.dot(gc) - c * kappa);
    }
    grad->col(i) = g;
  }
  f_smooth += (goal_m_ - xi_.col(n - 1)).squaredNorm();
  f_smooth *= 0.5 * (points - 1.0);
  ChompCost cost;
  cost.smooth = f_smooth;
  cost.obstacle = f_obs;
  cost.total = ws * f_smooth + wc * f_obs;
  return cost;
}

ChompCost ChompOptimizer::cost(const DistanceFn& distance) {
  if (options_.objective == Objective::Reference) return evaluateReference(distance, nullptr);
  sampleDistances(distance);
  return evaluate(nullptr);
}

ChompCost ChompOptimizer::costAndGradient(const DistanceFn& distance, Eigen::Matrix3Xd* gradient) {
  RMPB_CHECK(gradient != nullptr);
  gradient->resize(3, xi_.cols());
  if (options_.objective == Objective::Reference) return evaluateReference(distance, gradient);
  sampleDistances(distance);
  return evaluate(gradient);
}

void ChompOptimizer::applyMetricInverse() {
  if (options_.solver == Solver::Banded) {
    metric_.solveInPlace(step_);
    return;
  }
  // The authors' M.ldlt().solve(∇U): a dense factorization of A every update, kept on purpose
  // (it is their per-iteration cost); the buffers are reused, so nothing is allocated.
  dense_ldlt_.compute(dense_a_);
  dense_rhs_ = step_.transpose();
  dense_ldlt_.solveInPlace(dense_rhs_);
  step_ = dense_rhs_.transpose();
}

ChompSummary ChompOptimizer::optimize(const DistanceFn& distance) {
  const double t0_s = monotonicSeconds();
  ChompSummary summary;
  summary.solver = options_.solver;
  cost_history_.clear();
  cost_history_.reserve(static_cast<size_t>(options_.max_iterations) + 1);
  iteration_times_s_.clear();
  iteration_times_s_.reserve(static_cast<size_t>(options_.max_iterations));
  const bool reference = options_.objective == Objective::Reference;

  ChompCost current = costAndGradient(distance, &step_);
  summary.initial_cost = current;
  cost_history_.push_back(current.total);
  summary.stop_reason = StopReason::MaxIterations;
  ReferenceStopRule reference_stop(options_.tolerance, current.total);

  for (int it = 1; it <= options_.max_iterations; ++it) {
    const double iteration_t0_s = monotonicSeconds();
    if (iteration_t0_s - t0_s >= options_.time_limit_s) {
      summary.stop_reason = StopReason::TimeLimit;
      break;
    }
    // Covariant step: δ = (1/η) A⁻¹ ∇U, η = λ √it.
    applyMetricInverse();
    double scale = 1.0 / (options_.lambda * std::sqrt(static_cast<double>(it)));
    if (options_.max_step_m > 0.0) {
      const double largest_m = scale * std::sqrt(step_.colwise().squaredNorm().maxCoeff());
      if (largest_m > options_.max_step_m) scale *= options_.max_step_m / largest_m;
    }
    xi_.noalias() -= scale * step_;
    summary.iterations = it;

    const double previous = current.total;
    // The authors test the cost before this update, once it is applied (0-based update it − 1);
    // when they stop, the new waypoints need only their cost (for the summary), not ∇U.
    const bool reference_stops =
        options_.stop_rule == StopRule::Reference && reference_stop.stopAfter(it - 1, previous);
    if (reference)
      current = evaluateReference(distance, reference_stops ? nullptr : &step_);
    else {
      sampleDistances(distance);
      current = evaluate(reference_stops ? nullptr : &step_);
    }
    cost_history_.push_back(current.total);
    iteration_times_s_.push_back(monotonicSeconds() - iteration_t0_s);
    const bool relative_stops =
        options_.stop_rule == StopRule::Relative &&
        std::abs(previous - current.total) < options_.tolerance * std::abs(previous);
    if (reference_stops || relative_stops) {
      summary.stop_reason = StopReason::Converged;
      break;
    }
  }
  summary.final_cost = current;
  summary.wall_time_s = monotonicSeconds() - t0_s;
  for (double t : iteration_times_s_) summary.iteration_time_total_s += t;
  summary.iteration_time_median_s = median(iteration_times_s_);
  return summary;
}

}  // namespace chomp
}  // namespace rmpbench
