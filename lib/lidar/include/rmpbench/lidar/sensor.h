#pragma once
/// Spinning LiDAR sensor models (docs/method.md §7.1): the parameters, declared once, their named
/// presets (`os1-64`, `os0-128`, `generic`), the beam table they define and the CPU scan.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "rmpbench/core/declare.h"
#include "rmpbench/core/params.h"
#include "rmpbench/lidar/beam.h"

namespace rmpbench {

/// A spinning LiDAR: `channels` beams stacked in elevation, equally spaced from
/// vertical_min_deg to vertical_max_deg (or the explicit LidarModel elevations), swept over
/// `columns` azimuths per revolution at rate_hz revolutions per second; mounted on the body at
/// (mount_x/y/z_m) with yaw, pitch, roll (degrees, applied in that order: R = Rz·Ry·Rx).
struct LidarSensorParams {
  int channels = 64;
  int columns = 512;
  double vertical_min_deg = -16.6;
  double vertical_max_deg = 16.6;
  double rate_hz = 20;
  double min_range_m = 0.2;
  double max_range_m = 100;
  double range_sigma_m = 0.0;
  double dropout = 0.0;
  double mount_x_m = 0, mount_y_m = 0, mount_z_m = 0;
  double mount_yaw_deg = 0, mount_pitch_deg = 0, mount_roll_deg = 0;
  bool sweep_motion = false;
  double latency_s = 0;
};

template <class V>
void visitParams(V& v, LidarSensorParams& s) {
  v.field("channels", s.channels, Range{1, 4096}, "", "LiDAR beams per column (elevations)");
  v.field("columns", s.columns, Range{1, 1 << 16}, "", "LiDAR columns (azimuths) per revolution");
  v.field("vertical_min_deg", s.vertical_min_deg, Range{-90, 90}, "deg", "lowest beam elevation");
  v.field("vertical_max_deg", s.vertical_max_deg, Range{-90, 90}, "deg", "highest beam elevation");
  v.field("rate_hz", s.rate_hz, Range::above(0, 1e4), "Hz", "revolutions (scans) per second");
  v.field("min_range_m", s.min_range_m, Range{0, 1e4}, "m", "returns closer than this are dropped");
  v.field("max_range_m", s.max_range_m, Range::above(0, 1e4), "m",
          "returns beyond this are dropped");
  v.field("range_sigma_m", s.range_sigma_m, Range{0, 10}, "m", "Gaussian range noise σ");
  v.field("dropout", s.dropout, Range{0, 1}, "", "probability that a beam returns nothing");
  v.field("mount_x_m", s.mount_x_m, Range{-10, 10}, "m", "sensor origin in the body frame, x");
  v.field("mount_y_m", s.mount_y_m, Range{-10, 10}, "m", "sensor origin in the body frame, y");
  v.field("mount_z_m", s.mount_z_m, Range{-10, 10}, "m", "sensor origin in the body frame, z");
  v.field("mount_yaw_deg", s.mount_yaw_deg, Range{-360, 360}, "deg", "sensor yaw on the body");
  v.field("mount_pitch_deg", s.mount_pitch_deg, Range{-360, 360}, "deg",
          "sensor pitch on the body");
  v.field("mount_roll_deg", s.mount_roll_deg, Range{-360, 360}, "deg", "sensor roll on the body");
  v.flag("sweep_motion", s.sweep_motion,
         "each column at its own time within the revolution (else the whole scan at one instant)");
  v.field("latency_s", s.latency_s, Range{0, 10}, "s",
          "time from taking a scan until the policy sees it");
}

/// The named sensor: `os1-64`, `os0-128`, `generic`; InputError (naming "sensor") otherwise.
LidarSensorParams lidarSensorPreset(const std::string& name);
std::vector<std::string> lidarSensorPresetNames();
/// Declares "sensor" (a preset choice giving every field) and every LidarSensorParams field.
void declareLidarSensorParams(ParamSchema& schema, const std::string& default_sensor = "os1-64");
/// The sensor named by "sensor", with every set field applied.
LidarSensorParams lidarSensorParamsFrom(const ParamValues& values);

/// The sensor's rules across fields (min_range_m < max_range_m, vertical_min_deg <=
/// vertical_max_deg): the first one broken, blaming the field of the pair in `given` (the
/// explicitly given values; the lower one where both or neither are), or nothing.
std::optional<ParamConflict> lidarSensorConflict(const LidarSensorParams& params,
                                                 const nlohmann::json& given = nullptr);

/// The beams of a sensor: unit directions in the body frame (mount rotation applied), beam
/// index i = column·channels + channel (column c at azimuth 2π·c/columns, counter-clockwise from
/// the sensor's +x; channel k at elevation min + k·(max − min)/(channels − 1)).
class LidarModel {
 public:
  /// InputError naming the field and both values for an inconsistent sensor
  /// (lidarSensorConflict: "min_range_m: 10 m must be < max_range_m 1 m").
  explicit LidarModel(const LidarSensorParams& params);
  /// With explicit elevations (degrees, one per channel, `channels` taken from their count).
  LidarModel(const LidarSensorParams& params, const std::vector<double>& elevations_deg);

  const LidarSensorParams& params() const { return params_; }
  int channels() const { return params_.channels; }
  int columns() const { return params_.columns; }
  int beams() const { return params_.channels * params_.columns; }
  double periodSeconds() const { return 1.0 / params_.rate_hz; }
  /// 3 doubles per beam.
  const std::vector<double>& directions() const { return dirs_; }
  /// The device-copyable beam settings with this seed.
  lidar::BeamSetup beamSetup(uint64_t seed) const;

 private:
  void build(const std::vector<double>& elevations_deg);
  LidarSensorParams params_;
  std::vector<double> dirs_;
};

/// The CPU scan: ranges[i] of every beam (−1: no return) from body position x_m moving at v_mps
/// (used only with sweep_motion), scan number `scan` of the seeded noise stream. `ranges` must
/// hold model.beams() floats. No allocation.
void simulateScan(const LidarModel& model, uint64_t seed, const flat::FlatWorldView& world,
                  const double x_m[3], const double v_mps[3], uint64_t scan, float* ranges);

/// InputError unless the ray cast supports this flattened world (program depth).
void checkRaycastable(const flat::FlatWorld& world);

}  // namespace rmpbench
