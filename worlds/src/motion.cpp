#include "rmpbench/worlds/motion.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "rmpbench/core/error.h"

namespace rmpbench {

namespace {

[[noreturn]] void bad(const char* where, const std::string& what) {
  throw InputError(std::string(where) + ": " + what);
}

/// Keyframes: the time on the track for trial time t (loop folds times after the last key).
double trackTime(const Motion& m, double t_s) {
  const double first = m.times_s.front(), last = m.times_s.back();
  if (!m.loop || t_s <= last || last <= first) return t_s;
  const double period = last - first;
  double r = std::fmod(t_s - first, period);
  if (r < 0.0) r += period;
  return first + r;
}

}  // namespace

Motion Motion::linear(const Eigen::Vector3d& velocity_mps) {
  Motion m;
  m.kind = MotionKind::Linear;
  m.velocity_mps = velocity_mps;
  return m;
}

Motion Motion::backAndForth(const Eigen::Vector3d& displacement_m, double period_s) {
  Motion m;
  m.kind = MotionKind::BackAndForth;
  m.displacement_m = displacement_m;
  m.period_s = period_s;
  return m;
}

Motion Motion::backAndForthAtSpeed(const Eigen::Vector3d& displacement_m, double speed_mps) {
  return backAndForth(displacement_m, 2.0 * displacement_m.norm() / speed_mps);
}

Motion Motion::keyframes(std::vector<double> times_s, std::vector<Eigen::Vector3d> offsets_m,
                         bool loop) {
  Motion m;
  m.kind = MotionKind::Keyframes;
  m.times_s = std::move(times_s);
  m.offsets_m = std::move(offsets_m);
  m.loop = loop;
  return m;
}

Eigen::Vector3d Motion::offset(double t_s) const {
  switch (kind) {
    case MotionKind::Linear:
      return velocity_mps * t_s;
    case MotionKind::BackAndForth: {
      const double u = t_s / period_s;
      const double frac = u - std::floor(u);
      const double s = frac < 0.5 ? 2.0 * frac : 2.0 - 2.0 * frac;
      return s * displacement_m;
    }
    case MotionKind::Keyframes: {
      const double t = trackTime(*this, t_s);
      if (t <= times_s.front()) return offsets_m.front();
      if (t >= times_s.back()) return offsets_m.back();
      const size_t i = static_cast<size_t>(std::upper_bound(times_s.begin(), times_s.end(), t) -
                                           times_s.begin() - 1);
      const double w = (t - times_s[i]) / (times_s[i + 1] - times_s[i]);
      return offsets_m[i] + w * (offsets_m[i + 1] - offsets_m[i]);
    }
  }
  return Eigen::Vector3d::Zero();
}

void Motion::breakpoints(double t0_s, double t1_s, std::vector<double>& out) const {
  if (!(t1_s > t0_s)) return;
  switch (kind) {
    case MotionKind::Linear:
      return;
    case MotionKind::BackAndForth: {
      const double half = 0.5 * period_s;
      for (double k = std::floor(t0_s / half) + 1.0;; k += 1.0) {
        const double t = k * half;
        if (t >= t1_s) break;
        if (t > t0_s) out.push_back(t);
      }
      return;
    }
    case MotionKind::Keyframes: {
      const double first = times_s.front(), last = times_s.back();
      const double period = last - first;
      if (!loop || period <= 0.0) {
        for (double t : times_s)
          if (t > t0_s && t < t1_s) out.push_back(t);
        return;
      }
      // Cycle m covers [first + m·period, last + m·period]; cycles start at m = 0.
      const double m0 = std::max(0.0, std::floor((t0_s - first) / period));
      for (double m = m0;; m += 1.0) {
        const double base = first + m * period;
        if (base >= t1_s) break;
        // The first key of cycle m > 0 is the last key of cycle m − 1: skip it there.
        for (size_t i = (m > 0.0 ? 1 : 0); i < times_s.size(); ++i) {
          const double t = (times_s[i] - first) + base;
          if (t > t0_s && t < t1_s) out.push_back(t);
        }
      }
      return;
    }
  }
}

double Motion::maxSpeed() const {
  switch (kind) {
    case MotionKind::Linear:
      return velocity_mps.norm();
    case MotionKind::BackAndForth:
      return 2.0 * displacement_m.norm() / period_s;
    case MotionKind::Keyframes: {
      double v = 0.0;
      for (size_t i = 1; i < times_s.size(); ++i)
        v = std::max(v, (offsets_m[i] - offsets_m[i - 1]).norm() / (times_s[i] - times_s[i - 1]));
      return v;
    }
  }
  return 0.0;
}

void Motion::validate(const char* where) const {
  switch (kind) {
    case MotionKind::Linear:
      if (!velocity_mps.allFinite()) bad(where, "velocity must be finite");
      return;
    case MotionKind::BackAndForth:
      if (!displacement_m.allFinite()) bad(where, "displacement must be finite");
      if (!(std::isfinite(period_s) && period_s > 0.0)) bad(where, "period must be > 0");
      return;
    case MotionKind::Keyframes: {
      if (times_s.empty()) bad(where, "keyframes need at least one key");
      if (times_s.size() != offsets_m.size())
        bad(where, "times and offsets must have the same length");
      for (size_t i = 0; i < times_s.size(); ++i) {
        if (!std::isfinite(times_s[i])) bad(where, "times must be finite");
        if (i > 0 && !(times_s[i] > times_s[i - 1]))
          bad(where, "times must be strictly increasing (times[" + std::to_string(i) + "])");
        if (!offsets_m[i].allFinite()) bad(where, "offsets must be finite");
      }
      if (loop && times_s.size() < 2) bad(where, "a looped track needs at least two keys");
      if (loop && offsets_m.front() != offsets_m.back())
        bad(where, "a looped track must end where it starts (offsets[0] == offsets[last])");
      return;
    }
  }
}

}  // namespace rmpbench
