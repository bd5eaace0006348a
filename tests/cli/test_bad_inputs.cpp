// The error contract of the rmpbench binary (docs/architecture.md, "Errors"), table-driven: for
// each bad input (files, JSON, command-line values, impossible grids, unknown planners, parameters
// and keys, a start inside an obstacle, no GPU, unwritable outputs, a full disk) the exit code,
// stderr being exactly one line "rmpbench: error: ..." that names the field or file, nothing on
// stdout, and no file left behind in the folder the command was given.
#include <gtest/gtest.h>
#include <sys/mount.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <tuple>

#include "../run_child.h"
#include "rmpbench/worlds/world_io.h"

namespace fs = std::filesystem;
using namespace rmpbench;

namespace {

using rmpbench::test::Result;
using rmpbench::test::slurp;

/// Runs `rmpbench args...`; stdout and stderr go to files in `io_dir`.
Result runRmpbench(const std::vector<std::string>& args, const std::string& io_dir) {
  return rmpbench::test::runChild(RMPBENCH_BIN, args, io_dir);
}

/// Every path under `dir` (relative), with its size, to see what a failed command left behind.
std::set<std::string> listing(const std::string& dir) {
  std::set<std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    const std::string rel = fs::relative(e.path(), dir).string();
    out.insert(e.is_regular_file() ? rel + " (" + std::to_string(e.file_size()) + " B)" : rel);
  }
  return out;
}

void writeText(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

World smallWorld() {
  World w;
  w.bounds = {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(4, 4, 4)};
  w.start_m = {1, 1, 1};
  w.goal_m = {3, 3, 3};
  w.geometry = CsgNode::combine(CsgOp::Union, {CsgNode::sphere({2, 2, 2}, 0.5)});
  return w;
}

/// Writes DIR/inside.json: smallWorld() with its "start" or "goal" inside the sphere.
void saveInsideWorld(const std::string& dir, const std::string& which) {
  World w = smallWorld();
  (which == "start" ? w.start_m : w.goal_m) = Eigen::Vector3d(2, 2, which == "start" ? 2 : 2.2);
  saveWorld(dir + "/inside.json", w);
}

/// A quick valid experiment on generated worlds.
nlohmann::json experiment() {
  return {{"name", "bad-inputs"},
          {"world",
           {{"generator", "reference"}, {"obstacles", 5}, {"seeds", {{"first", 0}, {"count", 1}}}}},
          {"map", {{"voxel_size", 0.5}}},
          {"sim", {{"max_steps", 50}}},
          {"planners", {{{"type", "esdf"}}}}};
}

/// A world document whose geometry is `depth` unions nested in each other (text, built
/// iteratively: nlohmann::json's own recursion is not what is tested).
std::string nestedUnions(int depth) {
  std::string s =
      R"({"bounds": {"min": [0, 0, 0], "max": [4, 4, 4]}, "start": [1, 1, 1], "goal": [3, 3, 3],
 "geometry": )";
  for (int i = 0; i < depth; ++i) s += R"({"type": "union", "children": [)";
  s += R"({"type": "sphere", "center": [2, 2, 2], "radius": 0.5})";
  for (int i = 0; i < depth; ++i) s += "]}";
  return s + "}";
}

/// One bad input. `setup` writes what the case needs into `dir` and returns the arguments; an
/// empty `skip` from `skip_if` runs the case, otherwise it is skipped with that message.
struct Case {
  std::string name;
  std::function<std::vector<std::string>(const std::string& dir)> setup;
  int code;
  std::vector<std::string> mentions;  ///< each must appear in the one stderr line
  std::function<std::string(const std::string& dir)> skip_if = nullptr;
  std::string skip_on_success = {};  ///< skip, with this message, where the command succeeds
};

std::string W(const std::string& dir) {  // a valid world file in dir
  const std::string p = dir + "/w.json";
  if (!fs::exists(p)) saveWorld(p, smallWorld());
  return p;
}

std::string E(const std::string& dir, const nlohmann::json& doc) {  // an experiment file
  const std::string p = dir + "/e.json";
  writeText(p, doc.dump(2));
  return p;
}

std::string worldText(const std::string& dir, const std::string& text) {
  const std::string p = dir + "/bad.json";
  writeText(p, text);
  return p;
}

/// DIR/R: the output folder of a real `rmpbench run` of experiment() (stored paths, so `render
/// --run` draws its trial o5-s0), for the rows of outputs over a run's record files.
std::string R(const std::string& dir) {
  const std::string run = dir + "/R";
  if (fs::exists(run + "/summary.json")) return run;
  nlohmann::json doc = experiment();
  doc["output"] = {{"paths", true}};
  const std::string exp = dir + "/run.json";
  writeText(exp, doc.dump(2));
  const Result r = runRmpbench({"run", exp, "-o", run, "-q"}, dir + "/../io");
  if (r.code != 0) ADD_FAILURE() << "the run of the row's setup failed: " << r.err;
  return run;
}

const char* kWorldHead =
    R"({"bounds": {"min": [0, 0, 0], "max": [4, 4, 4]}, "start": [1, 1, 1], "goal": [3, 3, 3], )";

std::vector<Case> cases() {
  using Args = std::vector<std::string>;
  std::vector<Case> c;
  // --- the command line ---
  c.push_back({"UnknownCommand",
               [](auto&) { return Args{"frobnicate"}; },
               2,
               {"unknown command 'frobnicate'", "world, map", "--help"}});
  c.push_back({"OptionBeforeTheCommand",
               [](auto&) {
                 return Args{"--bogus", "run"};
               },
               2,
               {"unknown option '--bogus'", "world, map"}});
  c.push_back({"NoCommand",
               [](auto&) { return Args{}; },
               2,
               {"no command given (commands: world, map", "--help"}});
  c.push_back({"NegativeSeed",
               [](auto& d) {
                 return Args{"world", "-o", d + "/o.json", "-s", "-1"};
               },
               2,
               {"--seed", "[0, 18446744073709551615]", "rmpbench world --help"}});
  c.push_back({"SeedNotANumber",
               [](auto& d) {
                 return Args{"world", "-o", d + "/o.json", "-s", "1x"};
               },
               2,
               {"--seed", "'1x'"}});
  c.push_back({"ObstaclesOutOfRange",
               [](auto& d) {
                 return Args{"world", "-o", d + "/o.json", "-n", "-5"};
               },
               2,
               {"--obstacles", "[0, 1000000]"}});
  c.push_back({"ProbabilityAboveOne",
               [](auto& d) {
                 return Args{"world", "-o", d + "/o.json", "--p-sphere", "1.5"};
               },
               2,
               {"--p-sphere", "[0, 1]"}});
  c.push_back({"MovingSpeedBeyondTheFileBound",  // once wrote a period of 5e-299 s, exit 0
               [](auto& d) {
                 return Args{
                     "world", "-o", d + "/o.json", "--moving-fraction", "0.5", "--moving-speed-max",
                     "1e300"};
               },
               2,
               {"--moving-speed-max: 1e300 m/s is outside (0, 1000000] m/s"}});
  c.push_back({"MissingRequiredOption", [](auto&) { return Args{"world"}; }, 2, {"--output"}});
  c.push_back({"UnknownOption",
               [](auto& d) {
                 return Args{"map", W(d), "--voxel-size", "0.5", "--bogus"};
               },
               2,
               {"--bogus", "rmpbench map --help"}});
  c.push_back({"NegativeThreads",
               [](auto& d) {
                 return Args{"run", E(d, experiment()), "-o", d + "/out", "-q", "--threads", "-1"};
               },
               2,
               {"--threads", "[0, 4096]"}});
  c.push_back({"NegativeLimitTrials",  // once taken as "no limit": exit 0 after every trial
               [](auto& d) {
                 return Args{"run", E(d, experiment()), "-o", d + "/out",
                             "-q",  "--limit-trials",   "-5"};
               },
               2,
               {"--limit-trials: -5 is outside [1, 2147483647]"}});
  c.push_back({"LimitTrialsNotANumber",  // once CLI11's raw "Could not convert: ..."
               [](auto& d) {
                 return Args{"run", E(d, experiment()), "-o", d + "/out",
                             "-q",  "--limit-trials",   "abc"};
               },
               2,
               {"--limit-trials", "expected an integer", "'abc'"}});
  c.push_back({"EmptyOutputDirectory",  // once ": cannot create directory ..." (no option named)
               [](auto& d) {
                 return Args{"run", E(d, experiment()), "-o", "", "-q"};
               },
               2,
               {"--out: must not be empty"}});
  c.push_back({"EmptyRenderOutput",
               [](auto& d) {
                 saveWorld(d + "/w.json", smallWorld());
                 return Args{"render", d + "/w.json", "-o", ""};
               },
               2,
               {"--output: must not be empty"}});
  // An output file that is an existing directory: once "d: rename failed: Is a directory" after
  // the work (a whole benchmark, trial or render), naming no option. One row per option.
  const std::vector<std::pair<std::string, Args>> file_outputs = {
      {"WorldOutput", {"world", "-o", "@"}},
      {"MapEsdfNpy", {"map", "#", "--voxel-size", "0.5", "--esdf-npy", "@"}},
      {"MapTsdfNpy", {"map", "#", "--voxel-size", "0.5", "--tsdf-npy", "@"}},
      {"MapOccupancyNpy", {"map", "#", "--voxel-size", "0.5", "--occupancy-npy", "@"}},
      {"BenchJson", {"bench", "--quick", "--no-maps", "--device", "cpu", "--json", "@"}},
      {"ExportOut", {"export", "#", "--csv", "-o", "@"}},
      {"RenderOutput", {"render", "#", "-o", "@"}},
      {"LidarTrajectoryOut", {"lidar", "--scenario", "garage", "--trajectory-out", "@"}},
      {"LidarWorldOut", {"lidar", "--scenario", "garage", "--world-out", "@"}},
      {"LidarRender", {"lidar", "--scenario", "garage", "--render", "@"}},
      {"LidarBenchJson", {"lidar", "--bench", "--quick", "--bench-json", "@"}}};
  for (const auto& [what, args] : file_outputs) {
    const std::string option = args[args.size() - 2];
    const std::string named =
        option == "-o" ? (args[0] == "export" ? "--out" : "--output") : option;
    c.push_back({what + "IsADirectory",
                 [args = args](auto& d) {
                   fs::create_directories(d + "/adir");
                   Args a = args;
                   for (auto& x : a) x = x == "@" ? d + "/adir" : x == "#" ? W(d) : x;
                   return a;
                 },
                 2,
                 {named + ": ", "adir is a directory, expected a file path"}});
    // In a folder that does not exist: once the whole work, then "cannot write: No such file or
    // directory" (13 lines with Google Benchmark's context), naming no option.
    c.push_back({what + "InAMissingFolder",
                 [args = args](auto& d) {
                   Args a = args;
                   for (auto& x : a) x = x == "@" ? d + "/nosuch/out.x" : x == "#" ? W(d) : x;
                   return a;
                 },
                 2,
                 {named + ": ", "/nosuch is not a directory (the folder of ", "/nosuch/out.x)"}});
  }
  // Two outputs of one command naming one file: once the last written won, exit 0.
  c.push_back({"MapSameOutputTwice",
               [](auto& d) {
                 return Args{"map",        W(d),         "--voxel-size", "0.5",
                             "--esdf-npy", d + "/e.npy", "--tsdf-npy",   d + "/./e.npy"};
               },
               2,
               {"--esdf-npy ", "/e.npy and --tsdf-npy ", "/./e.npy are the same file",
                "(see 'rmpbench map --help')"}});
  c.push_back({"MapSameOutputThroughALinkedFolder",
               [](auto& d) {
                 fs::create_directories(d + "/real");
                 fs::create_directory_symlink(d + "/real", d + "/link");
                 return Args{"map",
                             W(d),
                             "--voxel-size",
                             "0.5",
                             "--occupancy-npy",
                             d + "/real/o.npy",
                             "--esdf-npy",
                             d + "/link/o.npy"};
               },
               2,
               {"--esdf-npy ", "link/o.npy and --occupancy-npy ", "real/o.npy are the same file"}});
  // An output naming the input world: once written over it, exit 0.
  c.push_back({"MapOutputOverTheWorld",
               [](auto& d) {
                 return Args{"map", W(d), "--voxel-size", "0.5", "--esdf-npy", d + "/./w.json"};
               },
               2,
               {"--esdf-npy ", "/./w.json is the input world ",
                "/w.json (write the output "
                "elsewhere)"}});
  c.push_back({"LidarWorldOutOverTheWorld",
               [](auto& d) {
                 return Args{"lidar", "--world", W(d), "--world-out", W(d)};
               },
               2,
               {"--world-out ", "w.json is the input --world "}});
  c.push_back({"LidarRenderFactsOverTheWorld",  // s.png's facts go to s.json, the world
               [](auto& d) {
                 saveWorld(d + "/s.json", smallWorld());
                 return Args{"lidar",      "--world",    d + "/s.json", "--render",
                             d + "/s.png", "--max-time", "0.01"};
               },
               2,
               {"--render: ", "s.json (the facts beside the PNG) is the input --world "}});
  // An output over a record file of the run folder the command reads (trials.jsonl,
  // trials.jsonl.gz, summary.json, experiment.json): `export RUN --csv -o RUN/trials.jsonl` once
  // replaced the run's trials with the CSV table and exited 0, `render --run OUT -o
  // OUT/summary.json` its summary with a PNG. Other files in the folder stay allowed.
  c.push_back(
      {"ExportOverTheRunsTrials",
       [](auto& d) {
         return Args{"export", R(d), "--csv", "-o", R(d) + "/trials.jsonl"};
       },
       2,
       {"--out ", "R/trials.jsonl would replace ",
        "R/trials.jsonl, a record file of the input run ", "/R (write the output elsewhere)"}});
  c.push_back({"ExportOverTheRunsSummaryThroughDotDot",
               [](auto& d) {
                 return Args{"export", R(d), "--csv", "-o", R(d) + "/../R/summary.json"};
               },
               2,
               {"--out ", "R/../R/summary.json would replace ", "R/summary.json, a record file"}});
  c.push_back({"ExportOmplOverTheRunsExperiment",
               [](auto& d) {
                 return Args{"export", R(d), "--ompl", "-o", R(d) + "/experiment.json"};
               },
               2,
               {"--out ", "R/experiment.json would replace ", "a record file of the input run"}});
  c.push_back({"ExportOverTheRunsGzName",  // compare and export would read it for the trials
               [](auto& d) {
                 return Args{"export", R(d), "--csv", "-o", R(d) + "/trials.jsonl.gz"};
               },
               2,
               {"--out ", "R/trials.jsonl.gz would replace ", "a record file of the input run"}});
  c.push_back({"RenderOverTheRunsSummary",
               [](auto& d) {
                 return Args{
                     "render", "--run", R(d), "--trial", "o5-s0", "-o", R(d) + "/summary.json",
                     "--size", "64",    "64"};
               },
               2,
               {"--output ", "R/summary.json would replace ",
                "a record file of the input run --run ", "/R (write the output elsewhere)"}});
  c.push_back({"RenderOverTheWorld",  // once a PNG in place of the world, exit 0
               [](auto& d) { return Args{"render", W(d), "-o", W(d), "--size", "64", "64"}; },
               2,
               {"--output ", "w.json is the input world ", "(write the output elsewhere)"}});
  c.push_back({"MergeIntoAnInputRun",  // once "R: is the output directory too", no option named
               [](auto& d) {
                 return Args{"merge", R(d), "-o", R(d) + "/.", "-q"};
               },
               2,
               {"--out ", "/R/. is the input run ", "/R (merge into a new directory)"}});
  c.push_back({"RunExperimentUnderARecordNameOfOut",  // once written over by the resolved one
               [](auto& d) {
                 fs::create_directories(d + "/R");
                 writeText(d + "/R/experiment.json", experiment().dump(2));
                 return Args{"run", d + "/R/experiment.json", "-o", d + "/R", "-q"};
               },
               2,
               {"--out ", "/R would write ", "/R/experiment.json over the experiment ",
                "(keep the experiment elsewhere)"}});
  c.push_back({"OutputFileInsideAFile",  // once "Not a directory" after the work
               [](auto& d) {
                 return Args{"world", "-o", W(d) + "/x.json"};
               },
               2,
               {"--output: ", "w.json is not a directory (the folder of ", "w.json/x.json)"}});
  c.push_back({"LidarRenderFactsIsADirectory",  // found only after the trial and the render
               [](auto& d) {
                 fs::create_directories(d + "/scan.json");
                 return Args{"lidar", "--scenario", "garage", "--render", d + "/scan.png"};
               },
               2,
               {"--render: ", "scan.json (the facts beside the PNG) is a directory"}});
  c.push_back({"OutputFileEndsInSlash",
               [](auto& d) {
                 return Args{"world", "-o", d + "/nosuch/"};
               },
               2,
               {"--output: ", "nosuch/ ends in '/', expected a file path"}});
  c.push_back({"EmptyCompareGate",  // once gated nothing: exit 0 whatever the runs
               [](auto& d) {
                 return Args{"compare", d + "/base", d + "/out", "--gate", ","};
               },
               2,
               {"--gate", "at least one metric", "','"}});
  c.push_back({"BenchFilterNotARegex",  // once Google Benchmark's own line and exit 0
               [](auto&) {
                 return Args{"bench", "--quick", "--no-maps", "--device", "cpu", "--filter", "("};
               },
               2,
               {"--filter", "'('", "not a valid regular expression"}});
  c.push_back({"BenchFilterMatchesNothing",  // likewise
               [](auto&) {
                 return Args{"bench", "--quick",  "--no-maps", "--device",
                             "cpu",   "--filter", "nosuchcase"};
               },
               2,
               {"--filter", "'nosuchcase'", "matches no case", "(see 'rmpbench bench --help')"}});
  // Errors the command finds itself (not the parser) end with the --help pointer too (once not).
  c.push_back({"RunShardZero",
               [](auto& d) {
                 return Args{"run", E(d, experiment()), "-o", d + "/out", "-q", "--shard", "0/4"};
               },
               2,
               {"--shard: ", "'0/4'", "(see 'rmpbench run --help')"}});
  c.push_back({"LidarScenarioAndWorld",
               [](auto& d) {
                 return Args{"lidar", "--scenario", "garage", "--world", W(d)};
               },
               2,
               {"--scenario: give exactly one of --scenario and --world",
                "(see 'rmpbench lidar --help')"}});
  // One run directory twice (once exit 0, every trial a "duplicate"), here as A and ./A/.
  c.push_back({"MergeSameDirectoryTwice",
               [](auto& d) {
                 fs::create_directories(d + "/setup-io");
                 const Result r = runRmpbench({"run", E(d, experiment()), "-o", d + "/A", "-q"},
                                              d + "/setup-io");
                 EXPECT_EQ(r.code, 0) << r.err;
                 return Args{"merge", d + "/A", d + "/./A/", "-o", d + "/merged"};
               },
               2,
               {"/./A/: the same directory as the input ", "/A (give each run directory once)"}});
  c.push_back({"ReproducePythonMissing",  // once found only after every run of the protocol
               [](auto& d) {
                 return Args{"reproduce", "-o", d + "/rep", "--quick", "--python", d + "/nosuch"};
               },
               2,
               {"--python", "nosuch", "not an executable file"}});
  c.push_back(
      {"ReproduceProtocolInsideItsOutput",  // reproduce.json was written over it
       [](auto& d) {
         fs::create_directories(d + "/rep");
         writeText(d + "/rep/reproduce.json", R"({"experiments": []})");
         return Args{"reproduce", "-o", d + "/rep/", "--protocol", d + "/rep/./reproduce.json"};
       },
       2,
       {"--protocol ", "/rep/./reproduce.json is inside -o ",
        "which reproduce writes (keep the protocol elsewhere)"}});
  c.push_back({"LidarStepsBeyondInt",  // 1e10 steps once overflowed: "timeout after 0 steps"
               [](auto&) {
                 return Args{"lidar", "--scenario", "garage", "--dt", "1e-5", "--max-time", "1e5"};
               },
               2,
               {"--max-time", "more than 1e7 steps"}});
  // Numeric ranges, one wording (cli_checks.h): CLI::Range once printed "Value 1e-9 not in range
  // 0.000010 to 10.000000", NonNegativeNumber the largest double in 310 digits, and render's
  // --samples and --sphere-level were found only after the planning, without the option's name.
  const std::vector<std::tuple<std::string, Args, std::string>> ranges = {
      {"LidarDtOutOfRange",
       {"lidar", "--scenario", "garage", "--dt", "1e-9"},
       "--dt: 1e-9 s is outside [1e-05, 10] s"},
      {"LidarDtJustAboveTheBound",  // once "10 s is outside [1e-05, 10] s" (%.10g of the value)
       {"lidar", "--scenario", "garage", "--dt", "10.000000000000002"},
       "--dt: 10.000000000000002 s is outside [1e-05, 10] s"},
      {"LidarDtNotANumber",
       {"lidar", "--scenario", "garage", "--dt", "abc"},
       "--dt: expected a finite number in [1e-05, 10] s, got 'abc'"},
      {"LidarMaxTimeOutOfRange",
       {"lidar", "--scenario", "garage", "--max-time", "1e9"},
       "--max-time: 1e9 s is outside [0.001, 100000] s"},
      {"LidarRobotRadiusNegative",
       {"lidar", "--scenario", "garage", "--robot-radius", "-1"},
       "--robot-radius: -1 m is outside [0, 10] m"},
      {"LidarStuckTimeZero",
       {"lidar", "--scenario", "garage", "--stuck-time", "0"},
       "--stuck-time: 0 s is outside [0.01, 100000] s"},
      {"LidarAtNegative",
       {"lidar", "--scenario", "garage", "--at", "-1"},
       "--at: -1 s is outside [0, 10000000] s"},
      {"LidarCropZero",
       {"lidar", "--scenario", "garage", "--render", "@/s.png", "--crop", "0"},
       "--crop: 0 m is not > 0"},
      {"LidarNegativeSeed",
       {"lidar", "--scenario", "garage", "--seed", "-1"},
       "--seed: expected an integer in [0, 18446744073709551615], got '-1'"},
      {"MovingFractionAboveOne",
       {"world", "-o", "@/o.json", "--moving-fraction", "2"},
       "--moving-fraction: 2 is outside [0, 1]"},
      {"BenchObstaclesNotAnInteger",
       {"bench", "--obstacles", "1.5"},
       "--obstacles: expected an integer in [0, 1000], got '1.5'"},
      {"ReproduceNegativeThreads",
       {"reproduce", "-o", "@/rep", "--threads", "-1"},
       "--threads: -1 is outside [0, 4096]"},
      {"ReproduceZeroSeeds",
       {"reproduce", "-o", "@/rep", "--seeds", "0"},
       "--seeds: 0 is outside [1, 1000000]"},
      {"RenderZeroSamples",
       {"render", "#", "-o", "@/r.png", "--samples", "0"},
       "--samples: 0 is outside [1, 16]"},
      {"RenderSphereLevelOutOfRange",
       {"render", "#", "-o", "@/r.png", "--sphere-level", "99"},
       "--sphere-level: 99 is outside [0, 7]"},
      {"RenderFovOutOfRange",
       {"render", "#", "-o", "@/r.png", "--fov", "500"},
       "--fov: 500 deg is outside (1, 170) deg"},
      {"RenderSizeBeyondTheLimit",
       {"render", "#", "-o", "@/r.png", "--size", "640", "9000"},
       "--size: height 9000 is outside [64, 8192]"},
      {"CompareAlphaAboveOne",
       {"compare", "@/base", "@/out", "--alpha", "5"},
       "--alpha: 5 is outside (0, 1)"},
      // Numbers at all: CLI11 alone said "Could not convert: --camera = a,0,5".
      {"RenderCameraNotANumber",
       {"render", "#", "-o", "@/r.png", "--camera", "a", "0", "5"},
       "--camera: expected a finite number, got 'a'"},
      {"RenderCameraBehindTheTarget",
       {"render", "#", "-o", "@/r.png", "--camera", "0", "30", "-5"},
       "--camera: distance -5 m is outside (0, 10000000] m"},
      {"RenderCameraElevationAtThePole",
       {"render", "#", "-o", "@/r.png", "--camera", "0", "90", "5"},
       // checked by the command, not the parser: the --help pointer all the same
       "--camera: elevation 90 deg is outside (-90, 90) deg (see 'rmpbench render --help')"},
      // Beyond the bound (world coordinates within 1e6 m, the distance 1e7 m): once a blank PNG
      // and exit 0 (--camera 30 20 1e308; --target 1e300 0 0).
      {"RenderCameraBeyondTheBound",
       {"render", "#", "-o", "@/r.png", "--camera", "30", "20", "1e308"},
       "--camera: distance 1e308 m is outside (0, 10000000] m (see 'rmpbench render --help')"},
      {"RenderTargetBeyondTheBound",
       {"render", "#", "-o", "@/r.png", "--target", "1e300", "0", "0"},
       "--target: 1e300 m is outside [-1000000, 1000000] m"},
      // Within the bound, the arena (radius 3.46 m) less than a pixel: found once the world is
      // read, before any planning.
      {"RenderCameraArenaBelowAPixel",
       {"render", "#", "-o", "@/r.png", "--camera", "30", "20", "1e5"},
       "--camera: the arena (radius 3.46 m) seen from 1e+05 m is less than a pixel of the 1024 px "
       "image at --fov 40 deg (the eye must be within 9.75e+03 m of its centre)"},
      {"RenderTargetArenaBelowAPixel",  // the default camera distance, looking far away
       {"render", "#", "-o", "@/r.png", "--target", "1e6", "1e6", "1e6", "--size", "512", "512"},
       "--target: the arena (radius 3.46 m) seen from 1.73e+06 m is less than a pixel of the "
       "512 px image at --fov 40 deg (the eye must be within 4.87e+03 m of its centre)"},
      {"LidarViewElevationAtThePole",  // once checked by the action, in words of its own
       {"lidar", "--scenario", "garage", "--render", "@/s.png", "--view", "0", "90"},
       "--view: elevation 90 deg is outside (-90, 90) deg (see 'rmpbench lidar --help')"},
      // Named by the options, not the generator's fields (once "generator: moving_speed_max_mps:
      // must be >= moving_speed_min_mps").
      {"WorldMovingSpeedMinAboveMax",
       {"world", "-o", "@/o.json", "--moving-speed-min", "2", "--moving-speed-max", "1"},
       "--moving-speed-max: 1 m/s is below --moving-speed-min 2 m/s (see 'rmpbench world --help')"},
      {"WorldKeepoutTooLarge",  // the generator's own check, the option named (once keepout_m)
       {"world", "-o", "@/o.json", "--keepout", "1e6", "-n", "5"},
       "--keepout: cannot place 5 obstacles: 0 accepted after 15000 attempts; each must keep 1e+06 "
       "m from start and goal, and no point of the bounds is more than 10.2 m from both (--keepout "
       "must be < 10.2 m) (see 'rmpbench world --help')"},
      {"WorldMovingSpeedMinAboveTheDefaultMax",
       {"world", "-o", "@/o.json", "--moving-speed-min", "2"},
       "--moving-speed-min: 2 m/s is above --moving-speed-max 1 m/s (its default)"},
      // The parameter schema's words, the option named first (once "eta_rep: must be ...").
      {"PolicySetOutOfRange",
       {"policy", "#", "--position", "1", "1", "1", "--set", "eta_rep=-1"},
       "--set eta_rep: must be in [0, 1e+06], got -1 (see 'rmpbench policy --help')"},
      {"PolicySetWithoutValue",
       {"policy", "#", "--position", "1", "1", "1", "--set", "eta_rep"},
       "--set 'eta_rep': expected name=value"},
      {"PolicyUnknownPreset",
       {"policy", "#", "--position", "1", "1", "1", "--preset", "nosuch"},
       "--preset: unknown value 'nosuch' (expected paper|"},
      {"LidarSetOutOfRange",
       {"lidar", "--scenario", "garage", "--set", "eta_rep=-1"},
       "--set eta_rep: must be in [0, 1e+06], got -1"},
      {"LidarUnknownSensor",
       {"lidar", "--scenario", "garage", "--sensor", "nosuch"},
       "--sensor: unknown value 'nosuch' (expected os1-64|"},
      {"RenderPlannerParameterOutOfRange",
       {"render", "#", "-o", "@/r.png", "--planner", "esdf:eta_rep=-1"},
       "--planner esdf: eta_rep: must be in [0, 1e+06], got -1"},
      {"RenderUnknownPlannerType",
       {"render", "#", "-o", "@/r.png", "--planner", "nosuch"},
       "--planner nosuch: unknown planner type 'nosuch' (known: "},
      {"RenderSimOutOfRange",
       {"render", "#", "-o", "@/r.png", "--sim", "dt_s=-1"},
       "--sim dt_s: must be in [1e-05, 10], got -1 (see 'rmpbench render --help')"},
      {"PolicyPositionNotANumber",
       {"policy", "#", "--position", "1", "1", "x"},
       "--position: expected a finite number, got 'x'"},
      {"LidarViewNotANumber",
       {"lidar", "--scenario", "garage", "--render", "@/s.png", "--view", "x", "5"},
       "--view: expected a finite number, got 'x'"},
      // Once accepted down to 1 px (a 10 x 10 render, its obstacles a pixel or two each).
      {"RenderSizeBelowTheMinimum",
       {"render", "#", "-o", "@/r.png", "--size", "10", "10"},
       "--size: width 10 is outside [64, 8192] (see 'rmpbench render --help')"},
      {"RenderHeightJustBelowTheMinimum",
       {"render", "#", "-o", "@/r.png", "--size", "640", "63"},
       "--size: height 63 is outside [64, 8192]"}};
  for (const auto& [name, args, message] : ranges)
    c.push_back({name,
                 [args = args](auto& d) {
                   Args a = args;
                   for (auto& x : a) {
                     if (x == "#") x = W(d);
                     if (x.rfind("@/", 0) == 0) x = d + x.substr(1);
                   }
                   return a;
                 },
                 2,
                 {message}});
  // lidar: --size checked per element with the figure's own bounds (once "integer in [1, 4096]"
  // advertised, then "--size: expected W H, 320..4096 by 240..4096" after the parse, and without
  // --render accepted silently); an output the mode would not write (once exit 0 without it).
  const std::vector<std::tuple<std::string, Args, std::vector<std::string>>> lidar_modes = {
      {"LidarSizeHeightBelowTheFigure",
       {"lidar", "--scenario", "garage", "--render", "@/s.png", "--size", "400", "100"},
       {"--size: height 100 is outside [240, 4096]"}},
      {"LidarSizeWidthBelowTheFigure",
       {"lidar", "--scenario", "garage", "--render", "@/s.png", "--size", "100", "800"},
       {"--size: width 100 is outside [320, 4096]"}},
      {"LidarSizeWithoutRender",
       {"lidar", "--scenario", "garage", "--size", "400", "300"},
       {"--size requires --render"}},
      {"LidarRenderAndTrajectoryOut",
       {"lidar", "--scenario", "moving-obstacle", "--render", "@/s.png", "--trajectory-out",
        "@/t.csv"},
       {"--render", "--trajectory-out", " excludes "}},
      {"LidarWorldOutAndRender",
       {"lidar", "--scenario", "garage", "--world-out", "@/ww.json", "--render", "@/s.png"},
       {"--world-out", "--render", " excludes "}},
      {"LidarWorldOutAndTrajectoryOut",
       {"lidar", "--scenario", "garage", "--world-out", "@/ww.json", "--trajectory-out", "@/t.csv"},
       {"--world-out", "--trajectory-out", " excludes "}},
      {"LidarBenchAndRender",
       {"lidar", "--bench", "--quick", "--render", "@/s.png"},
       {"--bench", "--render", " excludes "}},
      {"LidarBenchAndTrajectoryOut",
       {"lidar", "--bench", "--quick", "--trajectory-out", "@/t.csv"},
       {"--bench", "--trajectory-out", " excludes "}},
      {"LidarAtWithoutRender",
       {"lidar", "--scenario", "garage", "--at", "1"},
       {"--at requires --render"}},
      {"LidarViewWithoutRender",
       {"lidar", "--scenario", "garage", "--view", "0", "30"},
       {"--view requires --render"}},
      {"LidarCropWithoutRender",
       {"lidar", "--scenario", "garage", "--crop", "2"},
       {"--crop requires --render"}},
      {"LidarQuickWithoutBench",
       {"lidar", "--scenario", "garage", "--quick"},
       {"--quick requires --bench"}},
      {"LidarDeviceWithoutBench",
       {"lidar", "--scenario", "garage", "--device", "cpu"},
       {"--device requires --bench"}},
      {"LidarBenchJsonWithoutBench",
       {"lidar", "--scenario", "garage", "--bench-json", "@/b.json"},
       {"--bench-json requires --bench"}}};
  for (const auto& [name, args, mentions] : lidar_modes)
    c.push_back({name,
                 [args = args](auto& d) {
                   Args a = args;
                   for (auto& x : a)
                     if (x.rfind("@/", 0) == 0) x = d + x.substr(1);
                   return a;
                 },
                 2, mentions});
  c.push_back({"UnknownDevice",
               [](auto& d) {
                 return Args{"run", E(d, experiment()), "-o", d + "/out", "-q", "--device", "tpu"};
               },
               2,
               {"--device", "tpu"}});
  c.push_back({"ZeroVoxelSize",
               [](auto& d) {
                 return Args{"map", W(d), "--voxel-size", "0"};
               },
               2,
               {"--voxel-size: 0 m is not > 0"}});
  c.push_back({"PositionNeedsThreeNumbers",
               [](auto& d) {
                 return Args{"policy", W(d), "--position", "1", "2"};
               },
               2,
               {"--position"}});
  c.push_back({"PositionOutsideTheArena",
               [](auto& d) { return Args{"policy", W(d), "--position", "9", "1", "1"}; },
               2,
               {"--position", "outside the arena", "w.json"}});
  c.push_back({"PolicyVelocityBeyondFloat",  // once exit 0 with NaN ("null") forces and metrics
               [](auto& d) {
                 return Args{"policy", W(d),         "--position", "1", "1",
                             "1",      "--velocity", "1e300",      "0", "0"};
               },
               2,
               {"--velocity: 1e300 m/s is outside [-1000, 1000] m/s"}});
  c.push_back({"UnknownPolicyOverride",
               [](auto& d) {
                 return Args{"policy", W(d), "--position", "1", "1", "1", "--set", "nosuch=3"};
               },
               2,
               {"--set nosuch: unknown parameter"}});
  c.push_back({"OverrideBeyondDouble",
               [](auto& d) {
                 return Args{"policy", W(d), "--position", "1", "1", "1", "--set", "alpha=1e400"};
               },
               2,
               {"--set alpha: ", "out of range"}});
  // --- files ---
  c.push_back({"MissingWorldFile",
               [](auto& d) {
                 return Args{"map", d + "/nowhere.json", "--voxel-size", "0.5"};
               },
               2,
               {"nowhere.json", "no such file"}});
  // A world file and an experiment file mixed up: say which is which, not "unknown key".
  c.push_back({"ExperimentGivenAsWorld",
               [](auto& d) {
                 return Args{"map", E(d, experiment()), "--voxel-size", "0.5"};
               },
               2,
               {"e.json", "an experiment file", "not a world file", "rmpbench run"}});
  c.push_back({"WorldGivenAsExperiment",
               [](auto& d) {
                 return Args{"run", W(d), "-o", d + "/out", "-q"};
               },
               2,
               {"w.json", "a world file", "not an experiment", "\"files\""}});
  c.push_back({"WorldIsADirectory",
               [](auto& d) {
                 return Args{"map", d, "--voxel-size", "0.5"};
               },
               2,
               {"is a directory"}});
  c.push_back({"WorldIsADevice",
               [](auto&) {
                 return Args{"map", "/dev/zero", "--voxel-size", "0.5"};
               },
               2,
               {"/dev/zero", "not a regular file"}});
  // --- JSON ---
  c.push_back({"MalformedJson",
               [](auto& d) {
                 return Args{"map", worldText(d, "{\"bounds\": {\"min\": [0, 0,\n  0]]}"),
                             "--voxel-size", "0.5"};
               },
               2,
               {"bad.json: bounds.min", "line 2, column 5"}});
  c.push_back({"NumberBeyondDouble",
               [](auto& d) {
                 return Args{"map",
                             worldText(d, std::string(kWorldHead) +
                                              R"("geometry": {"type": "union", "children": [
  {"type": "sphere", "center": [2, 2, 2], "radius": 1e999}]}})"),
                             "--voxel-size", "0.5"};
               },
               2,
               {"bad.json: geometry.children[0].radius: number out of range"}});
  c.push_back(
      {"DuplicateKey",
       [](auto& d) {
         return Args{
             "map",
             worldText(d,
                       std::string(kWorldHead) +
                           R"("start": [2, 2, 2], "geometry": {"type": "union", "children": []}})"),
             "--voxel-size", "0.5"};
       },
       2,
       {"bad.json: start: duplicate key"}});
  c.push_back({"DeepJsonNesting",  // 30 000 levels used to crash `map` after 4.8 GB
               [](auto& d) {
                 return Args{"map", worldText(d, nestedUnions(30000)), "--voxel-size", "0.5"};
               },
               2,
               {"bad.json: geometry", "nested deeper than 256 levels"}});
  c.push_back({"DeepCsgNesting",
               [](auto& d) {
                 return Args{"map", worldText(d, nestedUnions(100)), "--voxel-size", "0.5"};
               },
               2,
               {"bad.json: geometry", "deeper than 64 levels"}});
  c.push_back({"UnknownNodeType",
               [](auto& d) {
                 return Args{
                     "map",
                     worldText(d, std::string(kWorldHead) + R"("geometry": {"type": "cone"}})"),
                     "--voxel-size", "0.5"};
               },
               2,
               {"bad.json: geometry.type", "cone"}});
  c.push_back({"InvertedBounds",
               [](auto& d) {
                 return Args{"map",
                             worldText(d, R"({"bounds": {"min": [0, 0, 0], "max": [4, -4, 4]},
 "start": [1, 1, 1], "goal": [3, 3, 3], "geometry": {"type": "union", "children": []}})"),
                             "--voxel-size", "0.5"};
               },
               2,
               {"bad.json: bounds.max"}});
  c.push_back({"ImpossibleGrid",
               [](auto& d) {
                 return Args{"map", W(d), "--voxel-size", "1e-6"};
               },
               3,  // a missing resource: the memory for 6.4e19 voxels
               {"voxels at 1e-06 m", "use a larger voxel size"}});
  c.push_back({"ExperimentImpossibleGrid",
               [](auto& d) {
                 auto e = experiment();
                 e["map"]["voxel_size"] = 1e-6;
                 return Args{"run", E(d, e), "-o", d + "/out", "-q"};
               },
               3,
               {"voxels at 1e-06 m", "use a larger voxel size"}});
  // --- experiments ---
  c.push_back({"UnknownTopLevelKey",
               [](auto& d) {
                 auto e = experiment();
                 e["sweeps"] = {{"rays", {8, 16}}};
                 return Args{"run", E(d, e), "-o", d + "/out", "-q"};
               },
               2,
               {"e.json: sweeps: unknown key"}});
  c.push_back({"UnknownSweepKey",
               [](auto& d) {
                 auto e = experiment();
                 e["sweep"] = {{"rays", {8, 16}}};
                 return Args{"run", E(d, e), "-o", d + "/out", "-q"};
               },
               2,
               {"e.json: sweep.rays: unknown sweep key"}});
  c.push_back({"UnknownPlannerType",
               [](auto& d) {
                 auto e = experiment();
                 e["planners"] = {{{"type", "rrt-magic"}}};
                 return Args{"run", E(d, e), "-o", d + "/out", "-q"};
               },
               2,
               {"e.json: planners[0].type", "rrt-magic"}});
  c.push_back({"UnknownPlannerParameter",
               [](auto& d) {
                 auto e = experiment();
                 e["planners"] = {{{"type", "rmp-ray"}, {"rayz", 8}}};
                 return Args{"run", E(d, e), "-o", d + "/out", "-q"};
               },
               2,
               {"e.json: planners[0].rayz"}});
  c.push_back({"ExperimentNumberBeyondDouble",
               [](auto& d) {
                 const std::string p = d + "/e.json";
                 std::string text = experiment().dump();
                 text.replace(text.find("0.5"), 3, "1e400");
                 writeText(p, text);
                 return Args{"run", p, "-o", d + "/out", "-q"};
               },
               2,
               {"e.json: map.voxel_size: number out of range"}});
  c.push_back({"TooManyWorlds",
               [](auto& d) {
                 auto e = experiment();
                 e["world"]["obstacles"] = {1, 2};
                 e["world"]["seeds"] = {{"first", 0}, {"count", 1000000}};
                 return Args{"run", E(d, e), "-o", d + "/out", "-q"};
               },
               2,
               {"e.json: world", "the limit is 1000000"}});
  c.push_back({"StartInsideAnObstacle",
               [](auto& d) {
                 saveInsideWorld(d, "start");
                 auto e = experiment();
                 e["world"] = {{"files", {"inside.json"}}};
                 return Args{"run", E(d, e), "-o", d + "/out", "-q"};
               },
               2,
               {"inside.json: start", "inside an obstacle"}});
  c.push_back({"LidarStartInsideAnObstacle",  // once ran the trial and exited 0
               [](auto& d) {
                 saveInsideWorld(d, "start");
                 return Args{"lidar", "--world", d + "/inside.json", "--max-time", "0.01"};
               },
               2,
               {"inside.json: start", "inside an obstacle"}});
  c.push_back({"RenderGoalInsideAnObstacle",  // once planned from it and exited 0
               [](auto& d) {
                 saveInsideWorld(d, "goal");
                 return Args{"render", d + "/inside.json", "-o", d + "/r.png", "--planner", "esdf"};
               },
               2,
               {"inside.json: goal", "inside an obstacle"}});
  c.push_back({"HugeBoxInAWorldFile",  // a box of size 1e300 once crashed FCL (SIGSEGV)
               [](auto& d) {
                 writeText(d + "/huge.json",
                           std::string(kWorldHead) + R"("geometry": {"type": "union", "children": [
 {"type": "box", "center": [2, 2, 2], "size": [1e300, 1, 1]}]}})");
                 auto e = experiment();
                 e["world"] = {{"files", {"huge.json"}}};
                 return Args{"run", E(d, e), "-o", d + "/out", "-q"};
               },
               2,
               {"huge.json: geometry.children[0].size[0]", "[-1e6, 1e6]"}});
  c.push_back({"WorldFileIsADevice",
               [](auto& d) {
                 auto e = experiment();
                 e["world"] = {{"files", {"/dev/zero"}}};
                 return Args{"run", E(d, e), "-o", d + "/out", "-q"};
               },
               2,
               {"e.json: world.files[0]", "/dev/zero"}});
  c.push_back({"DeviceGpuWithoutAGpu",
               [](auto& d) {
                 return Args{"run", E(d, experiment()), "-o", d + "/out", "-q", "--device", "gpu"};
               },
               3,
               {"--device gpu: no CUDA GPU available ("},
               nullptr,
               /*skip_on_success=*/"a GPU is present"});
  // --- outputs ---
  c.push_back({"OutputDirIsAFile",
               [](auto& d) {
                 writeText(d + "/afile", "x");
                 return Args{"run", E(d, experiment()), "-o", d + "/afile", "-q"};
               },
               2,
               {"afile"}});
  c.push_back({"OutputDirReadOnly",
               [](auto& d) {
                 fs::create_directories(d + "/ro");
                 ::chmod((d + "/ro").c_str(), 0555);
                 return Args{"run", E(d, experiment()), "-o", d + "/ro/out", "-q"};
               },
               2,
               {"ro/out"},
               [](const std::string& d) -> std::string {
                 fs::create_directories(d + "/probe");
                 ::chmod((d + "/probe").c_str(), 0555);
                 const bool writable = std::ofstream(d + "/probe/x").good();
                 fs::remove_all(d + "/probe");
                 return writable ? "read-only folders are writable here (running as root)" : "";
               }});
  c.push_back(
      {"WorldOutputInMissingFolder",  // once "cannot write" after the work
       [](auto& d) {
         return Args{"world", "-o", d + "/no/such/dir/w.json"};
       },
       2,
       {"--output: ", "no/such/dir is not a directory (the folder of ", "no/such/dir/w.json)"}});
  c.push_back({"TrialsExistWithoutResume",
               [](auto& d) {
                 fs::create_directories(d + "/out");
                 writeText(d + "/out/trials.jsonl", "");
                 return Args{"run", E(d, experiment()), "-o", d + "/out", "-q"};
               },
               2,
               {"out/trials.jsonl: exists", "--resume"}});
  // --- wording: each error in the option's name and our words (a new user's walkthrough) ---
  c.push_back({"LidarUnknownScenario",  // once "scenario: unknown scenario 'moon' (known: ...)"
               [](auto&) {
                 return Args{"lidar", "--scenario", "moon"};
               },
               2,
               {"--scenario: unknown scenario 'moon' (expected garage|office|moving-obstacle|"
                "crossing)"}});
  c.push_back({"PlannersParamUnknownSection",  // once "nope.x: unknown section 'nope' ..."
               [](auto&) {
                 return Args{"planners", "--param", "nope.x"};
               },
               2,
               {"--param nope.x: unknown section 'nope' (known: rmp-ray, "}});
  c.push_back({"PolicyOverrideNotANumber",  // once "cannot parse value 'abc' as double (malformed
                                            // JSON at line 1, column 1: ...)"
               [](auto& d) {
                 return Args{"policy", W(d), "--position", "1", "1", "1", "--set", "eta_rep=abc"};
               },
               2,
               {"--set eta_rep: expected a number, got 'abc' (see"}});
  c.push_back({"PolicyOverrideMisspelt",  // once "--set eta_rpe: unknown parameter", no list
               [](auto& d) {
                 return Args{"policy", W(d), "--position", "1", "1", "1", "--set", "eta_rpe=1"};
               },
               2,
               {"--set eta_rpe: unknown parameter (did you mean 'eta_rep'? known: ", "alpha"}});
  // CLI11's own errors in our words (main.cpp inOurWords), each once CLI11's sentence.
  c.push_back({"UnknownOptionInOurWords",  // "The following argument was not expected: ..."
               [](auto& d) {
                 return Args{"run", E(d, experiment()), "-o", d + "/out", "-q", "--frobnicate"};
               },
               2,
               {"error: unknown option '--frobnicate' (see 'rmpbench run --help')"}});
  c.push_back({"UnknownOptionBeforeAMissingOne",  // once "experiment is required"
               [](auto&) {
                 return Args{"run", "--frobnicate"};
               },
               2,
               {"error: unknown option '--frobnicate' (see 'rmpbench run --help')"}});
  c.push_back({"MisspeltOptionGetsAHint",
               [](auto& d) {
                 return Args{"map", W(d), "--voxel-size", "0.5", "--esdf-npyy", d + "/e.npy"};
               },
               2,
               {"unknown option '--esdf-npyy' (did you mean --esdf-npy?)"}});
  c.push_back({"UnexpectedArguments",
               [](auto& d) {
                 return Args{"run", E(d, experiment()), "-o", d + "/out", "-q", "extra1", "extra2"};
               },
               2,
               {"error: unexpected arguments 'extra1', 'extra2' (see 'rmpbench run --help')"}});
  c.push_back({"PositionTwoNumbersInOurWords",  // "--position: At least 3 required but received 2"
               [](auto& d) {
                 return Args{"policy", W(d), "--position", "1", "2"};
               },
               2,
               {"--position: expected 3 numbers, got 2"}});
  c.push_back({"PositionFourNumbers",  // "--position: At Most 3 required but received 4"
               [](auto& d) { return Args{"policy", W(d), "--position", "1", "2", "3", "4"}; },
               2,
               {"--position: expected 3 numbers, got 4"}});
  c.push_back({"GateMissingItsValue",  // "--gate: 1 required TEXT missing"
               [](auto&) {
                 return Args{"compare", "a", "b", "--gate"};
               },
               2,
               {"--gate: missing its value"}});
  c.push_back({"MissingPositionalArgument",  // "experiment is required"
               [](auto& d) {
                 return Args{"run", "-o", d + "/out"};
               },
               2,
               {"run: missing argument 'experiment'"}});
  c.push_back({"MissingRequiredOptionInOurWords",  // "--output is required"
               [](auto&) { return Args{"world"}; },
               2,
               {"--output: required, not given"}});
  c.push_back({"UnknownDeviceInOurWords",  // "--device: tpu not in {cpu,gpu,auto}"
               [](auto& d) {
                 return Args{"run", E(d, experiment()), "-o", d + "/out", "-q", "--device", "tpu"};
               },
               2,
               {"--device: unknown value 'tpu' (expected cpu|gpu|auto)"}});
  // Planner names that break what labels results (once run with exit 0: an empty name printed a
  // blank planner, and export --ompl wrote an empty planner line).
  const std::vector<std::tuple<std::string, std::string, std::string>> planner_names = {
      {"PlannerNameEmpty", "", "e.json: planners[0].name: must not be empty"},
      {"PlannerNameNewline", "esdf\nx",
       "e.json: planners[0].name: holds the control character 0x0a"},
      {"PlannerNameTab", "a\tb", "e.json: planners[0].name: holds the control character 0x09"},
      {"PlannerNameSlash", "a/b", "e.json: planners[0].name: 'a/b' holds '/'"},
      {"PlannerNameBar", "a|b", "e.json: planners[0].name: 'a|b' holds '|'"},
      {"PlannerNameTrailingSpace", "esdf ", "e.json: planners[0].name: 'esdf ' begins or ends"},
      {"PlannerNameReserved", "map", "e.json: planners[0].name: 'map' is reserved"}};
  for (const auto& [row, name, message] : planner_names)
    c.push_back({row,
                 [name = name](auto& d) {
                   auto e = experiment();
                   e["planners"] = {{{"name", name}, {"type", "esdf"}}};
                   return Args{"run", E(d, e), "-o", d + "/out", "-q"};
                 },
                 2,
                 {message}});
  c.push_back(
      {"PlannerNameDuplicateByDefault",  // both named by their type
       [](auto& d) {
         auto e = experiment();
         e["planners"] = {{{"type", "esdf"}}, {{"type", "esdf"}, {"units", "metres"}}};
         return Args{"run", E(d, e), "-o", d + "/out", "-q"};
       },
       2,
       {"e.json: planners[1]: duplicate planner name 'esdf' (the type, as no name is given)"}});
  // Start and goal: the experiment, the world, the field, a point in one number form with its
  // unit (once "./w.json: start (2.000000, ...) is inside" without the experiment, and
  // "e.json: ./w.json: start: [20.0, 1.0, 1.0] is outside ..." with it, in another form).
  c.push_back({"ExperimentStartInsideAnObstacle",
               [](auto& d) {
                 saveInsideWorld(d, "start");
                 auto e = experiment();
                 e["world"] = {{"files", {"inside.json"}}};
                 return Args{"run", E(d, e), "-o", d + "/out", "-q"};
               },
               2,
               {"/e.json: ", "/inside.json: start: (2, 2, 2) m is inside an obstacle"}});
  c.push_back({"ExperimentStartOutsideTheBounds",
               [](auto& d) {
                 writeText(d + "/far.json",
                           R"({"bounds": {"min": [0, 0, 0], "max": [4, 4, 4]}, "start": [20, 1, 1],
 "goal": [3, 3, 3], "geometry": {"type": "union", "children": []}})");
                 auto e = experiment();
                 e["world"] = {{"files", {"far.json"}}};
                 return Args{"run", E(d, e), "-o", d + "/out", "-q"};
               },
               2,
               {"/e.json: ",
                "/far.json: start: (20, 1, 1) m is outside the bounds (0, 0, 0) .. (4, "
                "4, 4) m"}});
  // Clear of the walls by 0.8 m, but not by the robot radius: once "start (1.000000, 1.000000,
  // 1.000000) is inside an obstacle", naming neither the experiment nor the radius.
  c.push_back({"ExperimentStartWithinTheRobotRadius",
               [](auto& d) {
                 auto e = experiment();
                 e["sim"]["robot_radius_m"] = 5;
                 return Args{"run", E(d, e), "-o", d + "/out", "-q"};
               },
               2,
               {"/e.json: sim.robot_radius_m: world o5-s0: start: (1, 1, 1) m is within 5 m of an "
                "obstacle (clearance 0.8 m)"}});
  // The map's voxel size, named: a map too large for the memory (exit 3, once naming no file or
  // field), a map too coarse to hold the arena (once every trial an instant "collision", exit 0).
  c.push_back({"ExperimentImpossibleGridNamesTheField",
               [](auto& d) {
                 auto e = experiment();
                 e["map"]["voxel_size"] = 1e-5;
                 return Args{"run", E(d, e), "-o", d + "/out", "-q"};
               },
               3,
               {"/e.json: map.voxel_size: map of ", "voxels at 1e-05 m",
                " PiB but only ",  // once "needs 1.39458e+13 MiB"
                "iB of memory is available"}});
  c.push_back(
      {"ExperimentVoxelSizeTooCoarse",
       [](auto& d) {
         auto e = experiment();
         e["map"]["voxel_size"] = 20;
         return Args{"run", E(d, e), "-o", d + "/out", "-q"};
       },
       2,
       {"/e.json: map.voxel_size: 20 m leaves 1 voxel across the arena of world o5-s0 "
        "(10.4 m on its shortest axis); at least 4 are needed, a voxel size <= 3.46666 m"}});
  c.push_back({"SweptVoxelSizeTooCoarse",
               [](auto& d) {
                 auto e = experiment();
                 e["sweep"] = {{"map.voxel_size", {0.5, 5}}};
                 return Args{"run", E(d, e), "-o", d + "/out", "-q"};
               },
               2,
               {"/e.json: sweep.map.voxel_size: 5 m leaves 3 voxels across the arena"}});
  c.push_back({"LimitTrialsZero",  // once ran nothing, "(incomplete)", exit 0 (--check does that)
               [](auto& d) {
                 return Args{"run", E(d, experiment()), "-o", d + "/out",
                             "-q",  "--limit-trials",   "0"};
               },
               2,
               {"--limit-trials: 0 is outside [1, 2147483647]", "(see 'rmpbench run --help')"}});
  c.push_back(
      {"ReproduceIntoARunFolder",  // once mixed runs/, figures/, logs/ into the run
       [](auto& d) {
         return Args{"reproduce", "-o", R(d), "--quick"};
       },
       2,
       {"-o ", "/R holds experiment.json, the output of rmpbench run, and no reproduce.json",
        "(see 'rmpbench reproduce --help')"}});
  c.push_back({"PlannersJsonAndMarkdown",  // once --json won silently
               [](auto&) {
                 return Args{"planners", "--json", "--markdown"};
               },
               2,
               {"--markdown", "--json", "(see 'rmpbench planners --help')"}});
  c.push_back({"ReproduceInsideAReproduction",  // once wrote a second one into its runs/
               [](auto& d) {
                 fs::create_directories(d + "/rep/runs");
                 writeText(d + "/rep/reproduce.json", "{}");
                 return Args{"reproduce", "-o", d + "/rep/runs", "--quick"};
               },
               2,
               {"-o ", "/rep/runs is inside the reproduction ", "/rep itself to continue it)"}});
  c.push_back({"LidarScenarioTypo",  // once no hint for a one-letter slip
               [](auto&) {
                 return Args{"lidar", "--scenario", "ofice"};
               },
               2,
               {"--scenario: unknown scenario 'ofice' (did you mean 'office'? expected "}});
  c.push_back({"RunDeviceTypo",
               [](auto& d) {
                 return Args{"run", E(d, experiment()), "-o", d + "/out", "--device", "gpuu"};
               },
               2,
               {"--device: unknown value 'gpuu' (did you mean 'gpu'? expected cpu|gpu|auto)"}});
  // compare: one run as BASE and OUT (once compared, every cell "same", exit 0), as A and ./A/,
  // through a link, or as a folder and its summary.json.
  c.push_back({"CompareOneRunTwice",
               [](auto& d) {
                 return Args{"compare", R(d), d + "/./R/"};
               },
               2,
               {"compare: BASE ", "/R and OUT ", "/./R/ are the same run",
                "(see 'rmpbench compare --help')"}});
  c.push_back({"CompareOneRunThroughALink",
               [](auto& d) {
                 fs::create_directory_symlink(R(d), d + "/link");
                 return Args{"compare", d + "/link", R(d)};
               },
               2,
               {"compare: BASE ", "/link and OUT ", "/R are the same run"}});
  c.push_back({"CompareARunAndItsSummary",
               [](auto& d) {
                 return Args{"compare", R(d), R(d) + "/summary.json"};
               },
               2,
               {"/R and OUT ", "/R/summary.json are the same run"}});
  c.push_back({"CompareMissingOut",  // named as docs/formats.md names it (once 'out')
               [](auto& d) {
                 return Args{"compare", d + "/base"};
               },
               2,
               {"compare: missing argument 'OUT'"}});
  // planners --param: a near miss named, as a file's unknown key gets it (once the list alone).
  c.push_back({"PlannersParamTypo",
               [](auto&) {
                 return Args{"planners", "--param", "rmp-ray.eta_rpe"};
               },
               2,
               {"--param rmp-ray.eta_rpe: unknown parameter of rmp-ray (did you mean 'eta_rep'? "
                "known: rays, "}});
  c.push_back({"PlannersParamSectionTypo",
               [](auto&) {
                 return Args{"planners", "--param", "rmp-ary.eta_rep"};
               },
               2,
               {"--param rmp-ary.eta_rep: unknown section 'rmp-ary' (did you mean 'rmp-ray'? "
                "known: rmp-ray, "}});
  // bench --filter with --device auto: the error alone (once after the note "GPU cases
  // skipped" on a host without a GPU; the rows above pass --device cpu).
  c.push_back({"BenchFilterNotARegexDeviceAuto",
               [](auto&) {
                 return Args{"bench", "--quick", "--no-maps", "--filter", "("};
               },
               2,
               {"--filter: '(' is not a valid regular expression"}});
  c.push_back({"BenchFilterMatchesNothingDeviceAuto",
               [](auto&) {
                 return Args{"bench", "--quick", "--no-maps", "--filter", "nosuchcase"};
               },
               2,
               {"--filter: 'nosuchcase' matches no case"}});
  // export: a second positional, hinted at the line meant (once "unexpected argument" alone).
  c.push_back({"ExportFileWithoutDashO",
               [](auto& d) {
                 return Args{"export", R(d), "--csv", d + "/t.csv"};
               },
               2,
               {"unexpected argument '", "/t.csv' (did you mean -o ",
                "/t.csv? the file to write follows -o)", "(see 'rmpbench export --help')"}});
  c.push_back(
      {"ExportFileBeforeTheRun",
       [](auto& d) {
         return Args{"export", "--csv", d + "/t.csv", R(d)};
       },
       2,
       {"(did you mean 'rmpbench export ", "/R --csv -o ", "/t.csv'? the run comes first"}});
  c.push_back({"ExportNeitherARun",
               [](auto& d) {
                 return Args{"export", "--ompl", d + "/run.log", "extra"};
               },
               2,
               {"unexpected argument 'extra' (neither is a run folder; ",
                "rmpbench export RUN --ompl -o FILE)"}});
  c.push_back(
      {"ExportOneExtraBesideDashO",
       [](auto& d) { return Args{"export", R(d), "--csv", "-o", d + "/t.csv", "extra"}; },
       2,
       {"unexpected argument 'extra' (export reads one run and writes the one file of -o"}});
  // render --no-paths ("the world only") with paths asked for: once the paths were drawn anyway.
  c.push_back({"RenderNoPathsWithPlanner",
               [](auto& d) {
                 return Args{"render",     W(d),        "-o",   d + "/r.png",
                             "--no-paths", "--planner", "chomp"};
               },
               2,
               {"--no-paths and --planner exclude each other (--no-paths draws the world only"}});
  c.push_back({"RenderNoPathsWithStoredTrials",
               [](auto& d) {
                 return Args{"render", "--run", R(d),         "--trial",
                             "o5-s0",  "-o",    d + "/r.png", "--no-paths"};
               },
               2,
               {"--no-paths and --run/--trial exclude each other"}});
  // A mistyped command gets a did-you-mean, as options and values do; `help` of one too.
  c.push_back({"UnknownCommandDidYouMean",
               [](auto&) { return Args{"runn"}; },
               2,
               {"unknown command 'runn' (did you mean 'run'? commands: world, map"}});
  c.push_back({"HelpOfAnUnknownCommand",
               [](auto&) {
                 return Args{"help", "rnu"};
               },
               2,
               {"unknown command 'rnu' (did you mean 'run'?"}});
  // A reproduce protocol given to run (experiments/paper/protocol.json lies among the
  // experiments): once "experiments: unknown key (allowed: ...)".
  c.push_back({"RunAProtocolFile",
               [](auto& d) {
                 writeText(d + "/protocol.json", R"({"experiments": [{"file": "rmp.json"}]})");
                 return Args{"run", d + "/protocol.json", "-o", d + "/out"};
               },
               2,
               {"/protocol.json: a protocol of rmpbench reproduce",
                "run it with 'rmpbench reproduce --protocol "}});
  // A world listed twice: once run twice and summarized once (trials_total 1, complete).
  c.push_back({"RunWorldSeedListedTwice",
               [](auto& d) {
                 nlohmann::json e = experiment();
                 e["world"]["seeds"] = {3, 3};
                 return Args{"run", E(d, e), "-o", d + "/out", "-q"};
               },
               2,
               {"/e.json: world.seeds[1]: duplicate seed 3"}});
  c.push_back({"RunWorldFileListedTwice",
               [](auto& d) {
                 nlohmann::json e = experiment();
                 W(d);
                 e["world"] = {{"files", {"w.json", "./w.json"}}};
                 return Args{"run", E(d, e), "-o", d + "/out", "--check"};
               },
               2,
               {"/e.json: world.files[1]: duplicate of world.files[0] (w.json)"}});
  // The LiDAR's rules across fields, with the file, planner, field and both values (once
  // "min_range_m: must be < max_range_m" alone, in a run and under --set).
  c.push_back({"RunLidarMinRangeAboveMax",
               [](auto& d) {
                 nlohmann::json e = experiment();
                 e["planners"] = {{{"type", "lidar"}, {"min_range_m", 10}, {"max_range_m", 1}}};
                 return Args{"run", E(d, e), "-o", d + "/out", "--check"};
               },
               2,
               {"/e.json: planners[0].min_range_m: 10 m must be < max_range_m 1 m"}});
  c.push_back({"LidarSetMinRangeAboveMax",
               [](auto&) {
                 return Args{"lidar", "--scenario", "garage", "--set", "min_range_m=200"};
               },
               2,
               {"--set min_range_m=200: must be < max_range_m 100 m", "rmpbench lidar --help"}});
  // The generator's errors by the experiment's path (once "generator: cannot place 10
  // obstacles: ... (keepout_m too large for the bounds?)", no file, no path).
  c.push_back({"RunKeepoutTooLarge",
               [](auto& d) {
                 nlohmann::json e = experiment();
                 e["world"]["keepout_m"] = 100;
                 return Args{"run", E(d, e), "-o", d + "/out", "--check"};
               },
               2,
               {"/e.json: world.keepout_m: cannot place 5 obstacles: ",
                "(keepout_m must be < 10.2 m) (world o5-s0)"}});
  c.push_back({"RunWallsTooThick",
               [](auto& d) {
                 nlohmann::json e = experiment();
                 e["world"]["wall_thickness_m"] = 6;
                 return Args{"run", E(d, e), "-o", d + "/out", "--check"};
               },
               2,
               {"/e.json: world.wall_thickness_m: 6 m walls leave no room: must be < 5.2 m"}});
  // Messages in the contract's words (once "expected auto|analytic|fcl" with no value, "an
  // unclosed '['" for an empty file, "a raw control character" for a Latin-1 byte).
  c.push_back({"RunCheckerTypo",
               [](auto& d) {
                 nlohmann::json e = experiment();
                 e["checker"] = "fcl2";
                 return Args{"run", E(d, e), "-o", d + "/out", "--check"};
               },
               2,
               {"/e.json: checker: unknown checker 'fcl2' (did you mean 'fcl'? expected "
                "auto|analytic|fcl)"}});
  c.push_back({"RunEmptyExperimentFile",
               [](auto& d) {
                 writeText(d + "/empty.json", "");
                 return Args{"run", d + "/empty.json", "-o", d + "/out", "--check"};
               },
               2,
               {"/empty.json: empty file (no JSON value)"}});
  c.push_back({"RunExperimentNotUtf8",
               [](auto& d) {
                 writeText(d + "/latin1.json", "{\"name\": \"caf\xe9\"}");
                 return Args{"run", d + "/latin1.json", "-o", d + "/out", "--check"};
               },
               2,
               {"/latin1.json: ", "invalid UTF-8 at byte 14 (JSON text is UTF-8)"}});
  c.push_back({"RunEmptyExperimentName",
               [](auto& d) {
                 nlohmann::json e = experiment();
                 e["name"] = "";
                 return Args{"run", E(d, e), "-o", d + "/out", "--check"};
               },
               2,
               {"/e.json: name: must not be empty"}});
  // A blank file is empty, with no position (once "at line 2, column 1" for one blank line); a
  // file that lost its final '}' ends early, said at its end without a path (once "planners: ",
  // a member that was complete).
  c.push_back({"RunBlankExperimentFile",
               [](auto& d) {
                 writeText(d + "/blank.json", " \n");
                 return Args{"run", d + "/blank.json", "-o", d + "/out", "--check"};
               },
               2,
               {"/blank.json: empty file (no JSON value)"}});
  c.push_back(
      {"RunTruncatedExperimentFile",
       [](auto& d) {
         const std::string text = experiment().dump(2);  // ends with "\n}"
         writeText(d + "/trunc.json", text.substr(0, text.size() - 1));
         return Args{"run", d + "/trunc.json", "-o", d + "/out", "--check"};
       },
       2,
       {"/trunc.json: malformed JSON at line ", ": unexpected end of file (an unclosed '{')"}});
  // Moving-obstacle speeds with both values (once "world.moving: speed_max_mps must be >=
  // speed_min_mps").
  c.push_back(
      {"RunMovingSpeedMaxBelowMin",
       [](auto& d) {
         nlohmann::json e = experiment();
         e["world"]["moving"] = {{"fraction", 0.5}, {"speed_min_mps", 2}, {"speed_max_mps", 1}};
         return Args{"run", E(d, e), "-o", d + "/out", "--check"};
       },
       2,
       {"/e.json: world.moving.speed_max_mps: 1 m/s is below speed_min_mps 2 m/s"}});
  c.push_back({"RunMovingSpeedMinAboveTheDefaultMax",
               [](auto& d) {
                 nlohmann::json e = experiment();
                 e["world"]["moving"] = {{"fraction", 0.5}, {"speed_min_mps", 3}};
                 return Args{"run", E(d, e), "-o", d + "/out", "--check"};
               },
               2,
               {"/e.json: world.moving.speed_min_mps: 3 m/s is above speed_max_mps 1 m/s (its "
                "default)"}});
  c.push_back({"RunMovingFractionAboveOne",
               [](auto& d) {
                 nlohmann::json e = experiment();
                 e["world"]["moving"] = {{"fraction", 1.5}};
                 return Args{"run", E(d, e), "-o", d + "/out", "--check"};
               },
               2,
               {"/e.json: world.moving.fraction: must be in [0, 1], got 1.5"}});
  // compare given a run's trials.jsonl (or another file that is no summary): the hint a folder
  // without summary.json gets (once "not valid JSON").
  c.push_back({"CompareATrialsFile",
               [](auto& d) {
                 return Args{"compare", R(d) + "/trials.jsonl", R(d)};
               },
               2,
               {"/R/trials.jsonl: expected a run's output folder (or its summary.json), got a file "
                "(is ",
                "/R the output folder of rmpbench run?)"}});
  c.push_back({"CompareAnExperimentFile",
               [](auto& d) {
                 return Args{"compare", R(d), R(d) + "/experiment.json"};
               },
               2,
               {"/R/experiment.json: expected a run's output folder (or its summary.json), got a "
                "file (is "}});
  // A judge that cannot take the worlds, refused before any trial (once --check passed and
  // every trial errored, exit 1).
  c.push_back({"RunFclCheckerWithCsgWorlds",
               [](auto& d) {
                 nlohmann::json e = experiment();
                 e["world"] = {{"generator", "csg"}, {"obstacles", 50}, {"seeds", {0}}};
                 e["checker"] = "fcl";
                 return Args{"run", E(d, e), "-o", d + "/out", "--check"};
               },
               2,
               {"/e.json: checker: 'fcl' needs union-only worlds; world o50-s0 has "
                "intersection/difference nodes (use 'analytic' or 'auto')"}});
  // A world against sim names the file, then the field (once the world first, no field lead).
  c.push_back(
      {"RunGoalWithinTheToleranceNamesTheFieldFirst",
       [](auto& d) {
         nlohmann::json e = experiment();
         e["sim"]["goal_tolerance_m"] = 30;
         return Args{"run", E(d, e), "-o", d + "/out", "--check"};
       },
       2,
       {"/e.json: sim.goal_tolerance_m: world o5-s0: goal: ", " is within 30 m of the start"}});
  // --resume of another build's run: refused as merge refuses it (once continued silently and
  // filed under this build alone).
  c.push_back({"RunResumeOfAnotherBuildsRun",
               [](auto& d) {
                 const std::string run = R(d);
                 nlohmann::json s = nlohmann::json::parse(slurp(run + "/summary.json"));
                 s["build"]["version"] = "0.0.9+deadbeef0000";
                 writeText(run + "/summary.json", s.dump(2));
                 return Args{"run", d + "/run.json", "-o", run, "--resume", "--check"};
               },
               2,
               {"/R: run by build \"0.0.9+deadbeef0000\", this build is ",
                "(runs of different builds do not resume; --allow-other-build continues it"}});
  // An experiment that is a directory or a FIFO: once "basic_filebuf::underflow error reading the
  // file: Is a directory" (exit 4), and for a FIFO the right line and then a wait forever (the
  // protocol check re-opened the file with an ifstream).
  c.push_back({"RunOfADirectory",
               [](auto& d) {
                 fs::create_directories(d + "/exp.d");
                 return Args{"run", d + "/exp.d", "-o", d + "/out"};
               },
               2,
               {"/exp.d: is a directory, not a JSON file"}});
  c.push_back({"RunCheckOfAFifo",
               [](auto& d) {
                 if (::mkfifo((d + "/ff").c_str(), 0644) != 0) ADD_FAILURE() << "mkfifo";
                 return Args{"run", d + "/ff", "-o", d + "/out", "--check"};
               },
               2,
               {"/ff: not a regular file"}});
  // Any writer's output over a record file of a folder holding a run (not only export's over its
  // input run): `world -o RUN/trials.jsonl` once replaced the trials with a world file, exit 0;
  // bench --json, map --esdf-npy/--tsdf-npy and render -o likewise.
  const std::vector<std::pair<std::string, std::function<Args(const std::string&)>>> over_records =
      {
          {"WorldOverARunsTrials",
           [](auto& d) {
             return Args{"world", "-n", "5", "-o", R(d) + "/trials.jsonl"};
           }},
          {"BenchJsonOverARunsSummary",
           [](auto& d) {
             return Args{"bench", "--quick", "--no-maps",           "--rays",
                         "16",    "--json",  R(d) + "/summary.json"};
           }},
          {"MapEsdfNpyOverARunsExperiment",
           [](auto& d) {
             return Args{"map", W(d),         "--voxel-size",
                         "0.5", "--esdf-npy", R(d) + "/experiment.json"};
           }},
          {"MapTsdfNpyOverARunsGzName",
           [](auto& d) {
             return Args{"map", W(d),         "--voxel-size",
                         "0.5", "--tsdf-npy", R(d) + "/trials.jsonl.gz"};
           }},
          {"RenderOfAWorldOverARunsSummary",
           [](auto& d) {
             return Args{"render", W(d), "-o", R(d) + "/summary.json", "--size", "64", "64"};
           }},
      };
  for (const auto& [name, args] : over_records)
    c.push_back({name,
                 args,
                 2,
                 {"/R/", " would replace a record file of the run in ",
                  "/R (write the output elsewhere)"}});
  // Trials kept only as trials.jsonl.gz (committed results): `reproduce -o results/paper` and
  // `run --resume` once planned every trial again without a word and wrote their summaries over
  // the committed ones.
  c.push_back({"RunResumeOfGzippedTrials",
               [](auto& d) {
                 const std::string run = R(d);
                 fs::rename(run + "/trials.jsonl", run + "/trials.jsonl.gz");
                 return Args{"run", d + "/run.json", "-o", run, "-q", "--resume"};
               },
               2,
               {"/R holds trials.jsonl.gz: gunzip it to continue, or use --force to plan again"}});
  // A plain run there (no --resume) once wrote its trials.jsonl beside the committed .gz: the
  // folder then held two experiments' trials.
  c.push_back({"RunOverGzippedTrials",
               [](auto& d) {
                 const std::string run = R(d);
                 fs::rename(run + "/trials.jsonl", run + "/trials.jsonl.gz");
                 return Args{"run", d + "/run.json", "-o", run, "-q"};
               },
               2,
               {"/R holds trials.jsonl.gz: gunzip it to continue, or use --force to plan again"}});
  c.push_back({"ReproduceOverAGzippedStage",
               [](auto& d) {
                 fs::create_directories(d + "/rep/runs/rmp");
                 writeText(d + "/rep/reproduce.json", "{}");
                 writeText(d + "/rep/runs/rmp/trials.jsonl.gz", "");
                 return Args{"reproduce", "-o", d + "/rep", "--quick"};
               },
               2,
               {"/rep/runs/rmp holds trials.jsonl.gz: gunzip it to continue, or use --force to "
                "plan again"}});
  c.push_back({"LidarRenderFactsOverARunsSummary",  // R/summary.png writes R/summary.json
               [](auto& d) {
                 return Args{"lidar",    "--scenario",          "office",
                             "--render", R(d) + "/summary.png", "--max-time",
                             "0.01"};
               },
               2,
               {"--render: ",
                "/R/summary.json (the facts beside the PNG) would replace a record "
                "file of the run in ",
                "/R (write the figure elsewhere)"}});
  return c;
}

void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

class BadInput : public ::testing::TestWithParam<Case> {
 protected:
  void SetUp() override {
    root_ = (fs::temp_directory_path() /
             ("rmpbench_bad_" + std::to_string(::getpid()) + "_" + GetParam().name))
                .string();
    fs::remove_all(root_);
    fs::create_directories(root_ + "/case");
    fs::create_directories(root_ + "/io");
  }
  void TearDown() override {
    for (const auto& e : fs::recursive_directory_iterator(root_))
      if (e.is_directory()) ::chmod(e.path().c_str(), 0755);
    fs::remove_all(root_);
  }
  std::string root_;
};

TEST_P(BadInput, ExitCodeOneLineNoFilesLeft) {
  const Case& c = GetParam();
  const std::string dir = root_ + "/case";
  if (c.skip_if) {
    const std::string why = c.skip_if(dir);
    if (!why.empty()) GTEST_SKIP() << why;
  }
  const std::vector<std::string> args = c.setup(dir);
  const std::set<std::string> before = listing(dir);
  const Result r = runRmpbench(args, root_ + "/io");
  if (r.code == 0 && !c.skip_on_success.empty()) GTEST_SKIP() << c.skip_on_success;
  EXPECT_EQ(r.code, c.code) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_EQ(r.err.rfind("rmpbench: error: ", 0), 0u) << r.err;
  EXPECT_LT(r.err.size(), 2000u) << "a one-line message is short";
  for (const auto& m : c.mentions)
    EXPECT_NE(r.err.find(m), std::string::npos) << m << "\n" << r.err;
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(listing(dir), before) << "the failed command left files behind";
  // The --help pointer (docs/architecture.md "Errors"): on every command-line error, whether the
  // parser or the command finds it, so on each line that names an option or the command first;
  // never on one that names a file first (nor on a missing resource, exit 3).
  if (c.code != 2 || args.empty() || r.err.rfind("rmpbench: error: ", 0) != 0) return;
  const std::string msg = r.err.substr(std::strlen("rmpbench: error: "));
  const std::string pointer = "(see 'rmpbench " + args[0] + " --help')\n";
  const bool ends_with_pointer =
      msg.size() >= pointer.size() &&
      msg.compare(msg.size() - pointer.size(), pointer.size(), pointer) == 0;
  if (msg.rfind("--", 0) == 0 || msg.rfind(args[0] + ": ", 0) == 0) {
    EXPECT_TRUE(ends_with_pointer) << r.err;
  }
  if (msg.rfind(root_, 0) == 0 || msg.rfind("/dev/", 0) == 0) {
    EXPECT_EQ(msg.find("--help')"), std::string::npos) << r.err;
  }
}

// A file's error names the file, not an option: no --help pointer (docs/architecture.md).
TEST(BadInputPointer, FileErrorHasNoHelpPointer) {
  const std::string dir =
      (fs::temp_directory_path() / ("rmpbench_ptr_" + std::to_string(::getpid()))).string();
  fs::remove_all(dir);
  fs::create_directories(dir);
  const Result r = runRmpbench({"map", dir + "/nosuch.json", "--voxel-size", "0.5"}, dir);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("nosuch.json"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("--help"), std::string::npos) << r.err;
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Table, BadInput, ::testing::ValuesIn(cases()),
                         [](const ::testing::TestParamInfo<Case>& info) {
                           return info.param.name;
                         });

/// A run into a full disk: a 64 KiB tmpfs holds experiment.json but not the trials. Exit 3 with
/// one line naming the file; trials.jsonl keeps only whole lines (a resume redoes the rest) and
/// no summary or temporary file is left.
TEST(FullDisk, RunKeepsWholeLinesAndFailsWithOneLine) {
  const std::string root =
      (fs::temp_directory_path() / ("rmpbench_full_" + std::to_string(::getpid()))).string();
  fs::remove_all(root);
  fs::create_directories(root + "/mnt");
  fs::create_directories(root + "/io");
  if (::mount("tmpfs", (root + "/mnt").c_str(), "tmpfs", 0, "size=64k") != 0) {
    const std::string why = std::strerror(errno);
    fs::remove_all(root);
    GTEST_SKIP() << "cannot mount a tmpfs here (" << why << ")";
  }
  auto e = experiment();
  e["world"]["seeds"] = {{"first", 0}, {"count", 400}};
  const std::string exp = root + "/io/e.json";
  writeText(exp, e.dump());
  const Result r = runRmpbench({"run", exp, "-o", root + "/mnt/out", "-q"}, root + "/io");
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find("mnt/out/trials.jsonl: write failed: No space left on device"),
            std::string::npos)
      << r.err;
  const std::string trials = slurp(root + "/mnt/out/trials.jsonl");
  EXPECT_FALSE(trials.empty());
  EXPECT_EQ(trials.back(), '\n') << "a cut-off last line";
  std::istringstream lines(trials);
  for (std::string line; std::getline(lines, line);)
    EXPECT_TRUE(nlohmann::json::accept(line)) << line;
  for (const auto& f : fs::directory_iterator(root + "/mnt/out")) {
    const std::string name = f.path().filename().string();
    EXPECT_TRUE(name == "trials.jsonl" || name == "experiment.json") << name;
  }
  ::umount((root + "/mnt").c_str());
  fs::remove_all(root);
}

}  // namespace
