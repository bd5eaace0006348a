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

}  // namespace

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
  const bool resized = o.waypoints != options_.waypoints || xi_.cols() != o.waypoints;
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
    double c = 0.0, dc = 0.0;
    if (d < 0.0) {
      c = -d + 0.5 * eps;
      dc = -1.0;
    } else if (d <= eps) {
      c = (d - eps) * (d - eps) / (2.0 * eps);
      dc = (d - eps) / eps;
    }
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

ChompCost ChompOptimizer::cost(const DistanceFn& distance) {
  sampleDistances(distance);
  return evaluate(nullptr);
}

ChompCost ChompOptimizer::costAndGradient(const DistanceFn& distance, Eigen::Matrix3Xd* gradient) {
  RMPB_CHECK(gradient != nullptr);
  gradient->resize(3, xi_.cols());
  sampleDistances(distance);
  return evaluate(gradient);
}

ChompSummary ChompOptimizer::optimize(const DistanceFn& distance) {
  const double t0_s = monotonicSeconds();
  ChompSummary summary;
  cost_history_.clear();
  cost_history_.reserve(static_cast<size_t>(options_.max_iterations) + 1);

  sampleDistances(distance);
  ChompCost current = evaluate(&step_);
  summary.initial_cost = current;
  cost_history_.push_back(current.total);
  summary.stop_reason = StopReason::MaxIterations;

  for (int it = 1; it <= options_.max_iterations; ++it) {
    if (monotonicSeconds() - t0_s >= options_.time_limit_s) {
      summary.stop_reason = StopReason::TimeLimit;
      break;
    }
    // Covariant step: δ = (1/η) A⁻¹ ∇U, η = λ √it.
    metric_.solveInPlace(step_);
    double scale = 1.0 / (options_.lambda * std::sqrt(static_cast<double>(it)));
    if (options_.max_step_m > 0.0) {
      const double largest_m = scale * std::sqrt(step_.colwise().squaredNorm().maxCoeff());
      if (largest_m > options_.max_step_m) scale *= options_.max_step_m / largest_m;
    }
    xi_.noalias() -= scale * step_;
    summary.iterations = it;

    const double previous = current.total;
    sampleDistances(distance);
    current = evaluate(&step_);
    cost_history_.push_back(current.total);
    if (std::abs(previous - current.total) < options_.tolerance * std::abs(previous)) {
      summary.stop_reason = StopReason::Converged;
      break;
    }
  }
  summary.final_cost = current;
  summary.wall_time_s = monotonicSeconds() - t0_s;
  return summary;
}

}  // namespace chomp
}  // namespace rmpbench
