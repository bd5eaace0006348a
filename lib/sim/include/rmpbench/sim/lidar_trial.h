#pragma once
/// One closed-loop LiDAR trial as the GPU batch runs it (docs/method.md §7.4), written once for
/// host and device (RMPB_HD): the sensor bookkeeping of LidarScanSource (clock, latency, pending
/// scans, the held scan, the velocity estimate for sweep motion) over plain arrays, the beam of a
/// held scan, the command (attractor + obstacle sum) and the judging of a step against a world
/// whose moving primitives move linearly over it. lib/cuda's trial kernels call these; tests run
/// them on the host against the CPU planner. Host code that includes this header compiles with
/// -ffp-contract=off, the device with -fmad=false.
#include <cstdint>
#include <vector>

#include "rmpbench/core/float_round.h"
#include "rmpbench/core/hd.h"
#include "rmpbench/lidar/beam.h"
#include "rmpbench/policy/observation.h"
#include "rmpbench/policy/rmp_math.h"
#include "rmpbench/sim/closed_loop.h"
#include "rmpbench/sim/sim_settings.h"
#include "rmpbench/worlds/flat_world.h"

namespace rmpbench {

class World;
class LidarModel;

/// Pending scans a trial may hold (LidarScanSource's ceil(latency / period) + 2 slots).
constexpr int kLidarMaxSlots = 16;

/// What every trial of a batch shares.
struct LidarTrialConfig {
  lidar::BeamSetup setup;        ///< the sensor (seed replaced per trial for the scans)
  const double* dirs = nullptr;  ///< 3 doubles per beam (host or device memory)
  int beams = 0;
  PolicyParams policy;
  float scale = 1.f;     ///< 1, or 1/beams when the policy normalizes by rays
  double period_s = 0;   ///< sensor clock (ObservationClock period)
  double latency_s = 0;  ///< a scan is seen at the first step at or after its time + latency
  int slots = 2;         ///< pending entries; range buffers per trial: slots + 1
  SimSettings sim;
  double collision_sample_m = 0.005;
};

/// One trial's state: the loop and LidarScanSource's bookkeeping, with the ranges of each
/// pending or held scan in one of the trial's slots + 1 range buffers.
struct LidarTrialState {
  LoopState loop;
  ObservationClock clock;
  int p_used[kLidarMaxSlots];
  double p_t[kLidarMaxSlots];
  int p_buf[kLidarMaxSlots];
  double buf_x[kLidarMaxSlots + 1][3], buf_v[kLidarMaxSlots + 1][3];  ///< where each was taken
  int held_buf;    ///< buffer of the held scan (−1: none yet)
  int scan_buf;    ///< buffer the scan of this step goes to (−1: no scan this step)
  int scan_index;  ///< its number in the trial's (and the batch's) scan schedule
  int scans, delivered;
  int have_prev;
  double prev_t, prev_x[3];
  int path_len;
  int approx_collision;  ///< 1: a sampled (not exact) segment test was used
  /// %globaltimer nanoseconds of this trial's sections (device), summed over their blocks.
  unsigned long long scan_ns, policy_ns, integrate_ns, collision_ns;
};

/// What the scans of a world see: one flattened snapshot per scan of the batch's schedule when the
/// world moves (snapshot j at scan time j, as CpuLidarScanner's World::atTime), else one.
struct LidarScanWorld {
  flat::FlatWorldView base;               ///< bounds, flags and counts of every snapshot
  const flat::FlatNode* nodes = nullptr;  ///< [snapshots][base.num_nodes]
  const flat::FlatNode* prims = nullptr;  ///< [snapshots][base.num_prims]
  int snapshots = 1;
};

/// What a step is judged against: walls and static obstacles, and the moving primitives at their
/// written centres with their offsets at every control time k·dt (k = 0 … max_steps).
struct LidarJudgeWorld {
  flat::FlatWorldView judge;
  const flat::FlatNode* moving = nullptr;
  int num_moving = 0;
  const double* offsets = nullptr;  ///< [(max_steps + 1)][num_moving][3]
};

/// The snapshot scan number `scan` sees.
RMPB_HD flat::FlatWorldView lidarScanView(const LidarScanWorld& w, int scan) {
  flat::FlatWorldView v = w.base;
  const int snap = w.snapshots > 1 ? (scan < w.snapshots - 1 ? scan : w.snapshots - 1) : 0;
  v.nodes = w.nodes ? w.nodes + static_cast<long long>(snap) * v.num_nodes : nullptr;
  v.prims = w.prims ? w.prims + static_cast<long long>(snap) * v.num_prims : nullptr;
  return v;
}

/// LidarScanSource::observe at the trial's current step (lib/sim/lidar_source.h), line by line:
/// the position as the policy hands it over (floats), the velocity estimate, the sensor clock,
/// the slot of a due scan (a free one, else the oldest), then the newest arrived scan becomes the
/// held one and it and older ones are released. The ranges of a due scan go to `scan_buf`, a
/// buffer neither pending nor held (the caller casts them before the step's sum).
RMPB_HD void lidarSensorPrep(const LidarTrialConfig& b, LidarTrialState& s) {
  const double t = loopTime(b.sim, s.loop.step);
  const double xd[3] = {roundToFloat(s.loop.x_m[0]), roundToFloat(s.loop.x_m[1]),
                        roundToFloat(s.loop.x_m[2])};
  double v[3] = {0, 0, 0};
  if (s.have_prev && t > s.prev_t)
    for (int k = 0; k < 3; ++k) v[k] = (xd[k] - s.prev_x[k]) / (t - s.prev_t);
  s.prev_t = t;
  for (int k = 0; k < 3; ++k) s.prev_x[k] = xd[k];
  s.have_prev = 1;
  s.scan_buf = -1;
  if (s.clock.due(t)) {
    int slot = 0;
    for (int i = 0; i < b.slots; ++i) {
      if (!s.p_used[i]) {
        slot = i;
        break;
      }
      if (s.p_t[i] < s.p_t[slot]) slot = i;
    }
    int buf = -1;
    if (s.p_used[slot]) {
      buf = s.p_buf[slot];  // an undelivered scan is overwritten, as on the host
    } else {
      for (int c = 0; c <= b.slots && buf < 0; ++c) {
        bool taken = c == s.held_buf;
        for (int i = 0; i < b.slots; ++i) taken = taken || (s.p_used[i] && s.p_buf[i] == c);
        if (!taken) buf = c;
      }
    }
    s.scan_buf = buf;
    s.p_used[slot] = 1;
    s.p_t[slot] = t;
    s.p_buf[slot] = buf;
    s.scan_index = s.scans++;
    for (int k = 0; k < 3; ++k) {
      s.buf_x[buf][k] = xd[k];
      s.buf_v[buf][k] = v[k];
    }
  }
  int ready = -1;
  for (int i = 0; i < b.slots; ++i)
    if (s.p_used[i] && s.p_t[i] + b.latency_s <= t + 1e-9 && (ready < 0 || s.p_t[i] > s.p_t[ready]))
      ready = i;
  if (ready >= 0) {
    s.held_buf = s.p_buf[ready];
    s.delivered += 1;
    const double t_ready = s.p_t[ready];
    for (int i = 0; i < b.slots; ++i)
      if (s.p_used[i] && s.p_t[i] <= t_ready) s.p_used[i] = 0;
  }
}

/// At rest at start, nothing scanned yet, then the sensor bookkeeping of step 0.
RMPB_HD void lidarTrialStart(const LidarTrialConfig& b, const double start_m[3],
                             const double goal_m[3], LidarTrialState& s) {
  loopStart(b.sim, start_m, goal_m, &s.loop);
  s.clock = ObservationClock{};
  s.clock.period_s = b.period_s;
  for (int i = 0; i < kLidarMaxSlots; ++i) {
    s.p_used[i] = 0;
    s.p_t[i] = 0;
    s.p_buf[i] = 0;
  }
  for (int i = 0; i <= kLidarMaxSlots; ++i)
    for (int k = 0; k < 3; ++k) s.buf_x[i][k] = s.buf_v[i][k] = 0;
  s.held_buf = -1;
  s.scan_buf = -1;
  s.scan_index = 0;
  s.scans = s.delivered = 0;
  s.have_prev = 0;
  s.prev_t = 0;
  for (int k = 0; k < 3; ++k) s.prev_x[k] = 0;
  s.path_len = 1;
  s.approx_collision = 0;
  s.scan_ns = s.policy_ns = s.integrate_ns = s.collision_ns = 0;
  if (s.loop.status == kLoopRunning) lidarSensorPrep(b, s);
}

/// Beam i of the held scan (its range r, −1: no return) added to *sum at the trial's current
/// velocity: the pair of beamPair from where the scan was taken (LidarScanSource::hold), then the
/// one accumulator.
RMPB_HD void lidarHeldBeam(const LidarTrialConfig& b, const LidarTrialState& s, int i, float r,
                           RmpSum* sum) {
  if (!(r >= 0.f)) return;
  const int buf = s.held_buf;
  Vec3f dir;
  float d;
  lidar::beamPair(b.setup, i, b.dirs + 3 * i, r, s.buf_x[buf], s.buf_v[buf], &dir, &d);
  const Vec3f vel{static_cast<float>(s.loop.v_mps[0]), static_cast<float>(s.loop.v_mps[1]),
                  static_cast<float>(s.loop.v_mps[2])};
  accumulateRay(b.policy, dir, d, vel, b.scale, sum);
}

/// The commanded acceleration: the obstacle sum combined with the attractor at the trial's state
/// (ObstacleReactivePolicy::acceleration).
RMPB_HD void lidarCommand(const LidarTrialConfig& b, const double goal_m[3], const RmpSum& obs,
                          const LidarTrialState& s, double a[3]) {
  const Vec3f x{static_cast<float>(s.loop.x_m[0]), static_cast<float>(s.loop.x_m[1]),
                static_cast<float>(s.loop.x_m[2])};
  const Vec3f v{static_cast<float>(s.loop.v_mps[0]), static_cast<float>(s.loop.v_mps[1]),
                static_cast<float>(s.loop.v_mps[2])};
  const Vec3f g{static_cast<float>(goal_m[0]), static_cast<float>(goal_m[1]),
                static_cast<float>(goal_m[2])};
  combineWithAttractor(obs, attractorForce(b.policy, x, g, v), b.policy.zero_threshold, a);
}

/// Does step `step` (control time k·dt → (k+1)·dt) from a to b collide? The walls and static
/// obstacles by segmentCollides; each moving primitive by the robot's segment relative to it,
/// both moving linearly over the step (exact unless the primitive turns within the step: the
/// runner's swept re-judging, SweptQueries, splits at the turn).
RMPB_HD bool lidarStepCollides(const LidarJudgeWorld& w, int step, const double a[3],
                               const double b[3], double rho, double sample_m) {
  if (flat::segmentCollides(w.judge, a, b, rho, sample_m)) return true;
  for (int m = 0; m < w.num_moving; ++m) {
    const double* o0 = w.offsets + (static_cast<long long>(step) * w.num_moving + m) * 3;
    const double* o1 = o0 + 3 * w.num_moving;
    const double pa[3] = {a[0] - o0[0], a[1] - o0[1], a[2] - o0[2]};
    const double pb[3] = {b[0] - o1[0], b[1] - o1[1], b[2] - o1[2]};
    if (flat::segmentHitsPrim(w.moving[m], pa, pb, rho)) return true;
  }
  return false;
}

// ---- Host preparation (lib/sim/src/lidar_trial.cpp) --------------------------------------------

/// The batch's sensor settings as LidarScanSource runs them (period 0 = the model's 1/rate_hz).
/// InputError when the latency needs more than kLidarMaxSlots pending scans.
LidarTrialConfig lidarTrialConfig(const LidarModel& model, const PolicyParams& policy,
                                  const SimSettings& sim, double observation_period_s);

/// Times of the scans over steps 0 … max_steps − 1: the same for every trial (the clock depends
/// on the step only).
std::vector<double> lidarScanTimes(const LidarTrialConfig& b);

/// A world's host data for a batch: the scan snapshots, the judging world, the moving leaves and
/// their offsets. InputError for a world the ray cast cannot take or a motion swept judging does
/// not support.
struct LidarWorldData {
  flat::FlatWorld base;  ///< the world as flattened at its written centres
  std::vector<flat::FlatNode> scan_nodes, scan_prims;
  int snapshots = 1;
  flat::FlatWorld judge;  ///< walls + static obstacles
  std::vector<flat::FlatNode> moving;
  std::vector<double> offsets;
  bool dynamic = false;
  /// Views with these pointers (host vectors or device copies of them).
  LidarScanWorld scanView(const flat::FlatNode* nodes, const flat::FlatNode* prims) const;
  LidarJudgeWorld judgeView(const flat::FlatNode* judge_nodes, const flat::FlatNode* judge_prims,
                            const flat::FlatNode* moving_ptr, const double* offsets_ptr) const;
};
LidarWorldData lidarWorldData(const World& world, const std::vector<double>& scan_times,
                              const SimSettings& sim);

}  // namespace rmpbench
