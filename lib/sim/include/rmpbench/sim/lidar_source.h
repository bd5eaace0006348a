#pragma once
/// The LiDAR scan as an obstacle source (docs/method.md §7.3): scans simulated by exact ray
/// casting of the analytic world at the sensor's rate, every returned beam one (direction_W,
/// range) pair for the one accumulator; no map. Header-only (rmpb_sim links rmpb_lidar).
#include <cmath>
#include <memory>
#include <vector>

#include "rmpbench/lidar/sensor.h"
#include "rmpbench/policy/pair_policy.h"
#include "rmpbench/sim/obstacle_source.h"
#include "rmpbench/worlds/flat_world.h"
#include "rmpbench/worlds/world.h"

namespace rmpbench {

/// Takes one scan of a world: ranges[i] per beam (−1: no return), from body position x_m moving
/// at v_mps, at world time t_s, scan number `scan` of the noise stream.
class LidarScanner {
 public:
  virtual ~LidarScanner() = default;
  virtual void scan(double t_s, const double x_m[3], const double v_mps[3], uint64_t scan,
                    float* ranges) = 0;
};

/// The CPU scanner: simulateScan over the flattened world (flattened once; a world with moving
/// obstacles is flattened at each scan's time — World::atTime, which allocates; with
/// sweep_motion every column of a scan still sees the obstacles at the scan's time).
class CpuLidarScanner final : public LidarScanner {
 public:
  /// `model` and `world` must outlive the scanner. InputError for a world the ray cast cannot
  /// take (CSG deeper than flat::kMaxRayStack).
  CpuLidarScanner(const LidarModel& model, const World& world, uint64_t seed)
      : model_(model), world_(world), seed_(seed), flat_(flat::flattenWorld(world)) {
    checkRaycastable(flat_);
  }
  void scan(double t_s, const double x_m[3], const double v_mps[3], uint64_t scan,
            float* ranges) override {
    if (world_.isDynamic()) {  // the obstacles where they are at the scan's time
      flat_ = flat::flattenWorld(world_.atTime(t_s));
      checkRaycastable(flat_);
    }
    simulateScan(model_, seed_, flat_.hostView(), x_m, v_mps, scan, ranges);
  }

 private:
  const LidarModel& model_;
  const World& world_;
  uint64_t seed_;
  flat::FlatWorld flat_;
};

/// Scans at the sensor's rate, each seen `latency_s` after it was taken; the policy observes at
/// every control step (ObstacleReactivePolicy with observation_period_s = 0) and this source runs
/// the sensor's own ObservationClock: a scan is taken at the first control step at or after each
/// tick j·period_s, from the body position of that step (the velocity for sweep motion is the
/// difference of the last two positions over their time), and becomes the held observation at the
/// first step at or after its time + latency_s. The held pairs are the returned beams as seen from
/// where the scan was taken, summed at the current velocity (no reprojection, as FieldRaySource)
/// by accumulatePairsSimd (the accumulator's float operations in SIMD lanes).
/// No allocation after construction.
class LidarScanSource final : public ObstacleSource {
 public:
  /// `model` and `scanner` must outlive the source; period_s = 0: the model's 1/rate_hz.
  LidarScanSource(const LidarModel& model, LidarScanner& scanner, const PolicyParams& policy,
                  double period_s = 0)
      : model_(model), scanner_(scanner), policy_(policy) {
    clock_.period_s = period_s > 0 ? period_s : model.periodSeconds();
    latency_s_ = model.params().latency_s;
    const int slots = static_cast<int>(std::ceil(latency_s_ / clock_.period_s)) + 2;
    pending_.resize(slots);
    for (auto& p : pending_) p.ranges.resize(model.beams());
    dir_W_.resize(model.beams());
    ux_.resize(model.beams());
    uy_.resize(model.beams());
    uz_.resize(model.beams());
    distance_m_.resize(model.beams());
    scale_ = policy.normalize_by_rays ? 1.f / static_cast<float>(model.beams()) : 1.f;
  }

  void observe(double t_s, Vec3f x) override {
    const double xd[3] = {x.x, x.y, x.z};
    double v[3] = {0, 0, 0};
    if (have_prev_ && t_s > prev_t_)
      for (int k = 0; k < 3; ++k) v[k] = (xd[k] - prev_x_[k]) / (t_s - prev_t_);
    prev_t_ = t_s;
    for (int k = 0; k < 3; ++k) prev_x_[k] = xd[k];
    have_prev_ = true;
    if (clock_.due(t_s)) {
      Pending* slot = &pending_[0];  // a free slot, else the oldest
      for (auto& p : pending_) {
        if (!p.used) {
          slot = &p;
          break;
        }
        if (p.t_s < slot->t_s) slot = &p;
      }
      scanner_.scan(t_s, xd, v, scans_, slot->ranges.data());
      slot->used = true;
      slot->t_s = t_s;
      slot->index = scans_++;
      for (int k = 0; k < 3; ++k) {
        slot->x_m[k] = xd[k];
        slot->v_mps[k] = v[k];
      }
    }
    const Pending* ready = nullptr;  // the newest scan that has arrived
    for (auto& p : pending_)
      if (p.used && p.t_s + latency_s_ <= t_s + 1e-9 && (!ready || p.t_s > ready->t_s)) ready = &p;
    if (ready) {
      hold(*ready);
      for (auto& p : pending_)  // older scans are superseded
        if (p.used && p.t_s <= ready->t_s) p.used = false;
    }
  }

  RmpSum obstacleSum(Vec3f, Vec3f v_mps) override {
    RmpSum sum;
    accumulatePairsSimd(policy_, ux_.data(), uy_.data(), uz_.data(), distance_m_.data(), count_,
                        v_mps, scale_, &sum);
    return sum;
  }

  void copyObservation(Observation& out) const override {
    out.dir_W.assign(dir_W_.begin(), dir_W_.begin() + count_);
    out.distance_m.assign(distance_m_.begin(), distance_m_.begin() + count_);
    out.scale = scale_;
  }

  ObservationView view() const {
    return ObservationView{dir_W_.data(), distance_m_.data(), count_, scale_};
  }
  int scans() const { return static_cast<int>(scans_); }  ///< scans taken
  int delivered() const { return delivered_; }            ///< scans the policy has seen
  int heldPairs() const { return count_; }                ///< returned beams held now
  double heldScanTime() const { return held_t_s_; }       ///< when the held scan was taken

 private:
  struct Pending {
    bool used = false;
    double t_s = 0;
    uint64_t index = 0;
    double x_m[3] = {0, 0, 0}, v_mps[3] = {0, 0, 0};
    std::vector<float> ranges;
  };

  void hold(const Pending& p) {
    const lidar::BeamSetup s = model_.beamSetup(0);
    const double* dirs = model_.directions().data();
    int n = 0;
    for (int i = 0; i < model_.beams(); ++i) {
      if (!(p.ranges[i] >= 0.f)) continue;
      lidar::beamPair(s, i, dirs + 3 * i, p.ranges[i], p.x_m, p.v_mps, &dir_W_[n], &distance_m_[n]);
      ux_[n] = dir_W_[n].x;
      uy_[n] = dir_W_[n].y;
      uz_[n] = dir_W_[n].z;
      ++n;
    }
    count_ = n;
    held_t_s_ = p.t_s;
    ++delivered_;
  }

  const LidarModel& model_;
  LidarScanner& scanner_;
  PolicyParams policy_;
  ObservationClock clock_;
  double latency_s_ = 0;
  std::vector<Pending> pending_;
  std::vector<Vec3f> dir_W_;
  std::vector<float> ux_, uy_, uz_;  // dir_W_ by component, for the SIMD sum
  std::vector<float> distance_m_;
  int count_ = 0;
  float scale_ = 1.f;
  uint64_t scans_ = 0;
  int delivered_ = 0;
  double held_t_s_ = -1;
  bool have_prev_ = false;
  double prev_t_ = 0, prev_x_[3] = {0, 0, 0};
};

}  // namespace rmpbench
