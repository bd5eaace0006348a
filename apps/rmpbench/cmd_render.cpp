// rmpbench render: off-screen render of a world (obstacles, start, goal) and the trajectories of
// the requested planners, re-planned here, or of trials stored by a run with "output": {"paths":
// true} (--run OUTDIR --trial KEY, no re-planning), to PNG with a colour legend (docs/method.md
// §8.5).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "cli_checks.h"
#include "commands.h"
#include "rmpbench/core/atomic_file.h"
#include "rmpbench/core/counted.h"
#include "rmpbench/core/error.h"
#include "rmpbench/core/json_check.h"
#include "rmpbench/core/system.h"
#include "rmpbench/experiment/experiment.h"
#include "rmpbench/experiment/path_store.h"
#include "rmpbench/experiment/runner.h"
#include "rmpbench/map/voxel_map.h"
#include "rmpbench/planners/planner.h"
#include "rmpbench/regress/export.h"
#include "rmpbench/render/image.h"
#include "rmpbench/render/legend.h"
#include "rmpbench/render/renderer.h"
#include "rmpbench/render/world_scene.h"
#include "rmpbench/sim/collision.h"
#include "rmpbench/sim/metrics.h"
#include "rmpbench/sim/sim_settings.h"
#include "rmpbench/worlds/world_io.h"

namespace rmpbench::cli {

namespace {

/// The primitives of `n` that move (each drawn at its written centre, t = 0).
size_t movingPrimitives(const CsgNode& n) {
  size_t k = n.isPrimitive() && n.motion ? 1 : 0;
  for (const CsgNode& c : n.children) k += movingPrimitives(c);
  return k;
}

/// --camera's largest distance and --target's largest coordinate (see addRenderCommand).
constexpr double kMaxCameraDistanceM = 1e7, kMaxTargetM = 1e6;

/// --size's bounds per side [px], our choice (docs/architecture.md "Errors"): below 64 px a
/// world's obstacles are a few pixels each (the colour legend, 10 × 18 px glyphs, is left out
/// below 40 × 72 px); 8192 is the renderer's own limit (OffscreenRenderer), where an image
/// already holds 1.75 GiB (1 sample) to 9.25 GiB (16 samples; renderMemoryBytes) — more would
/// exhaust a workstation's memory. Within the limits, checkRenderMemory asks the machine.
constexpr int kMinSidePx = 64, kMaxSidePx = 8192;

/// Bytes an image of w × h px with `samples` MSAA samples holds at once: OSMesa's RGBA buffer,
/// the multisampled colour and 32-bit depth renderbuffers, the resolved colour, the read-back,
/// the image and (at most) its PNG: (20 + 8 · samples) bytes per pixel.
double renderMemoryBytes(int w, int h, int samples) {
  return static_cast<double>(w) * h * (20.0 + 8.0 * samples);
}

/// ResourceError (exit 3) naming --size and --samples where the image would not fit in the
/// memory available now (80 % of it, as checkAllocation allows a map), before any planning.
void checkRenderMemory(int w, int h, int samples) {
  const double need = renderMemoryBytes(w, h, samples);
  const double avail = static_cast<double>(availableMemoryBytes());
  if (avail <= 0 || need <= 0.8 * avail) return;
  char msg[256];
  std::snprintf(msg, sizeof msg,
                "--size %d %d with --samples %d: the image needs %.1f GiB but only %.1f GiB of "
                "memory is available (a smaller --size or fewer --samples)",
                w, h, samples, need / (1u << 30), avail / (1u << 30));
  throw ResourceError(msg);
}

/// "TYPE", "TYPE:N" (N rays) or "TYPE:key=value,key=value" → type and parameter assignments.
std::pair<std::string, std::vector<std::string>> parsePlannerSpec(const std::string& spec) {
  const size_t colon = spec.find(':');
  const std::string type = spec.substr(0, colon);
  std::vector<std::string> assignments;
  if (colon == std::string::npos) return {type, assignments};
  const std::string rest = spec.substr(colon + 1);
  if (rest.empty()) throw UsageError("--planner " + spec + ": nothing after ':'");
  if (rest.find('=') == std::string::npos) {
    if (rest.find_first_not_of("0123456789") != std::string::npos)
      throw UsageError("--planner " + spec + ": expected TYPE:RAYS or TYPE:key=value,...");
    assignments.push_back("rays=" + rest);
    return {type, assignments};
  }
  size_t start = 0;
  while (start <= rest.size()) {
    const size_t comma = rest.find(',', start);
    const std::string a = rest.substr(start, comma - start);
    if (!a.empty()) assignments.push_back(a);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return {type, assignments};
}

/// Whether the --trial PLANNER part `want` names the trial of `planner` at sweep point `point`
/// (`name`: omplPlannerName's, rmp-16[eta_rep=44]). Empty: every trial; PLANNER: every point;
/// PLANNER[K=V,...]: the points whose value of each K prints as V, K spelled as the name prints it
/// (eta_rep) or in full (rmp-16.eta_rep, map.voxel_size), the assignments in any order, separated
/// by commas and/or spaces, and any subset of the point's keys (rmp-16[eta_rep=44] in a sweep over
/// eta_rep and map.voxel_size draws both voxel sizes).
bool trialWanted(const std::string& want, const std::string& planner, const std::string& name,
                 const nlohmann::json& point) {
  if (want.empty() || want == planner || want == name) return true;
  if (want.size() < planner.size() + 3 || want.rfind(planner + "[", 0) != 0 || want.back() != ']' ||
      !point.is_object())
    return false;
  const std::string inner = want.substr(planner.size() + 1, want.size() - planner.size() - 2);
  size_t assignments = 0;
  for (size_t b = 0; b < inner.size();) {
    const size_t e = std::min(inner.find(',', b), inner.find(' ', b));
    std::string a = inner.substr(b, e == std::string::npos ? std::string::npos : e - b);
    b = e == std::string::npos ? inner.size() : e + 1;
    if (a.empty()) continue;
    ++assignments;
    const size_t eq = a.find('=');
    if (eq == std::string::npos) return false;
    // The key as omplPlannerName prints it: without the planner's own prefix.
    if (a.rfind(planner + ".", 0) == 0) a = a.substr(planner.size() + 1);
    bool met = false;
    for (const auto& [k, v] : point.items())
      met = met || omplPlannerName(planner, nlohmann::json{{k, v}}) == planner + "[" + a + "]";
    if (!met) return false;
  }
  return assignments > 0;
}

/// The world and stored paths of the trials `keys` of run `run_dir`: KEY is "PLANNER|WORLD" (the
/// planner's trial, at every sweep point in a sweep), "PLANNER[POINT]|WORLD" (its trials at the
/// sweep points POINT picks: trialWanted) or
/// "WORLD" (every stored trial of that world); all keys must name one world.
World storedTrials(const std::string& run_dir, const std::vector<std::string>& keys,
                   std::vector<Trajectory>& paths) {
  const std::string exp_path = run_dir + "/experiment.json";
  const nlohmann::json stored = readJsonFile(exp_path);
  if (!stored.is_object() || !stored.contains("document"))
    throw InputError(exp_path + ": not an experiment record of `rmpbench run`");
  // World files relative to the experiment file's folder, as the run read them (merge does the
  // same), and only the worlds the run flew: a world file edited since is refused, not drawn.
  const ExperimentConfig cfg =
      parseExperiment(stored["document"], exp_path, stored.value("base_dir", std::string(".")));
  if (stored.contains("experiment_hash") && stored["experiment_hash"].is_string()) {
    const std::string now = experimentHash(resolvedExperiment(cfg));
    if (now != stored["experiment_hash"].get<std::string>())
      throw InputError(exp_path + ": its document now resolves to experiment " + now + ", not " +
                       stored["experiment_hash"].get<std::string>() +
                       " (a world file changed since the run: its paths were planned in another "
                       "world)");
  }
  std::string world_id;
  std::vector<std::pair<std::string, std::string>> wanted;  // planner ("" = all), world
  for (const std::string& k : keys) {
    const size_t bar = k.rfind('|');  // a point's string value may hold '|', a world id does not
    const std::string planner = bar == std::string::npos ? "" : k.substr(0, bar);
    const std::string world = bar == std::string::npos ? k : k.substr(bar + 1);
    if (!world_id.empty() && world != world_id)
      throw UsageError("--trial " + k + ": every --trial must name the same world (" + world_id +
                       ")");
    world_id = world;
    wanted.emplace_back(planner, world);
  }
  const WorldSpec* spec = nullptr;
  for (const WorldSpec& w : cfg.worlds)
    if (w.id == world_id) spec = &w;
  if (spec == nullptr) {
    std::string ids;
    for (size_t i = 0; i < cfg.worlds.size() && i < 3; ++i)
      ids += (i ? ", " : "") + cfg.worlds[i].id;
    throw UsageError("--trial: world '" + world_id + "' is not part of the run in " + run_dir +
                     " (its worlds: " + ids + (cfg.worlds.size() > 3 ? ", ..." : "") + ")");
  }
  const std::string trials_path = run_dir + "/trials.jsonl";
  size_t without_path = 0;
  // A planner's trials of this world by the name of their point (one name outside sweeps).
  std::map<std::string, std::set<std::string>> named;
  std::vector<bool> drawn_for(wanted.size(), false);  // a path drawn for each --trial
  for (const nlohmann::json& r : readTrials(trials_path)) {
    if (r["world"] != world_id) continue;
    const std::string planner = r["planner"].get<std::string>();
    // A sweep's trial is named with its point, as export names it (rmp-16[eta_rep=44]): a
    // planner's paths at several points once read alike, and one of them could not be picked.
    const nlohmann::json point = r.value("point", nlohmann::json());
    const std::string name = omplPlannerName(planner, point);
    named[planner].insert(name);
    std::vector<bool> match(wanted.size());
    bool want = false;
    for (size_t i = 0; i < wanted.size(); ++i)
      want |= match[i] = trialWanted(wanted[i].first, planner, name, point);
    if (!want) continue;
    if (!r.contains("path")) {
      ++without_path;
      continue;
    }
    Trajectory t;
    t.label = name + " (" + r.value("outcome", std::string("?")) + ")";
    t.path_m = decodePath(r["path"], trials_path + ": " + name + "|" + world_id + ".path");
    t.color = trajectoryColor(paths.size());
    char smooth[32] = "-";  // as the re-planning branch prints it (%.4f); null when undefined
    if (r.contains("smoothness") && r["smoothness"].is_number())
      std::snprintf(smooth, sizeof smooth, "%.4f", r["smoothness"].get<double>());
    std::printf("%-24s %s, %s, smoothness %s, colour rgb(%d,%d,%d)\n", name.c_str(),
                r.value("outcome", std::string("?")).c_str(),
                counted(t.path_m.size(), "point").c_str(), smooth,
                static_cast<int>(255 * t.color.x()), static_cast<int>(255 * t.color.y()),
                static_cast<int>(255 * t.color.z()));
    paths.push_back(std::move(t));
    for (size_t i = 0; i < wanted.size(); ++i) drawn_for[i] = drawn_for[i] || match[i];
  }
  for (size_t i = 0; i < wanted.size(); ++i) {
    if (drawn_for[i]) continue;
    const auto& [p, w] = wanted[i];
    // PLANNER[POINT] of a planner of the run at a point it did not run at: the points it ran at.
    for (const auto& [planner, names] : named) {
      if (named.count(p) > 0 || p.rfind(planner + "[", 0) != 0 || p.back() != ']' ||
          names.count(p) > 0)
        continue;
      std::string list;
      for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
      throw UsageError("--trial " + p + "|" + w + ": planner " + planner +
                       " has no trial at the sweep point " +
                       p.substr(planner.size() + 1, p.size() - planner.size() - 2) + " in " +
                       trials_path + " (its trials of " + w + ": " + list + ")");
    }
    throw UsageError("--trial " + (p.empty() ? w : p + "|" + w) + ": no stored path in " +
                     trials_path +
                     (without_path > 0 ? " (its trials were run without \"output\": "
                                         "{\"paths\": true})"
                                       : " (no such trial)"));
  }
  return materializeWorld(cfg, *spec);
}

}  // namespace

void addRenderCommand(CLI::App& sub, Action& action) {
  struct Options {
    std::string world, output;
    std::vector<std::string> planners;
    bool no_paths = false;
    double voxel_size_m = 0.2;
    std::vector<int> size = {1024, 1024};
    std::vector<double> camera;  // az el dist; empty = default view
    std::vector<double> target;  // x y z; empty = interior centre
    double fov_deg = 40.0;
    int samples = 4;
    int sphere_level = 3;
    double fallback_voxel_m = 0.05;
    bool cull = false;
    uint64_t seed = 0;
    std::vector<std::string> sim;
    std::string run_dir;
    std::vector<std::string> trials;
    bool no_legend = false;
  };
  auto opt = std::make_shared<Options>();
  CLI::Option* world = sub.add_option("world", opt->world, "world file (JSON); not with --run");
  CLI::Option* run =
      sub.add_option("--run", opt->run_dir,
                     "draw stored paths of this run's OUTDIR (run with \"output\": {\"paths\": "
                     "true}) instead of re-planning");
  sub.add_option(
         "--trial", opt->trials,
         "with --run: PLANNER|WORLD (one trial; in a sweep at every point), "
         "PLANNER[K=V,...]|WORLD (at the sweep points with those values, keys as printed or in "
         "full, any order or subset: 'rmp-16[eta_rep=44]|o100-s7') "
         "or WORLD (its every stored trial), e.g. 'rmp-64|o100-s7' (repeatable, one world)")
      ->allow_extra_args(false);
  sub.add_flag("--no-legend", opt->no_legend, "no colour legend in the image");
  CLI::Option* output = sub.add_option("-o,--output", opt->output, "PNG file to write (atomically)")
                            ->required()
                            ->check(cli::outputFile());
  cli::distinctOutputFiles(sub, {output}, {world}, {run});
  sub.add_option("--planner", opt->planners,
                 "planner whose path to draw: TYPE, TYPE:RAYS or TYPE:key=value,... (repeatable; "
                 "default rmp-ray:4096, the paper's 64² rays)")
      ->allow_extra_args(false);
  sub.add_flag("--no-paths", opt->no_paths,
               "draw the world only (not with --planner or --run/--trial)");
  sub.add_option("--voxel-size", opt->voxel_size_m, "voxel size of the planners' map [m]")
      ->check(cli::positiveNumber("m"))
      ->capture_default_str();
  sub.add_option("--size", opt->size,
                 "image width and height [px], each in [64, 8192] (default 1024 1024)")
      ->expected(2)
      ->check(cli::integerIn(kMinSidePx, kMaxSidePx, "width").application_index(0).description(""))
      ->check(
          cli::integerIn(kMinSidePx, kMaxSidePx, "height").application_index(1).description(""));
  // Bounds (docs/architecture.md "Errors"): world files hold coordinates within [-1e6, 1e6] m
  // (docs/formats.md), so the target is there and a distance up to 1e7 m frames any world a file
  // can hold; beyond, the float32 GL pipeline quantizes the eye to metres and, by 1e38, to inf
  // (--camera 30 20 1e308 once wrote a blank PNG and exited 0). A distance within the bound at
  // which the arena is less than a pixel is refused once the world is read (the action).
  sub.add_option("--camera", opt->camera,
                 "orbit camera: azimuth [deg], elevation [deg] in (-90, 90), distance [m] in (0, "
                 "1e7], the arena at least a pixel tall (default: the paper-like view of the "
                 "arena)")
      ->expected(3)
      ->check(cli::finiteNumber())
      ->check(cli::numberIn(cli::openInterval(-90, 90), "deg", "elevation")
                  .application_index(1)
                  .description(""))
      ->check(cli::numberIn(cli::aboveUpTo(0, kMaxCameraDistanceM), "m", "distance")
                  .application_index(2)
                  .description(""));
  sub.add_option("--target", opt->target,
                 "point the camera looks at [m], each coordinate in [-1e6, 1e6] (default: arena "
                 "centre)")
      ->expected(3)
      ->check(cli::numberIn(-kMaxTargetM, kMaxTargetM, "m"));
  sub.add_option("--fov", opt->fov_deg, "vertical field of view [deg]")
      ->check(cli::numberIn(cli::openInterval(1, 170), "deg"))
      ->capture_default_str();
  sub.add_option("--samples", opt->samples, "MSAA samples per pixel (1 = none)")
      ->check(cli::integerIn(1, 16))
      ->capture_default_str();
  sub.add_option("--sphere-level", opt->sphere_level,
                 "icosphere subdivisions of sphere obstacles (20·4^L triangles)")
      ->check(cli::integerIn(0, 7))
      ->capture_default_str();
  sub.add_option("--fallback-voxel", opt->fallback_voxel_m,
                 "grid spacing when a CSG boolean falls back to marching tetrahedra [m]")
      ->check(cli::positiveNumber("m"))
      ->capture_default_str();
  sub.add_flag("--cull-backfaces", opt->cull, "cull back faces (as the paper's Fig. 5)");
  sub.add_option("--seed", opt->seed, "trial seed passed to stochastic planners")
      ->check(cli::seedValue())
      ->capture_default_str();
  sub.add_option("--sim", opt->sim, "simulation override key=value (repeatable), e.g. dt_s=0.05")
      ->allow_extra_args(false);
  action = [opt]() -> int {
    const double t0 = monotonicSeconds();
    if (opt->run_dir.empty() == opt->world.empty())
      throw UsageError(opt->run_dir.empty()
                           ? "render: give a world file, or --run OUTDIR --trial KEY"
                           : "render: a world file and --run exclude each other");
    if (!opt->run_dir.empty() && opt->trials.empty())
      throw UsageError("--run: needs --trial PLANNER|WORLD or --trial WORLD");
    if (opt->run_dir.empty() && !opt->trials.empty())
      throw UsageError("--trial: needs --run OUTDIR");
    // --no-paths draws the world only: with paths asked for too, refused rather than one ignored.
    if (opt->no_paths && (!opt->planners.empty() || !opt->run_dir.empty()))
      throw UsageError(std::string("--no-paths and ") +
                       (opt->planners.empty() ? "--run/--trial" : "--planner") +
                       " exclude each other (--no-paths draws the world only; leave it out to "
                       "draw the paths)");
    checkRenderMemory(opt->size[0], opt->size[1], opt->samples);
    std::vector<Trajectory> paths;
    const World world = opt->run_dir.empty() ? loadWorld(opt->world)
                                             : storedTrials(opt->run_dir, opt->trials, paths);
    Camera cam = defaultCamera(world);
    if (opt->camera.empty()) {  // keep the arena filling the frame at any field of view
      cam.distance_m *= std::sin(0.5 * cam.fov_y_deg * M_PI / 180.0) /
                        std::sin(0.5 * opt->fov_deg * M_PI / 180.0);
    } else {
      cam.azimuth_deg = opt->camera[0];
      cam.elevation_deg = opt->camera[1];
      cam.distance_m = opt->camera[2];
    }
    cam.fov_y_deg = opt->fov_deg;
    if (!opt->target.empty())
      cam.target_m = Eigen::Vector3d(opt->target[0], opt->target[1], opt->target[2]);
    cam.validate();
    if (!opt->camera.empty() || !opt->target.empty()) {  // the arena at least a pixel tall
      const Aabb in = world.interior();
      const double radius = 0.5 * in.extent().norm();  // its bounding sphere
      const double d = (cam.eye_m() - 0.5 * (in.min + in.max)).norm();
      const double per_px = 2.0 * std::tan(0.5 * cam.fov_y_deg * M_PI / 180.0) / opt->size[1];
      if (d > radius && 2.0 * radius / d < per_px) {
        char msg[320];
        std::snprintf(msg, sizeof msg,
                      "%s: the arena (radius %.3g m) seen from %.3g m is less than a pixel of the "
                      "%d px image at --fov %g deg (the eye must be within %.3g m of its centre)",
                      opt->camera.empty() ? "--target" : "--camera", radius, d, opt->size[1],
                      cam.fov_y_deg, 2.0 * radius / per_px);
        throw UsageError(msg);
      }
    }

    std::vector<std::string> specs = opt->planners;
    if (specs.empty() && !opt->no_paths && opt->run_dir.empty()) specs.push_back("rmp-ray:4096");
    if (!specs.empty()) {
      ParamSchema sim_schema;
      declareSimParams(sim_schema);
      const nlohmann::json empty = nlohmann::json::object();
      const SimSettings sim = simSettingsFrom(overrideNamingOption(
          sim_schema, sim_schema.parse(JsonIn(empty, "sim")), opt->sim, "--sim"));
      checkEndpoints(world, sim.robot_radius_m, opt->run_dir.empty() ? opt->world : opt->run_dir);
      MapOptions mo;
      mo.voxel_size_m = opt->voxel_size_m;
      const VoxelMap map = buildMap(world, mo);
      const AnalyticChecker checker(world);
      for (const std::string& spec : specs) {
        const auto [type, assignments] = parsePlannerSpec(spec);
        const PlannerType* found = nullptr;
        try {
          found = &PlannerRegistry::instance().get(type);
        } catch (const InputError& e) {
          throw UsageError("--planner " + spec + ": " + e.what());
        }
        const PlannerType& pt = *found;
        const ParamValues values =
            overrideNamingOption(pt.schema, pt.schema.parse(JsonIn(empty, "planner")), assignments,
                                 "--planner " + type + ":");
        const std::unique_ptr<Planner> planner = pt.make(values);
        const PlanningContext ctx = makePlanningContext(world, map, checker, sim, opt->seed);
        const PlanResult r = planner->plan(ctx);
        const int bad = firstCollidingSegment(checker, r.path_m, sim.robot_radius_m);
        Trajectory t;
        t.label = spec + " (" + outcomeName(r.outcome) + ")";
        t.path_m = r.path_m;
        t.color = trajectoryColor(paths.size());
        std::printf(
            "%-24s %s%s, %s, %s, length %.2f m, smoothness %.4f, "
            "planning %.3f s, colour rgb(%d,%d,%d)\n",
            spec.c_str(), outcomeName(r.outcome), bad >= 0 ? " (path collides)" : "",
            counted(r.steps, "step").c_str(), counted(r.path_m.size(), "point").c_str(),
            pathLength(r.path_m), smoothness(r.path_m), r.planning_time_s,
            static_cast<int>(255 * t.color.x()), static_cast<int>(255 * t.color.y()),
            static_cast<int>(255 * t.color.z()));
        paths.push_back(std::move(t));
      }
    }

    // Moving obstacles are drawn where the file writes them, at t = 0 (no motion is drawn): said
    // on stdout and in the legend, or a path stopping in free space next to them reads wrongly.
    const size_t moving = movingPrimitives(world.geometry);
    const std::string moving_note =
        moving == 0 ? std::string()
                    : "obstacles at t = 0 s; " + std::to_string(moving) + " of them move";
    if (!moving_note.empty()) std::printf("%s\n", moving_note.c_str());
    WorldSceneOptions so;
    so.mesh.sphere_subdivisions = opt->sphere_level;
    so.mesh.fallback_voxel_m = opt->fallback_voxel_m;
    CsgMeshReport report;
    Scene scene = buildWorldScene(world, paths, so, &report);
    scene.cull_backfaces = opt->cull;
    for (const std::string& m : report.messages) std::fprintf(stderr, "render: %s\n", m.c_str());
    size_t triangles = 0;
    for (const DrawItem& d : scene.items) triangles += d.mesh.triangles.size();

    OffscreenRenderer renderer(opt->size[0], opt->size[1], opt->samples);
    Image img = renderer.render(scene, cam);
    if (!opt->no_legend) {
      std::vector<LegendEntry> legend = {{"start", kStartColor}, {"goal", kGoalColor}};
      for (const Trajectory& t : paths) legend.push_back({t.label, t.color});
      if (!moving_note.empty()) legend.push_back({moving_note, so.obstacle_bottom});
      drawLegend(img, legend);
    }
    const std::string png = encodePng(img);
    writeFileAtomic(opt->output, png);
    std::printf("wrote %s: %dx%d, %.0f KB, %s (%s, %s), %s, %s, %.2f s\n", opt->output.c_str(),
                img.width, img.height, png.size() / 1024.0, counted(triangles, "triangle").c_str(),
                counted(report.cgal_nodes, "CGAL boolean").c_str(),
                counted(report.fallback_nodes, "grid fallback").c_str(),
                renderer.glRenderer().c_str(), counted(renderer.samples(), "sample").c_str(),
                monotonicSeconds() - t0);
    return 0;
  };
}

}  // namespace rmpbench::cli
