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

void requireRange(bool ok, const char* field, double value, const char* what) {
  if (!ok)
    throw InputError(std::string("chomp: ") + field + " = " + std::to_string(value) + " " + what);
}

/// A DistanceFn as the core's distance (value only; objective reference).
struct FnDistance {
  const DistanceFn& fn;
  double value(const double* p) const { return fn(Eigen::Vector3d(p[0], p[1], p[2]), nullptr); }
};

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

ReferenceStopRule::ReferenceStopRule(double tolerance, double initial_cost) {
  rule_.tolerance = tolerance;
  rule_.checked_cost = initial_cost;
}

core::Params coreParams(const ChompOptions& o) {
  core::Params p;
  p.n = o.waypoints;
  p.w_smooth = o.w_smooth;
  p.w_collision = o.w_collision;
  p.epsilon_m = o.epsilon_m;
  p.lambda = o.lambda;
  p.tolerance = o.tolerance;
  p.max_step_m = o.max_step_m;
  p.robot_radius_m = o.robot_radius_m;
  p.fd_step_m = o.fd_step_m;
  p.max_iterations = o.max_iterations;
  p.time_limit_s = o.time_limit_s;
  p.init = o.init;
  p.gradient = o.gradient;
  p.objective = o.objective;
  p.stop_rule = o.stop_rule;
  p.solver = o.solver;
  p.lookup = o.lookup;
  return p;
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
  inv_diag_.resize(n);
  sub_.resize(std::max(n - 1, 0));
  // NOTE: sub_ has n − 1 entries; the core writes sub[i − 1] for i >= 1 only.
  core::secondDifferenceFactor(n, inv_diag_.data(), sub_.data());
}

void TridiagonalCholesky::solveInPlace(Eigen::Matrix3Xd& x) const {
  const Eigen::Index n = inv_diag_.size();
  RMPB_CHECK(x.cols() == n);
  for (int axis = 0; axis < 3; ++axis)
    core::bandedSolveAxis(static_cast<int>(n), inv_diag_.data(), sub_.data(), x.data(), axis);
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
  for (int i = 0; i < n; ++i)
    core::initialWaypoint(options_.init, i, n, start_m.data(), goal_m.data(), xi_.col(i).data());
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
  const int n = static_cast<int>(xi_.cols());
  const core::Params P = coreParams(options_);
  const bool exact = options_.gradient == GradientKind::Exact;
  const double* xi = xi_.data();
  core::CostSum sum;
  for (int i = 0; i < n; ++i) {
    const double* prev = i == 0 ? start_m_.data() : xi + 3 * (i - 1);
    const double* next = i == n - 1 ? goal_m_.data() : xi + 3 * (i + 1);
    sum.add(core::oursWaypoint(P, prev, xi + 3 * i, next, d_[i], grad_d_.col(i).data(),
                               grad ? grad->col(i).data() : nullptr, cu_.col(i).data()));
  }
  if (grad && exact)
    for (int i = 0; i < n; ++i)
      core::exactCorrection(P, i > 0 ? cu_.col(i - 1).data() : nullptr,
                            i < n - 1 ? cu_.col(i + 1).data() : nullptr, grad->col(i).data());
  return sum.finish(P, xi + 3 * (n - 1), goal_m_.data());
}

ChompCost ChompOptimizer::evaluateReference(const DistanceFn& distance, Eigen::Matrix3Xd* grad) {
  const int n = static_cast<int>(xi_.cols());
  const core::Params P = coreParams(options_);
  const FnDistance dist{distance};
  const double* xi = xi_.data();
  core::CostSum sum;
  double c_prev = core::referencePotential(P, dist, start_m_.data());
  for (int i = 0; i < n; ++i) {
    const double* q = xi + 3 * i;
    const double* prev = i == 0 ? start_m_.data() : xi + 3 * (i - 1);
    const double* next = i == n - 1 ? goal_m_.data() : xi + 3 * (i + 1);
    const double c = core::referencePotential(P, dist, q);
    double gc[3] = {0, 0, 0};
    if (grad) core::referencePotentialGradient(P, dist, q, gc);
    sum.add(core::referenceWaypoint(P, prev, q, next, c, c_prev, gc,
                                    grad ? grad->col(i).data() : nullptr));
    c_prev = c;
  }
  return sum.finish(P, xi + 3 * (n - 1), goal_m_.data());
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
  const core::Params params = coreParams(options_);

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
    const double scale = core::stepScale(params, it, step_.data(), static_cast<int>(step_.cols()));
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
    const bool relative_stops = options_.stop_rule == StopRule::Relative &&
                                core::relativeStops(previous, current.total, options_.tolerance);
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
