// rmpbench bench: policy evaluation rate vs ray count (single query: launch + reduce + read back,
// as the paper measures; CPU: RayPolicyCpu on one core), batched throughput in ray-policies/s,
// map build times per voxel size, the GPU EDT of a 256³ grid, and optionally a 900-trial GPU-only
// protocol on the GPU. Results go to stdout as a table and (with --json) to a JSON file that
// records device, driver, commit and date.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <vector>

#include "cli_checks.h"
#include "commands.h"
#include "rmpbench/core/atomic_file.h"
#include "rmpbench/core/error.h"
#include "rmpbench/core/system.h"
#include "rmpbench/map/voxel_map.h"
#include "rmpbench/policy/presets.h"
#include "rmpbench/policy/ray_policy.h"
#include "rmpbench/worlds/generator.h"
#include "rmpbench/worlds/world.h"
#if defined(RMPBENCH_WITH_CUDA)
#include "rmpbench/cuda/gpu.h"
#include "rmpbench/cuda/gpu_map.h"
#include "rmpbench/cuda/gpu_ray_policy.h"
#include "rmpbench/cuda/gpu_trials.h"
#endif

namespace rmpbench::cli {
namespace {

struct BenchOptions {
  std::string device = "auto";
  std::string json_path;
  bool quick = false;
  bool protocol = false;
  int obstacles = 100;
  uint64_t seed = 0;
};

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double nowS() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

RaycastParams raycastFor(const PolicyParams& p, double voxel_m) {
  return defaultRaycastParams(p, voxel_m);
}

/// States in free space whose clearance is below the policy radius (every ray is traced: the
/// early exit of far-from-obstacle states would flatter the rate), with random velocities.
void benchStates(const World& w, const VoxelMap& map, float radius, int n, std::vector<Vec3f>& xs,
                 std::vector<Vec3f>& vs) {
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> u(0.0, 1.0), uv(-1.5, 1.5);
  const Aabb in = w.interior();
  const FieldView f = map.esdfView();
  while (static_cast<int>(xs.size()) < n) {
    const Eigen::Vector3d p =
        in.min + (in.max - in.min).cwiseProduct(Eigen::Vector3d(u(rng), u(rng), u(rng)));
    const Vec3f x{static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())};
    const float d = f.nearest(x.x, x.y, x.z);
    if (d <= 0.f || d >= radius) continue;
    xs.push_back(x);
    vs.push_back(Vec3f{static_cast<float>(uv(rng)), static_cast<float>(uv(rng)),
                       static_cast<float>(uv(rng))});
  }
}

std::vector<int> rayCounts(bool quick) {
  if (quick) return {16, 1024, 65536};
  return {16, 64, 256, 1024, 4096, 16384, 65536, 262144};
}

struct MapCase {
  double voxel_m;
  World world;
  VoxelMap map;
  std::vector<Vec3f> xs, vs;
};

nlohmann::json benchCpu(const BenchOptions& o, std::vector<MapCase>& cases, const PolicyParams& p) {
  nlohmann::json out = nlohmann::json::object();
  nlohmann::json single = nlohmann::json::array();
  for (MapCase& c : cases) {
    const RaycastParams rp = raycastFor(p, c.voxel_m);
    for (int n : rayCounts(o.quick)) {
      RayPolicyCpu cpu(n, p, rp);
      const FieldView f = c.map.esdfView();
      const int reps = std::max(3, std::min(2000, static_cast<int>(2e6 / n))) / (o.quick ? 4 : 1);
      std::vector<double> t;
      double sink = 0;
      for (int r = 0; r < reps; ++r) {
        const size_t s = r % c.xs.size();
        const double t0 = nowS();
        const RayPolicyEval e = cpu.evaluate(f, c.xs[s], c.vs[s]);
        t.push_back(nowS() - t0);
        sink += e.obstacles.A[0];
      }
      const double med = median(t);
      std::printf("cpu  single  voxel %.2f m  N %6d: %10.1f Hz  (%.3g ray-policies/s, 1 core)%s\n",
                  c.voxel_m, n, 1.0 / med, n / med, sink == 12345.678 ? " " : "");
      single.push_back({{"voxel_m", c.voxel_m},
                        {"rays", n},
                        {"median_s", med},
                        {"rate_hz", 1.0 / med},
                        {"ray_policies_per_s", n / med},
                        {"reps", reps}});
    }
  }
  out["single_query"] = single;
  nlohmann::json maps = nlohmann::json::array();
  for (MapCase& c : cases) {
    MapOptions mo;
    mo.voxel_size_m = c.voxel_m;
    MapTimings t;
    buildMap(c.world, mo, &t);
    std::printf(
        "cpu  map     voxel %.2f m: total %.1f ms (occupancy %.1f, esdf %.1f) on %u threads\n",
        c.voxel_m, t.total_s * 1e3, t.occupancy_s * 1e3, t.esdf_s * 1e3, hardwareThreads());
    maps.push_back({{"voxel_m", c.voxel_m},
                    {"voxels", c.map.grid.count()},
                    {"total_s", t.total_s},
                    {"occupancy_s", t.occupancy_s},
                    {"esdf_s", t.esdf_s},
                    {"threads", hardwareThreads()}});
  }
  out["map_build"] = maps;
  return out;
}

#if defined(RMPBENCH_WITH_CUDA)
nlohmann::json benchGpu(const BenchOptions& o, std::vector<MapCase>& cases, const PolicyParams& p) {
  nlohmann::json out = nlohmann::json::object();
  const GpuInfo info = gpuInfo();
  out["device"] = info.name;
  out["cuda_driver"] = info.driver_version;
  out["cuda_runtime"] = info.runtime_version;
  out["nvidia_driver"] = info.nvidia_driver;
  out["multiprocessors"] = info.multiprocessors;
  GpuStream stream;
  nlohmann::json single = nlohmann::json::array(), batched = nlohmann::json::array();
  for (MapCase& c : cases) {
    GpuMap gm(stream);
    gm.upload(c.map);
    const RaycastParams rp = raycastFor(p, c.voxel_m);
    GpuRayPolicy gpu(gm.deviceEsdfView(), 16, p, rp, stream, 4096);
    for (int n : rayCounts(o.quick)) {
      gpu.setNumRays(n);
      for (GpuLaunchMode mode :
           {GpuLaunchMode::Plain, GpuLaunchMode::Graph, GpuLaunchMode::Persistent}) {
        gpu.setLaunchMode(mode);
        const int reps = o.quick ? 500 : 3000;
        std::vector<double> t;
        for (int r = 0; r < 100; ++r) gpu.evaluate(c.xs[r % c.xs.size()], c.vs[r % c.xs.size()]);
        for (int r = 0; r < reps; ++r) {
          const size_t s = r % c.xs.size();
          const double t0 = nowS();
          gpu.evaluate(c.xs[s], c.vs[s]);
          t.push_back(nowS() - t0);
        }
        const double med = median(t);
        const char* mname = mode == GpuLaunchMode::Plain   ? "plain"
                            : mode == GpuLaunchMode::Graph ? "graph"
                                                           : "persistent";
        std::printf("gpu  single  voxel %.2f m  N %6d %s: %10.1f Hz  (median %.2f us)\n", c.voxel_m,
                    n, mname, 1.0 / med, med * 1e6);
        single.push_back({{"voxel_m", c.voxel_m},
                          {"rays", n},
                          {"mode", mname},
                          {"median_s", med},
                          {"rate_hz", 1.0 / med},
                          {"ray_policies_per_s", n / med},
                          {"reps", reps}});
      }
    }
    // Batched: B states × N rays in one launch, timed by wall clock around synchronize (events
    // would give the same within a few µs at these sizes).
    // Each batched case in the three arithmetic modes (docs/method.md "GPU arithmetic modes").
    for (int n : {1024, 65536}) {
      const int b = n == 1024 ? 4096 : 256;
      std::vector<Vec3f> xs(b), vs(b);
      for (int i = 0; i < b; ++i) {
        xs[i] = c.xs[i % c.xs.size()];
        vs[i] = c.vs[i % c.xs.size()];
      }
      gpu.setNumRays(n);
      gpu.uploadBatchStates(xs, vs);
      for (GpuMath math : {GpuMath::Exact, GpuMath::Fast, GpuMath::FastHalf}) {
        gpu.setMath(math);
        std::vector<double> t;
        for (int r = 0; r < 5; ++r) gpu.enqueueBatch(b);
        stream.synchronize();
        for (int r = 0; r < (o.quick ? 10 : 50); ++r) {
          const double t0 = nowS();
          gpu.enqueueBatch(b);
          stream.synchronize();
          t.push_back(nowS() - t0);
        }
        const double med = median(t);
        const double rate = static_cast<double>(n) * b / med;
        std::printf(
            "gpu  batch   voxel %.2f m  %6d rays x %4d states %-9s: %.3f ms  %.2f G "
            "ray-policies/s\n",
            c.voxel_m, n, b, gpuMathName(math), med * 1e3, rate * 1e-9);
        batched.push_back({{"voxel_m", c.voxel_m},
                           {"rays", n},
                           {"states", b},
                           {"math", gpuMathName(math)},
                           {"median_s", med},
                           {"ray_policies_per_s", rate}});
      }
      gpu.setMath(GpuMath::Exact);
    }
  }
  out["single_query"] = single;
  out["batched"] = batched;
  nlohmann::json maps = nlohmann::json::array();
  for (MapCase& c : cases) {
    MapOptions mo;
    mo.voxel_size_m = c.voxel_m;
    GpuMap gm(stream);
    std::vector<double> occ, esdf, total;
    for (int r = 0; r < (o.quick ? 3 : 20); ++r) {
      GpuMapTimings t;
      gm.build(c.world, mo, &t);
      if (r == 0) continue;  // warm-up
      occ.push_back(t.occupancy_ms);
      esdf.push_back(t.esdf_ms);
      total.push_back(t.total_ms);
    }
    std::printf("gpu  map     voxel %.2f m: total %.3f ms (occupancy %.3f, esdf+tsdf %.3f)\n",
                c.voxel_m, median(total), median(occ), median(esdf));
    maps.push_back({{"voxel_m", c.voxel_m},
                    {"voxels", c.map.grid.count()},
                    {"total_ms", median(total)},
                    {"occupancy_ms", median(occ)},
                    {"esdf_ms", median(esdf)}});
  }
  {
    // ESDF of a 256³ grid (the reference world at 10.4 m / 256 voxels).
    MapOptions mo;
    mo.voxel_size_m = 10.4 / 256;
    GpuMap gm(stream);
    std::vector<double> occ, esdf;
    for (int r = 0; r < (o.quick ? 3 : 20); ++r) {
      GpuMapTimings t;
      gm.build(cases.front().world, mo, &t);
      if (r == 0) continue;
      occ.push_back(t.occupancy_ms);
      esdf.push_back(t.esdf_ms);
    }
    const GridSpec& g = gm.grid();
    std::printf("gpu  esdf    %dx%dx%d: EDT+TSDF %.3f ms, occupancy %.3f ms\n", g.nx, g.ny, g.nz,
                median(esdf), median(occ));
    maps.push_back({{"voxel_m", mo.voxel_size_m},
                    {"voxels", g.count()},
                    {"grid", {g.nx, g.ny, g.nz}},
                    {"esdf_ms", median(esdf)},
                    {"occupancy_ms", median(occ)}});
  }
  out["map_build"] = maps;
  if (o.protocol) {
    // The paper protocol: 9 densities × 100 seeds × 10 RMP planners (n² rays, n up to 256).
    const std::vector<int> ns = {4, 8, 16, 32, 48, 64, 96, 128, 192, 256};
    const int seeds = o.quick ? 10 : 100;
    std::vector<World> worlds;
    std::vector<std::unique_ptr<GpuMap>> maps_dev;
    std::vector<GpuTrialWorld> gw;
    std::vector<GpuTrialSpec> specs;
    const double tb = nowS();
    for (int d = 0; d < 9; ++d)
      for (int s = 0; s < seeds; ++s) {
        GeneratorConfig gc;
        gc.obstacles = 25 * d;
        gc.seed = static_cast<uint64_t>(1000 * d + s);
        worlds.push_back(generateWorld(gc));
      }
    for (size_t w = 0; w < worlds.size(); ++w) {
      maps_dev.push_back(std::make_unique<GpuMap>(stream));
      maps_dev.back()->build(worlds[w], MapOptions{});
    }
    const double t_maps = nowS() - tb;
    for (size_t w = 0; w < worlds.size(); ++w) {
      gw.push_back(GpuTrialWorld{&worlds[w], nullptr, maps_dev[w].get()});
      for (int n : ns) {
        GpuTrialSpec sp;
        sp.num_rays = n * n;
        sp.policy = p;
        sp.raycast = raycastFor(p, 0.2);
        sp.start_m = worlds[w].start_m;
        sp.goal_m = worlds[w].goal_m;
        sp.world = static_cast<int>(w);
        specs.push_back(sp);
      }
    }
    const double t0 = nowS();
    const std::vector<PlanResult> res = runTrialsGpuMulti(gw, specs, SimSettings{});
    const double wall = nowS() - t0;
    const double gpu_s = res.empty() ? 0 : res[0].stats.at("batch_time_s").get<double>();
    nlohmann::json per = nlohmann::json::array();
    long long steps = 0, ray_policies = 0;
    for (size_t k = 0; k < ns.size(); ++k) {
      int ok = 0, tot = 0;
      for (size_t t = k; t < res.size(); t += ns.size()) {
        ok += res[t].outcome == Outcome::Success;
        ++tot;
        steps += res[t].steps;
        ray_policies += static_cast<long long>(res[t].steps) * specs[t].num_rays;
      }
      per.push_back({{"rays", ns[k] * ns[k]}, {"trials", tot}, {"success", ok}});
      std::printf("gpu  protocol N %6d: success %d / %d\n", ns[k] * ns[k], ok, tot);
    }
    std::printf(
        "gpu  protocol: %zu trials, %lld steps, GPU time %.2f s (wall %.2f s; %zu maps "
        "built on the GPU in %.2f s)\n",
        res.size(), steps, gpu_s, wall, worlds.size(), t_maps);
    out["protocol"] = {{"trials", res.size()},
                       {"gpu_time_s", gpu_s},
                       {"wall_s", wall},
                       {"maps_s", t_maps},
                       {"steps", steps},
                       {"ray_policies", ray_policies},
                       {"per_planner", per},
                       {"densities", "obstacles 0..200 step 25"},
                       {"seeds_per_density", seeds}};
  }
  return out;
}
#endif

int runBench(const BenchOptions& o) {
  bool use_gpu = false;
  if (o.device == "gpu" || o.device == "auto") {
#if defined(RMPBENCH_WITH_CUDA)
    std::string why;
    const bool ok = gpuAvailable(&why);
    if (o.device == "gpu" && !ok) throw ResourceError("--device gpu: " + why);
    use_gpu = ok;
#else
    if (o.device == "gpu")
      throw ResourceError("--device gpu: no CUDA GPU available (this build has no CUDA backend)");
#endif
  }
  const PolicyParams p = policyPreset("paper");
  std::vector<MapCase> cases;
  for (double voxel : {0.2, 0.05}) {
    MapCase c;
    c.voxel_m = voxel;
    GeneratorConfig gc;
    gc.obstacles = o.obstacles;
    gc.seed = o.seed;
    c.world = generateWorld(gc);
    MapOptions mo;
    mo.voxel_size_m = voxel;
    c.map = buildMap(c.world, mo);
    benchStates(c.world, c.map, p.radius_m, 256, c.xs, c.vs);
    cases.push_back(std::move(c));
  }
  nlohmann::json j;
  j["format_version"] = 1;
  j["command"] = "rmpbench bench";
  j["commit"] = buildVersion();
  j["date"] = utcNowIso8601();
  j["host"] = hostName();
  j["device_kind"] = use_gpu ? "gpu" : "cpu";
  j["quick"] = o.quick;
  j["world"] = {{"generator", "reference"}, {"obstacles", o.obstacles}, {"seed", o.seed}};
  j["preset"] = "paper";
  j["states"] = "256 free-space states with clearance < policy radius, random velocities";
  j["timing"] =
      "single query: host wall clock around launch + reduce + read back + sync, median after "
      "100 warm-up queries; batched: median of repeated launches; maps: CUDA events, median";
#if defined(RMPBENCH_WITH_CUDA)
  if (use_gpu) j["gpu"] = benchGpu(o, cases, p);
#endif
  if (!use_gpu) j["cpu"] = benchCpu(o, cases, p);
  if (!o.json_path.empty()) writeFileAtomic(o.json_path, j.dump(2) + "\n");
  return 0;
}

}  // namespace

void addBenchCommand(CLI::App& sub, Action& action) {
  auto o = std::make_shared<BenchOptions>();
  sub.add_option("--device", o->device, "cpu | gpu | auto (gpu if one is usable)")
      ->check(CLI::IsMember({"cpu", "gpu", "auto"}));
  sub.add_option("--json", o->json_path, "write the results as JSON to this file");
  sub.add_flag("--quick", o->quick, "fewer sizes and repetitions");
  sub.add_flag("--protocol", o->protocol,
               "also run a 900-trial protocol of rmp-ray alone (GPU only; the paper protocol is "
               "experiments/paper_protocol.json)");
  sub.add_option("--obstacles", o->obstacles, "obstacles of the reference world")
      ->check(CLI::Range(0, 1000));
  sub.add_option("--seed", o->seed, "seed of the reference world")->check(seedValue());
  action = [o]() -> int { return runBench(*o); };
}

}  // namespace rmpbench::cli
