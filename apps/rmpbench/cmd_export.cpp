// rmpbench export RUN (--ompl | --csv) -o FILE: a finished run for other tools. --ompl writes
// OMPL benchmark logs (one experiment per obstacle count; run.log -> run-o50.log, ... when the
// run has several), --csv the trials as one table (gzip-compressed when FILE ends in .gz).
// Formats: docs/formats.md.
#include <cstdio>
#include <filesystem>
#include <memory>

#include "cli_checks.h"
#include "commands.h"
#include "rmpbench/core/counted.h"
#include "rmpbench/core/error.h"
#include "rmpbench/regress/export.h"

namespace rmpbench::cli {

void addExportCommand(CLI::App& sub, Action& action) {
  struct Args {
    std::string run, out;
    bool ompl = false, csv = false;
  };
  auto a = std::make_shared<Args>();
  CLI::Option* run =
      sub.add_option("run", a->run,
                     "output folder of rmpbench run (summary.json + trials.jsonl[.gz])")
          ->required();
  auto* ompl = sub.add_flag("--ompl", a->ompl,
                            "OMPL benchmark log(s), for ompl_benchmark_statistics.py / Planner "
                            "Arena: one log per obstacle count, so -o FILE itself for a run of one "
                            "count, else <stem>-o<N><ext> beside it per count N (-o run.log: "
                            "run-o50.log, run-o150.log; each file written is printed)");
  sub.add_flag("--csv", a->csv, "CSV table of the trials (.gz: gzip-compressed)")->excludes(ompl);
  CLI::Option* out =
      sub.add_option("-o,--out", a->out, "output file (not one of the run's record files)")
          ->required()
          ->check(cli::outputFile());
  cli::distinctOutputFiles(sub, {out}, {}, {run});
  // A second positional is most likely the file to write, typed without -o (`export RUN --csv
  // t.csv`), or the run itself after such a file (`export --csv t.csv RUN`): the hint gives the
  // line meant, told apart by which argument is a folder (a run is one, an output file is not:
  // outputFile() refuses a directory).
  setExtraArgumentsHint(
      sub,
      [run, out, ompl,
       csv = sub.get_option("--csv")](const std::vector<std::string>& extras) -> std::string {
        const std::string form = "rmpbench export RUN --csv|--ompl -o FILE";
        if (extras.size() != 1 || run->count() == 0) return "export reads one run: " + form;
        if (out->count() > 0)
          return "export reads one run and writes the one file of -o (" + out->as<std::string>() +
                 "): " + form;
        auto folder = [](const std::string& p) {
          std::error_code ec;
          return std::filesystem::is_directory(p, ec);
        };
        const std::string given = run->as<std::string>(), extra = extras[0];
        const std::string format = ompl->count()  ? " --ompl"
                                   : csv->count() ? " --csv"
                                                  : " --csv|--ompl";
        if (folder(given)) return "did you mean -o " + extra + "? the file to write follows -o";
        if (folder(extra))
          return "did you mean 'rmpbench export " + extra + format + " -o " + given +
                 "'? the run comes first, the file to write after -o";
        return "neither is a run folder; export reads one run and writes the file after -o: "
               "rmpbench export RUN" +
               format + " -o FILE";
      });
  action = [a]() {
    if (!a->ompl && !a->csv) throw UsageError("export: name a format: --ompl or --csv");
    const RunData run = loadRun(a->run, /*need_trials=*/true);
    // What the export leaves out, said as merge and --resume say it (docs/formats.md).
    if (!run.bad_lines.empty())
      std::fprintf(stderr, "rmpbench: warning: %s\n", unreadableLinesNote(run).c_str());
    if (!run.summary.value("complete", true))
      std::fprintf(stderr,
                   "rmpbench: warning: %s: incomplete run (%s of %s): the export holds the trials "
                   "saved so far\n",
                   a->run.c_str(), std::to_string(run.summary.value("trials_saved", 0)).c_str(),
                   counted(run.summary.value("trials_total", 0), "trial").c_str());
    if (a->ompl) {
      for (const auto& f : writeOmplLogs(run, a->out)) std::printf("wrote %s\n", f.c_str());
    } else {
      writeTrialsCsv(run, a->out);
      std::printf("wrote %s (%s)\n", a->out.c_str(), counted(run.trials.size(), "trial").c_str());
    }
    return 0;
  };
}

}  // namespace rmpbench::cli
