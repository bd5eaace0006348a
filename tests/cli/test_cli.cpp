// rmpbench run through the built binary: exit code and a one-line message for each way a run
// can go wrong, and Ctrl-C then --resume giving the same trials as an uninterrupted run.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <sstream>
#include <thread>

#include "../../apps/rmpbench/text_table.h"
#include "../run_child.h"
#include "rmpbench/worlds/world_io.h"

namespace fs = std::filesystem;
using namespace rmpbench;

namespace {

using rmpbench::test::Result;
using rmpbench::test::slurp;

class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = (fs::temp_directory_path() /
            ("rmpbench_cli_" + std::to_string(::getpid()) + "_" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name()))
               .string();
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string write(const std::string& name, const nlohmann::json& doc) const {
    const std::string p = dir_ + "/" + name;
    std::ofstream(p) << doc.dump(2);
    return p;
  }

  /// Starts `rmpbench args...` with stdout/stderr to files; returns the child's pid.
  pid_t start(const std::vector<std::string>& args) const {
    return rmpbench::test::startChild(RMPBENCH_BIN, args, dir_);
  }
  Result wait(pid_t pid) const { return rmpbench::test::waitChild(pid, dir_); }
  Result run(const std::vector<std::string>& args) const { return wait(start(args)); }
  /// As start(), with a SIGINT (or `sig`) already pending when rmpbench starts: blocked and
  /// raised before the exec (mask and pending signals survive it), so it arrives the moment
  /// rmpbench unblocks it, deterministically: a Ctrl-C in the first milliseconds. With
  /// `sigint_ignored`, rmpbench starts with SIGINT ignored, as a background job of a
  /// non-interactive shell does (an ignored signal survives the exec too; blocked, Linux keeps it
  /// pending, so it reaches a handler that rmpbench installs over the SIG_IGN).
  pid_t startInterrupted(const std::vector<std::string>& args, int sig = SIGINT,
                         bool sigint_ignored = false) const {
    return rmpbench::test::startChild(RMPBENCH_BIN, args, dir_, [sig, sigint_ignored]() {
      if (sigint_ignored) ::signal(SIGINT, SIG_IGN);
      sigset_t s;
      sigemptyset(&s);
      sigaddset(&s, SIGINT);
      sigaddset(&s, sig);
      sigprocmask(SIG_BLOCK, &s, nullptr);
      ::raise(SIGINT);
      ::raise(sig);
    });
  }

  std::string dir_;
};

/// A quick experiment: esdf on `seeds` small reference worlds.
nlohmann::json experiment(int seeds) {
  return {{"name", "cli"},
          {"world",
           {{"generator", "reference"},
            {"obstacles", 20},
            {"seeds", {{"first", 0}, {"count", seeds}}}}},
          {"map", {{"voxel_size", 0.25}}},
          {"sim", {{"max_steps", 800}}},
          {"planners", {{{"type", "esdf"}}}}};
}

/// stderr is exactly one line containing `what`.
void expectOneLine(const Result& r, const std::string& what) {
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find(what), std::string::npos) << r.err;
}

size_t lineCount(const std::string& path) {
  const std::string s = slurp(path);
  return static_cast<size_t>(std::count(s.begin(), s.end(), '\n'));
}

std::set<std::string> deterministicTrials(const std::string& path) {
  std::set<std::string> out;
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) {
    auto t = nlohmann::json::parse(line);
    t.erase("planning_time_s");
    t.erase("time_per_step_s");
    t["stats"].erase("timers");
    out.insert(t.dump());
  }
  return out;
}

World worldWithStartInSphere() {
  World w;
  w.bounds = {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(10, 10, 10)};
  w.start_m = {2, 2, 2};
  w.goal_m = {8, 8, 8};
  w.geometry = CsgNode::combine(CsgOp::Union, {CsgNode::sphere({2, 2, 2}, 0.5)});
  return w;
}

}  // namespace

TEST_F(Cli, UnknownExperimentKey) {
  nlohmann::json doc = experiment(1);
  doc["colour"] = "blue";
  const Result r = run({"run", write("e.json", doc), "-o", dir_ + "/out", "-q"});
  EXPECT_EQ(r.code, 2);
  expectOneLine(r, "colour");
  EXPECT_FALSE(fs::exists(dir_ + "/out"));
}

TEST_F(Cli, MissingWorldFile) {
  nlohmann::json doc = experiment(1);
  doc["world"] = {{"files", {"nowhere.json"}}};
  const Result r = run({"run", write("e.json", doc), "-o", dir_ + "/out", "-q"});
  EXPECT_EQ(r.code, 2);
  expectOneLine(r, "nowhere.json");
  EXPECT_FALSE(fs::exists(dir_ + "/out"));
}

TEST_F(Cli, StartInsideAnObstacle) {
  saveWorld(dir_ + "/bad.json", worldWithStartInSphere());
  nlohmann::json doc = experiment(1);
  doc["world"] = {{"files", {"bad.json"}}};
  const Result r = run({"run", write("e.json", doc), "-o", dir_ + "/out", "-q"});
  EXPECT_EQ(r.code, 2);
  expectOneLine(r, "bad.json: start");
  EXPECT_NE(r.err.find("inside an obstacle"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ + "/out"));
}

TEST_F(Cli, ResumeAndForceTogether) {
  const Result r = run(
      {"run", write("e.json", experiment(1)), "-o", dir_ + "/out", "-q", "--resume", "--force"});
  EXPECT_EQ(r.code, 2);
  expectOneLine(r, "--resume and --force");
}

TEST_F(Cli, DeviceGpuWithoutAGpu) {
  const Result r =
      run({"run", write("e.json", experiment(1)), "-o", dir_ + "/out", "-q", "--device", "gpu"});
  if (r.code == 0) GTEST_SKIP() << "a GPU is present";
  EXPECT_EQ(r.code, 3);
  expectOneLine(r, "--device gpu");
  EXPECT_FALSE(fs::exists(dir_ + "/out"));
}

// Kills: --device auto falling back to the CPU without a word (the runner before this change).
TEST_F(Cli, DeviceAutoWithoutAGpuSaysSo) {
  nlohmann::json doc = experiment(1);
  doc["planners"] = {{{"name", "rmp-8"}, {"type", "rmp-ray"}, {"rays", 64}}};  // has a GPU form
  const std::string e = write("e.json", doc);
  const Result g = run({"run", e, "-o", dir_ + "/g", "-q", "--device", "gpu", "--check"});
  if (g.code == 0) GTEST_SKIP() << "a GPU is present";
  const Result r = run({"run", e, "-o", dir_ + "/out", "-q", "--device", "auto"});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("rmpbench: note: --device auto: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("; every trial runs on the CPU"), std::string::npos) << r.err;
  const Result c = run({"run", e, "-o", dir_ + "/cpu", "-q", "--device", "cpu"});
  EXPECT_EQ(c.err.find("--device auto"), std::string::npos) << c.err;
}

// Kills: a run that dies on SIGINT without its summary, exits 0, or loses or duplicates trials
// on resume.
TEST_F(Cli, InterruptThenResumeEqualsAnUninterruptedRun) {
  const std::string exp = write("e.json", experiment(30));
  const Result full = run({"run", exp, "-o", dir_ + "/full", "-q", "--threads", "1"});
  ASSERT_EQ(full.code, 0) << full.err;

  const std::string part = dir_ + "/part";
  const pid_t pid = start({"run", exp, "-o", part, "-q", "--threads", "1"});
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (lineCount(part + "/trials.jsonl") < 2 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  ::kill(pid, SIGINT);
  const Result r = wait(pid);
  ASSERT_EQ(r.code, 130) << r.err;
  const size_t saved = lineCount(part + "/trials.jsonl");
  EXPECT_LT(saved, 30u);
  expectOneLine(r, std::to_string(saved) + " of 30 trials saved; continue with --resume");
  const auto summary = nlohmann::json::parse(slurp(part + "/summary.json"));
  EXPECT_EQ(summary["trials_saved"], saved);
  EXPECT_TRUE(summary["interrupted"].get<bool>());

  const Result resumed = run({"run", exp, "-o", part, "-q", "--threads", "2", "--resume"});
  ASSERT_EQ(resumed.code, 0) << resumed.err;
  EXPECT_EQ(deterministicTrials(part + "/trials.jsonl"),
            deterministicTrials(dir_ + "/full/trials.jsonl"));
}

// Kills: a second stop that only sets the flag again (SA_RESETHAND reset the first signal's
// handler only, so a SIGTERM after a Ctrl-C waited for the trials in flight and exited 130).
// docs/architecture.md "Errors": a second signal of either kind kills.
TEST_F(Cli, ASecondStopSignalKills) {
  const std::string out = dir_ + "/out";
  const pid_t pid =
      start({"run", write("e.json", experiment(30)), "-o", out, "-q", "--threads", "1"});
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (lineCount(out + "/trials.jsonl") < 1 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  ::kill(pid, SIGINT);
  ::kill(pid, SIGTERM);
  const Result r = wait(pid);
  // Killed by whichever of the two was handled second (waitChild: 128 + signal); a clean stop
  // would also exit 130, but after its "N of M trials saved" line.
  EXPECT_TRUE(r.code == 128 + SIGINT || r.code == 128 + SIGTERM) << r.code << ": " << r.err;
  EXPECT_EQ(r.err.find("trials saved"), std::string::npos) << r.err;
}

// Kills: handlers installed only after the experiment was loaded (a Ctrl-C before them killed
// the process: 130 with no message), or a stop before any trial that still writes OUTDIR. The
// old binary left SIGINT blocked, ran every trial and exited 0.
TEST_F(Cli, InterruptBeforeAnyTrialSaysSoAndWritesNothing) {
  const Result r =
      wait(startInterrupted({"run", write("e.json", experiment(3)), "-o", dir_ + "/out", "-q"}));
  EXPECT_EQ(r.code, 130) << r.err;
  expectOneLine(r, "rmpbench: interrupted before any trial ran; nothing written");
  EXPECT_EQ(r.out, "");
  EXPECT_FALSE(fs::exists(dir_ + "/out"));
}

// Kills: reproduce installing its handlers only when its action starts, and never unblocking
// them (a stop pending at the start was held until the end: the whole protocol ran); a stop
// before any stage that still reads the protocol, fails on it, or creates DIR.
TEST_F(Cli, ReproduceInterruptBeforeAnyStageSaysSoAndWritesNothing) {
  std::ofstream(dir_ + "/protocol.json") << "{ not json";
  const Result r = wait(startInterrupted({"reproduce", "-o", dir_ + "/rep", "--device", "cpu",
                                          "--protocol", dir_ + "/protocol.json", "-q"}));
  if (r.code == 3 && r.err.find("--python") != std::string::npos)
    GTEST_SKIP() << "no Python with numpy and matplotlib: " << r.err;
  EXPECT_EQ(r.code, 130) << r.err;
  expectOneLine(r, "rmpbench: interrupted before any stage ran; nothing written");
  EXPECT_EQ(r.out, "");
  EXPECT_FALSE(fs::exists(dir_ + "/rep"));
}

// Kills: a handler installed over an inherited SIG_IGN for SIGINT (a background job of `sh -c
// '... &'`, where the shell's Ctrl-C is not meant for it, stopped on it), or SIGTERM no longer
// handled where SIGINT is ignored (killed with no summary or message).
TEST_F(Cli, RunStartedWithSigintIgnoredKeepsIgnoringItButStopsOnSigterm) {
  const std::string exp = write("e.json", experiment(3));
  const Result ignored =
      wait(startInterrupted({"run", exp, "-o", dir_ + "/out", "-q"}, SIGINT, true));
  EXPECT_EQ(ignored.code, 0) << ignored.err;
  EXPECT_EQ(ignored.err, "");
  EXPECT_EQ(lineCount(dir_ + "/out/trials.jsonl"), 3u);

  const Result term =
      wait(startInterrupted({"run", exp, "-o", dir_ + "/out2", "-q"}, SIGTERM, true));
  EXPECT_EQ(term.code, 130) << term.err;
  expectOneLine(term, "rmpbench: interrupted before any trial ran; nothing written");
  EXPECT_FALSE(fs::exists(dir_ + "/out2"));
}

// The rule against outputs over a run (docs/architecture.md "Errors") is the run's record files,
// not its folder: an export or a render kept beside the run it came from is fine. Kills a rule
// refusing every file in the folder.
TEST_F(Cli, OutputsBesideARunsRecordFilesAreWritten) {
  nlohmann::json doc = experiment(1);
  doc["output"] = {{"paths", true}};
  const std::string out = dir_ + "/out";
  ASSERT_EQ(run({"run", write("e.json", doc), "-o", out, "-q"}).code, 0);
  const std::string trials = slurp(out + "/trials.jsonl");
  const Result csv = run({"export", out, "--csv", "-o", out + "/trials.csv"});
  EXPECT_EQ(csv.code, 0) << csv.err;
  EXPECT_TRUE(fs::exists(out + "/trials.csv"));
  const Result png = run({"render", "--run", out, "--trial", "o20-s0", "-o", out + "/o20-s0.png",
                          "--size", "64", "64", "--samples", "1"});
  if (png.err.find("unknown command 'render'") == std::string::npos) {
    EXPECT_EQ(png.code, 0) << png.err;
    EXPECT_TRUE(fs::exists(out + "/o20-s0.png"));
  }
  EXPECT_EQ(slurp(out + "/trials.jsonl"), trials);
}

// Kills: lidar --bench --device auto on a host without a GPU silently measuring the CPU only,
// where bench says so; the note in other words than bench's.
TEST_F(Cli, LidarBenchAutoWithoutAGpuNotesItAsBenchDoes) {
  const std::string out = dir_ + "/lb.json";
  const Result r = run({"lidar", "--bench", "--quick", "--device", "auto", "--bench-json", out});
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(slurp(out));
  if (j.at("device_kind") == "gpu") {
    EXPECT_TRUE(j.contains("gpu"));
    EXPECT_FALSE(j.contains("gpu_skipped"));
    EXPECT_EQ(r.err.find("GPU cases skipped"), std::string::npos) << r.err;
    return;
  }
  const std::string why = j.at("gpu_skipped").get<std::string>();
  EXPECT_FALSE(why.empty());
  EXPECT_EQ(r.err, "rmpbench: note: GPU cases skipped: " + why + "\n");
  // bench's note, word for word, on this host.
  const Result b =
      run({"bench", "--device", "auto", "--rays", "16", "--voxel-size", "0.4", "--no-maps",
           "--repetitions", "1", "--min-time", "0.002", "--filter", "^cpu/"});
  ASSERT_EQ(b.code, 0) << b.err;
  EXPECT_NE(b.err.find("rmpbench: note: GPU cases skipped: " + why + "\n"), std::string::npos)
      << b.err;
}

namespace {

/// Code points of `s` before byte offset `pos` (UTF-8).
size_t column(const std::string& s, size_t pos) {
  size_t chars = 0;
  for (size_t i = 0; i < pos && i < s.size(); ++i)
    chars += (static_cast<unsigned char>(s[i]) & 0xC0) != 0x80;
  return chars;
}

// Every option that takes a value shows its default in --help (CLI11's "=VALUE", a "default"
// in its text, or REQUIRED), but those that have none by nature (a file to write, a filter, an
// override list): once run's --threads and --device, reproduce's --threads and lidar's --sensor,
// --seed, --dt, --max-time and --robot-radius showed none.
TEST_F(Cli, EveryValueOptionShowsItsDefault) {
  const std::set<std::string> none = {"--scenario", "--world", "--set",   "--filter", "--shard",
                                      "--param",    "--run",   "--trial", "--sim",    "--inputs"};
  const std::regex value_type("^ *(-\\w,)?(--[\\w-]+) (INT|UINT|FLOAT|TEXT)");
  const std::regex shown_default("(INT|UINT|FLOAT|TEXT)[^ ]*( [^ ]+)*?=[^ ]|REQUIRED|[Dd]efault");
  for (const char* cmd : {"world", "map", "policy", "run", "planners", "bench", "compare", "export",
                          "reproduce", "merge", "lidar", "render"}) {
    const Result r = run({cmd, "--help"});
    if (std::string(cmd) == "render" && r.code != 0) continue;  // a build without the renderer
    ASSERT_EQ(r.code, 0) << cmd << ": " << r.err;
    std::istringstream in(r.out.substr(r.out.find("Options:")));
    std::vector<std::string> entries;  // an option's lines, joined
    for (std::string line; std::getline(in, line);) {
      if (line.rfind("  -", 0) == 0)
        entries.push_back(line);
      else if (!entries.empty() && line.rfind("     ", 0) == 0)
        entries.back() += " " + line;
    }
    for (const auto& e : entries) {
      std::smatch m;
      if (!std::regex_search(e, m, value_type)) continue;  // a flag
      const std::string name = m[2];
      if (none.count(name) || e.find(":FILE") != std::string::npos) continue;
      EXPECT_TRUE(std::regex_search(e, shown_default)) << cmd << " " << name << ": " << e;
    }
  }
}

// Help that reads cleanly: CLI11 once glued "Excludes: --markdown" between an option and its
// description ("--json Excludes: --markdown print the report as JSON"); run's help named OUTDIR
// while its option read "-o,--out TEXT:PATH"; `rmpbench help run` was an unknown command.
TEST_F(Cli, HelpReadsCleanly) {
  for (const char* cmd : {"world", "map", "policy", "run", "planners", "bench", "compare", "export",
                          "reproduce", "merge", "lidar", "render"}) {
    const Result r = run({cmd, "--help"});
    if (std::string(cmd) == "render" && r.code != 0) continue;  // a build without the renderer
    ASSERT_EQ(r.code, 0) << cmd << ": " << r.err;
    EXPECT_EQ(r.out.find("Excludes:"), std::string::npos) << cmd << ":\n" << r.out;
    EXPECT_EQ(r.out.find("Needs:"), std::string::npos) << cmd << ":\n" << r.out;
    // The output folder is named as the help and docs name it (OUTDIR, OUT, DIR), not TEXT:PATH.
    EXPECT_EQ(r.out.find("TEXT:PATH"), std::string::npos) << cmd << ":\n" << r.out;
    const Result h = run({"help", cmd});
    EXPECT_EQ(h.code, 0) << h.err;
    EXPECT_EQ(h.out, r.out) << cmd;
  }
  const Result c = run({"compare", "--help"});
  EXPECT_NE(
      c.out.find("--json                      print the report as JSON (not with --markdown)"),
      std::string::npos)
      << c.out;
  const Result l = run({"lidar", "--help"});
  EXPECT_NE(l.out.find("(needs --render)"), std::string::npos) << l.out;
  EXPECT_NE(l.out.find("(not with --bench, --render or --world-out)"), std::string::npos) << l.out;
  const Result rh = run({"run", "--help"});
  EXPECT_NE(rh.out.find("-o,--out OUTDIR REQUIRED"), std::string::npos) << rh.out;
  EXPECT_EQ(rh.out.find("TEXT:PATH"), std::string::npos) << rh.out;
  const Result top = run({"help"});
  EXPECT_EQ(top.code, 0);
  EXPECT_EQ(top.out, run({"--help"}).out);
}

// map reports a TSDF time only for a TSDF it built: once "TSDF 0.00 ms" and "tsdf_s": 0.0
// without one, which read as a measured zero (docs/formats.md).
TEST_F(Cli, MapReportsNoTsdfTimeWithoutATsdf) {
  saveWorld(dir_ + "/w.json", worldWithStartInSphere());
  const std::string w = dir_ + "/w.json";
  Result r = run({"map", w, "--voxel-size", "0.5", "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_FALSE(nlohmann::json::parse(r.out).contains("tsdf_s")) << r.out;
  r = run({"map", w, "--voxel-size", "0.5"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("TSDF not built"), std::string::npos) << r.out;
  r = run({"map", w, "--voxel-size", "0.5", "--json", "--tsdf-npy", dir_ + "/t.npy"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(nlohmann::json::parse(r.out).at("tsdf_s").is_number()) << r.out;
  r = run({"map", w, "--voxel-size", "0.5", "--tsdf-npy", dir_ + "/t.npy"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out.find("TSDF not built"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(" ms, total "), std::string::npos) << r.out;
}

// A map no run would plan on (fewer than 4 voxels across an axis of the arena): map and policy
// build it, with one warning saying so (once silent while run refused the same voxel size).
TEST_F(Cli, MapWarnsOfAGridNoRunAccepts) {
  saveWorld(dir_ + "/w.json", worldWithStartInSphere());
  const std::string w = dir_ + "/w.json";
  Result r = run({"map", w, "--voxel-size", "5"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("rmpbench: warning: --voxel-size 5 m leaves "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("rmpbench run refuses fewer than 4"), std::string::npos) << r.err;
  r = run({"map", w, "--voxel-size", "0.5"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err.find("warning"), std::string::npos) << r.err;
  // policy builds the same one map, with the same warning (once silent).
  r = run({"policy", w, "--voxel-size", "5", "--position", "2", "2", "2"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("rmpbench: warning: --voxel-size 5 m leaves "), std::string::npos) << r.err;
}

// A map too large for this host: `map` and `run` refuse it with one memory figure for one world
// and voxel size (mapMemoryBytes; once 9.0 PiB from map and 13.0 PiB from run, the run counting an
// EDT scratch that lives in the ESDF array and map leaving out the TSDF a run builds).
TEST_F(Cli, MapAndRunPrintOneMemoryFigure) {
  ASSERT_EQ(run({"world", "-n", "5", "-o", dir_ + "/w.json"}).code, 0);
  nlohmann::json doc = experiment(1);
  doc["world"] = {{"files", {"w.json"}}};
  doc["map"]["voxel_size"] = 0.0001;
  const std::string exp = write("e.json", doc);
  const std::regex needs("needs ([0-9.e+]+ [KMGTP]?i?B) but only");
  std::smatch m;
  std::vector<std::string> figures;
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"map", dir_ + "/w.json", "--voxel-size", "0.0001"},
        std::vector<std::string>{"map", dir_ + "/w.json", "--voxel-size", "0.0001", "--tsdf-npy",
                                 dir_ + "/t.npy"},
        std::vector<std::string>{"run", exp, "-o", dir_ + "/out", "-q"},
        std::vector<std::string>{"run", exp, "-o", dir_ + "/out", "-q", "--check"}}) {
    const Result r = run(args);
    EXPECT_EQ(r.code, 3) << args[0] << ": " << r.err;
    expectOneLine(r, "voxels at 0.0001 m: needs ");
    ASSERT_TRUE(std::regex_search(r.err, m, needs)) << r.err;
    figures.push_back(m[1]);
  }
  for (const std::string& f : figures)
    EXPECT_EQ(f, figures[0]) << "map, map --tsdf-npy, run, run --check";
  EXPECT_FALSE(fs::exists(dir_ + "/out"));
}

// export --ompl names its files by obstacle count only when the run has several: --help says
// both forms (once only "OMPL benchmark log(s)", and a run.log or run-o50.log... came as a
// surprise).
TEST_F(Cli, ExportHelpSaysHowOmplLogsAreNamed) {
  const Result r = run({"export", "--help"});
  ASSERT_EQ(r.code, 0) << r.err;
  std::string text = r.out;  // CLI11 wraps long texts: one line
  for (size_t i; (i = text.find("\n ")) != std::string::npos;) text.replace(i, 2, " ");
  for (size_t i; (i = text.find("  ")) != std::string::npos;) text.replace(i, 2, " ");
  EXPECT_NE(text.find("-o FILE itself for a run of one count"), std::string::npos) << r.out;
  EXPECT_NE(text.find("<stem>-o<N><ext>"), std::string::npos) << r.out;
}

}  // namespace

// Kills: the table padded in bytes (printf's %-Ns), so a cell with a multi-byte UTF-8 character
// (a unit once written m/s², a symbol) shifted the rest of its row left, and fixed widths, so a
// name over 20 characters (vehicle_thrust_min_mps2) or a long preset list (of rmp-ray's preset)
// pushed its row's doc out of line. Every parameter's default and doc start at the header's
// "default" and "doc" columns, counted in display columns, wherever the table prints them.
TEST_F(Cli, PlannersTableColumnsLineUp) {
  const Result r = run({"planners"});
  ASSERT_EQ(r.code, 0) << r.err;
  const Result j = run({"planners", "--json"});
  ASSERT_EQ(j.code, 0) << j.err;
  const nlohmann::json d = nlohmann::json::parse(j.out);
  std::vector<std::string> lines;
  std::istringstream in(r.out);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  ASSERT_FALSE(lines.empty());
  const std::string& header = lines[0];
  ASSERT_EQ(header.rfind("    parameter ", 0), 0u) << header;
  const size_t default_col = column(header, header.find(" default ") + 1);
  const size_t doc_col = column(header, header.find(" doc") + 1);
  // Each section's rows: from its title line ("rmp-ray: ...", "sim (experiment ...") to the next.
  std::vector<std::pair<std::string, const nlohmann::json*>> sections;
  for (const auto& t : d["planners"])
    sections.emplace_back(t["type"].get<std::string>() + ": ", &t["params"]);
  sections.emplace_back("sim (", &d["sim"]);
  sections.emplace_back("map (", &d["map"]);
  size_t params = 0, docs_seen = 0;
  for (const auto& [title, list] : sections) {
    size_t first = 0, last = lines.size();
    for (size_t i = 1; i < lines.size(); ++i) {
      if (first == 0 && lines[i].rfind(title, 0) == 0) {
        first = i + 1;
      } else if (first != 0 && !lines[i].empty() && lines[i][0] != ' ') {
        last = i;
        break;
      }
    }
    ASSERT_NE(first, 0u) << title;
    for (const auto& p : *list) {
      ++params;
      const std::string name = p.at("name"), doc = p.at("doc");
      std::string value =
          p.at("default").is_string() ? p.at("default").get<std::string>() : p.at("default").dump();
      if (p.contains("unit")) value += " " + p.at("unit").get<std::string>();
      bool found = false;
      for (size_t i = first; i < last && !found; ++i) {
        const std::string& line = lines[i];
        if (line.rfind("    " + name + " ", 0) != 0) continue;  // not the parameter's row
        found = true;
        const size_t at = line.find(" " + value + " ");
        ASSERT_NE(at, std::string::npos) << value << "\n" << line;
        EXPECT_EQ(column(line, at + 1), default_col) << line;
        // Its doc ends the row, or the row's continuation line (a range that ran over).
        for (size_t k = i; k < std::min(i + 2, last); ++k) {
          const std::string& l = lines[k];
          if (l.size() > doc.size() && l.compare(l.size() - doc.size(), doc.size(), doc) == 0 &&
              l[l.size() - doc.size() - 1] == ' ') {
            ++docs_seen;
            EXPECT_EQ(column(l, l.size() - doc.size()), doc_col) << l;
            break;
          }
        }
      }
      EXPECT_TRUE(found) << title << name;
    }
  }
  ASSERT_GT(params, 50u);
  EXPECT_EQ(docs_seen, params);
}

// The table's widths are display columns: a combining mark none, a wide (CJK) character two,
// any other code point one, whatever its bytes; a cell over its column continues the row below.
TEST(TextTable, AlignsByDisplayWidthNotBytes) {
  using rmpbench::cli::displayWidth;
  EXPECT_EQ(displayWidth("m/s^2"), 5u);
  EXPECT_EQ(displayWidth("m/s\u00b2"), 4u);     // 5 bytes
  EXPECT_EQ(displayWidth("-16.6 \u00b0"), 7u);  // 8 bytes
  EXPECT_EQ(displayWidth("\u03b7_rep"), 5u);    // 6 bytes
  EXPECT_EQ(displayWidth("e\u0301"), 1u);       // e + combining acute
  EXPECT_EQ(displayWidth("\u65e5\u672c"), 4u);  // two wide characters, 6 bytes
  EXPECT_EQ(displayWidth("\xff"), 1u);          // not UTF-8: one column, as shown
  EXPECT_EQ(displayWidth("\xe6\x97"), 2u);      // a cut-off sequence: a column a byte
  const std::vector<size_t> widths = {6, 4};
  const std::string a = rmpbench::cli::tableRow({"m/s\u00b2", "x", "doc"}, widths, 2);
  const std::string b = rmpbench::cli::tableRow({"m/s^2", "y", "doc"}, widths, 2);
  EXPECT_EQ(a, "  m/s\u00b2   x    doc");
  EXPECT_EQ(b, "  m/s^2  y    doc");
  EXPECT_EQ(column(a, a.find("doc")), column(b, b.find("doc")));
  EXPECT_EQ(rmpbench::cli::tableRow({"longer-than-6", "x", "doc"}, widths, 0),
            "longer-than-6\n       x    doc");
  EXPECT_EQ(rmpbench::cli::columnWidths({{"\u03b1", "abc"}, {"ab", "\u65e5"}}, {SIZE_MAX, 1}),
            (std::vector<size_t>{2, 1}));
}

// The units of the table in one spelling, ASCII as the CLI's own messages write them (--fov: 500
// deg, m/s^2 of policy and lidar): once m/s² beside m/s^2, and ° beside deg.
TEST_F(Cli, PlannersUnitsInOneSpelling) {
  const Result j = run({"planners", "--json"});
  ASSERT_EQ(j.code, 0) << j.err;
  const nlohmann::json d = nlohmann::json::parse(j.out);
  std::set<std::string> units;
  auto add = [&](const nlohmann::json& params) {
    for (const auto& p : params)
      if (p.contains("unit")) units.insert(p["unit"].get<std::string>());
  };
  for (const auto& t : d["planners"]) add(t["params"]);
  add(d["sim"]);
  add(d["map"]);
  for (const std::string& u : units)
    for (const char c : u) EXPECT_LT(static_cast<unsigned char>(c), 0x80) << "'" << u << "'";
  EXPECT_EQ(units.count("m/s^2"), 1u);
  EXPECT_EQ(units.count("deg"), 1u);
  // esdf's η_damp stays 1/m whatever its `units`: d/ν_damp has none, the velocity is in m/s
  // (docs/method.md §1.4).
  for (const auto& t : d["planners"])
    for (const auto& p : t["params"]) {
      if (p["name"] == "eta_damp") {
        EXPECT_EQ(p.value("unit", ""), "1/m") << t["type"];
      }
    }
}

// The positionals as docs/formats.md names them, "rmpbench compare BASE OUT" (once "base out":
// a user read `out` as a file to write).
TEST_F(Cli, CompareUsageNamesBaseAndOut) {
  const Result r = run({"compare", "--help"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("compare [OPTIONS] BASE OUT\n"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("  OUT TEXT REQUIRED "), std::string::npos) << r.out;
  const std::string formats = slurp(std::string(RMPBENCH_SOURCE_DIR) + "/docs/formats.md");
  EXPECT_NE(formats.find("`rmpbench compare BASE OUT "), std::string::npos);
}

// Kills: reproduce --device gpu without a GPU making DIR (runs/, figures/, logs/,
// reproduce.json) and printing its first stage's progress line before the error.
TEST_F(Cli, ReproduceDeviceGpuWithoutAGpuFailsBeforeMakingDir) {
  const Result probe =
      run({"run", write("e.json", experiment(1)), "-o", dir_ + "/probe", "-q", "--device", "gpu"});
  if (probe.code != 3) GTEST_SKIP() << "a GPU is present";
  const std::string out = dir_ + "/rep";
  const Result r = run({"reproduce", "-o", out, "--quick", "--device", "gpu"});
  EXPECT_EQ(r.code, 3) << r.err;
  expectOneLine(r, "--device gpu: no CUDA GPU available (");
  EXPECT_FALSE(fs::exists(out));
}

// Kills: bench --filter matched against Google Benchmark's own names, which carry suffixes
// (/min_time:0.002/repeats:1): 'rays:16$' printed the library's "Failed to match any
// benchmarks" line before ours and exited 2. The filter is over the JSON rows' names. With 16 and
// 16384 rays the anchor matters: unanchored, 'rays:16' also selects rays:16384.
TEST_F(Cli, BenchFilterAnchoredAtTheEndOfTheCaseName) {
  const std::string out = dir_ + "/bench.json";
  const Result r =
      run({"bench", "--device", "cpu", "--no-maps", "--voxel-size", "0.4", "--rays", "16", "16384",
           "--repetitions", "1", "--min-time", "0.002", "--filter", "rays:16$", "--json", out});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err.find("Failed to match"), std::string::npos) << r.err;
  const nlohmann::json j = nlohmann::json::parse(slurp(out));
  ASSERT_EQ(j.at("cpu").at("single_query").size(), 1u) << j.dump(2);
  EXPECT_EQ(j["cpu"]["single_query"][0].at("name"), "cpu/single_query/voxel_m:0.4/rays:16");
  // Only 16-ray cases anywhere in the file (no rays:16384 row in another group either).
  EXPECT_EQ(slurp(out).find("rays:16384"), std::string::npos) << j.dump(2);
  // The unanchored filter selects both: what the anchor is for.
  const Result both =
      run({"bench", "--device", "cpu", "--no-maps", "--voxel-size", "0.4", "--rays", "16", "16384",
           "--repetitions", "1", "--min-time", "0.002", "--filter", "rays:16", "--json", out});
  ASSERT_EQ(both.code, 0) << both.err;
  EXPECT_EQ(nlohmann::json::parse(slurp(out)).at("cpu").at("single_query").size(), 2u);
  // The negative filter: every case but that one.
  const Result neg =
      run({"bench", "--device", "cpu", "--no-maps", "--voxel-size", "0.4", "--rays", "16", "16384",
           "--repetitions", "1", "--min-time", "0.002", "--filter", "-rays:16$", "--json", out});
  ASSERT_EQ(neg.code, 0) << neg.err;
  const nlohmann::json n = nlohmann::json::parse(slurp(out));
  ASSERT_EQ(n.at("cpu").at("single_query").size(), 1u) << n.dump(2);
  EXPECT_EQ(n["cpu"]["single_query"][0].at("name"), "cpu/single_query/voxel_m:0.4/rays:16384");
}

// --resume of an OUT that holds no run (a typo, or a preempted array task that never began): one
// note on stderr, then every trial runs, exit 0 (once silent: a typo re-ran everything).
TEST_F(Cli, ResumeOfNoRunNotesIt) {
  const Result r =
      run({"run", write("e.json", experiment(2)), "-o", dir_ + "/nodir/out", "-q", "--resume"});
  EXPECT_EQ(r.code, 0) << r.err;
  expectOneLine(r, "rmpbench: note: --resume: " + dir_ +
                       "/nodir/out holds no run (no such folder); running all 2 trials\n");
  EXPECT_EQ(lineCount(dir_ + "/nodir/out/trials.jsonl"), 2u);
  fs::create_directories(dir_ + "/empty");
  const Result e =
      run({"run", write("e.json", experiment(1)), "-o", dir_ + "/empty", "-q", "--resume"});
  EXPECT_EQ(e.code, 0) << e.err;
  expectOneLine(
      e, "--resume: " + dir_ + "/empty holds no run (no trials.jsonl); running its 1 trial\n");
}

// --check: everything a run checks, nothing written (submit.sh's check; once --limit-trials 0,
// which wrote OUT and reported an incomplete run).
TEST_F(Cli, CheckWritesNothing) {
  const std::string exp = write("e.json", experiment(2));
  const Result r = run({"run", exp, "-o", dir_ + "/out", "-q", "--check"});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, "check: " + exp + " would run 2 of 2 trials; nothing written\n");
  EXPECT_EQ(r.err, "");
  EXPECT_FALSE(fs::exists(dir_ + "/out"));
  // One trial is "1 trial" (once "would run 1 of 1 trials").
  const std::string one = write("one.json", experiment(1));
  EXPECT_EQ(run({"run", one, "-o", dir_ + "/out", "-q", "--check"}).out,
            "check: " + one + " would run 1 of 1 trial; nothing written\n");
  nlohmann::json bad = experiment(1);
  bad["map"]["voxel_size"] = 20;
  const Result b = run({"run", write("bad.json", bad), "-o", dir_ + "/out", "-q", "--check"});
  EXPECT_EQ(b.code, 2);
  expectOneLine(b, "map.voxel_size: 20 m leaves 1 voxel");
  EXPECT_FALSE(fs::exists(dir_ + "/out"));
}

// --check --resume says what the resume would do, as run --resume does: trials done and left,
// the notes of what it would drop, a note for an OUT that holds no run (once only "would run N
// of M trials", the resume not mentioned).
TEST_F(Cli, CheckOfAResumeSaysWhatItWouldDo) {
  const std::string exp = write("e.json", experiment(3));
  const std::string out = dir_ + "/out";
  ASSERT_EQ(run({"run", exp, "-o", out, "-q", "--limit-trials", "2"}).code, 0);
  Result r = run({"run", exp, "-o", out, "-q", "--check", "--resume"});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, "check: " + exp + " would run 1 of 3 trials (--resume of " + out +
                       ": 2 done, 1 left); nothing written\n");
  EXPECT_EQ(r.err, "");
  EXPECT_EQ(lineCount(out + "/trials.jsonl"), 2u);
  ASSERT_EQ(run({"run", exp, "-o", out, "-q", "--resume"}).code, 0);
  std::ofstream(out + "/trials.jsonl", std::ios::app) << "{\"cut off\n";
  r = run({"run", exp, "-o", out, "-q", "--check", "--resume"});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, "check: " + exp + " would run 0 of 3 trials (--resume of " + out +
                       ": 3 done, 0 left: nothing to run); nothing written\n");
  expectOneLine(r, "[check] resume would find: 1 unreadable line in " + out +
                       "/trials.jsonl (line 4): dropped, its trial is redone\n");
  EXPECT_EQ(lineCount(out + "/trials.jsonl"), 4u) << "the check drops nothing";
  r = run({"run", exp, "-o", dir_ + "/none", "-q", "--check", "--resume"});
  EXPECT_EQ(r.code, 0) << r.err;
  expectOneLine(r, "rmpbench: note: --resume: " + dir_ +
                       "/none holds no run (no such folder); a run would run all 3 trials\n");
  EXPECT_FALSE(fs::exists(dir_ + "/none"));
}

// A stop while the first world's map is built (OUT made, no trial finished): the run removes the
// OUT it made and writes nothing (once exit 130 with "0 of 1 trials saved", leaving OUT with
// experiment.json, summary.json and an empty trials.jsonl). The map (0.04 m voxels, 260³) takes
// far longer than the signal's way here, so no trial can finish in between.
TEST_F(Cli, StopDuringTheFirstMapWritesNothing) {
  nlohmann::json doc = experiment(1);
  doc["map"]["voxel_size"] = 0.04;
  const std::string exp = write("e.json", doc);
  const std::string out = dir_ + "/made/out";
  const pid_t pid = start({"run", exp, "-o", out, "-q", "--threads", "1"});
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (!fs::exists(out + "/experiment.json") && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  ::kill(pid, SIGINT);
  const Result r = wait(pid);
  EXPECT_EQ(r.code, 130) << r.err;
  expectOneLine(r, "rmpbench: interrupted before any trial ran; nothing written\n");
  EXPECT_FALSE(fs::exists(dir_ + "/made")) << "the folders the run made are gone";

  // An OUT that existed is kept, with the run's records of 0 trials.
  fs::create_directories(dir_ + "/given");
  const pid_t given = start({"run", exp, "-o", dir_ + "/given", "-q", "--threads", "1"});
  while (!fs::exists(dir_ + "/given/experiment.json") &&
         std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  ::kill(given, SIGINT);
  const Result g = wait(given);
  EXPECT_EQ(g.code, 130) << g.err;
  expectOneLine(g, "0 of 1 trial saved");
  EXPECT_TRUE(fs::exists(dir_ + "/given/summary.json"));
}

// The docs name every command-line option and every declared parameter (the repository's docs
// are the reference a cloner has): each option that `rmpbench help CMD` lists appears in the
// command's part of docs/architecture.md "Command-line reference", and each parameter that
// `rmpbench planners --json` declares (planner types, sim, map) in docs/method.md. Kills an
// option or parameter added without its line in the docs.
TEST_F(Cli, DocsNameEveryOption) {
  const std::string arch = slurp(std::string(RMPBENCH_SOURCE_DIR) + "/docs/architecture.md");
  const std::string method = slurp(std::string(RMPBENCH_SOURCE_DIR) + "/docs/method.md");
  const size_t ref = arch.find("\n## Command-line reference\n");
  ASSERT_NE(ref, std::string::npos);
  const std::string reference = arch.substr(ref);
  // `--name` as a whole option name: not the start of a longer one (--moving-speed-m...).
  auto names = [](const std::string& text, const std::string& opt) {
    const auto word = [](char c) {
      return std::isalnum(static_cast<unsigned char>(c)) || c == '-';
    };
    for (size_t at = text.find(opt); at != std::string::npos; at = text.find(opt, at + 1)) {
      const size_t end = at + opt.size();
      if ((at == 0 || !word(text[at - 1])) && (end == text.size() || !word(text[end]))) return true;
    }
    return false;
  };
  const Result top = run({"--help"});
  ASSERT_EQ(top.code, 0) << top.err;
  const std::regex command_line(R"(^  ([a-z]+) +\S)");
  const std::regex option_line(R"(^  (?:-[a-zA-Z],)?--([a-z][a-z0-9-]*))");
  std::vector<std::string> commands;
  std::istringstream top_lines(top.out.substr(top.out.find("Subcommands:")));
  for (std::string line; std::getline(top_lines, line);) {
    std::smatch m;
    if (std::regex_search(line, m, command_line)) commands.push_back(m[1]);
  }
  EXPECT_GE(commands.size(), 12u) << top.out;
  for (const std::string& cmd : commands) {
    const size_t head = reference.find("\n### `rmpbench " + cmd);
    ASSERT_NE(head, std::string::npos) << "no '### `rmpbench " << cmd << "' in the reference";
    const size_t next = reference.find("\n##", head + 1);
    const std::string part = reference.substr(head, next == std::string::npos ? next : next - head);
    const Result help = run({"help", cmd});
    ASSERT_EQ(help.code, 0) << help.err;
    std::istringstream lines(help.out);
    size_t options = 0;
    for (std::string line; std::getline(lines, line);) {
      std::smatch m;
      if (!std::regex_search(line, m, option_line) || m[1] == "help") continue;
      ++options;
      EXPECT_TRUE(names(part, "--" + m[1].str())) << "rmpbench " << cmd << " --" << m[1];
    }
    EXPECT_GT(options, 0u) << cmd;
  }

  const Result j = run({"planners", "--json"});
  ASSERT_EQ(j.code, 0) << j.err;
  const nlohmann::json d = nlohmann::json::parse(j.out);
  auto documented = [&](const std::string& name) {
    return method.find("`" + name + "`") != std::string::npos ||
           method.find("." + name + "`") != std::string::npos;
  };
  size_t params = 0;
  for (const auto& t : d["planners"])
    for (const auto& p : t["params"]) {
      ++params;
      EXPECT_TRUE(documented(p["name"])) << t["type"] << "." << p["name"];
    }
  for (const char* block : {"sim", "map"})
    for (const auto& p : d[block]) {
      ++params;
      EXPECT_TRUE(documented(p["name"])) << block << "." << p["name"];
    }
  EXPECT_GT(params, 50u);
}

// The defaults docs/method.md states in its parameter tables are the code's: every row of the
// form "| `name` | ... |" in the tables below compares its value column with the default that
// `rmpbench planners --json` declares (or a preset's value). Kills a default changed in the
// code whose table still shows the old one (method.md §6.2 once gave CHOMP's default waypoints
// as 200 where the default preset has 198).
TEST_F(Cli, DocsDefaultsAreTheCodes) {
  const std::string method = slurp(std::string(RMPBENCH_SOURCE_DIR) + "/docs/method.md");
  const Result j = run({"planners", "--json"});
  ASSERT_EQ(j.code, 0) << j.err;
  const nlohmann::json d = nlohmann::json::parse(j.out);
  auto paramsOf = [&](const std::string& type) {
    for (const auto& t : d["planners"])
      if (t["type"] == type) return t["params"];
    ADD_FAILURE() << "no planner type " << type;
    return nlohmann::json::array();
  };
  // name -> value: the declared defaults, or the values of one preset of parameter `preset`.
  auto defaults = [](const nlohmann::json& params) {
    std::map<std::string, nlohmann::json> m;
    for (const auto& p : params) m[p["name"]] = p["default"];
    return m;
  };
  auto preset = [](const nlohmann::json& params, const std::string& param, const std::string& n) {
    std::map<std::string, nlohmann::json> m;
    for (const auto& p : params)
      if (p["name"] == param)
        for (const auto& [k, v] : p.at("presets").at(n).items()) m[k] = v;
    return m;
  };
  // The cells of a table row, split at '|' but not at an escaped "\|".
  auto cells = [](const std::string& line) {
    std::vector<std::string> out;
    std::string cur;
    for (size_t i = 1; i < line.size(); ++i) {
      if (line[i] == '|' && line[i - 1] != '\\') {
        out.push_back(cur);
        cur.clear();
      } else {
        cur += line[i];
      }
    }
    for (auto& c : out) {
      c.erase(0, c.find_first_not_of(' '));
      c.erase(c.find_last_not_of(' ') + 1);
    }
    return out;
  };
  // A cell's value: its first word without backticks, a degree sign or a trailing ';'; the
  // powers of ten as the tables write them (10⁻¹²).
  auto value = [](std::string c) {
    c.erase(std::remove(c.begin(), c.end(), '`'), c.end());
    c = c.substr(0, c.find(' '));
    for (const std::string tail : {"°", ";", ","})
      if (c.size() > tail.size() && c.compare(c.size() - tail.size(), tail.size(), tail) == 0)
        c.erase(c.size() - tail.size());
    for (const auto& [text, num] : std::vector<std::pair<std::string, std::string>>{
             {"10⁻¹²", "1e-12"}, {"10⁻⁴", "1e-4"}, {"10⁻³", "1e-3"}})
      if (c == text) c = num;
    return c;
  };
  auto section = [&](const std::string& from, const std::string& to) {
    const size_t a = method.find(from);
    EXPECT_NE(a, std::string::npos) << from;
    const size_t b = method.find(to, a == std::string::npos ? 0 : a);
    EXPECT_NE(b, std::string::npos) << to;
    if (a == std::string::npos || b == std::string::npos) return std::string();
    return method.substr(a, b - a);
  };
  size_t compared = 0;
  auto check = [&](const std::string& where, const std::string& text, size_t column,
                   const std::map<std::string, nlohmann::json>& want) {
    std::istringstream lines(text);
    for (std::string line; std::getline(lines, line);) {
      if (line.rfind("| `", 0) != 0) continue;
      const std::vector<std::string> c = cells(line);
      if (c.size() <= column || c[0].size() < 3 || c[0].front() != '`' || c[0].back() != '`')
        continue;
      const std::string name = c[0].substr(1, c[0].size() - 2);
      const auto it = want.find(name);
      if (it == want.end()) continue;
      ++compared;
      const std::string doc = value(c[column]);
      const nlohmann::json& code = it->second;
      if (code.is_number()) {
        char* end = nullptr;
        const double x = std::strtod(doc.c_str(), &end);
        EXPECT_TRUE(end && *end == '\0' && !doc.empty() &&
                    std::abs(x - code.get<double>()) <=
                        1e-9 * std::max(1.0, std::abs(code.get<double>())))
            << where << ": " << name << " is " << code << " in the code, '" << doc
            << "' in docs/method.md";
      } else if (code.is_boolean()) {
        EXPECT_EQ(doc, code.get<bool>() ? "true" : "false") << where << ": " << name;
      } else {
        EXPECT_EQ(doc, code.get<std::string>()) << where << ": " << name;
      }
    }
  };
  std::map<std::string, nlohmann::json> sim;
  for (const auto& p : d["sim"]) sim[p["name"]] = p["default"];
  const nlohmann::json rmp = paramsOf("rmp-ray"), chomp = paramsOf("chomp"),
                       ompl = paramsOf("ompl"), lidar = paramsOf("lidar");
  check("§5.1", section("### 5.1 State", "### 5.2 "), 1, sim);
  check("§4", section("## 4. Raycasting", "### 4.1 "), 1, defaults(rmp));
  const std::string table19 = section("### 1.9 Parameter table", "### 1.10 ");
  check("§1.9 paper", table19, 3, defaults(rmp));  // paper: rmp-ray's default preset
  check("§1.9 reference", table19, 4, preset(rmp, "preset", "reference"));
  const std::string table62 = section("### 6.2 Settings", "### 6.3 ");
  check("§6.2 reference", table62, 2, defaults(chomp));  // reference: chomp's default preset
  check("§6.2 ours", table62, 3, preset(chomp, "preset", "ours"));
  check("§6.4", section("### 6.4 Sampling", "### 6.5 "), 2, defaults(ompl));
  const std::string table71 = section("### 7.1 Sensors", "### 7.2 ");
  check("§7.1 os1-64", table71, 1, preset(lidar, "sensor", "os1-64"));
  check("§7.1 os0-128", table71, 2, preset(lidar, "sensor", "os0-128"));
  check("§7.1 generic", table71, 3, preset(lidar, "sensor", "generic"));
  EXPECT_GE(compared, 80u);
}

// Counts with the noun in the right number (once "1 obstacles (0 spheres, 1 boxes, ...)").
TEST_F(Cli, WorldCountsReadInTheRightNumber) {
  const Result r = run({"world", "-n", "1", "-s", "3", "-o", dir_ + "/w.json"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find(": reference world, seed 3, 1 obstacle (0 spheres, 1 box, 0 csg nodes), "
                       "1 primitive, 0 moving, 0 rejected draws, walls on"),
            std::string::npos)
      << r.out;
}

// The largest voxel size the run's check accepts, from the same function (once only "refuses
// fewer than 4": the 10 m arena takes <= 3.33333 m, which no message said).
TEST_F(Cli, CoarseGridWarningGivesTheLargestAcceptedSize) {
  saveWorld(dir_ + "/w.json", worldWithStartInSphere());
  for (const char* cmd : {"map", "policy"}) {
    std::vector<std::string> args = {cmd, dir_ + "/w.json", "--voxel-size", "5"};
    if (std::string(cmd) == "policy") args.insert(args.end(), {"--position", "5", "5", "5"});
    const Result r = run(args);
    ASSERT_EQ(r.code, 0) << r.err;
    expectOneLine(r,
                  "rmpbench: warning: --voxel-size 5 m leaves 2 voxels across the arena's "
                  "shortest axis (10 m); rmpbench run refuses fewer than 4 (it accepts a voxel "
                  "size <= 3.33333 m here)\n");
  }
}

// Why a position is occupied (once "inside an obstacle" for (0, 0, 0) of a world without walls,
// with 0 rays hit and no obstacle force): the bounds' surface counts as occupied.
TEST_F(Cli, PolicySaysWhyThePositionIsOccupied) {
  World w = worldWithStartInSphere();  // no walls, a sphere at (2, 2, 2)
  saveWorld(dir_ + "/w.json", w);
  w.wall_thickness_m = 0.2;
  saveWorld(dir_ + "/walls.json", w);
  const auto warning = [&](const std::string& world, const std::vector<std::string>& at) {
    std::vector<std::string> args = {"policy", dir_ + "/" + world, "--voxel-size", "0.5",
                                     "--position"};
    args.insert(args.end(), at.begin(), at.end());
    const Result r = run(args);
    EXPECT_EQ(r.code, 0) << r.err;
    return r.err;
  };
  EXPECT_EQ(warning("w.json", {"0", "0", "0"}),
            "rmpbench: warning: the position is on the arena's boundary (x = 0 m), which counts "
            "as occupied (a world without walls is closed at its bounds)\n");
  EXPECT_EQ(warning("w.json", {"5", "10", "5"}),
            "rmpbench: warning: the position is on the arena's boundary (y = 10 m), which counts "
            "as occupied (a world without walls is closed at its bounds)\n");
  EXPECT_EQ(warning("walls.json", {"5", "5", "0.1"}),
            "rmpbench: warning: the position is inside a wall (z = 0.1 m; the walls are 0.2 m "
            "thick inside the bounds 0 to 10 m)\n");
  EXPECT_EQ(warning("w.json", {"2", "2", "2.2"}),
            "rmpbench: warning: the position is inside an obstacle\n");
  EXPECT_EQ(warning("w.json", {"5", "5", "5"}), "");
}

// A stored path of a sweep is named with its point, as export names it (once "esdf (success)"
// for each of the two points alike).
TEST_F(Cli, RenderOfASweepRunNamesEachPathsPoint) {
  nlohmann::json doc = experiment(1);
  doc["output"] = {{"paths", true}};
  doc["sweep"] = {{"esdf.alpha", {5, 10}}};
  const std::string out = dir_ + "/out";
  ASSERT_EQ(run({"run", write("e.json", doc), "-o", out, "-q"}).code, 0);
  const Result r = run({"render", "--run", out, "--trial", "esdf|o20-s0", "-o", dir_ + "/r.png",
                        "--size", "64", "64", "--samples", "1"});
  if (r.err.find("unknown command 'render'") != std::string::npos) GTEST_SKIP() << r.err;
  ASSERT_EQ(r.code, 0) << r.err;
  for (const std::string name : {"esdf[alpha=5] ", "esdf[alpha=10] "})  // each a line's start
    EXPECT_TRUE(r.out.rfind(name, 0) == 0 || r.out.find("\n" + name) != std::string::npos)
        << name << "\n"
        << r.out;
  EXPECT_NE(r.out.find(", 1 sample, "), std::string::npos) << r.out;
}

// A sweep's trial at one point: --trial PLANNER[POINT]|WORLD, the name its path is printed with
// (once only PLANNER|WORLD, every point at once); a point the planner did not run at is one line
// naming the points it ran at.
TEST_F(Cli, RenderPicksOneSweepPointByItsName) {
  nlohmann::json doc = experiment(1);
  doc["output"] = {{"paths", true}};
  doc["sweep"] = {{"esdf.alpha", {5, 10}}};
  const std::string out = dir_ + "/out";
  ASSERT_EQ(run({"run", write("e.json", doc), "-o", out, "-q"}).code, 0);
  const Result r = run({"render", "--run", out, "--trial", "esdf[alpha=10]|o20-s0", "-o",
                        dir_ + "/r.png", "--size", "64", "64", "--samples", "1"});
  if (r.err.find("unknown command 'render'") != std::string::npos) GTEST_SKIP() << r.err;
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out.rfind("esdf[alpha=10] ", 0), 0u) << r.out;
  EXPECT_EQ(r.out.find("esdf[alpha=5]"), std::string::npos) << r.out;
  const Result bad = run({"render", "--run", out, "--trial", "esdf[alpha=7]|o20-s0", "-o",
                          dir_ + "/bad.png", "--size", "64", "64", "--samples", "1"});
  EXPECT_EQ(bad.code, 2);
  expectOneLine(bad,
                "--trial esdf[alpha=7]|o20-s0: planner esdf has no trial at the sweep point "
                "alpha=7 in " +
                    out + "/trials.jsonl (its trials of o20-s0: esdf[alpha=10], esdf[alpha=5])");
  EXPECT_FALSE(fs::exists(dir_ + "/bad.png"));
}

// A new user's spellings of a point: the experiment's full keys, another order, spaces, and a
// subset of a two-axis point (each refused once: only 'esdf[alpha=10,map.voxel_size=0.2]' drew).
TEST_F(Cli, RenderPicksSweepPointsByAnySpellingOfTheirValues) {
  nlohmann::json doc = experiment(1);
  doc["output"] = {{"paths", true}};
  doc["sweep"] = {{"esdf.alpha", {5, 10}}, {"map.voxel_size", {0.2, 0.25}}};
  const std::string out = dir_ + "/out";
  ASSERT_EQ(run({"run", write("e.json", doc), "-o", out, "-q"}).code, 0);
  const auto drawn = [&](const std::string& planner) {
    const Result r = run({"render", "--run", out, "--trial", planner + "|o20-s0", "-o",
                          dir_ + "/r.png", "--size", "64", "64", "--samples", "1"});
    EXPECT_EQ(r.code, 0) << planner << ": " << r.err;
    std::vector<std::string> names;
    std::istringstream lines(r.out);
    for (std::string line; std::getline(lines, line);)
      if (line.rfind("esdf[", 0) == 0) names.push_back(line.substr(0, line.find(' ')));
    std::sort(names.begin(), names.end());
    return names;
  };
  const Result probe = run({"render", "--run", out, "--trial", "esdf|o20-s0", "-o", dir_ + "/p.png",
                            "--size", "64", "64", "--samples", "1"});
  if (probe.err.find("unknown command 'render'") != std::string::npos) GTEST_SKIP() << probe.err;
  using V = std::vector<std::string>;
  const V one = {"esdf[alpha=10,map.voxel_size=0.2]"};
  EXPECT_EQ(drawn("esdf[alpha=10,map.voxel_size=0.2]"), one);
  EXPECT_EQ(drawn("esdf[esdf.alpha=10,map.voxel_size=0.2]"), one);
  EXPECT_EQ(drawn("esdf[map.voxel_size=0.2,alpha=10]"), one);
  EXPECT_EQ(drawn("esdf[map.voxel_size=0.2 esdf.alpha=10]"), one);
  EXPECT_EQ(drawn("esdf[alpha=10]"),
            V({"esdf[alpha=10,map.voxel_size=0.25]", "esdf[alpha=10,map.voxel_size=0.2]"}));
  EXPECT_EQ(drawn("esdf").size(), 4u);
  const Result bad = run({"render", "--run", out, "--trial", "esdf[alpha=7]|o20-s0", "-o",
                          dir_ + "/bad.png", "--size", "64", "64", "--samples", "1"});
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("planner esdf has no trial at the sweep point alpha=7"), std::string::npos)
      << bad.err;
}

// Kills: render --run reading a run's world files relative to the current directory (the run
// read them beside its experiment file: "cannot read world file './w.json'") and drawing a world
// file edited since the run; and "ids look like o100-s7" for a run of file worlds.
TEST_F(Cli, RenderOfARunReadsItsWorldFilesAsTheRunDid) {
  ASSERT_EQ(run({"world", "-n", "5", "--seed", "3", "-o", dir_ + "/w.json"}).code, 0);
  nlohmann::json doc = experiment(1);
  doc["world"] = {{"files", {"w.json"}}};
  doc["planners"] = {{{"type", "esdf"}}};
  doc["output"] = {{"paths", true}};
  const std::string out = dir_ + "/out";
  ASSERT_EQ(run({"run", write("e.json", doc), "-o", out, "-q"}).code, 0);
  const auto render = [&](const std::string& trial) {
    return run({"render", "--run", out, "--trial", trial, "-o", dir_ + "/r.png", "--size", "64",
                "64", "--samples", "1"});
  };
  const Result ok = render("esdf|w.json");
  if (ok.err.find("unknown command 'render'") != std::string::npos) GTEST_SKIP() << ok.err;
  EXPECT_EQ(ok.code, 0) << ok.err;
  const Result other = render("esdf|o20-s0");
  EXPECT_EQ(other.code, 2);
  EXPECT_NE(other.err.find("(its worlds: w.json)"), std::string::npos) << other.err;
  ASSERT_EQ(run({"world", "-n", "6", "--seed", "4", "-o", dir_ + "/w.json"}).code, 0);
  const Result edited = render("esdf|w.json");
  EXPECT_EQ(edited.code, 2);
  expectOneLine(edited, out + "/experiment.json: its document now resolves to experiment ");
  EXPECT_NE(edited.err.find("(a world file changed since the run"), std::string::npos)
      << edited.err;
}

// A count meets its noun in the right number: the progress line of a run of one trial (once
// "[run] 1/1 trials").
TEST_F(Cli, TheProgressLineOfOneTrialSaysTrial) {
  const Result r = run({"run", write("e.json", experiment(1)), "-o", dir_ + "/out"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("[run] 1/1 trial  "), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("1/1 trials"), std::string::npos) << r.err;
}

// Kills: a run whose output pipe closes dying of SIGPIPE (exit 141) at its first line, with no
// summary (`rmpbench run E -o OUT | head -1`). docs/architecture.md "Errors": the output is
// dropped, the run goes on to its summary and its usual exit code.
TEST_F(Cli, AClosedOutputPipeCostsTheOutputNotTheRun) {
  const std::string out = dir_ + "/out";
  const pid_t pid = rmpbench::test::startChild(
      RMPBENCH_BIN, {"run", write("e.json", experiment(3)), "-o", out, "--threads", "1"}, dir_, [] {
        int fds[2];
        if (::pipe(fds) != 0) ::_exit(126);
        ::close(fds[0]);  // no reader: every write fails (SIGPIPE, EPIPE)
        ::dup2(fds[1], 1);
        ::dup2(fds[1], 2);
        ::close(fds[1]);
      });
  const Result r = wait(pid);
  EXPECT_EQ(r.code, 0);
  ASSERT_TRUE(fs::exists(out + "/summary.json"));
  const auto summary = nlohmann::json::parse(slurp(out + "/summary.json"));
  EXPECT_TRUE(summary["complete"].get<bool>()) << summary.dump();
  EXPECT_EQ(summary["trials_saved"], 3);
  EXPECT_EQ(lineCount(out + "/trials.jsonl"), 3u);
}

// Kills: a stop that waits for the read of a large world file to end (a world of a million
// obstacles took minutes to read and a Ctrl-C was seen only after it). The world here is cut
// short at its end: read whole, it is a malformed file (exit 2); the pending stop ends the read
// long before (exit 130, the run's usual line).
TEST_F(Cli, AStopEndsTheReadOfALargeWorld) {
  const std::string w = dir_ + "/w.json";
  ASSERT_EQ(run({"world", "--obstacles", "3000", "--seed", "1", "-o", w}).code, 0);
  fs::resize_file(w, fs::file_size(w) - 3);
  nlohmann::json doc = experiment(1);
  doc["world"] = {{"files", {"w.json"}}};
  const std::string e = write("e.json", doc);
  const Result bad = run({"run", e, "-o", dir_ + "/out", "-q"});
  EXPECT_EQ(bad.code, 2);
  expectOneLine(bad, "malformed JSON");
  const Result r = wait(startInterrupted({"run", e, "-o", dir_ + "/out", "-q"}));
  EXPECT_EQ(r.code, 130) << r.err;
  expectOneLine(r, "rmpbench: interrupted before any trial ran; nothing written");
  EXPECT_FALSE(fs::exists(dir_ + "/out"));
}

// Kills: a render of a world with moving obstacles that draws them at t = 0 without saying so
// (a path then stops in free space next to the static ones): the line "obstacles at t = 0 s; N
// of them move" on stdout (and in the legend); none for a static world.
TEST_F(Cli, RenderOfMovingObstaclesSaysTheyAreDrawnAtTimeZero) {
  const std::string m = dir_ + "/m.json", s = dir_ + "/s.json";
  const Result made =
      run({"world", "--obstacles", "30", "--seed", "7", "--moving-fraction", "0.2", "-o", m});
  ASSERT_EQ(made.code, 0) << made.err;
  std::smatch g;
  ASSERT_TRUE(std::regex_search(made.out, g, std::regex(", (\\d+) moving,"))) << made.out;
  ASSERT_NE(g[1].str(), "0") << made.out;
  ASSERT_EQ(run({"world", "--obstacles", "30", "--seed", "7", "-o", s}).code, 0);
  const std::vector<std::string> small = {"--no-paths", "--size", "64", "64", "--samples", "1"};
  std::vector<std::string> args = {"render", m, "-o", dir_ + "/m.png"};
  args.insert(args.end(), small.begin(), small.end());
  const Result r = run(args);
  if (r.err.find("unknown command 'render'") != std::string::npos) GTEST_SKIP() << r.err;
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("obstacles at t = 0 s; " + g[1].str() + " of them move\n"),
            std::string::npos)
      << r.out;
  args = {"render", s, "-o", dir_ + "/s.png"};
  args.insert(args.end(), small.begin(), small.end());
  const Result st = run(args);
  ASSERT_EQ(st.code, 0) << st.err;
  EXPECT_EQ(st.out.find("of them move"), std::string::npos) << st.out;
}
