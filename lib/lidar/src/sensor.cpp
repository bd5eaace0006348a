#include "rmpbench/lidar/sensor.h"

#include <cmath>
#include <sstream>

#include "rmpbench/core/error.h"
#include "rmpbench/core/param_archive.h"

namespace rmpbench {

namespace {

struct SensorPreset {
  const char* name;
  LidarSensorParams params;
};

std::vector<SensorPreset> makeSensorPresets() {
  LidarSensorParams os1;  // Ouster OS-1 64 as on the paper's MAV (docs/method.md §7.1)
  os1.channels = 64;
  os1.columns = 512;
  os1.vertical_min_deg = -16.6;
  os1.vertical_max_deg = 16.6;
  os1.rate_hz = 20;
  os1.min_range_m = 0.2;
  os1.max_range_m = 100;
  LidarSensorParams os0 = os1;  // Ouster OS-0 128: the paper's 262 144-policy example
  os0.channels = 128;
  os0.columns = 2048;
  os0.vertical_min_deg = -45;
  os0.vertical_max_deg = 45;
  os0.rate_hz = 10;
  os0.max_range_m = 50;
  LidarSensorParams generic;  // the published simulation's sensor (rmpcpp_lidar_sim)
  generic.channels = 64;
  generic.columns = 512;
  generic.vertical_min_deg = -45;
  generic.vertical_max_deg = 45;
  generic.rate_hz = 10;
  generic.min_range_m = 0.6;
  generic.max_range_m = 24;
  generic.range_sigma_m = 0.02;
  generic.mount_z_m = 0.1;
  return {{"os1-64", os1}, {"os0-128", os0}, {"generic", generic}};
}

const std::vector<SensorPreset>& sensorPresets() {
  static const std::vector<SensorPreset> list = makeSensorPresets();
  return list;
}

constexpr double kDeg = M_PI / 180.0;

}  // namespace

LidarSensorParams lidarSensorPreset(const std::string& name) {
  for (const auto& p : sensorPresets())
    if (name == p.name) return p.params;
  std::string known;
  for (const auto& p : sensorPresets()) known += (known.empty() ? "" : ", ") + std::string(p.name);
  throw InputError("sensor: unknown sensor '" + name + "' (known: " + known + ")");
}

std::vector<std::string> lidarSensorPresetNames() {
  std::vector<std::string> names;
  for (const auto& p : sensorPresets()) names.push_back(p.name);
  return names;
}

void declareLidarSensorParams(ParamSchema& s, const std::string& default_sensor) {
  std::vector<std::pair<std::string, nlohmann::json>> table;
  for (const auto& p : sensorPresets()) table.emplace_back(p.name, toJson(p.params));
  s.addPresets("sensor", default_sensor, std::move(table),
               "LiDAR model: gives every sensor field below; a field given overrides it");
  declareParams(s, lidarSensorPreset(default_sensor));
}

LidarSensorParams lidarSensorParamsFrom(const ParamValues& v) {
  const LidarSensorParams base =
      v.isSet("sensor") ? lidarSensorPreset(v.getString("sensor")) : LidarSensorParams{};
  return paramsFrom(v, base);
}

std::optional<ParamConflict> lidarSensorConflict(const LidarSensorParams& p,
                                                 const nlohmann::json& given) {
  auto num = [](double x, const char* unit) {
    std::ostringstream s;  // %g
    s << x << " " << unit;
    return s.str();
  };
  struct Rule {
    const char *lo, *hi, *unit;
    double lo_value, hi_value;
    bool strict;
  };
  const Rule rules[] = {{"min_range_m", "max_range_m", "m", p.min_range_m, p.max_range_m, true},
                        {"vertical_min_deg", "vertical_max_deg", "deg", p.vertical_min_deg,
                         p.vertical_max_deg, false}};
  for (const Rule& r : rules) {
    if (r.strict ? r.lo_value < r.hi_value : r.lo_value <= r.hi_value) continue;
    const bool blame_hi = given.is_object() && !given.contains(r.lo) && given.contains(r.hi);
    const char* op = blame_hi ? (r.strict ? ">" : ">=") : (r.strict ? "<" : "<=");
    if (blame_hi)
      return ParamConflict{
          r.hi, num(r.hi_value, r.unit),
          std::string("must be ") + op + " " + r.lo + " " + num(r.lo_value, r.unit)};
    return ParamConflict{r.lo, num(r.lo_value, r.unit),
                         std::string("must be ") + op + " " + r.hi + " " + num(r.hi_value, r.unit)};
  }
  return std::nullopt;
}

namespace {

[[noreturn]] void throwConflict(const ParamConflict& c) {
  throw InputError(c.param + ": " + c.value + " " + c.rule);
}

}  // namespace

LidarModel::LidarModel(const LidarSensorParams& params) : params_(params) {
  validateParams(params_);
  if (params_.vertical_min_deg > params_.vertical_max_deg)
    throwConflict(*lidarSensorConflict(params_));
  std::vector<double> el(params_.channels);
  for (int k = 0; k < params_.channels; ++k)
    el[k] = params_.channels == 1
                ? 0.5 * (params_.vertical_min_deg + params_.vertical_max_deg)
                : params_.vertical_min_deg + (params_.vertical_max_deg - params_.vertical_min_deg) *
                                                 k / (params_.channels - 1);
  build(el);
}

LidarModel::LidarModel(const LidarSensorParams& params, const std::vector<double>& elevations_deg)
    : params_(params) {
  if (elevations_deg.empty()) throw InputError("elevations: need at least one channel");
  params_.channels = static_cast<int>(elevations_deg.size());
  validateParams(params_);
  for (double e : elevations_deg)
    if (!(e >= -90 && e <= 90)) throw InputError("elevations: must be in [-90, 90] degrees");
  build(elevations_deg);
}

void LidarModel::build(const std::vector<double>& el) {
  if (!(params_.min_range_m < params_.max_range_m)) throwConflict(*lidarSensorConflict(params_));
  const double cy = std::cos(params_.mount_yaw_deg * kDeg),
               sy = std::sin(params_.mount_yaw_deg * kDeg);
  const double cp = std::cos(params_.mount_pitch_deg * kDeg),
               sp = std::sin(params_.mount_pitch_deg * kDeg);
  const double cr = std::cos(params_.mount_roll_deg * kDeg),
               sr = std::sin(params_.mount_roll_deg * kDeg);
  // R_B_S = Rz(yaw)·Ry(pitch)·Rx(roll).
  const double R[3][3] = {{cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr},
                          {sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr},
                          {-sp, cp * sr, cp * cr}};
  const int C = params_.columns, K = params_.channels;
  dirs_.assign(static_cast<size_t>(C) * K * 3, 0.0);
  for (int c = 0; c < C; ++c) {
    const double az = 2.0 * M_PI * c / C;
    for (int k = 0; k < K; ++k) {
      const double e = el[k] * kDeg;
      const double s[3] = {std::cos(e) * std::cos(az), std::cos(e) * std::sin(az), std::sin(e)};
      double b[3];
      for (int i = 0; i < 3; ++i) b[i] = R[i][0] * s[0] + R[i][1] * s[1] + R[i][2] * s[2];
      const double n = std::sqrt(b[0] * b[0] + b[1] * b[1] + b[2] * b[2]);
      double* out = &dirs_[(static_cast<size_t>(c) * K + k) * 3];
      for (int i = 0; i < 3; ++i) out[i] = b[i] / n;
    }
  }
}

lidar::BeamSetup LidarModel::beamSetup(uint64_t seed) const {
  lidar::BeamSetup s;
  s.channels = params_.channels;
  s.columns = params_.columns;
  s.min_range_m = params_.min_range_m;
  s.max_range_m = params_.max_range_m;
  s.range_sigma_m = params_.range_sigma_m;
  s.dropout = params_.dropout;
  s.seed = seed;
  s.mount_m[0] = params_.mount_x_m;
  s.mount_m[1] = params_.mount_y_m;
  s.mount_m[2] = params_.mount_z_m;
  s.sweep_s = params_.sweep_motion ? periodSeconds() : 0.0;
  return s;
}

void simulateScan(const LidarModel& model, uint64_t seed, const flat::FlatWorldView& world,
                  const double x_m[3], const double v_mps[3], uint64_t scan, float* ranges) {
  const lidar::BeamSetup s = model.beamSetup(seed);
  const double* dirs = model.directions().data();
  const int n = model.beams();
  for (int i = 0; i < n; ++i)
    ranges[i] = lidar::simulateBeam(s, world, dirs + 3 * i, x_m, v_mps, scan, i);
}

void checkRaycastable(const flat::FlatWorld& world) {
  if (world.max_stack > flat::kMaxRayStack)
    throw InputError("world: CSG tree too deep for the LiDAR ray cast (needs a stack of " +
                     std::to_string(world.max_stack) + ", at most " +
                     std::to_string(flat::kMaxRayStack) + ")");
}

}  // namespace rmpbench
