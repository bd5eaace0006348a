// rmpbench merge OUT1 OUT2 ... -o OUT: shards (--shard K/N) and resumed runs of one experiment
// into one run directory whose summary equals an unsharded run's (docs/formats.md "Merged runs").
// Exit codes: 0 complete; 1 trials missing or errored; 2 inputs of different experiments or
// builds, or trials that disagree.
#include <cstdio>
#include <memory>

#include "cli_checks.h"
#include "commands.h"
#include "rmpbench/core/counted.h"
#include "rmpbench/experiment/merge.h"
#include "rmpbench/experiment/runner.h"

namespace rmpbench::cli {

void addMergeCommand(CLI::App& sub, Action& action) {
  auto opt = std::make_shared<MergeOptions>();
  auto quiet = std::make_shared<bool>(false);
  sub.add_option("inputs", opt->inputs, "output directories of rmpbench run (shards)")->required();
  sub.add_option("-o,--out", opt->out_dir, "directory of the merged run")
      ->required()
      ->type_name("OUT")  // as --force's help names it
      ->check(cli::nonEmptyPath().description(""));
  sub.add_flag("--force", opt->force, "replace a merged run already in OUT");
  sub.add_flag("--allow-other-build", opt->allow_other_build,
               "join shards of different builds (summary.json lists every build)");
  sub.add_flag("-q,--quiet", *quiet, "no summary table");
  action = [opt, quiet]() {
    const MergeResult r = mergeRuns(*opt);
    for (const auto& note : r.notes) std::fprintf(stderr, "[merge] %s\n", note.c_str());
    if (!*quiet) std::printf("%s", formatSummaryTable(r.summary).c_str());
    const size_t saved = r.summary["trials_saved"], total = r.summary["trials_total"];
    const size_t errors = r.summary["errors"];
    std::printf("merged %s: %zu of %s, %s, %zu missing -> %s\n",
                counted(opt->inputs.size(), "input").c_str(), saved,
                counted(total, "trial").c_str(), counted(r.duplicates, "duplicate").c_str(),
                r.missing, opt->out_dir.c_str());
    std::fflush(stdout);
    if (r.missing > 0) {
      std::fprintf(stderr, "rmpbench: error: %zu of %s missing from the inputs\n", r.missing,
                   counted(total, "trial").c_str());
      return 1;
    }
    if (errors > 0) {
      std::fprintf(stderr, "rmpbench: error: %zu of %s errored\n", errors,
                   counted(total, "trial").c_str());
      return 1;
    }
    return 0;
  };
}

}  // namespace rmpbench::cli
