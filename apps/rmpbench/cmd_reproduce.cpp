// rmpbench reproduce [-o DIR] [--device auto|cpu|gpu] [--seeds N] [--quick] [--lidar-only]:
// the paper's protocol end to end (docs/reproduce.md): the experiments of
// experiments/paper/protocol.json through runExperiment (resumed when DIR already holds them),
// the evaluation-rate benchmark
// (`rmpbench bench`), the LiDAR stage (`rmpbench lidar`: closed loop per scenario and sensor
// variant, the scan figures, the beam-policy rate benchmark), renders of stored paths (`rmpbench
// render --run`), the plots and the Halton figure (scripts/plot_*.py), then DIR/REPORT.md
// (scripts/report_paper.py). Re-running continues
// where it stopped; stages whose output exists are skipped. Exit codes: 0 done, 1 a stage failed,
// 2 bad input, 130 interrupted (the message says how to continue).
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli_checks.h"
#include "commands.h"
#include "rmpbench/core/atomic_file.h"
#include "rmpbench/core/counted.h"
#include "rmpbench/core/error.h"
#include "rmpbench/core/json_check.h"
#include "rmpbench/core/system.h"
#include "rmpbench/experiment/runner.h"
#include "rmpbench/experiment/world_files.h"
#include "rmpbench/map/voxel_map.h"
#include "stop_signals.h"

#if defined(RMPBENCH_WITH_CUDA)
#include "rmpbench/cuda/gpu.h"
#endif

extern char** environ;

namespace rmpbench::cli {

namespace {

namespace fs = std::filesystem;

std::atomic<bool>& g_stop = stopRequested();  // the stop shared with run (stop_signals.h)

struct Options {
  std::string out_dir = "reproduce";
  std::string device = "auto";
  int seeds = 0;  // 0 = the protocol's
  bool quick = false;
  int threads = 0;
  std::string protocol;  // default: <source>/experiments/paper/protocol.json
  std::string python = "/usr/bin/python3";
  bool quiet = false;
  bool lidar_only = false;  // only the LiDAR stage and the report, on a DIR that holds the rest
  bool force = false;       // plan a stage again whose trials.jsonl.gz stands alone
  bool allow_other_build = false;  // resume stage runs another build wrote (run's flag)
};

/// The repository root: $RMPBENCH_SOURCE_DIR, else the one this binary was configured from.
std::string sourceDir() {
  if (const char* e = std::getenv("RMPBENCH_SOURCE_DIR"); e != nullptr && *e) return e;
#ifdef RMPBENCH_SOURCE_DIR_DEFAULT
  return RMPBENCH_SOURCE_DIR_DEFAULT;
#else
  return ".";
#endif
}

std::string selfExe() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string("rmpbench") : p.string();
}

std::string commandLine(const Options& o) {
  // The tests' tiny protocol is part of the settings a DIR was made with: say it, or the line
  // printed would be refused.
  const char* tiny = std::getenv("RMPBENCH_REPRODUCE_TINY");
  std::string s =
      std::string(tiny && std::string(tiny) == "1" ? "RMPBENCH_REPRODUCE_TINY=1 " : "") +
      "rmpbench reproduce -o " + o.out_dir + " --device " + o.device;
  if (o.seeds > 0) s += " --seeds " + std::to_string(o.seeds);
  if (o.quick) s += " --quick";
  if (o.lidar_only) s += " --lidar-only";
  return s;
}

[[noreturn]] void interrupted(const Options& o, const std::string& stage) {
  std::fprintf(stderr,
               "rmpbench: reproduce interrupted during %s; what is done is kept. Continue with: "
               "%s\n",
               stage.c_str(), commandLine(o).c_str());
  std::exit(130);
}

/// Starts argv with the file actions `fa` in its own process group, registered for the stop
/// (stop_signals.h: a stop reaches each child once, also when sent to reproduce alone); returns
/// the child's pid, or -1 if it could not be started.
pid_t spawnRegistered(const std::vector<std::string>& argv, posix_spawn_file_actions_t& fa) {
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  sigset_t none;
  sigemptyset(&none);
  posix_spawnattr_setsigmask(&attr, &none);  // not the mask of the guard below
  posix_spawnattr_setpgroup(&attr, 0);       // a group of its own, led by the child
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETPGROUP);
  ChildGuard guard;
  pid_t pid = 0;
  const int err = posix_spawn(&pid, args[0], &fa, &attr, args.data(), environ);
  posix_spawnattr_destroy(&attr);
  if (err != 0) return -1;
  guard.add(pid);
  return pid;
}

/// Runs argv with stdout and stderr appended to `log`; returns the exit status (128 + signal
/// when killed).
int runChild(const std::vector<std::string>& argv, const std::string& log) {
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);  // no terminal to read
  posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  const pid_t pid = spawnRegistered(argv, fa);
  posix_spawn_file_actions_destroy(&fa);
  if (pid < 0) return 127;
  int status = 0;
  pid_t got = 0;
  while ((got = waitpid(pid, &status, 0)) < 0 && errno == EINTR) {
  }
  removeChild(pid);
  if (got < 0) return 127;
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return WEXITSTATUS(status);
}

/// Starts argv with stdout to `out` (truncated; "" = the log) and stderr appended to `log`;
/// returns the child's pid, or -1 if it could not be started.
pid_t spawnChild(const std::vector<std::string>& argv, const std::string& out,
                 const std::string& log) {
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);  // no terminal to read
  posix_spawn_file_actions_addopen(&fa, 2, log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  if (out.empty())
    posix_spawn_file_actions_adddup2(&fa, 2, 1);
  else
    posix_spawn_file_actions_addopen(&fa, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  const pid_t pid = spawnRegistered(argv, fa);
  posix_spawn_file_actions_destroy(&fa);
  return pid;
}

/// One child of a parallel stage: its command, where its stdout goes, and its exit status.
struct ChildJob {
  std::vector<std::string> argv;
  std::string out;  ///< stdout file ("" = the log)
  int rc = -1;
};

/// Runs the jobs, at most `parallel` at a time, stderr appended to `log`; stops starting new
/// ones once g_stop is set (those not started keep rc = -1). `progress(done)` after each.
template <class Progress>
void runChildren(std::vector<ChildJob>& jobs, int parallel, const std::string& log,
                 Progress&& progress) {
  std::map<pid_t, size_t> running;
  size_t next = 0, done = 0;
  while (next < jobs.size() || !running.empty()) {
    const size_t at_once =
        std::min<size_t>(kMaxChildren, static_cast<size_t>(std::max(1, parallel)));
    while (!g_stop.load() && next < jobs.size() && running.size() < at_once) {
      const pid_t pid = spawnChild(jobs[next].argv, jobs[next].out, log);
      if (pid < 0)
        jobs[next].rc = 127;
      else
        running[pid] = next;
      ++next;
    }
    if (running.empty()) {
      if (g_stop.load()) break;
      continue;
    }
    int status = 0;
    const pid_t pid = waitpid(-1, &status, 0);
    if (pid < 0) {
      if (errno == EINTR) continue;
      break;
    }
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    removeChild(pid);
    jobs[it->second].rc = WIFSIGNALED(status) ? 128 + WTERMSIG(status) : WEXITSTATUS(status);
    running.erase(it);
    progress(++done);
  }
}

/// The planners of `doc` that this build accepts: one whose preset it does not know runs with the
/// type's default preset, one it rejects otherwise is left out; each case is a note. Its parses
/// read the world files through `world_files` (each file once for all of them).
nlohmann::json acceptedPlanners(const nlohmann::json& doc, const std::string& file,
                                const std::string& base,
                                const std::shared_ptr<WorldFileCache>& world_files,
                                std::vector<std::string>& notes) {
  nlohmann::json kept = nlohmann::json::array();
  for (const nlohmann::json& pl : doc.at("planners")) {
    nlohmann::json one = doc;
    one["planners"] = nlohmann::json::array({pl});
    const std::string name = pl.value("name", pl.value("type", "?"));
    try {
      (void)parseExperiment(one, file, base, nullptr, world_files);
      kept.push_back(pl);
      continue;
    } catch (const InputError& e) {
      if (pl.contains("preset")) {
        nlohmann::json alt = pl;
        alt.erase("preset");
        one["planners"] = nlohmann::json::array({alt});
        try {
          (void)parseExperiment(one, file, base, nullptr, world_files);
          kept.push_back(alt);
          notes.push_back(name + ": this build rejects preset " + pl["preset"].dump() + " (" +
                          e.what() + "); ran with the type's default preset");
          continue;
        } catch (const InputError&) {
        }
      }
      notes.push_back(name + ": left out (" + std::string(e.what()) + ")");
    }
  }
  return kept;
}

/// Keys of an experiment document that the protocol changes: seeds per density, densities,
/// planners left out (--quick), a tiny protocol for tests (RMPBENCH_REPRODUCE_TINY=1).
nlohmann::json shrink(nlohmann::json doc, const nlohmann::json& entry, const nlohmann::json& quick,
                      const Options& o, bool tiny) {
  const bool fixed = entry.value("seeds", std::string()) == "fixed";
  nlohmann::json& w = doc["world"];
  if (!fixed) {
    int seeds = o.seeds;
    if (seeds == 0 && o.quick) seeds = quick.value("seeds", 5);
    if (tiny) seeds = 2;
    if (seeds > 0) w["seeds"] = {{"first", 0}, {"count", seeds}};
    if (o.quick && quick.contains("obstacles")) w["obstacles"] = quick["obstacles"];
    if (tiny) w["obstacles"] = nlohmann::json::array({0, 25});
  } else if (tiny && w.contains("obstacles") && w["obstacles"].is_array() &&
             !w["obstacles"].empty()) {
    w["obstacles"] = nlohmann::json::array({w["obstacles"][0]});
  }
  if (o.quick && quick.contains("drop_planners")) {
    nlohmann::json kept = nlohmann::json::array();
    for (const auto& p : doc["planners"]) {
      bool drop = false;
      for (const auto& d : quick["drop_planners"]) drop = drop || p.value("name", "") == d;
      if (!drop) kept.push_back(p);
    }
    doc["planners"] = kept;
  }
  return doc;
}

std::string fmtSeconds(double s) {
  char b[32];
  if (s < 90)
    std::snprintf(b, sizeof b, "%.0f s", s);
  else if (s < 5400)
    std::snprintf(b, sizeof b, "%.1f min", s / 60);
  else
    std::snprintf(b, sizeof b, "%.1f h", s / 3600);
  return b;
}

/// Trials of the run folder `dir` that a resume keeps (its readable records that are no error),
/// at most n: the trials the ETA need not count again.
size_t keptTrials(const std::string& dir, size_t n) {
  const std::string path = dir + "/trials.jsonl";
  if (!fs::exists(path)) return 0;
  size_t kept = 0;
  for (const nlohmann::json& r : readTrials(path)) kept += r.value("outcome", "") != "error";
  return std::min(kept, n);
}

int reproduce(const Options& o) {
  if (o.device == "gpu") {  // first: before DIR is made, not after the first stage has started
#if defined(RMPBENCH_WITH_CUDA)
    std::string why;
    if (!gpuAvailable(&why)) throw ResourceError("--device gpu: " + why);
#else
    throw ResourceError("--device gpu: no CUDA GPU available (this build has no CUDA backend)");
#endif
  }
  std::error_code dir_ec;
  const fs::path dir = fs::weakly_canonical(o.out_dir, dir_ec);  // DIR resolved, for the checks
  // reproduce writes its records, runs and figures anywhere under DIR (reproduce.json among them).
  if (!o.protocol.empty()) {
    std::error_code ec1;
    const fs::path proto = fs::weakly_canonical(o.protocol, ec1);
    if (!ec1 && !dir_ec) {
      const auto [d, p] = std::mismatch(dir.begin(), dir.end(), proto.begin(), proto.end());
      if (d == dir.end())
        throw UsageError("--protocol " + o.protocol + " is inside -o " + o.out_dir +
                         ", which reproduce writes (keep the protocol elsewhere)");
    }
  }
  // A run's output folder is no reproduce folder: its runs/, figures/ and logs/ would be mixed
  // into the run's records (docs/reproduce.md).
  if (std::error_code e; !fs::exists(fs::path(o.out_dir) / "reproduce.json", e))
    for (const std::string& name : runRecordFiles())
      if (fs::exists(fs::path(o.out_dir) / name, e))
        throw UsageError("-o " + o.out_dir + " holds " + name +
                         ", the output of rmpbench run, and no reproduce.json: reproduce would "
                         "mix its runs/, figures/ and logs/ into it (give a new folder or one of "
                         "reproduce's)");
  // Nor a folder inside another reproduction (a folder above with reproduce.json and runs/): its
  // records would get a second reproduction among them.
  if (std::error_code e; !dir_ec)
    for (fs::path up = dir.parent_path(); !up.empty() && up != up.parent_path();
         up = up.parent_path())
      if (fs::is_regular_file(up / "reproduce.json", e) && fs::is_directory(up / "runs", e))
        throw UsageError("-o " + o.out_dir + " is inside the reproduction " + up.string() +
                         " (give a folder of its own, or " + up.string() +
                         " itself to continue it)");
  // A stage whose trials are only gzipped (a committed reproduction, results/paper): a resume
  // reads trials.jsonl, so it would plan every trial again and write its summaries over the
  // committed ones, without a word (docs/reproduce.md).
  if (std::error_code e; !o.force && !o.lidar_only && fs::is_directory(o.out_dir + "/runs", e)) {
    std::vector<fs::path> stages;
    for (const auto& entry : fs::directory_iterator(o.out_dir + "/runs", e))
      if (entry.is_directory(e)) stages.push_back(entry.path());
    std::sort(stages.begin(), stages.end());
    for (const fs::path& s : stages)
      if (fs::exists(s / "trials.jsonl.gz", e) && !fs::exists(s / "trials.jsonl", e))
        throw InputError(s.string() +
                         " holds trials.jsonl.gz: gunzip it to continue, or use --force to plan "
                         "again");
  }
  // The plots and the report need it last, after the runs: check it before anything runs.
  std::error_code ec;
  if (!fs::is_regular_file(o.python, ec) || access(o.python.c_str(), X_OK) != 0)
    throw UsageError("--python: '" + o.python + "' is not an executable file");
  const int python_rc = runChild({o.python, "-c", "import numpy, matplotlib"}, "/dev/null");
  if (stoppedBeforeAny("stage")) return 130;  // a Ctrl-C stops the check's Python too
  if (python_rc != 0)
    throw ResourceError("--python: " + o.python + " cannot import numpy and matplotlib");
  const bool tiny = std::getenv("RMPBENCH_REPRODUCE_TINY") != nullptr &&
                    std::string(std::getenv("RMPBENCH_REPRODUCE_TINY")) == "1";
  const std::string src = sourceDir();
  const std::string protocol_path =
      o.protocol.empty() ? src + "/experiments/paper/protocol.json" : o.protocol;
  const nlohmann::json protocol = readJsonFile(protocol_path);
  if (!protocol.is_object() || !protocol.contains("experiments") ||
      !protocol["experiments"].is_array())
    throw InputError(protocol_path + ": expected {\"experiments\": [...]}");
  const nlohmann::json quick = protocol.value("quick", nlohmann::json::object());
  const fs::path proto_dir = fs::path(protocol_path).parent_path();
  const std::string scripts = src + "/scripts";
  for (const char* s : {"plot_results.py", "plot_halton.py", "report_paper.py"})
    if (!fs::exists(scripts + "/" + s))
      throw InputError(scripts + "/" + s +
                       ": not found (set RMPBENCH_SOURCE_DIR to the repository)");
  if (o.seeds < 0) throw UsageError("--seeds: must be >= 1");

  if (o.lidar_only && !fs::exists(o.out_dir + "/reproduce.json"))
    throw UsageError("--lidar-only: " + o.out_dir +
                     "/reproduce.json not found (run the whole reproduction into this DIR first)");
  if (stoppedBeforeAny("stage")) return 130;  // from here on each stage says where it stopped
  makeDirectories(o.out_dir + "/runs");
  makeDirectories(o.out_dir + "/figures");
  makeDirectories(o.out_dir + "/logs");
  const std::string meta_path = o.out_dir + "/reproduce.json";
  const nlohmann::json mode = {{"quick", o.quick}, {"seeds", o.seeds}, {"tiny", tiny}};
  nlohmann::json meta = nlohmann::json::object();
  if (fs::exists(meta_path)) {
    meta = readJsonFile(meta_path);
    // The settings as the options that give them: "--quick --seeds 3", "the full protocol".
    const auto words = [](const nlohmann::json& m) {
      std::string w;
      if (m.value("quick", false)) w += " --quick";
      if (m.value("seeds", 0) > 0) w += " --seeds " + std::to_string(m.value("seeds", 0));
      if (m.value("tiny", false)) w += " RMPBENCH_REPRODUCE_TINY=1";
      return w.empty() ? std::string("the full protocol") : w.substr(1);
    };
    const nlohmann::json stored = meta.value("mode", nlohmann::json::object());
    if (stored != mode)
      throw InputError(o.out_dir + " holds a reproduction made with " + words(stored) +
                       ", not with " + words(mode) + "; use another -o DIR (or the same options)");
  }
  meta["mode"] = mode;
  if (o.lidar_only) {  // the rest of DIR stays as its own run wrote it
    meta["lidar_command"] = commandLine(o);
  } else {
    meta["command"] = commandLine(o);
    meta["version"] = buildVersion();
    meta["host"] = hostName();
    meta["threads"] = o.threads > 0 ? static_cast<unsigned>(o.threads) : hardwareThreads();
    meta["device_requested"] = o.device;
    if (!meta.contains("started")) meta["started"] = utcNowIso8601();
    meta["experiments"] = nlohmann::json::array();
  }
  auto saveMeta = [&]() { writeFileAtomic(meta_path, meta.dump(2) + "\n"); };
  saveMeta();
  const double t_all = monotonicSeconds();
  auto stage = [&](int k, const char* name, const std::string& what) {
    if (!o.quiet)
      std::fprintf(stderr, "[reproduce %d/6 %s] %s (elapsed %s)\n", k, name, what.c_str(),
                   fmtSeconds(monotonicSeconds() - t_all).c_str());
  };

  // 1. Experiments, resumed where DIR holds them.
  struct Planned {
    nlohmann::json entry;
    std::string name, dir;
    std::unique_ptr<ExperimentConfig> cfg;
    std::string skipped;
    std::vector<std::string> notes;
    size_t trials = 0, kept = 0;  ///< the experiment's trials, those DIR holds already
  };
  std::vector<Planned> plan;
  size_t total = 0;
  // Every parse of every experiment reads a world file through this: once for the reproduction.
  const auto world_files = std::make_shared<WorldFileCache>();
  for (const nlohmann::json& e : protocol["experiments"]) {
    if (o.lidar_only) break;
    Planned p;
    p.entry = e;
    const std::string file = (proto_dir / e.at("file").get<std::string>()).string();
    p.name = fs::path(file).stem().string();
    p.dir = o.out_dir + "/runs/" + p.name;
    try {
      const std::string base = proto_dir.empty() ? "." : proto_dir.string();
      nlohmann::json doc = shrink(readJsonFile(file), e, quick, o, tiny);
      doc["planners"] = acceptedPlanners(doc, file, base, world_files, p.notes);
      for (const std::string& n : p.notes)
        std::fprintf(stderr, "rmpbench: warning: %s: %s\n", p.name.c_str(), n.c_str());
      p.cfg = std::make_unique<ExperimentConfig>(
          parseExperiment(doc, file, base, nullptr, world_files));
      p.trials = p.cfg->worlds.size() * p.cfg->planners.size();
      p.kept = keptTrials(p.dir, p.trials);
      total += p.trials;
    } catch (const InputError& err) {  // e.g. a preset this build does not have
      p.skipped = err.what();
      std::fprintf(stderr, "rmpbench: warning: skipping %s: %s\n", p.name.c_str(), err.what());
    }
    plan.push_back(std::move(p));
  }
  size_t done_before = 0, new_trials = 0;
  double run_time = 0;
  const double t_runs = monotonicSeconds();
  int failed = 0;
  for (size_t i = 0; i < plan.size(); ++i) {
    Planned& p = plan[i];
    nlohmann::json rec = {{"name", p.name},
                          {"role", p.entry.value("role", p.name)},
                          {"dir", "runs/" + p.name},
                          {"notes", p.notes}};
    if (!p.skipped.empty()) {
      rec["skipped"] = p.skipped;
      meta["experiments"].push_back(rec);
      continue;
    }
    const size_t n = p.trials;
    // The trials left, this experiment and the ones after it, without those DIR holds (a resume
    // keeps them): none left says so (once "ETA unknown" on a DIR whose trials were all done).
    size_t left = 0;
    for (size_t j = i; j < plan.size(); ++j)
      if (plan[j].skipped.empty()) left += plan[j].trials - plan[j].kept;
    std::string eta;
    if (left == 0)
      eta = "nothing left to run: every trial is in " + o.out_dir + " already";
    else if (new_trials > 0 && run_time > 0)
      eta = "ETA about " + fmtSeconds(left * run_time / new_trials) + " for the " +
            counted(left, "trial") + " left";
    else
      eta = "ETA unknown until trials have run; " + counted(left, "trial") + " left";
    const std::string before = p.kept == n  ? ", all done before"
                               : p.kept > 0 ? ", " + std::to_string(p.kept) + " done before"
                                            : "";
    stage(1, "runs",
          p.name + ": " + counted(n, "trial") + before + " (" + std::to_string(i + 1) + "/" +
              counted(plan.size(), "experiment") + ", " + std::to_string(done_before) + "/" +
              counted(total, "trial") + " before it; " + eta + ")");
    RunOptions ro;
    ro.out_dir = p.dir;
    ro.device = o.device;
    ro.threads = o.threads;
    ro.progress = !o.quiet;
    ro.stop = &g_stop;
    ro.allow_other_build = o.allow_other_build;
    ro.resume = fs::exists(p.dir + "/trials.jsonl");
    // --force: a stage kept only gzipped starts over as `run --force` does (its trials.jsonl.gz
    // and summary removed), and so do the figures drawn from its trials before: the files
    // plot_results.py writes in figures/NAME (a throughput.png is not redrawn for a run without
    // batches; any other file there, a user's own, stays) and, for the renders, the
    // figures/render_WORLD.png that would be kept.
    if (o.force && !ro.resume && fs::exists(p.dir + "/trials.jsonl.gz")) {
      ro.force = true;
      for (const char* plot : {"success_rate.png", "smoothness_vs_time.png",
                               "smoothness_vs_time_zoom.png", "throughput.png", "summary.md"})
        fs::remove(o.out_dir + "/figures/" + p.name + "/" + plot);
      if (p.name == "renders")
        for (const WorldSpec& w : p.cfg->worlds)
          fs::remove(o.out_dir + "/figures/render_" + w.id + ".png");
    }
    const size_t kept = ro.resume ? readTrials(p.dir + "/trials.jsonl").size() : 0;
    const double t_exp = monotonicSeconds();
    nlohmann::json summary;
    try {
      summary = runExperiment(*p.cfg, ro);
    } catch (const UsageError& err) {  // --resume's (its runs': DIR/runs/...), as main reports it
      throw UsageError(std::string(err.what()) + " [" + p.dir + "]");
    } catch (const InputError& err) {
      throw InputError(std::string(err.what()) + " [" + p.dir + "]");
    }
    const size_t saved = summary["trials_saved"];
    done_before += saved;
    if (summary["interrupted"].get<bool>()) interrupted(o, "the runs (" + p.name + ")");
    // Only trials run now (not kept from before) set the rate of the ETA.
    if (saved > kept) {
      new_trials += saved - kept;
      run_time += monotonicSeconds() - t_exp;
    }
    // The run's wall time over all its invocations (summary.json `timing` sums a resume's
    // segments, docs/formats.md), not only this one's: a resumed REPORT.md reads it.
    const nlohmann::json timing = summary.value("timing", nlohmann::json::object());
    rec["wall_s"] = timing.value("wall_s", monotonicSeconds() - t_exp);
    rec["invocations"] = timing.value("invocations", 1);
    rec["trials"] = saved;
    rec["errors"] = summary["errors"];
    rec["device"] = summary["build"].value("device", "cpu");
    if (summary["build"].contains("gpu")) rec["gpu"] = summary["build"]["gpu"];
    meta["experiments"].push_back(rec);
    saveMeta();
  }
  if (!o.lidar_only) meta["runs_wall_s"] = monotonicSeconds() - t_runs;
  if (g_stop.load()) interrupted(o, "the runs");

  // Density: the occupied fraction of the maps of the first worlds of each obstacle count.
  const std::string density_path = o.out_dir + "/density.json";
  if (!fs::exists(density_path)) {
    for (const Planned& p : plan) {
      if (!p.cfg || p.entry.value("role", "") != "rmp") continue;
      nlohmann::json rows = nlohmann::json::array();
      std::map<int, int> taken;
      std::map<int, std::vector<double>> all, interior;
      for (const WorldSpec& w : p.cfg->worlds) {
        if (taken[w.obstacles]++ >= 5) continue;
        const World world = materializeWorld(*p.cfg, w);
        const VoxelMap map = buildMap(world, p.cfg->map);
        all[w.obstacles].push_back(map.occupiedFraction());
        interior[w.obstacles].push_back(map.occupiedFraction(world.interior()));
      }
      for (const auto& [n, v] : all) {
        double a = 0, b = 0;
        for (size_t k = 0; k < v.size(); ++k) a += v[k], b += interior[n][k];
        rows.push_back({{"obstacles", n},
                        {"worlds", v.size()},
                        {"occupied_fraction", a / v.size()},
                        {"occupied_fraction_interior", b / v.size()}});
      }
      writeFileAtomic(
          density_path,
          nlohmann::json{{"voxel_size_m", p.cfg->map.voxel_size_m}, {"rows", rows}}.dump(2) + "\n");
      break;
    }
  }

  // 2. Evaluation rate vs rays (Hz per device): the CPU always, the GPU unless --device cpu.
  std::vector<std::string> devices = {"cpu"};
  if (o.device != "cpu") devices.push_back(o.device);
  for (const std::string& dev : devices) {
    if (o.lidar_only) break;
    const std::string name = dev == "cpu" ? "cpu" : "gpu";
    const std::string bench_json = o.out_dir + "/bench-" + name + ".json";
    if (fs::exists(bench_json)) {
      stage(2, "bench", bench_json + " exists, kept");
      continue;
    }
    stage(2, "bench",
          "evaluation rate vs rays, --device " + dev +
              (o.quick || tiny ? " --quick (ETA about 1 min)" : " (ETA a few minutes)") + "; log " +
              o.out_dir + "/logs/bench.txt");
    std::vector<std::string> args = {selfExe(), "bench", "--device", dev, "--json", bench_json};
    if (o.quick || tiny) args.push_back("--quick");
    const int rc = runChild(args, o.out_dir + "/logs/bench.txt");
    if (g_stop.load()) interrupted(o, "the benchmark");
    if (rc != 0) {
      std::fprintf(stderr,
                   "rmpbench: warning: bench --device %s exited %d (see %s/logs/bench.txt)\n",
                   dev.c_str(), rc, o.out_dir.c_str());
      if (dev == "cpu") ++failed;  // no GPU under auto is no failure
      continue;
    }
    if (name == "gpu" && readJsonFile(bench_json).value("device_kind", "") != "gpu")
      fs::remove(bench_json);  // auto fell back to the CPU: that is bench-cpu.json already
  }

  // 3. LiDAR: the beam-policy rate benchmark, closed loop per scenario × sensor variant × seed,
  // the scan figures (protocol "lidar"; docs/reproduce.md). Each output file that exists is kept.
  if (protocol.contains("lidar")) {
    const double t_lidar = monotonicSeconds();
    const nlohmann::json& L = protocol["lidar"];
    const nlohmann::json shrinkL = tiny      ? L.value("tiny", nlohmann::json::object())
                                   : o.quick ? L.value("quick", nlohmann::json::object())
                                             : nlohmann::json::object();
    const std::string preset = L.value("preset", std::string("lidar-paper"));
    makeDirectories(o.out_dir + "/lidar");
    const std::string lidar_log = o.out_dir + "/logs/lidar.txt";
    // Benchmark: the CPU always, the GPU unless --device cpu (auto without a GPU: CPU only).
    for (const std::string& dev : devices) {
      const std::string name = dev == "cpu" ? "cpu" : "gpu";
      const std::string bench_json = o.out_dir + "/lidar-bench-" + name + ".json";
      if (fs::exists(bench_json)) {
        stage(3, "lidar", bench_json + " exists, kept");
        continue;
      }
      stage(3, "lidar",
            "beam-policy evaluation rate vs beams, --device " + dev + " (ETA under a minute)");
      std::vector<std::string> args = {selfExe(),  "lidar", "--bench",      "--device", dev,
                                       "--preset", preset,  "--bench-json", bench_json};
      if (o.quick || tiny) args.push_back("--quick");
      const int rc = runChild(args, lidar_log);
      if (g_stop.load()) interrupted(o, "the LiDAR benchmark");
      if (rc != 0) {
        std::fprintf(stderr, "rmpbench: warning: lidar --bench --device %s exited %d (see %s)\n",
                     dev.c_str(), rc, lidar_log.c_str());
        if (dev == "cpu") ++failed;
        continue;
      }
      if (name == "gpu" && readJsonFile(bench_json).value("device_kind", "") != "gpu")
        fs::remove(bench_json);
    }
    // Closed loop.
    std::vector<std::string> keep_variants;
    for (const auto& v : shrinkL.value("variants", nlohmann::json::array()))
      keep_variants.push_back(v.get<std::string>());
    const int seeds_cap = shrinkL.value("seeds", 0);
    nlohmann::json trials = nlohmann::json::array();
    std::vector<ChildJob> jobs;
    for (const auto& v : L.at("variants")) {
      const std::string vname = v.at("name").get<std::string>();
      if (!keep_variants.empty() &&
          std::find(keep_variants.begin(), keep_variants.end(), vname) == keep_variants.end())
        continue;
      int seeds = v.value("seeds", 1);
      if (seeds_cap > 0) seeds = std::min(seeds, seeds_cap);
      for (const auto& sc : v.value("scenarios", L.at("scenarios"))) {
        const std::string scen = sc.get<std::string>();
        for (int seed = 0; seed < seeds; ++seed) {
          const std::string rel =
              "lidar/" + scen + "__" + vname + "__s" + std::to_string(seed) + ".json";
          trials.push_back({{"scenario", scen},
                            {"variant", vname},
                            {"sensor", v.at("sensor")},
                            {"set", v.value("set", nlohmann::json::array())},
                            {"args", v.value("args", nlohmann::json::array())},
                            {"seed", seed},
                            {"file", rel}});
          const std::string path = o.out_dir + "/" + rel;
          if (fs::exists(path)) continue;
          ChildJob j;
          j.argv = {selfExe(),    "lidar",
                    "--scenario", scen,
                    "--sensor",   v.at("sensor").get<std::string>(),
                    "--preset",   preset,
                    "--seed",     std::to_string(seed),
                    "--json"};
          for (const auto& a : v.value("set", nlohmann::json::array())) {
            j.argv.push_back("--set");
            j.argv.push_back(a.get<std::string>());
          }
          for (const auto& a : v.value("args", nlohmann::json::array()))
            j.argv.push_back(a.get<std::string>());
          j.out = path + ".tmp";
          jobs.push_back(std::move(j));
        }
      }
    }
    const int parallel = o.threads > 0 ? o.threads : static_cast<int>(hardwareThreads());
    if (!jobs.empty()) {
      stage(3, "lidar",
            counted(jobs.size(), "closed-loop LiDAR trial") + " (" +
                std::to_string(trials.size() - jobs.size()) + " kept; " + std::to_string(parallel) +
                " at a time; ETA about 2-20 s each, the OS-0 128 ones the slowest); log " +
                lidar_log);
      const double t0 = monotonicSeconds();
      runChildren(jobs, parallel, lidar_log, [&](size_t done) {
        if (o.quiet || done % std::max<size_t>(1, jobs.size() / 4) != 0) return;
        const double el = monotonicSeconds() - t0;
        std::fprintf(stderr, "[reproduce 3/6 lidar] %zu/%s, ETA %s\n", done,
                     counted(jobs.size(), "trial").c_str(),
                     fmtSeconds(el / done * (jobs.size() - done)).c_str());
      });
      for (ChildJob& j : jobs) {
        const std::string final_path = j.out.substr(0, j.out.size() - 4);
        bool ok = j.rc == 0;
        if (ok) {
          try {
            (void)readJsonFile(j.out);
          } catch (const std::exception&) {
            ok = false;
          }
        }
        if (ok) {
          fs::rename(j.out, final_path);
        } else {
          std::error_code ec;
          fs::remove(j.out, ec);
          // -1: not started; > 128 after a stop: ended by the stop passed on to it (SIGTERM,
          // or SIGKILL on a second signal; run again on resume)
          if (j.rc != -1 && !(g_stop.load() && j.rc > 128)) {
            std::fprintf(stderr, "rmpbench: warning: %s exited %d (see %s)\n",
                         (j.argv[3] + " " + j.argv[5]).c_str(), j.rc, lidar_log.c_str());
            ++failed;
          }
        }
      }
      if (g_stop.load()) interrupted(o, "the LiDAR trials");
    }
    // Scan figures.
    nlohmann::json figures = nlohmann::json::array();
    for (const auto& f : L.value("figures", nlohmann::json::array())) {
      const std::string name = f.at("name").get<std::string>();
      const std::string rel = "figures/lidar_scan_" + name + ".png";
      figures.push_back(
          {{"name", name}, {"png", rel}, {"json", "figures/lidar_scan_" + name + ".json"}});
      if (fs::exists(o.out_dir + "/" + rel)) continue;
      stage(3, "lidar", "scan figure " + name + " (ETA ~5 s)");
      std::vector<std::string> args = {selfExe(),    "lidar",
                                       "--scenario", f.at("scenario").get<std::string>(),
                                       "--sensor",   f.value("sensor", std::string("os1-64")),
                                       "--preset",   preset,
                                       "--render",   o.out_dir + "/" + rel};
      if (f.contains("at_s")) {
        args.push_back("--at");
        args.push_back(std::to_string(f["at_s"].get<double>()));
      }
      if (o.quick || tiny) {
        args.insert(args.end(), {"--size", "960", "640"});
      }
      const int rc = runChild(args, lidar_log);
      if (g_stop.load()) interrupted(o, "the LiDAR figures");
      if (rc != 0) {
        std::fprintf(stderr, "rmpbench: warning: LiDAR figure %s exited %d (see %s)\n",
                     name.c_str(), rc, lidar_log.c_str());
        ++failed;
      }
    }
    meta["lidar"] = {{"version", buildVersion()},
                     {"host", hostName()},
                     {"finished", utcNowIso8601()},
                     {"wall_s", monotonicSeconds() - t_lidar},
                     {"preset", preset},
                     {"scenarios", L.at("scenarios")},
                     {"trials", trials},
                     {"figures", figures}};
    saveMeta();
  }

  // 4. Renders of stored paths.
  const std::string renders_dir = o.out_dir + "/runs/renders";
  std::vector<std::string> render_worlds;
  for (const auto& w : protocol.value("renders", nlohmann::json::array())) {
    for (const Planned& p : plan)
      if (p.name == "renders" && p.cfg)
        for (const WorldSpec& s : p.cfg->worlds)
          if (s.id == w.get<std::string>()) render_worlds.push_back(s.id);
  }
  const double t_render = monotonicSeconds();
  size_t rendered = 0;
  for (size_t i = 0; i < render_worlds.size(); ++i) {
    const std::string& w = render_worlds[i];
    const std::string png = o.out_dir + "/figures/render_" + w + ".png";
    if (fs::exists(png)) continue;
    std::string eta = rendered > 0 ? "ETA " + fmtSeconds((monotonicSeconds() - t_render) /
                                                         rendered * (render_worlds.size() - i))
                                   : "ETA ~10 s each";
    stage(4, "renders",
          w + " (" + std::to_string(i + 1) + "/" + std::to_string(render_worlds.size()) + ", " +
              eta + ")");
    const std::string size = o.quick || tiny ? "640" : "1000";
    const int rc = runChild({selfExe(), "render", "--run", renders_dir, "--trial", w, "-o", png,
                             "--size", size, size, "--samples", "2"},
                            o.out_dir + "/logs/render.txt");
    if (g_stop.load()) interrupted(o, "the renders");
    if (rc != 0) {
      std::fprintf(stderr, "rmpbench: warning: render of %s exited %d (see %s/logs/render.txt)\n",
                   w.c_str(), rc, o.out_dir.c_str());
      ++failed;
    }
    ++rendered;
  }

  // 5. Plots and the Halton figure.
  stage(5, "plots", "success, smoothness, latency and throughput per experiment; Halton rays");
  for (const Planned& p : plan) {
    if (!p.skipped.empty() || p.name == "renders") continue;
    const int rc = runChild(
        {o.python, scripts + "/plot_results.py", p.dir, "--out", o.out_dir + "/figures/" + p.name},
        o.out_dir + "/logs/plots.txt");
    if (g_stop.load()) interrupted(o, "the plots");
    if (rc != 0) ++failed;
  }
  const std::string halton = o.out_dir + "/figures/halton.png";
  if (!o.lidar_only && !fs::exists(halton)) {
    const int rc = runChild({o.python, scripts + "/plot_halton.py", "--out", halton},
                            o.out_dir + "/logs/plots.txt");
    if (g_stop.load()) interrupted(o, "the Halton figure");
    if (rc != 0) ++failed;
  }

  // 6. The report.
  if (!o.lidar_only) {
    meta["finished"] = utcNowIso8601();
    meta["wall_s"] = monotonicSeconds() - t_all + meta.value("wall_s_before", 0.0);
  }
  saveMeta();
  stage(6, "report", o.out_dir + "/REPORT.md");
  // "wrote REPORT.md" only where the script wrote it: a Python that exits 0 for anything passes
  // the import check, so the file must exist and be newer than before (docs/reproduce.md).
  const fs::path report_md = fs::path(o.out_dir) / "REPORT.md";
  std::error_code report_ec;
  const auto report_before = fs::last_write_time(report_md, report_ec);
  const bool report_existed = !report_ec;
  const int rc =
      runChild({o.python, scripts + "/report_paper.py", o.out_dir}, o.out_dir + "/logs/report.txt");
  if (g_stop.load()) interrupted(o, "the report");
  if (rc != 0) {
    std::fprintf(stderr, "rmpbench: error: report_paper.py exited %d (see %s/logs/report.txt)\n",
                 rc, o.out_dir.c_str());
    return 1;
  }
  const auto report_after = fs::last_write_time(report_md, report_ec);
  if (report_ec || (report_existed && report_after == report_before)) {
    std::fprintf(stderr,
                 "rmpbench: error: %s exited 0 but wrote no %s (is --python %s the Python of the "
                 "report? see %s/logs/report.txt)\n",
                 (scripts + "/report_paper.py").c_str(), report_md.string().c_str(),
                 o.python.c_str(), o.out_dir.c_str());
    return 1;
  }
  std::printf("wrote %s/REPORT.md (%s)\n", o.out_dir.c_str(),
              fmtSeconds(monotonicSeconds() - t_all).c_str());
  if (failed > 0) {
    std::fprintf(stderr, "rmpbench: error: %s failed (logs in %s/logs)\n",
                 counted(failed, "stage").c_str(), o.out_dir.c_str());
    return 1;
  }
  return 0;
}

}  // namespace

void addReproduceCommand(CLI::App& sub, Action& action) {
  auto o = std::make_shared<Options>();
  sub.add_option("-o,--out", o->out_dir, "output directory (resumed when it exists)")
      ->type_name("DIR")  // as the other options' help and docs/reproduce.md name it
      ->check(cli::nonEmptyPath().description(""))
      ->capture_default_str();
  sub.add_option("--device", o->device, "cpu | gpu | auto, for the RMP runs and the benchmark")
      ->check(CLI::IsMember({"cpu", "gpu", "auto"}))
      ->capture_default_str();
  sub.add_option("--seeds", o->seeds, "worlds per obstacle count (default: the protocol's 100)")
      ->check(integerIn(1, 1000000));
  sub.add_flag("--quick", o->quick,
               "a small protocol of the same shape (minutes on 2 CPU cores; docs/reproduce.md)");
  sub.add_option("--threads", o->threads,
                 "worker threads; 0 = all hardware threads (" + std::to_string(hardwareThreads()) +
                     " here)")
      ->check(integerIn(0, 4096))
      ->capture_default_str();
  sub.add_option("--protocol", o->protocol,
                 "protocol file (default: experiments/paper/protocol.json of the source tree)");
  sub.add_option("--python", o->python, "Python with numpy and matplotlib")->capture_default_str();
  sub.add_flag("-q,--quiet", o->quiet, "no progress lines");
  sub.add_flag("--lidar-only", o->lidar_only,
               "run only the LiDAR stage and the report, in a DIR whose other stages are done "
               "(e.g. made by an older build)");
  sub.add_flag("--force", o->force,
               "run a stage whose DIR/runs/NAME holds trials.jsonl.gz but no trials.jsonl from "
               "the start (its summaries are replaced; without it reproduce refuses)");
  sub.add_flag("--allow-other-build", o->allow_other_build,
               "continue stage runs in DIR whose trials another build wrote (as run --resume "
               "--allow-other-build; their summary.json lists every build)");
  sub.preparse_callback([](size_t) { installStopHandlers(); });
  action = [o]() { return reproduce(*o); };
}

}  // namespace rmpbench::cli
