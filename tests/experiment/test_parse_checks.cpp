// Parse-time checks of an experiment file that the user's mistakes once slipped past: a world
// listed twice (it ran twice and was summarized once), errors without the file and field path.
// Each message is one line "e.json: PATH: ..." (docs/formats.md, docs/architecture.md "Errors").
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "helpers.h"
#include "rmpbench/core/error.h"
#include "rmpbench/experiment/experiment.h"
#include "rmpbench/experiment/runner.h"
#include "toy/toy_planner.h"

using namespace rmpbench;
using namespace rmpbench::test_support;

namespace {

nlohmann::json generated() {
  return nlohmann::json::parse(R"({
    "name": "checks",
    "world": {"generator": "reference", "obstacles": [10], "seeds": [3]},
    "map": {"voxel_size": 0.5},
    "sim": {"max_steps": 50},
    "planners": [{"type": "esdf"}]})");
}

/// The InputError's message parsing `doc` as e.json in `dir`, or "" where it parses.
std::string parseError(const nlohmann::json& doc, const std::string& dir = ".") {
  try {
    (void)parseExperiment(doc, "e.json", dir);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

// Kills: a seed, an obstacle count or a world file listed twice accepted (it ran its trials
// twice under one trial key; summary.json counted them once and said complete).
TEST(ParseChecks, AWorldListedTwiceIsRefusedNamingBothEntries) {
  nlohmann::json d = generated();
  d["world"]["seeds"] = {3, 4, 3};
  EXPECT_EQ(parseError(d), "e.json: world.seeds[2]: duplicate seed 3");
  d = generated();
  d["world"]["obstacles"] = {10, 10};
  EXPECT_EQ(parseError(d), "e.json: world.obstacles[1]: duplicate obstacle count 10");
  d = generated();
  d["world"]["obstacles"] = {10, 20};
  d["world"]["seeds"] = {3, 4};
  EXPECT_EQ(parseError(d), "");  // distinct values: 4 worlds

  const std::string dir = tempDir("parse_dup_files");
  std::filesystem::create_directories(dir + "/sub");
  saveWorld(dir + "/w2.json", arena(false));
  saveWorld(dir + "/w3.json", arena(true));
  for (const char* again : {"w2.json", "./w2.json", "sub/../w2.json"}) {
    nlohmann::json f = generated();
    f["world"] = {{"files", {"w2.json", "w3.json", again}}};
    EXPECT_EQ(parseError(f, dir), "e.json: world.files[2]: duplicate of world.files[0] (w2.json)")
        << again;
  }
  nlohmann::json f = generated();
  f["world"] = {{"files", {"w2.json", dir + "/w2.json"}}};  // absolute and relative: one file
  EXPECT_EQ(parseError(f, dir), "e.json: world.files[1]: duplicate of world.files[0] (w2.json)");
  f["world"] = {{"files", {"w2.json", "w3.json"}}};
  EXPECT_EQ(parseError(f, dir), "");
  std::filesystem::remove_all(dir);
}

// The sweep forms: a grid value listed twice is refused (test_sweep.cpp), 1 and 1.0 too; a
// sampled "values" list likewise (its points are kept once, but a repeat weights the draw).
TEST(ParseChecks, ASweepValueListedTwiceIsRefused) {
  nlohmann::json d = generated();
  d["sweep"] = {{"sim.max_steps", {50, 50.0}}};
  EXPECT_EQ(parseError(d), "e.json: sweep.sim.max_steps[1]: duplicate value 50.0");
  d["sweep"] = {{"sample", "random"},
                {"count", 4},
                {"params", {{"sim.max_steps", {{"values", {40, 50, 40}}}}}}};
  EXPECT_EQ(parseError(d), "e.json: sweep.params.sim.max_steps.values[2]: duplicate value 40");
}

// Kills: the LiDAR's rules across fields failing at the preflight as "min_range_m: must be <
// max_range_m" (no file, no planner, no values).
TEST(ParseChecks, LidarRulesAcrossFieldsNameThePlannerFieldAndBothValues) {
  nlohmann::json d = generated();
  d["planners"] = {{{"type", "esdf"}},
                   {{"name", "l1"}, {"type", "lidar"}},
                   {{"name", "l2"}, {"type", "lidar"}, {"min_range_m", 10}, {"max_range_m", 1}}};
  EXPECT_EQ(parseError(d), "e.json: planners[2].min_range_m: 10 m must be < max_range_m 1 m");
  d["planners"][2] = {{"type", "lidar"}, {"max_range_m", 0.1}};  // min_range_m 0.2 of os1-64
  EXPECT_EQ(parseError(d), "e.json: planners[2].max_range_m: 0.1 m must be > min_range_m 0.2 m");
  d["planners"][2] = {{"type", "lidar"}, {"vertical_min_deg", 30}, {"vertical_max_deg", -30}};
  EXPECT_EQ(parseError(d),
            "e.json: planners[2].vertical_min_deg: 30 deg must be <= vertical_max_deg -30 deg");
  d["planners"][2] = {{"type", "lidar"}, {"min_range_m", 0.5}, {"max_range_m", 1}};
  EXPECT_EQ(parseError(d), "");
  // A sweep that makes one point inconsistent names the swept key.
  d["planners"][2] = {{"name", "l2"}, {"type", "lidar"}, {"max_range_m", 20}};
  d["sweep"] = {{"l2.min_range_m", {1, 30}}};
  EXPECT_EQ(parseError(d), "e.json: sweep.l2.min_range_m: 30 m must be < max_range_m 20 m");
}

// Kills: the generator's errors in an experiment as "generator: wall_thickness_m: walls too
// thick for the bounds: 6" and "generator: cannot place 10 obstacles: ... (keepout_m too large
// for the bounds?)": no file, no path, no bound.
TEST(ParseChecks, GeneratorErrorsNameTheFileThePathAndTheBound) {
  nlohmann::json d = generated();
  d["world"]["wall_thickness_m"] = 6;
  EXPECT_EQ(parseError(d),
            "e.json: world.wall_thickness_m: 6 m walls leave no room: must be < 5.2 m (half the "
            "shortest side of the bounds, 10.4 m)");
  d = generated();
  d["world"]["keepout_m"] = 100;  // found as the world is generated (the preflight)
  const ExperimentConfig cfg = parseExperiment(d, "e.json");
  try {
    (void)materializeWorld(cfg, cfg.worlds[0]);
    ADD_FAILURE() << "generated a world keeping 100 m from start and goal";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.rfind("e.json: world.keepout_m: cannot place 10 obstacles: 0 accepted after ", 0),
              0u)
        << m;
    EXPECT_NE(m.find("each must keep 100 m from start and goal"), std::string::npos) << m;
    EXPECT_NE(m.find("(keepout_m must be < 10.2 m)"), std::string::npos) << m;
    EXPECT_NE(m.find(" (world o10-s3)"), std::string::npos) << m;
  }
}

// Kills: the voxel-size floor stated as extent / 4 (2.6 m) while ceil(10.4 / 3.4) = 4 passes:
// the stated size passes the check, the next size at 6 significant digits does not, and a run's
// refusal states it.
TEST(ParseChecks, TheVoxelSizeFloorStatesTheLargestSizeTheCheckAccepts) {
  const World w = arena(false);  // 10 m
  EXPECT_DOUBLE_EQ(largestVoxelSize(w, kMinVoxelsAcross), 3.33333);
  World big = w;
  big.bounds.max = Eigen::Vector3d(10.4, 10.4, 10.4);
  const double x = largestVoxelSize(big, kMinVoxelsAcross);
  EXPECT_DOUBLE_EQ(x, 3.46666);
  EXPECT_EQ(voxelsAcrossArena(big, x), kMinVoxelsAcross);
  EXPECT_EQ(voxelsAcrossArena(big, 3.46667), kMinVoxelsAcross - 1);
  EXPECT_EQ(voxelsAcrossArena(big, 3.4), kMinVoxelsAcross);  // once said to be refused

  const std::string dir = tempDir("parse_voxel_floor");
  nlohmann::json d = generated();  // the reference generator's 10.4 m arena
  RunOptions o;
  o.out_dir = dir;
  o.check_only = true;
  d["map"]["voxel_size"] = 3.46666;
  EXPECT_NO_THROW(runExperiment(parseExperiment(d, "e.json"), o));
  d["map"]["voxel_size"] = 3.46667;
  try {
    runExperiment(parseExperiment(d, "e.json"), o);
    ADD_FAILURE() << "3.46667 m voxels accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("leaves 3 voxels across the arena of world o10-s3 (10.4 m "
                                         "on its shortest axis); at least 4 are needed, a voxel "
                                         "size <= 3.46666 m"),
              std::string::npos)
        << e.what();
  }
  std::filesystem::remove_all(dir);
}

// Kills: --resume (and merge, which reads lines the same way) taking any outcome string: an
// edited "outcome": "banana" landed in the summary's outcome counts. An invalid line is an
// unreadable line: reported, dropped and its trial redone (docs/formats.md, trials.jsonl).
TEST(ParseChecks, ResumeTreatsAnInvalidTrialLineAsUnreadableAndRedoesIt) {
  static const PlannerRegistry registry = registryWithToy();
  const nlohmann::json doc = nlohmann::json::parse(R"({
    "world": {"generator": "reference", "obstacles": [5], "seeds": {"first": 0, "count": 5}},
    "map": {"voxel_size": 0.4},
    "planners": [{"type": "toy"}]})");
  const ExperimentConfig cfg = parseExperiment(doc, "exp.json", ".", &registry);
  const std::string dir = tempDir("parse_invalid_lines");
  RunOptions o;
  o.out_dir = dir;
  o.progress = false;
  o.threads = 1;
  runExperiment(cfg, o);
  const std::string path = dir + "/trials.jsonl";
  std::vector<nlohmann::json> t = readTrialFile(path).records;
  ASSERT_EQ(t.size(), 5u);
  const std::vector<nlohmann::json> original = t;
  t[0]["outcome"] = "banana";
  t[1]["success"] = t[1]["outcome"] != "success";  // contradicts its outcome
  t[2]["stuck"] = "yes";
  t[3]["stats"] = {{"batch_time_s", "1"}, {"batch_trials", 1}};
  {
    std::ofstream out(path);
    for (const auto& r : t) out << r.dump() << "\n";
  }
  const TrialFile edited = readTrialFile(path);
  EXPECT_EQ(edited.bad_lines, (std::vector<size_t>{1, 2, 3, 4}));
  EXPECT_EQ(edited.records.size(), 1u);
  o.resume = true;
  o.progress = true;
  ::testing::internal::CaptureStderr();
  const nlohmann::json s = runExperiment(cfg, o);
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_NE(
      err.find("4 unreadable lines in " + path + " (lines 1, 2, 3, 4): dropped, their trials"),
      std::string::npos)
      << err;
  EXPECT_TRUE(s["complete"].get<bool>());
  EXPECT_EQ(s.dump().find("banana"), std::string::npos) << s.dump();
  const TrialFile after = readTrialFile(path);
  EXPECT_TRUE(after.bad_lines.empty());
  EXPECT_EQ(deterministicView(after.records), deterministicView(original));  // redone, same
  std::filesystem::remove_all(dir);
}

// Kills: a world whose goal is its start (or within the goal tolerance of it) accepted: each trial
// a success of 0 m, counted in the success rate.
TEST(ParseChecks, AGoalWithinTheGoalToleranceOfTheStartIsRefused) {
  const std::string dir = tempDir("parse_start_goal");
  std::filesystem::create_directories(dir);
  World w = arena(false);
  w.goal_m = w.start_m;
  saveWorld(dir + "/same.json", w);
  w.goal_m = w.start_m + Eigen::Vector3d(0.03, 0, 0);  // within the default 0.05 m
  saveWorld(dir + "/near.json", w);
  w.goal_m = w.start_m + Eigen::Vector3d(0.5, 0, 0);
  saveWorld(dir + "/apart.json", w);
  nlohmann::json d = generated();
  auto firstWorldError = [&](const nlohmann::json& doc) -> std::string {
    const ExperimentConfig cfg = parseExperiment(doc, "e.json", dir);
    try {
      (void)materializeWorld(cfg, cfg.worlds[0]);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  };
  d["world"] = {{"files", {"same.json"}}};
  EXPECT_EQ(firstWorldError(d), "e.json: sim.goal_tolerance_m: " + dir +
                                    "/same.json: goal: (1, 1, 1) m is within 0.05 m of the start "
                                    "(1, 1, 1) m (0 m apart): the trial would succeed without "
                                    "moving");
  d["world"] = {{"files", {"near.json"}}};
  EXPECT_NE(firstWorldError(d).find("/near.json: goal: (1.03, 1, 1) m is within"),
            std::string::npos);
  d["world"] = {{"files", {"apart.json"}}};
  EXPECT_EQ(firstWorldError(d), "");
  d["sim"]["goal_tolerance_m"] = 0.6;  // now the goal counts as reached at the start
  EXPECT_NE(firstWorldError(d).find("e.json: sim.goal_tolerance_m: "), std::string::npos);
  EXPECT_NE(firstWorldError(d).find("within 0.6 m"), std::string::npos);
  d.erase("sim");
  d["sweep"] = {{"sim.goal_tolerance_m", {0.6}}};
  EXPECT_NE(firstWorldError(d).find("e.json: sweep.sim.goal_tolerance_m: "), std::string::npos);
  EXPECT_NE(firstWorldError(d).find("within 0.6 m"), std::string::npos);
  std::filesystem::remove_all(dir);
}

// Kills: messages off the contract (docs/architecture.md "Errors"): no "got" or did-you-mean, %f
// numbers, no bound, an empty object called "not an object", a swept value named as the block's.
TEST(ParseChecks, MessagesGiveTheValueTheBoundAndTheSweptName) {
  nlohmann::json d = generated();
  d["checker"] = "fcl2";
  EXPECT_EQ(parseError(d),
            "e.json: checker: unknown checker 'fcl2' (did you mean 'fcl'? expected "
            "auto|analytic|fcl)");
  d = generated();
  d["world"]["generator"] = "csgg";
  EXPECT_EQ(parseError(d),
            "e.json: world.generator: unknown generator 'csgg' (did you mean 'csg'? expected "
            "reference|csg)");
  d = generated();
  d["world"]["obstacles"] = {10, 100001};
  EXPECT_EQ(parseError(d), "e.json: world.obstacles[1]: must be in [0, 100000], got 100001");
  d = generated();
  d["sim"] = {
      {"vehicle", "multirotor"}, {"vehicle_thrust_min_mps2", 30}, {"vehicle_thrust_max_mps2", 20}};
  EXPECT_EQ(parseError(d),
            "e.json: sim.vehicle_thrust_max_mps2: 20 m/s^2 must exceed vehicle_thrust_min_mps2 30 "
            "m/s^2");
  d["sim"] = {{"vehicle", "multirotor"}, {"vehicle_thrust_min_mps2", 10}};
  EXPECT_EQ(parseError(d),
            "e.json: sim.gravity_mps2: must lie within [vehicle_thrust_min_mps2, "
            "vehicle_thrust_max_mps2] = [10, 20] m/s^2 (else the vehicle cannot hover), got 9.81 "
            "m/s^2");
  d = generated();
  d["sweep"] = nlohmann::json::object();
  EXPECT_EQ(parseError(d),
            "e.json: sweep: is empty: name at least one key (\"sim.dt_s\": [0.01, 0.02]) or a "
            "\"sample\"");
  d = generated();
  d["name"] = "";
  EXPECT_EQ(parseError(d),
            "e.json: name: must not be empty (it labels progress lines and summaries; leave "
            "\"name\" out for \"experiment\")");
  // A swept robot radius that puts the start within it names the swept key.
  d = generated();
  d["sweep"] = {{"sim.robot_radius_m", {0.1, 5}}};
  const ExperimentConfig cfg = parseExperiment(d, "e.json");
  ASSERT_EQ(cfg.worlds.size(), 2u);
  (void)materializeWorld(cfg, cfg.worlds[0]);
  try {
    (void)materializeWorld(cfg, cfg.worlds[1]);
    ADD_FAILURE() << "a 5 m robot fits at the start";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "e.json: sweep.sim.robot_radius_m: world o10-s3: start: (1, 1, 1) m is within 5 m of "
              "an obstacle (clearance 0.8 m)");
  }
}

// World files: "an intersection", %g for a coordinate beyond the bound.
TEST(ParseChecks, WorldFileMessagesReadRight) {
  const auto error = [](const std::string& text) -> std::string {
    try {
      (void)worldFromJson(nlohmann::json::parse(text), "w.json");
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  };
  const std::string head =
      R"({"bounds": {"min": [0, 0, 0], "max": [4, 4, 4]}, "start": [1, 1, 1], "goal": [3, 3, 3], )";
  EXPECT_EQ(error(head + R"("geometry": {"type": "intersection", "children": []}})"),
            "w.json: geometry.children: an intersection needs at least one child");
  EXPECT_EQ(error(head + R"("geometry": {"type": "difference", "children": []}})"),
            "w.json: geometry.children: a difference needs at least one child");
  EXPECT_EQ(
      error(head + R"("geometry": {"type": "box", "center": [2, 2, 2], "size": [1, 1, 1e7]}})"),
      "w.json: geometry.size[2]: must be within [-1e6, 1e6], got 1e+07");
}

// Settings that cannot act are one warning line each (docs/formats.md "Warnings"); a run that
// sets none prints none.
TEST(ParseChecks, SettingsWithoutEffectAreWarnings) {
  EXPECT_TRUE(parseExperiment(generated(), "e.json").warnings.empty());
  nlohmann::json d = generated();
  d["world"]["p_csg"] = 0.5;
  d["sim"] = {{"max_steps", 100}, {"stuck_window_steps", 5000}, {"vehicle_tau_s", 0.2}};
  const std::vector<std::string> w = parseExperiment(d, "e.json").warnings;
  ASSERT_EQ(w.size(), 3u);
  EXPECT_EQ(w[0],
            "e.json: world.p_csg: has no effect with the reference generator (only \"generator\": "
            "\"csg\" draws CSG nodes)");
  EXPECT_EQ(w[1],
            "e.json: sim.vehicle_tau_s: has no effect with sim.vehicle point-mass (the default; "
            "only multirotor reads it)");
  EXPECT_EQ(w[2],
            "e.json: sim.stuck_window_steps: 5000 is more than sim.max_steps 100: no trial can end "
            "stuck or be labelled stuck");
  d["world"]["generator"] = "csg";
  d["sim"] = {{"vehicle", "multirotor"}, {"vehicle_tau_s", 0.2}};
  EXPECT_TRUE(parseExperiment(d, "e.json").warnings.empty());
  // A sweep over the key that makes the base value act at some of its points: no warning (once
  // both warned although half the points fly the multirotor with 1000 steps).
  d = generated();
  d["sim"] = {{"max_steps", 300}, {"stuck_window_steps", 500}, {"vehicle_tau_s", 0.2}};
  d["sweep"] = {{"sim.vehicle", {"point-mass", "multirotor"}}, {"sim.max_steps", {300, 1000}}};
  EXPECT_TRUE(parseExperiment(d, "e.json").warnings.empty());

  // Printed by the run (also --check) after its checks; --batch-trials on the CPU, where no
  // built-in planner batches, too.
  const std::string dir = tempDir("parse_warnings");
  d = generated();
  d["world"]["p_csg"] = 0.5;
  RunOptions o;
  o.out_dir = dir;
  o.check_only = true;
  o.device = "cpu";
  o.batch_trials = 5;
  ::testing::internal::CaptureStderr();
  runExperiment(parseExperiment(d, "e.json"), o);
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(err,
            "rmpbench: warning: e.json: world.p_csg: has no effect with the reference generator "
            "(only \"generator\": \"csg\" draws CSG nodes)\n"
            "rmpbench: warning: --batch-trials 5 has no effect: every trial runs on the CPU, where "
            "no planner of this experiment batches\n");
  std::filesystem::remove_all(dir);
}
