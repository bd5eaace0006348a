// rmpbench run EXPERIMENT.json -o OUTDIR: every planner on every world, results streamed.
// Exit codes: 0 done; 1 some trials errored (recorded with outcome "error"); 2 bad input;
// 3 missing resource (e.g. --device gpu without a GPU); 130 interrupted (SIGINT/SIGTERM).
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "cli_checks.h"
#include "commands.h"
#include "rmpbench/core/counted.h"
#include "rmpbench/core/error.h"
#include "rmpbench/core/json_check.h"
#include "rmpbench/core/system.h"
#include "rmpbench/experiment/runner.h"
#include "stop_signals.h"

namespace rmpbench::cli {

namespace {

/// "K/N" with 1 <= K <= N <= 100000; InputError naming --shard otherwise.
void parseShard(const std::string& text, int& k, int& n) {
  const auto slash = text.find('/');
  auto number = [&](const std::string& s) {
    if (s.empty() || s.size() > 6 || s.find_first_not_of("0123456789") != std::string::npos)
      throw UsageError("--shard: expected K/N (e.g. 2/4), got '" + text + "'");
    return std::stoi(s);
  };
  if (slash == std::string::npos)
    throw UsageError("--shard: expected K/N (e.g. 2/4), got '" + text + "'");
  k = number(text.substr(0, slash));
  n = number(text.substr(slash + 1));
  if (n < 1 || n > 100000 || k < 1 || k > n)
    throw UsageError("--shard: expected 1 <= K <= N <= 100000, got '" + text + "'");
}

/// Whether `file` reads as a protocol of `rmpbench reproduce`: by the strict reader, so a
/// directory, FIFO or device is no protocol (an ifstream here once threw "basic_filebuf::underflow"
/// for a directory, exit 4, and waited forever on a FIFO).
bool isProtocol(const std::string& file) {
  nlohmann::json doc;
  try {
    doc = readJsonFile(file);
  } catch (const InputError&) {
    return false;
  }
  return doc.is_object() && doc.contains("experiments") && doc["experiments"].is_array() &&
         !doc.contains("planners");
}

/// loadExperiment, except that a protocol of `rmpbench reproduce` (experiments/paper/
/// protocol.json lies among the experiments) is named as one, with the command that runs it,
/// rather than refused for its unknown key "experiments".
ExperimentConfig loadExperimentNotProtocol(const std::string& file) {
  try {
    return loadExperiment(file);
  } catch (const InputError&) {
    if (isProtocol(file))
      throw InputError(file +
                       ": a protocol of rmpbench reproduce (\"experiments\": [...]), not an "
                       "experiment: run it with 'rmpbench reproduce --protocol " +
                       file + " -o DIR'");
    throw;
  }
}

}  // namespace

void addRunCommand(CLI::App& sub, Action& action) {
  auto file = std::make_shared<std::string>();
  auto opt = std::make_shared<RunOptions>();
  auto quiet = std::make_shared<bool>(false);
  auto shard = std::make_shared<std::string>();
  sub.add_option("experiment", *file, "experiment JSON file")->required();
  // Named OUTDIR here as in the other options' help and docs/formats.md.
  sub.add_option("-o,--out", opt->out_dir, "output directory")
      ->required()
      ->type_name("OUTDIR")
      ->check(cli::nonEmptyPath().description(""));
  sub.add_option("--threads", opt->threads,
                 "worker threads; 0 = all hardware threads (" + std::to_string(hardwareThreads()) +
                     " here)")
      ->check(integerIn(0, 4096))
      ->capture_default_str();
  sub.add_flag("--resume", opt->resume,
               "continue OUTDIR: keep its finished trials and run the rest (same experiment only)");
  sub.add_flag("--force", opt->force, "start over in an OUTDIR that holds trials");
  sub.add_flag("--allow-other-build", opt->allow_other_build,
               "with --resume: continue an OUTDIR whose trials another build wrote (summary.json "
               "then lists every build in \"builds\")");
  sub.add_option("--device", opt->device, "cpu | gpu | auto (auto: the GPU if one is usable)")
      ->check(CLI::IsMember({"cpu", "gpu", "auto"}))
      ->capture_default_str();
  sub.add_option("--limit-trials", opt->limit_trials,
                 "stop after this many new trials (for testing interrupted runs; default: no "
                 "limit)")
      ->check(integerIn(1, 2147483647));
  sub.add_flag("--check", opt->check_only,
               "check the experiment, its worlds, maps and planners and OUTDIR as a run would, "
               "then stop: no trial runs, nothing is written (with --resume: the trials done and "
               "left)");
  sub.add_option("--batch-trials", opt->batch_trials,
                 "batch planners: at most N trials per planner in one device launch (default 1024)")
      ->check(integerIn(1, 1 << 20));
  sub.add_option("--shard", *shard,
                 "K/N: run the K-th of N disjoint parts of the trials (rmpbench merge joins them)");
  sub.add_flag("-q,--quiet", *quiet, "no progress line");
  sub.preparse_callback([](size_t) { installStopHandlers(); });
  action = [file, opt, quiet, shard]() {
    if (!shard->empty()) parseShard(*shard, opt->shard, opt->shards);
    // The experiment file kept in OUT under a record's name: run would write over it. (An OUT
    // that is no folder is the runner's error: it cannot hold the experiment.)
    std::error_code ec;
    if (const std::string record = std::filesystem::is_directory(opt->out_dir, ec)
                                       ? replacedRunRecord(*file, opt->out_dir)
                                       : std::string();
        !record.empty())
      throw UsageError("--out " + opt->out_dir + " would write " + record +
                       " over the experiment " + *file + " (keep the experiment elsewhere)");
    // Trials kept only gzipped (a committed run): the resume reads trials.jsonl, so it would run
    // every trial again and write its summary over the committed one.
    if (opt->resume && std::filesystem::exists(opt->out_dir + "/trials.jsonl.gz", ec) &&
        !std::filesystem::exists(opt->out_dir + "/trials.jsonl", ec))
      throw InputError(opt->out_dir +
                       " holds trials.jsonl.gz: gunzip it to continue, or use --force to plan "
                       "again");
    opt->progress = !*quiet;
    opt->stop = &stopRequested();
    nlohmann::json summary;
    try {
      const ExperimentConfig cfg = loadExperimentNotProtocol(*file);
      // From here on the runner stops cleanly and writes its summary.
      if (stoppedBeforeAny("trial")) return 130;
      summary = runExperiment(cfg, *opt);
    } catch (const ReadStopped&) {  // a stop while the experiment or a world was read
      (void)stoppedBeforeAny("trial");
      return 130;
    }
    // Stopped before any trial finished: the same line as a stop before the run began.
    if (summary.value("nothing_written", false) && stoppedBeforeAny("trial")) return 130;
    if (opt->check_only) {
      const size_t todo = summary["trials_todo"], total = summary["trials_total"];
      std::string resume;
      if (opt->resume) {
        // What the resume would do, as `run --resume` says it (its notes on stderr).
        for (const auto& note : summary["resume_notes"])
          std::fprintf(stderr, "[check] resume would find: %s\n", note.get<std::string>().c_str());
        const std::string none = summary["nothing_to_resume"];
        if (!none.empty())
          std::fprintf(
              stderr, "rmpbench: note: --resume: %s holds no run (%s); a run would run %s\n",
              opt->out_dir.c_str(), none.c_str(),
              (todo == 1 ? std::string("its 1 trial") : "all " + counted(todo, "trial")).c_str());
        const size_t done = summary["trials_done"];
        resume = " (--resume of " + opt->out_dir + ": " + std::to_string(done) + " done, " +
                 std::to_string(todo) + " left" + (todo == 0 ? ": nothing to run" : "") + ")";
      }
      std::printf("check: %s would run %zu of %s%s; nothing written\n", file->c_str(), todo,
                  counted(total, "trial").c_str(), resume.c_str());
      return 0;
    }
    std::printf("%s", formatSummaryTable(summary).c_str());
    std::printf("results: %s/trials.jsonl, %s/summary.json%s\n", opt->out_dir.c_str(),
                opt->out_dir.c_str(), summary["complete"].get<bool>() ? "" : " (incomplete)");
    std::printf("%s", formatRunTiming(summary.value("timing", nlohmann::json())).c_str());
    std::fflush(stdout);
    const size_t saved = summary["trials_saved"], total = summary["trials_total"];
    if (summary["interrupted"].get<bool>()) {
      std::fprintf(stderr, "rmpbench: interrupted: %zu of %s saved; continue with --resume\n",
                   saved, counted(total, "trial").c_str());
      return 130;
    }
    const size_t errors = summary["errors"];
    if (errors > 0) {
      std::fprintf(stderr,
                   "rmpbench: error: %zu of %s errored (outcome \"error\" with its message "
                   "in %s/trials.jsonl; --resume redoes them)\n",
                   errors, counted(total, "trial").c_str(), opt->out_dir.c_str());
      return 1;
    }
    return 0;
  };
}

}  // namespace rmpbench::cli
