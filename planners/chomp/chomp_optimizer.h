#pragma once
/// CHOMP trajectory optimizer core (Zucker et al., IJRR 2013) for a point/sphere robot in R³,
/// independent of maps and worlds: the obstacle term reads a distance+gradient callable, so tests
/// can inject an analytic signed distance and the planner its ESDF lookup.
///
/// Conventions (one time unit per waypoint interval, i.e. Δt = 1, K unscaled):
/// - ξ = (q_1..q_n) interior waypoints, q_0 = start and q_{n+1} = goal fixed.
/// - f_smooth = ½‖Kξ + e‖² = ½ Σ_{j=0..n} ‖q_{j+1} − q_j‖² (metres²); A = KᵀK = tridiag(−1, 2, −1),
///   ∇f_smooth = Aξ + b with b = Kᵀe (b_1 = −q_0, b_n = −q_{n+1}).
/// - f_obs = Σ_{i=1..n} c(D(q_i))·‖q̇_i‖ with q̇_i = (q_{i+1} − q_{i−1})/2, so f_obs ≈ ∫ c ds (an
///   arc-length integral in metres², independent of n); D = distance − robot_radius_m and
///   c(D) = −D + ε/2 (D < 0), (D − ε)²/(2ε) (0 ≤ D ≤ ε), 0 otherwise.
/// - U = w_smooth·f_smooth + w_collision·f_obs. (docs/method.md §6 writes U = f_smooth + λ f_obs
///   and uses λ for the step; here the two weights set the objective and λ only the step, as in
///   rmp_dl's chomp.yml where both weights and λ appear.)
/// - Obstacle gradient, `functional` (default, Zucker eq. 10–12):
///   ∇f_obs(q_i) = ‖q̇_i‖ [(I − q̂̇q̂̇ᵀ) c'(D) ∇D − c κ_i], κ_i = ‖q̇_i‖⁻² (I − q̂̇q̂̇ᵀ) q̈_i with
///   q̈_i = q_{i+1} − 2q_i + q_{i−1}. It approximates the exact gradient of the discrete f_obs to
///   O(Δt²) of the path's variation; `exact` gives that exact discrete gradient instead
///   (‖q̇_i‖ c'_i ∇D_i + ½(c_{i−1} q̂̇_{i−1} − c_{i+1} q̂̇_{i+1})) for verification.
/// - Update at iteration i = 1, 2, ...: ξ ← ξ − (1/η_i) A⁻¹ ∇U with η_i = λ·√i (learning rate
///   (1/λ)/√i), A⁻¹ applied by a tridiagonal Cholesky solve per dimension (`solver` banded) or by
///   a dense LDLT of the n×n A re-factorized every update (`solver` dense, the authors' cost
///   profile; same result to rounding). If max_step_m > 0 and some waypoint would move farther,
///   the whole update is scaled down uniformly so that the largest waypoint move is max_step_m.
/// - Stop rule `relative` (ours): |U_{k−1} − U_k| < tolerance·|U_{k−1}| after update k (tolerance 0
///   never converges). Also: max_iterations updates, or time_limit_s passed.
///
/// `objective` reference: the optimizer of the paper's authors (docs/method.md §6), with N = n + 2
/// points in all (start and goal included):
/// - f_smooth = (N−1)·½ Σ_{j=0..n} ‖q_{j+1} − q_j‖², ∇f_smooth = (N−1)(Aξ + b).
/// - f_obs = Σ_{i=1..n} ½/(N−1)·‖v_i‖·(c_i + c_{i−1}) with v_i = N(q_{i+1} − q_{i−1})/2 and c_0 the
///   potential at the start (the goal's potential never enters).
/// - ∇f_obs(q_i) = (1/N)‖v_i‖ (P g_i − c_i P a_i/‖v_i‖²), P = I − v̂v̂ᵀ, a_i = N²(q_{i+1} − 2q_i +
///   q_{i−1}), g_i = central differences of the potential c(D(q_i ± h e_k))/(2h), h = fd_step_m
///   (the map resolution). N cancels: this is the functional gradient above with c'(D)∇D
///   replaced by g_i. It is not the gradient of this f_obs (that is the authors' choice).
/// - Stop rule `reference`: at 0-based update i ≥ 6, after applying it, stop if
///   |U_i − U_p|/(U_p + 1) < tolerance where U_i is the cost before update i and U_p the cost
///   of the previous check (U_0 at the first check). So at least 7 updates run.
#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "rmpbench/planners/chomp_core.h"

namespace rmpbench {
namespace chomp {

/// Signed distance to the obstacles at p (metres, positive in free space); writes its gradient
/// (pointing away from obstacles) to *grad unless grad is null (the reference objective never
/// asks for it).
using DistanceFn = std::function<double(const Eigen::Vector3d& p_m, Eigen::Vector3d* grad)>;

const char* stopReasonName(StopReason r);  ///< "converged", "max_iterations", "time_limit"
const char* solverName(Solver s);          ///< "banded", "dense"

/// Optimizer settings; defaults are docs/method.md §6 (rmp_dl chomp.yml).
struct ChompOptions {
  int waypoints = 200;          ///< n, interior waypoints (start and goal are extra, fixed)
  double w_smooth = 0.1;        ///< weight of f_smooth
  double w_collision = 40.0;    ///< weight of f_obs
  double epsilon_m = 0.1;       ///< ε: clearance where the obstacle cost starts
  double lambda = 1000.0;       ///< η_1; the step is 1/η_i with η_i = λ·√i
  int max_iterations = 250;     ///< cap on updates (the swept CHOMP variant label)
  double tolerance = 1e-4;      ///< relative cost change for convergence
  double time_limit_s = 10.0;   ///< wall-time limit of optimize()
  double max_step_m = 0.0;      ///< largest waypoint move per update; 0 = unlimited
  double robot_radius_m = 0.0;  ///< subtracted from the distance: D = distance − radius
  InitKind init = InitKind::Straight;
  GradientKind gradient = GradientKind::Functional;  ///< objective ours only
  Objective objective = Objective::Ours;
  StopRule stop_rule = StopRule::Relative;
  Solver solver = Solver::Banded;
  DistanceLookup lookup = DistanceLookup::Trilinear;  ///< read by the planner, not the optimizer
  /// h of the reference potential gradient, m; must be > 0 for objective reference (the planner
  /// replaces 0 by the map's voxel size).
  double fd_step_m = 0.0;
};

/// The options of a preset: `ours` (= ChompOptions()) or `reference` (the authors' optimizer:
/// N = 200 points, i.e. 198 waypoints; reference objective and stop rule; nearest lookup; dense
/// solve). InputError naming "preset" for another name.
ChompOptions chompPreset(const std::string& name);

/// The authors' stop test (objective reference, see above), fed the cost before every update.
/// (core::ReferenceStop, the source the device runs too.)
class ReferenceStopRule {
 public:
  ReferenceStopRule(double tolerance, double initial_cost);
  /// U_i = cost before 0-based update i (after i updates); true: stop after applying update i.
  bool stopAfter(int i, double cost_before) { return rule_.stopAfter(i, cost_before); }

 private:
  core::ReferenceStop rule_;
};

/// The numeric settings of `o` as the shared core (and the GPU batch) take them.
core::Params coreParams(const ChompOptions& o);

/// Result of optimize().
struct ChompSummary {
  int iterations = 0;  ///< updates applied
  StopReason stop_reason = StopReason::MaxIterations;
  ChompCost initial_cost;
  ChompCost final_cost;  ///< of the returned waypoints
  double wall_time_s = 0.0;
  double iteration_time_median_s = 0.0;  ///< median wall time of one update (0 if none)
  double iteration_time_total_s = 0.0;   ///< sum over the updates (wall_time_s minus setup)
  Solver solver = Solver::Banded;
};

/// Per-trial stats of a run: solver, iteration_time_median_s, iteration_time_total_s and
/// timers {"chomp/iteration": total} (seconds).
nlohmann::json iterationStats(const ChompSummary& summary);

/// Cholesky factor of a symmetric positive definite tridiagonal matrix (banded, O(n) memory),
/// solving A x = b for the rows of a 3×n matrix in place (one solve per dimension, fused).
class TridiagonalCholesky {
 public:
  /// Factors A with diagonal `diag` (n) and off-diagonal `off` (n−1). Aborts if A is not SPD.
  void factor(const Eigen::VectorXd& diag, const Eigen::VectorXd& off);
  /// Factors tridiag(−1, 2, −1) of size n (the CHOMP smoothness metric A = KᵀK).
  void factorSecondDifference(int n);
  /// Overwrites each row of x (3×n) with A⁻¹ applied to it. No allocation.
  void solveInPlace(Eigen::Matrix3Xd& x) const;
  int size() const { return static_cast<int>(inv_diag_.size()); }

 private:
  Eigen::VectorXd inv_diag_;  ///< 1 / L_ii
  Eigen::VectorXd sub_;       ///< L_{i+1,i}
};

/// The optimizer. Buffers are allocated in setOptions/initialize only; optimize() and the cost
/// functions do not allocate (apart from whatever the DistanceFn does).
class ChompOptimizer {
 public:
  /// InputError naming the field if an option is out of range.
  explicit ChompOptimizer(const ChompOptions& options = ChompOptions());
  /// Replaces the options (validated), resizing buffers if the waypoint count changed.
  void setOptions(const ChompOptions& options);
  const ChompOptions& options() const { return options_; }

  /// Fixes the end points and sets the initial waypoints per options().init.
  void initialize(const Eigen::Vector3d& start_m, const Eigen::Vector3d& goal_m);
  /// Fixes the end points and sets the waypoints (3×n, n = options().waypoints).
  void setTrajectory(const Eigen::Vector3d& start_m, const Eigen::Vector3d& goal_m,
                     const Eigen::Matrix3Xd& waypoints_m);

  /// Cost of the current waypoints.
  ChompCost cost(const DistanceFn& distance);
  /// Cost of the current waypoints and ∇U (3×n) per options().gradient.
  ChompCost costAndGradient(const DistanceFn& distance, Eigen::Matrix3Xd* gradient);
  /// Runs CHOMP from the current waypoints until convergence, the iteration cap or the time limit.
  ChompSummary optimize(const DistanceFn& distance);

  const Eigen::Matrix3Xd& waypoints() const { return xi_; }
  Eigen::Vector3d start() const { return start_m_; }
  Eigen::Vector3d goal() const { return goal_m_; }
  /// U before every update and of the final waypoints (iterations + 1 entries).
  const std::vector<double>& costHistory() const { return cost_history_; }

 private:
  /// Distances (minus radius) and their gradients at all waypoints into d_, grad_d_.
  void sampleDistances(const DistanceFn& distance);
  /// Costs from d_ (and gradient into `grad` when non-null).
  ChompCost evaluate(Eigen::Matrix3Xd* grad);
  /// Reference objective (see above) from the current waypoints: samples the distances itself.
  ChompCost evaluateReference(const DistanceFn& distance, Eigen::Matrix3Xd* grad);
  /// Overwrites step_ with A⁻¹ step_ per options().solver.
  void applyMetricInverse();
  void resize(int n);

  ChompOptions options_;
  Eigen::Vector3d start_m_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d goal_m_ = Eigen::Vector3d::Zero();
  TridiagonalCholesky metric_;
  Eigen::Matrix3Xd xi_;      ///< waypoints, one column each (contiguous xyz)
  Eigen::Matrix3Xd grad_d_;  ///< ∇D at each waypoint
  Eigen::VectorXd d_;        ///< D at each waypoint
  Eigen::Matrix3Xd cu_;      ///< c_i·q̂̇_i (exact gradient only)
  Eigen::Matrix3Xd step_;    ///< ∇U, then A⁻¹∇U
  Eigen::MatrixXd dense_a_;  ///< n×n A (solver dense only)
  Eigen::LDLT<Eigen::MatrixXd> dense_ldlt_;
  Eigen::MatrixXd dense_rhs_;  ///< n×3
  std::vector<double> cost_history_;
  std::vector<double> iteration_times_s_;
};

}  // namespace chomp
}  // namespace rmpbench
