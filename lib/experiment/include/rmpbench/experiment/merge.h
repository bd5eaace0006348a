#pragma once
/// rmpbench merge: combines the output directories of the shards of one experiment (and resumed
/// runs of it) into one, whose summary.json is the one an unsharded run writes (docs/formats.md
/// "Merged runs" says which fields differ: the build's host, date and threads, timings).
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace rmpbench {

struct MergeOptions {
  std::vector<std::string> inputs;  ///< output directories of `rmpbench run` (shards or whole)
  std::string out_dir;              ///< where the merged run goes (must not be an input)
  bool force = false;               ///< replace a merged run already in out_dir
  /// join inputs of different builds (shards continued after a rebuild): the merged summary's
  /// `builds` lists every build of every input; disagreeing trials are still refused
  bool allow_other_build = false;
};

struct MergeResult {
  nlohmann::json summary;          ///< also written to out_dir/summary.json
  std::vector<std::string> notes;  ///< duplicates dropped, unreadable lines, missing trials
  size_t duplicates = 0;           ///< trials found in more than one input (kept once)
  size_t missing = 0;              ///< trials of the experiment found in no input
};

/// Refuses an input given twice (the same directory by std::filesystem::equivalent: A and ./A/,
/// a symlink) with an InputError naming both spellings. Checks that every input holds the same
/// experiment (experiment hash) run by the same build (build.version of its summary.json, and its
/// `builds` list where a run was resumed across builds, which the merged summary keeps):
/// InputError naming the first that differs (unless allow_other_build). Trials found twice with
/// different outcomes or step counts are an InputError too (a deterministic run never disagrees
/// with itself); equal duplicates are kept once and counted; missing trials are counted and the
/// merged summary is incomplete. Files are written atomically.
MergeResult mergeRuns(const MergeOptions& options);

}  // namespace rmpbench
