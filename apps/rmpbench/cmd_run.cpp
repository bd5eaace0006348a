// rmpbench run EXPERIMENT.json -o OUTDIR: every planner on every world, results streamed.
#include <cstdio>
#include <memory>

#include "commands.h"
#include "rmpbench/experiment/runner.h"

namespace rmpbench::cli {

void addRunCommand(CLI::App& sub, Action& action) {
  auto file = std::make_shared<std::string>();
  auto opt = std::make_shared<RunOptions>();
  auto quiet = std::make_shared<bool>(false);
  sub.add_option("experiment", *file, "experiment JSON file")->required();
  sub.add_option("-o,--out", opt->out_dir, "output directory")->required();
  sub.add_option("--threads", opt->threads, "worker threads (0 = all cores)")
      ->check(CLI::NonNegativeNumber);
  sub.add_flag("--resume", opt->resume, "keep finished trials of OUTDIR and run the rest");
  sub.add_flag("--force", opt->force, "overwrite an existing OUTDIR/trials.jsonl");
  sub.add_option("--device", opt->device, "cpu | gpu | auto")
      ->check(CLI::IsMember({"cpu", "gpu", "auto"}));
  sub.add_option("--limit-trials", opt->limit_trials,
                 "stop after this many new trials (for testing interrupted runs)");
  sub.add_flag("-q,--quiet", *quiet, "no progress line");
  action = [file, opt, quiet]() {
    const ExperimentConfig cfg = loadExperiment(*file);
    opt->progress = !*quiet;
    const nlohmann::json summary = runExperiment(cfg, *opt);
    std::printf("%s", formatSummaryTable(summary).c_str());
    std::printf("results: %s/trials.jsonl, %s/summary.json%s\n", opt->out_dir.c_str(),
                opt->out_dir.c_str(), summary["complete"].get<bool>() ? "" : " (incomplete)");
    return 0;
  };
}

}  // namespace rmpbench::cli
