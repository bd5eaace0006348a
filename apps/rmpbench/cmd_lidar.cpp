// rmpbench lidar: the LiDAR planner (docs/method.md §7).
//   --scenario NAME [--sensor S] [--seed N] [--json] [--trajectory-out F]: one closed-loop trial in
//     a built-in scenario (§7.5); a hold scenario is labelled held / collision / not-returned.
//   --scenario NAME --render PNG [--at T]: the scan figure of that trial at time T (§7.7): one scan
//     coloured by each beam's metric weight, the goal, obstacle and combined accelerations.
//   --bench [--device cpu|gpu|auto] [--quick] [--bench-json F]: the beam policy's single-query
//     evaluation rate vs beams (§7.6) from this binary, for `rmpbench reproduce`.
//   --scenario NAME --world-out F: the scenario's world file. Each mode writes only its own
//   outputs; any other output option with it is refused as the line is read (docs/formats.md).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

#include "cli_checks.h"
#include "commands.h"
#include "rmpbench/core/atomic_file.h"
#include "rmpbench/core/counted.h"
#include "rmpbench/core/error.h"
#include "rmpbench/core/params.h"
#include "rmpbench/core/system.h"
#include "rmpbench/lidar/sensor.h"
#include "rmpbench/map/voxel_map.h"
#include "rmpbench/planners/planner.h"
#include "rmpbench/policy/observation.h"
#include "rmpbench/policy/pair_policy.h"
#include "rmpbench/policy/presets.h"
#include "rmpbench/sim/collision.h"
#include "rmpbench/sim/metrics.h"
#include "rmpbench/worlds/flat_world.h"
#include "rmpbench/worlds/scenarios.h"
#include "rmpbench/worlds/world_io.h"
#ifdef RMPBENCH_WITH_RENDER
#include "rmpbench/render/image.h"
#include "rmpbench/render/scan_figure.h"
#endif
#if defined(RMPBENCH_WITH_CUDA)
#include "rmpbench/cuda/gpu.h"
#include "rmpbench/cuda/gpu_lidar.h"
#endif

namespace rmpbench::cli {

namespace {
struct LidarArgs {
  std::string scenario, world_file, sensor = "os1-64", preset = "lidar-paper";
  std::vector<std::string> overrides;
  uint64_t seed = 0;
  double dt_s = 0.01, max_time_s = 60, robot_radius_m = 0, stuck_s = 5;
  bool json = false;
  std::string trajectory_out, world_out;
  // --render
  std::string render_png;
  double at_s = -1;  // < 0: the time of the smallest clearance
  std::vector<int> size = {1200, 800};
  std::vector<double> view;  // empty: from behind the robot, 35° off the obstacle push
  double crop_m = 4.8;
  // --bench
  bool bench = false, quick = false;
  std::string device = "cpu", bench_json;
};

/// A hold scenario's verdict (docs/method.md §7.5): held = no collision for the whole hold and back
/// within kHoldReturnM of the held point at the end.
constexpr double kHoldReturnM = 0.1;

struct Trial {
  Scenario sc;
  ParamValues values;
  SimSettings sim;
  PlanResult r;
  int first_hit = -1;
  double final_goal_m = 0;
};

/// ceil(seconds / dt) as a step count, InputError naming `what` beyond 1e7 steps, the declared
/// maximum of sim.max_steps (lib/sim sim_settings.h): an int beyond it overflowed to "timeout
/// after 0 steps"; within it a trial is minutes, not hours.
int stepsOf(double seconds, double dt_s, const char* what) {
  const double steps = std::ceil(seconds / dt_s);
  if (steps > 1e7) {
    char msg[200];
    std::snprintf(msg, sizeof msg, "%s: %g s at --dt %g s is more than 1e7 steps", what, seconds,
                  dt_s);
    throw UsageError(msg);
  }
  return static_cast<int>(steps);
}

Trial runTrial(const LidarArgs& a) {
  Trial t;
  if (!a.scenario.empty()) {
    t.sc = builtinScenario(a.scenario);
  } else {
    t.sc.name = a.world_file;
    t.sc.world = loadWorld(a.world_file);
  }
  const World& world = t.sc.world;
  const PlannerType& type = PlannerRegistry::instance().get("lidar");
  const nlohmann::json empty = nlohmann::json::object();
  ParamValues v = type.schema.parse(JsonIn(empty, "lidar"));
  v = overrideFromOption(type.schema, v, "sensor", a.sensor, "--sensor");
  v = overrideFromOption(type.schema, v, "preset", a.preset, "--preset");
  t.values = overrideNamingOption(type.schema, v, a.overrides, "--set");
  if (type.check)  // rules across fields, named by the --set that gave the value blamed
    if (const auto c = type.check(t.values)) {
      std::string set;
      for (const auto& o : a.overrides)
        if (o.rfind(c->param + "=", 0) == 0) set = o;
      throw UsageError(set.empty() ? "--set: " + c->param + " " + c->value + " " + c->rule
                                   : "--set " + set + ": " + c->rule);
    }
  if (a.scenario.empty()) checkEndpoints(world, a.robot_radius_m, a.world_file);
  SimSettings& sim = t.sim;
  sim.dt_s = a.dt_s;
  sim.max_steps = stepsOf(a.max_time_s, a.dt_s, "--max-time");
  sim.robot_radius_m = a.robot_radius_m;
  sim.stuck_window_steps = stepsOf(a.stuck_s, a.dt_s, "--stuck-time");
  if (t.sc.hold_s > 0) {  // hold the position: never "arrive", never "stuck"
    sim.max_steps = stepsOf(t.sc.hold_s, a.dt_s, "the scenario's hold time");
    sim.goal_tolerance_m = -1;  // the goal test of the loop never passes
    sim.stuck_window_steps = sim.max_steps + 1;
  }
  MapOptions mo;  // the planner reads no map; the trial contract still carries one
  mo.voxel_size_m = 0.5;
  mo.build_tsdf = false;
  mo.threads = 1;
  const VoxelMap map = buildMap(world, mo);
  const auto checker = makeCollisionChecker(world, "analytic");
  const PlanningContext ctx = makePlanningContext(world, map, *checker, sim, a.seed);
  const auto planner = type.make(t.values);
  t.r = planner->plan(ctx);
  t.first_hit = firstCollidingSegment(*checker, t.r.path_m, sim.robot_radius_m, sim.dt_s);
  t.final_goal_m = (t.r.path_m.back() - world.goal_m).norm();
  return t;
}

nlohmann::json trialJson(const LidarArgs& a, const Trial& t) {
  const World& world = t.sc.world;
  const PlanResult& r = t.r;
  const bool hold = t.sc.hold_s > 0;
  const bool no_hit = t.first_hit < 0;
  const bool reached = hold ? no_hit && t.final_goal_m <= kHoldReturnM
                            : no_hit && t.final_goal_m <= t.sim.goal_tolerance_m;
  std::string outcome = outcomeName(r.outcome);
  if (hold) outcome = !no_hit ? "collision" : (reached ? "held" : "not-returned");
  double max_disp = 0;
  for (const auto& p : r.path_m) max_disp = std::max(max_disp, (p - world.goal_m).norm());
  nlohmann::json out = {{"scenario", t.sc.name},
                        {"sensor", a.sensor},
                        {"preset", a.preset},
                        {"seed", a.seed},
                        {"beams", r.stats["beams"]},
                        {"task", hold ? "hold" : "reach"},
                        {"outcome", outcome},
                        {"success", hold ? reached : (no_hit && r.outcome == Outcome::Success)},
                        {"reached_goal", reached},
                        {"collisions", no_hit ? 0 : 1},
                        {"min_clearance_m", minClearance(world, r.path_m, t.sim.dt_s)},
                        {"final_goal_distance_m", t.final_goal_m},
                        {"steps", r.steps},
                        {"duration_s", r.steps * t.sim.dt_s},
                        {"path_length_m", pathLength(r.path_m)},
                        {"planning_time_s", r.planning_time_s},
                        {"policy_eval_s", r.stats["policy_eval_s"]},
                        {"scans", r.stats["scans"]},
                        {"timers", r.stats["timers"]}};
  if (hold) {
    out["hold_s"] = t.sc.hold_s;
    out["loop_outcome"] = outcomeName(r.outcome);  // the loop's own label (always timeout)
    out["max_displacement_m"] = max_disp;
  }
  return out;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::string cpuModel() {
  std::ifstream f("/proc/cpuinfo");
  std::string line;
  while (std::getline(f, line))
    if (line.rfind("model name", 0) == 0) {
      const size_t c = line.find(':');
      if (c != std::string::npos) return line.substr(line.find_first_not_of(' ', c + 1));
    }
  return "unknown CPU";
}

const double kBenchX[3] = {3.6, 6.6, 1.5}, kBenchV[3] = {0, 0, 0};

/// The returned pairs of one OS-0 128 scan in the garage beside a pillar (every beam within 2.5 m
/// of a surface), as bench/lidar uses them.
void benchPairs(std::vector<Vec3f>& dir, std::vector<float>& dist) {
  const Scenario sc = builtinScenario("garage");
  const LidarModel m(lidarSensorPreset("os0-128"));
  const flat::FlatWorld fw = flat::flattenWorld(sc.world);
  std::vector<float> r(m.beams());
  simulateScan(m, 1, fw.hostView(), kBenchX, kBenchV, 0, r.data());
  const lidar::BeamSetup s = m.beamSetup(1);
  for (int i = 0; i < m.beams(); ++i) {
    if (r[i] < 0) continue;
    Vec3f d;
    float dd;
    lidar::beamPair(s, i, &m.directions()[3 * i], r[i], kBenchX, kBenchV, &d, &dd);
    dir.push_back(d);
    dist.push_back(dd);
  }
}

/// Median wall time of `reps` calls of f after `warm` unmeasured ones.
template <class F>
std::pair<double, int> timeIt(int reps, int warm, F&& f) {
  for (int i = 0; i < warm; ++i) f();
  std::vector<double> t;
  t.reserve(reps);
  for (int i = 0; i < reps; ++i) {
    const double t0 = monotonicSeconds();
    f();
    t.push_back(monotonicSeconds() - t0);
  }
  return {median(t), reps};
}

nlohmann::json rateRow(int beams, const std::string& mode, std::pair<double, int> m) {
  std::printf("%-28s %7d beams: %10.1f Hz  (%.3g beam policies/s)\n", mode.c_str(), beams,
              1.0 / m.first, beams / m.first);
  return {{"beams", beams},
          {"mode", mode},
          {"median_s", m.first},
          {"rate_hz", 1.0 / m.first},
          {"beam_policies_per_s", beams / m.first},
          {"reps", m.second}};
}

int runBench(const LidarArgs& a) {
  bool use_gpu = false;
  std::string gpu_skipped;
  if (a.device == "gpu" || a.device == "auto") {
#if defined(RMPBENCH_WITH_CUDA)
    std::string why;
    const bool ok = gpuAvailable(&why);
    if (a.device == "gpu" && !ok) throw ResourceError("--device gpu: " + why);
    use_gpu = ok;
#else
    const std::string why = "no CUDA GPU available (this build has no CUDA backend)";
    if (a.device == "gpu") throw ResourceError("--device gpu: " + why);
#endif
    if (!use_gpu) gpu_skipped = why;  // auto: the CPU rows only, and a note (as bench gives)
  }
  if (!gpu_skipped.empty()) noteGpuSkipped(gpu_skipped);
  const std::vector<int> counts =
      a.quick ? std::vector<int>{1024, 32768, 262144}
              : std::vector<int>{1024, 4096, 16384, 32768, 65536, 131072, 262144};
  std::vector<Vec3f> base_dir;
  std::vector<float> base_dist;
  benchPairs(base_dir, base_dist);
  const PolicyParams pol = policyPreset(a.preset);
  const Vec3f vel{0.4f, -0.1f, 0.f};
  nlohmann::json j;
  j["format_version"] = 1;
  j["command"] = "rmpbench lidar --bench";
  j["commit"] = buildVersion();
  j["date"] = utcNowIso8601();
  j["host"] = hostName();
  j["device_kind"] = use_gpu ? "gpu" : "cpu";
  if (!gpu_skipped.empty()) j["gpu_skipped"] = gpu_skipped;
  j["quick"] = a.quick;
  j["preset"] = a.preset;
  j["pairs"] =
      "returns of one OS-0 128 scan of the garage beside a pillar (every beam within 2.5 m of a "
      "surface), repeated to the beam count";
  j["timing"] = "single query: host wall clock per call, median after warm-up calls";
  nlohmann::json rows = nlohmann::json::array();
  volatile double sink = 0;
  if (!use_gpu) {
    for (int n : counts) {
      std::vector<Vec3f> dir(n);
      std::vector<float> dist(n), ux(n), uy(n), uz(n);
      for (int i = 0; i < n; ++i) {
        dir[i] = base_dir[i % base_dir.size()];
        dist[i] = base_dist[i % base_dist.size()];
        ux[i] = dir[i].x, uy[i] = dir[i].y, uz[i] = dir[i].z;
      }
      const int reps = std::max(5, std::min(2000, static_cast<int>(2e7 / n))) / (a.quick ? 4 : 1);
      rows.push_back(rateRow(n, "simd", timeIt(reps, 3, [&] {
                               RmpSum s;
                               accumulatePairsSimd(pol, ux.data(), uy.data(), uz.data(),
                                                   dist.data(), n, vel, 1.f, &s);
                               sink = sink + s.A[0];
                             })));
      const ObservationView view{dir.data(), dist.data(), n, 1.f};
      rows.push_back(rateRow(n, "scalar", timeIt(std::max(3, reps / 6), 1, [&] {
                               RmpSum s;
                               accumulateObservation(pol, view, vel, &s);
                               sink = sink + s.A[0];
                             })));
    }
    j["cpu"] = {{"device", cpuModel()},
                {"threads", 1},
                {"note",
                 "one core: simd = accumulatePairsSimd (what the planner runs), scalar = "
                 "accumulateObservation"},
                {"single_query", rows}};
  }
#if defined(RMPBENCH_WITH_CUDA)
  if (use_gpu) {
    const GpuInfo info = gpuInfo();
    GpuStream stream;
    const Scenario sc = builtinScenario("garage");
    const flat::FlatWorld fw = flat::flattenWorld(sc.world);
    const int max_n = counts.back();
    std::vector<Vec3f> dir(max_n);
    std::vector<float> dist(max_n);
    for (int i = 0; i < max_n; ++i) {
      dir[i] = base_dir[i % base_dir.size()];
      dist[i] = base_dist[i % base_dist.size()];
    }
    {
      const LidarModel os0(lidarSensorPreset("os0-128"));  // GpuLidar keeps a pointer to it
      GpuLidar gpu(os0, fw, 1, stream, max_n);
      for (int n : counts)
        rows.push_back(
            rateRow(n, "pairs-upload", timeIt(a.quick ? 200 : 1000, 50, [&] {
                      sink = sink + gpu.evaluatePairs(dir.data(), dist.data(), n, pol, vel).A[0];
                    })));
    }
    for (const char* sensor : {"os1-64", "os0-128"}) {
      const LidarModel m(lidarSensorPreset(sensor));
      GpuLidar gpu(m, fw, 1, stream);
      std::vector<float> ranges(m.beams());
      simulateScan(m, 1, fw.hostView(), kBenchX, kBenchV, 0, ranges.data());
      std::copy(ranges.begin(), ranges.end(), gpu.rangeStaging());
      rows.push_back(rateRow(
          m.beams(), std::string("range-image-upload ") + sensor,
          timeIt(a.quick ? 200 : 1000, 50, [&] {
            sink = sink + gpu.evaluateRanges(gpu.rangeStaging(), kBenchX, kBenchV, pol, vel).A[0];
          })));
      uint64_t scan = 0;
      rows.push_back(rateRow(m.beams(), std::string("scan-and-evaluate ") + sensor,
                             timeIt(a.quick ? 200 : 1000, 50, [&] {
                               sink = sink +
                                      gpu.scanAndEvaluate(kBenchX, kBenchV, scan++, pol, vel).A[0];
                             })));
    }
    j["gpu"] = {{"device", info.name},
                {"cuda_driver", info.driver_version},
                {"cuda_runtime", info.runtime_version},
                {"nvidia_driver", info.nvidia_driver},
                {"note",
                 "pairs-upload: n (direction, range) pairs from pageable host memory; "
                 "range-image-upload: the sensor's range image from pinned memory; "
                 "scan-and-evaluate: the scan simulated and evaluated on the device"},
                {"single_query", rows}};
  }
#endif
  (void)sink;
  if (!a.bench_json.empty()) writeFileAtomic(a.bench_json, j.dump(2) + "\n");
  return 0;
}

#ifdef RMPBENCH_WITH_RENDER
std::string fmtAcc(const char* what, const Eigen::Vector3d& v) {
  char b[96];
  std::snprintf(b, sizeof b, "%s %.2f m/s^2", what, v.norm());
  return b;
}

/// The facts file written beside --render's PNG: its name with .json for .png.
std::string factsPath(std::string png) {
  if (png.size() > 4 && png.substr(png.size() - 4) == ".png") png.resize(png.size() - 4);
  return png + ".json";
}

int renderScan(const LidarArgs& a) {
  // Before the trial: the PNG itself is checked as the command line is read (cli::outputFile).
  std::error_code ec;
  if (std::filesystem::is_directory(factsPath(a.render_png), ec))
    throw UsageError("--render: " + factsPath(a.render_png) +
                     " (the facts beside the PNG) is a directory, expected a file path");
  if (!a.world_file.empty() && overwritesInput(factsPath(a.render_png), a.world_file))
    throw UsageError("--render: " + factsPath(a.render_png) +
                     " (the facts beside the PNG) is the input --world " + a.world_file +
                     " (write the figure elsewhere)");
  if (const std::string facts = factsPath(a.render_png); !recordOfARun(facts).empty()) {
    const std::string folder = std::filesystem::path(facts).parent_path().string();
    throw UsageError("--render: " + facts +
                     " (the facts beside the PNG) would replace a record file of the run in " +
                     (folder.empty() ? std::string(".") : folder) +
                     " (write the figure elsewhere)");
  }
  const Trial t = runTrial(a);
  const World& world = t.sc.world;
  const auto& path = t.r.path_m;
  const double dt = t.sim.dt_s;
  // The step shown: --at T (clamped to the trial), else the step of the smallest clearance.
  size_t k = 0;
  if (a.at_s >= 0) {
    k = std::min(path.size() - 1, static_cast<size_t>(std::llround(a.at_s / dt)));
  } else {
    double best = 1e300;
    for (size_t i = 0; i < path.size(); ++i) {
      const double d = world.atTime(i * dt).signedDistance(path[i]);
      if (d < best) best = d, k = i;
    }
  }
  const double t_s = k * dt;
  const Eigen::Vector3d x = path[k];
  const Eigen::Vector3d v =
      k > 0 ? Eigen::Vector3d((path[k] - path[k - 1]) / dt) : Eigen::Vector3d::Zero();
  // One scan from there, of the obstacles where they are at t (noise stream scan 0).
  const LidarModel model(lidarSensorParamsFrom(t.values));
  const PolicyParams pol = policyParamsFrom(t.values);
  const World now = world.atTime(t_s);
  const flat::FlatWorld fw = flat::flattenWorld(now);
  checkRaycastable(fw);
  std::vector<float> ranges(model.beams());
  const double xd[3] = {x.x(), x.y(), x.z()}, vd[3] = {v.x(), v.y(), v.z()};
  simulateScan(model, a.seed, fw.hostView(), xd, vd, 0, ranges.data());
  const lidar::BeamSetup setup = model.beamSetup(a.seed);
  const float scale = pol.normalize_by_rays ? 1.f / static_cast<float>(model.beams()) : 1.f;
  const Vec3f vf{static_cast<float>(v.x()), static_cast<float>(v.y()), static_cast<float>(v.z())};
  ScanFigure fig;
  RmpSum sum;
  int weighted = 0;
  for (int i = 0; i < model.beams(); ++i) {
    if (!(ranges[i] >= 0.f)) continue;
    Vec3f d;
    float dist;
    lidar::beamPair(setup, i, &model.directions()[3 * i], ranges[i], xd, vd, &d, &dist);
    RmpSum one;  // this beam's metric is w·d dᵀ with |d| = 1: its trace is the weight w
    accumulateRay(pol, d, dist, vf, scale, &one);
    accumulateRay(pol, d, dist, vf, scale, &sum);
    const float w = static_cast<float>(one.A[0] + one.A[3] + one.A[5]);
    weighted += w > 0.f;
    fig.points_m.push_back(x + static_cast<double>(dist) * Eigen::Vector3d(d.x, d.y, d.z));
    fig.weights.push_back(w);
  }
  const Vec3f xf{static_cast<float>(x.x()), static_cast<float>(x.y()), static_cast<float>(x.z())};
  const Vec3f gf{static_cast<float>(world.goal_m.x()), static_cast<float>(world.goal_m.y()),
                 static_cast<float>(world.goal_m.z())};
  const Vec3f fa = attractorForce(pol, xf, gf, vf);
  double fo[3] = {0, 0, 0}, fc[3] = {0, 0, 0};
  combine(sum, pol.zero_threshold, fo);
  combineWithAttractor(sum, fa, pol.zero_threshold, fc);
  const Eigen::Vector3d acc_goal(fa.x, fa.y, fa.z), acc_obs(fo[0], fo[1], fo[2]),
      acc_comb(fc[0], fc[1], fc[2]);
  fig.world = now;
  fig.robot_m = x;
  fig.goal_m = world.goal_m;
  fig.crop = Aabb{x - Eigen::Vector3d(a.crop_m, a.crop_m, a.crop_m),
                  x + Eigen::Vector3d(a.crop_m, a.crop_m, a.crop_m)};
  fig.crop.min.z() = std::max(fig.crop.min.z(), world.interior().min.z() - 0.05);
  fig.crop.max.z() = std::min(fig.crop.max.z(), world.interior().max.z() - 0.3);
  const Eigen::Vector3f green(0.05f, 0.62f, 0.10f), red(0.88f, 0.08f, 0.05f),
      blue(0.10f, 0.20f, 0.95f);
  fig.arrows = {{fmtAcc("goal (attractor)", acc_goal), x, acc_goal, green},
                {fmtAcc("obstacles (beams)", acc_obs), x, acc_obs, red},
                {fmtAcc("combined", acc_comb), x, acc_comb, blue}};
  char line[160];
  std::snprintf(line, sizeof line, "%s, %s", t.sc.name.c_str(), a.sensor.c_str());
  fig.title.push_back(line);
  std::snprintf(line, sizeof line, "%s, t = %.2f s", a.preset.c_str(), t_s);
  fig.title.push_back(line);
  std::snprintf(line, sizeof line, "%d/%s weighted", weighted,
                counted(model.beams(), "beam").c_str());
  fig.title.push_back(line);
  double arrow_scale = 0;
  // Default view: the camera behind the robot as the obstacles push it (so the weighted faces
  // are seen), 35° to the side, 35° up.
  double az = -40, el = 35;
  if (!a.view.empty()) {
    az = a.view[0], el = a.view[1];
  } else if (std::hypot(acc_obs.x(), acc_obs.y()) > 1e-9) {
    az = std::atan2(acc_obs.y(), acc_obs.x()) * 180.0 / M_PI + 35.0;
  }
  const Image img =
      renderScanFigure(fig, scanFigureCamera(fig, az, el), a.size[0], a.size[1], 4, &arrow_scale);
  writePng(a.render_png, img);
  float wmax = 0;
  for (float w : fig.weights) wmax = std::max(wmax, w);
  auto vec = [](const Eigen::Vector3d& e) { return nlohmann::json{e.x(), e.y(), e.z()}; };
  const nlohmann::json facts = {{"scenario", t.sc.name},
                                {"sensor", a.sensor},
                                {"preset", a.preset},
                                {"seed", a.seed},
                                {"time_s", t_s},
                                {"step", k},
                                {"position_m", vec(x)},
                                {"velocity_mps", vec(v)},
                                {"goal_m", vec(world.goal_m)},
                                {"clearance_m", now.signedDistance(x)},
                                {"beams", model.beams()},
                                {"returns", fig.points_m.size()},
                                {"weighted_beams", weighted},
                                {"weight_max", wmax},
                                {"metric_trace", sum.A[0] + sum.A[3] + sum.A[5]},
                                {"acc_goal_mps2", vec(acc_goal)},
                                {"acc_obstacle_mps2", vec(acc_obs)},
                                {"acc_combined_mps2", vec(acc_comb)},
                                {"arrow_m_per_mps2", arrow_scale},
                                {"trial", trialJson(a, t)},
                                {"png", a.render_png}};
  writeFileAtomic(factsPath(a.render_png), facts.dump(2) + "\n");
  if (a.json)
    std::printf("%s\n", facts.dump().c_str());
  else
    std::printf(
        "wrote %s: %s at t = %.2f s, %d of %s weighted; goal %.2f, obstacle %.2f, combined "
        "%.2f m/s^2\n",
        a.render_png.c_str(), t.sc.name.c_str(), t_s, weighted,
        counted(model.beams(), "beam").c_str(), acc_goal.norm(), acc_obs.norm(), acc_comb.norm());
  return 0;
}
#endif
}  // namespace

void addLidarCommand(CLI::App& sub, Action& action) {
  auto a = std::make_shared<LidarArgs>();
  // Checked as the line is read, in the option's name: "--scenario: unknown scenario 'moon'
  // (expected garage|office|...)", not the library's "scenario: ..." after the preflight.
  sub.add_option("--scenario", a->scenario,
                 "built-in scenario: garage | office | moving-obstacle | crossing")
      ->check(CLI::Validator(
          [](std::string& s) -> std::string {
            const std::vector<std::string> names = builtinScenarioNames();
            if (std::find(names.begin(), names.end(), s) != names.end()) return {};
            return "unknown scenario '" + s + "' " + expectedOneOf(s, names);
          },
          "NAME"));
  CLI::Option* world =
      sub.add_option("--world", a->world_file, "a world file instead of a scenario");
  sub.add_option("--sensor", a->sensor, "LiDAR model: os1-64 | os0-128 | generic")
      ->capture_default_str();
  sub.add_option("--preset", a->preset, "policy preset (default lidar-paper)");
  sub.add_option("--set", a->overrides,
                 "override a planner field (policy, sensor): name=value (repeatable)");
  sub.add_option("--seed", a->seed, "noise seed")->check(seedValue())->capture_default_str();
  sub.add_option("--dt", a->dt_s, "control period (s); 0.01 = 100 Hz")
      ->check(numberIn(1e-5, 10.0, "s"))
      ->capture_default_str();
  sub.add_option("--max-time", a->max_time_s, "time budget (s)")
      ->check(numberIn(1e-3, 1e5, "s"))
      ->capture_default_str();
  sub.add_option("--robot-radius", a->robot_radius_m, "robot sphere radius (m; 0 = a point)")
      ->check(numberIn(0.0, 10.0, "m"))
      ->capture_default_str();
  sub.add_option("--stuck-time", a->stuck_s,
                 "stuck when the best goal distance improves less than 5 cm in this long (s; "
                 "default 5)")
      ->check(numberIn(0.01, 1e5, "s"));
  sub.add_flag("--json", a->json, "print JSON");
  CLI::Option* trajectory_out =
      sub.add_option("--trajectory-out", a->trajectory_out, "write the path as CSV (t_s,x,y,z)")
          ->check(outputFile());
  CLI::Option* world_out =
      sub.add_option("--world-out", a->world_out, "write the scenario's world file and exit")
          ->check(outputFile());
  CLI::Option* render =
      sub.add_option("--render", a->render_png,
                     "write the scan figure of the trial to this PNG (and its facts to .json "
                     "beside)")
          ->check(outputFile());
  sub.add_option("--at", a->at_s,
                 "--render: the trial time shown (s; default: the step of the smallest clearance)")
      ->check(numberIn(0.0, 1e7, "s"))
      ->needs(render);
  // The bounds of the scan figure's image (render/scan_figure.h), per element, as the line is read.
  sub.add_option("--size", a->size,
                 "--render: image W H, W in [320, 4096], H in [240, 4096] (default 1200 800)")
      ->expected(2)
      ->check(integerIn(320, 4096, "width").application_index(0).description(""))
      ->check(integerIn(240, 4096, "height").application_index(1).description(""))
      ->needs(render);
  sub.add_option("--view", a->view,
                 "--render: camera azimuth and elevation (deg, elevation in (-90, 90); default: "
                 "behind the robot as the obstacles push it, 35° aside and up)")
      ->expected(2)
      ->check(finiteNumber())
      ->check(
          numberIn(openInterval(-90, 90), "deg", "elevation").application_index(1).description(""))
      ->needs(render);
  sub.add_option("--crop", a->crop_m,
                 "--render: half side of the box around the robot that is drawn (m; default 4.8)")
      ->check(positiveNumber("m"))
      ->needs(render);
  CLI::Option* bench =
      sub.add_flag("--bench", a->bench, "benchmark the beam policy's evaluation rate vs beams");
  sub.add_option("--device", a->device, "--bench: cpu | gpu | auto (default cpu)")
      ->check(CLI::IsMember({"cpu", "gpu", "auto"}))
      ->needs(bench);
  sub.add_flag("--quick", a->quick, "--bench: three beam counts, fewer repetitions")->needs(bench);
  CLI::Option* bench_json =
      sub.add_option("--bench-json", a->bench_json, "--bench: write the results as JSON here")
          ->check(outputFile())
          ->needs(bench);
  // The --render and --bench options above need their mode (once silently ignored without it).
  // One output per mode (the action below): --bench writes only --bench-json, --world-out only
  // the world, --render the PNG and its facts; any other output asked with them would be
  // silently not written, so the pair is a command-line error ("--render excludes
  // --trajectory-out").
  bench->excludes(render)->excludes(trajectory_out)->excludes(world_out);
  world_out->excludes(render)->excludes(trajectory_out);
  render->excludes(trajectory_out);
  // So no two outputs are asked together (the facts beside --render's PNG are checked with the
  // PNG, renderScan); none may be the --world read.
  distinctOutputFiles(sub, {trajectory_out, world_out, render, bench_json}, {world});
  action = [a]() {
    if (a->bench) return runBench(*a);
    if (a->scenario.empty() == a->world_file.empty())
      throw UsageError("--scenario: give exactly one of --scenario and --world");
    if (!a->world_out.empty()) {
      const World w =
          a->scenario.empty() ? loadWorld(a->world_file) : builtinScenario(a->scenario).world;
      saveWorld(a->world_out, w);
      return 0;
    }
    if (!a->render_png.empty()) {
#ifdef RMPBENCH_WITH_RENDER
      return renderScan(*a);
#else
      throw ResourceError("--render: this build has no renderer (OSMesa not found)");
#endif
    }
    const Trial t = runTrial(*a);
    const nlohmann::json out = trialJson(*a, t);
    if (!a->trajectory_out.empty()) {
      std::ostringstream csv;
      csv.precision(17);
      csv << "t_s,x_m,y_m,z_m\n";
      for (size_t i = 0; i < t.r.path_m.size(); ++i)
        csv << static_cast<double>(i) * t.sim.dt_s << ',' << t.r.path_m[i].x() << ','
            << t.r.path_m[i].y() << ',' << t.r.path_m[i].z() << '\n';
      writeFileAtomic(a->trajectory_out, csv.str());
    }
    if (a->json) {
      std::printf("%s\n", out.dump().c_str());
    } else if (t.sc.hold_s > 0) {
      std::printf(
          "%s, %s (%s): %s — hold %.0f s: pushed %.2f m away at most, %.3f m from the held "
          "point at the end (held = no collision and back within %.1f m), min clearance %.3f m\n",
          t.sc.name.c_str(), a->sensor.c_str(), counted(out["beams"].get<int>(), "beam").c_str(),
          out["outcome"].get<std::string>().c_str(), t.sc.hold_s,
          out["max_displacement_m"].get<double>(), t.final_goal_m, kHoldReturnM,
          out["min_clearance_m"].get<double>());
    } else {
      std::printf("%s, %s (%s): %s after %s (%.2f s), min clearance %.3f m\n", t.sc.name.c_str(),
                  a->sensor.c_str(), counted(out["beams"].get<int>(), "beam").c_str(),
                  out["outcome"].get<std::string>().c_str(), counted(t.r.steps, "step").c_str(),
                  t.r.steps * t.sim.dt_s, out["min_clearance_m"].get<double>());
    }
    if (!a->json)
      std::printf("scans %d, policy evaluation median %.1f us, p90 %.1f us\n",
                  out["scans"].get<int>(), 1e6 * out["policy_eval_s"]["median"].get<double>(),
                  1e6 * out["policy_eval_s"]["p90"].get<double>());
    return 0;
  };
}

}  // namespace rmpbench::cli
