#pragma once
/// Motion of a moving primitive (docs/method.md §2.8, docs/formats.md "Moving primitives"): a
/// rigid translation offset(t) of the primitive's written centre, a pure function of time t
/// (seconds; trial time 0 = the start of the trial). Piecewise linear in t between the times
/// breakpoints() names, so a swept test over a sub-interval between breakpoints is exact.
#include <Eigen/Core>
#include <vector>

namespace rmpbench {

enum class MotionKind {
  Linear,        ///< offset = velocity · t (any sign of t)
  BackAndForth,  ///< from the centre to centre + displacement and back, one cycle per period
  Keyframes      ///< piecewise-linear offsets at increasing times; held or looped after the last
};

struct Motion {
  MotionKind kind = MotionKind::Linear;
  Eigen::Vector3d velocity_mps = Eigen::Vector3d::Zero();    ///< Linear
  Eigen::Vector3d displacement_m = Eigen::Vector3d::Zero();  ///< BackAndForth: far end − centre
  double period_s = 1.0;        ///< BackAndForth: time of one full cycle (there and back), > 0
  std::vector<double> times_s;  ///< Keyframes: strictly increasing, >= 1 key
  std::vector<Eigen::Vector3d> offsets_m;  ///< Keyframes: offset at each key
  /// Keyframes: after the last key the track restarts at the first key (period = last − first
  /// time; a looped track must end where it starts); false: the last offset is held. Before the
  /// first key the first offset is held.
  bool loop = false;

  static Motion linear(const Eigen::Vector3d& velocity_mps);
  static Motion backAndForth(const Eigen::Vector3d& displacement_m, double period_s);
  /// Back and forth at constant speed: period = 2·|displacement| / speed.
  static Motion backAndForthAtSpeed(const Eigen::Vector3d& displacement_m, double speed_mps);
  static Motion keyframes(std::vector<double> times_s, std::vector<Eigen::Vector3d> offsets_m,
                          bool loop);

  /// Translation of the primitive at time t_s.
  Eigen::Vector3d offset(double t_s) const;
  /// Appends to `out`, ascending, every time strictly inside (t0_s, t1_s) where the velocity may
  /// change (turnarounds, keys). Between consecutive breakpoints offset() is linear in t.
  void breakpoints(double t0_s, double t1_s, std::vector<double>& out) const;
  /// Largest speed of the motion (m/s).
  double maxSpeed() const;
  /// Throws InputError (prefixed by `where`) if the parameters are not a valid motion.
  void validate(const char* where) const;
};

}  // namespace rmpbench
