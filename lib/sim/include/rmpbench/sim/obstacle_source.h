#pragma once
/// What the obstacle policy of a reactive planner sees, on the host (docs/method.md §1, §5): a
/// source takes observations — (direction_W, distance_m) pairs, observation.h — at the times the
/// policy asks, holds the latest, and sums its obstacle RMPs at the current state through the one
/// accumulator. Sources: rays through the ESDF (FieldRaySource), the one ESDF pair
/// (EsdfPairSource); a LiDAR scan is another source of pairs, with no map.
#include <vector>

#include "rmpbench/policy/observation.h"

namespace rmpbench {

/// The pairs of one observation, owned (for tests and figures).
struct Observation {
  std::vector<Vec3f> dir_W;       ///< unit, from the robot toward the obstacle
  std::vector<float> distance_m;  ///< along dir_W (signed for a signed field)
  float scale = 1.f;              ///< weight of every pair (ObservationView::scale)
  /// A view of the pairs (valid while this object is unchanged).
  ObservationView view() const {
    return ObservationView{dir_W.data(), distance_m.data(), static_cast<int>(dir_W.size()), scale};
  }
};

/// A source of observations for one trial at a time (one thread). observe() and obstacleSum()
/// must not allocate: they run at every control step.
class ObstacleSource {
 public:
  virtual ~ObstacleSource() = default;
  /// Takes a new observation at time t_s from position x_m; it is held until the next one.
  virtual void observe(double t_s, Vec3f x_m) = 0;
  /// The obstacle sum (ΣA, ΣAf) of the held observation for the robot at (x_m, v_mps). Before
  /// the first observe(): zero.
  virtual RmpSum obstacleSum(Vec3f x_m, Vec3f v_mps) = 0;
  /// The pairs of the held observation into `out` (may allocate; not for the control loop).
  virtual void copyObservation(Observation& out) const = 0;
};

}  // namespace rmpbench
