#pragma once
/// A finished run as `rmpbench compare` and `rmpbench export` read it: OUT/summary.json and,
/// when present, the per-trial records of OUT/trials.jsonl (or OUT/trials.jsonl.gz).
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace rmpbench {

struct RunData {
  std::string path;         ///< as given on the command line
  nlohmann::json summary;   ///< summary.json, checked (format_version 1, cells)
  bool has_trials = false;  ///< per-trial records were found
  std::string trials_path;  ///< the file they came from
  std::vector<nlohmann::json>
      trials;  ///< the summary's trials: its hash, its planners, deduplicated
  /// Line numbers (1-based) of trial lines that are not a trial record (cut off by a kill,
  /// edited), skipped; `rmpbench export` reports them.
  std::vector<size_t> bad_lines;
};

/// Reads a run: a directory holding summary.json (and trials.jsonl or trials.jsonl.gz, used
/// when present), or a summary.json file (summary only; another file is refused as "expected a
/// run's output folder (or its summary.json), got a file"). `need_trials` makes missing trials an
/// error. Throws InputError naming the file and field on bad input.
RunData loadRun(const std::string& path, bool need_trials = false);

/// The note on the run's unreadable trial lines, as `export`, `compare`, `merge` and `--resume`
/// give it: "PATH: 2 unreadable lines skipped (the first: line 7)"; "" when there are none.
std::string unreadableLinesNote(const RunData& run);

/// Reads a whole file, gunzipping it when it is gzip-compressed. Throws InputError naming it.
std::string readMaybeGzipFile(const std::string& path);
/// gzip-compresses `data` (deterministic: no file name, mtime 0).
std::string gzipCompress(const std::string& data);

/// A sweep point (`{"KEY": value}` of a trial or cell) as text, "KEY=value" joined by spaces in
/// key order, strings without quotes ("rmp-ray.eta_rep=44 map.voxel_size=0.2"); "" for null or
/// an empty object.
std::string sweepPointText(const nlohmann::json& point);

/// A trial record without the fields that measure time: every key, at the top level and in
/// `stats`, whose name contains "time" or "latency" or ends in "_per_s" or "_hz", and
/// `stats.batch_trials` — except `sim_time_s` (steps × dt). What is left must be equal, bit for
/// bit, between two CPU runs of the same commit and seeds (docs/formats.md, "Exact
/// reproducibility").
nlohmann::json withoutTimings(const nlohmann::json& record);

}  // namespace rmpbench
