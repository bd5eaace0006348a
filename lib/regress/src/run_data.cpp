// Reading finished runs (run_data.h): summary.json, trials.jsonl or trials.jsonl.gz.
#include "rmpbench/regress/run_data.h"
#include "rmpbench/experiment/runner.h"

#include <zlib.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "rmpbench/core/counted.h"
#include "rmpbench/core/error.h"

namespace fs = std::filesystem;

namespace rmpbench {

std::string readMaybeGzipFile(const std::string& path) {
  gzFile f = gzopen(path.c_str(), "rb");  // reads plain files as they are
  if (!f) throw InputError(path + ": cannot open");
  std::string out;
  char buf[1 << 16];
  for (;;) {
    const int n = gzread(f, buf, sizeof(buf));
    if (n < 0) {
      int err = 0;
      const std::string msg = gzerror(f, &err);
      gzclose(f);
      throw InputError(path + ": cannot read (" + msg + ")");
    }
    if (n == 0) break;
    out.append(buf, static_cast<size_t>(n));
  }
  gzclose(f);
  return out;
}

std::string gzipCompress(const std::string& data) {
  z_stream zs = {};
  // windowBits 15 + 16: a gzip wrapper with a default header (no name, mtime 0).
  if (deflateInit2(&zs, 9, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY) != Z_OK)
    throw std::runtime_error("zlib: deflateInit2 failed");
  std::string out(deflateBound(&zs, data.size()) + 64, '\0');
  zs.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(data.data()));
  zs.avail_in = static_cast<uInt>(data.size());
  zs.next_out = reinterpret_cast<Bytef*>(out.data());
  zs.avail_out = static_cast<uInt>(out.size());
  const int rc = deflate(&zs, Z_FINISH);
  const size_t written = zs.total_out;
  deflateEnd(&zs);
  if (rc != Z_STREAM_END) throw std::runtime_error("zlib: deflate did not finish");
  out.resize(written);
  return out;
}

namespace {

void checkSummary(const nlohmann::json& s, const std::string& file) {
  if (!s.is_object()) throw InputError(file + ": not a JSON object");
  if (!s.contains("format_version") || s["format_version"] != 1)
    throw InputError(file + ": format_version: must be 1 (a summary.json of rmpbench run)");
  if (!s.contains("cells") || !s["cells"].is_array())
    throw InputError(file + ": cells: missing or not an array");
  for (size_t i = 0; i < s["cells"].size(); ++i) {
    const auto& c = s["cells"][i];
    const std::string at = file + ": cells[" + std::to_string(i) + "]";
    if (!c.is_object()) throw InputError(at + ": not an object");
    if (!c.contains("planner") || !c["planner"].is_string())
      throw InputError(at + ".planner: missing or not a string");
    for (const char* k : {"obstacles", "trials", "successes"})
      if (!c.contains(k) || !c[k].is_number_integer() || c[k].get<long>() < 0)
        throw InputError(at + "." + k + ": missing or not an integer >= 0");
    if (c["successes"].get<long>() > c["trials"].get<long>())
      throw InputError(at + ".successes: more than trials");
  }
  for (const char* k : {"experiment_hash"})
    if (!s.contains(k) || !s[k].is_string()) throw InputError(file + ": " + k + ": missing");
  if (!s.contains("resolved") || !s["resolved"].is_object())
    throw InputError(file + ": resolved: missing or not an object");
}

}  // namespace

RunData loadRun(const std::string& path, bool need_trials) {
  RunData run;
  run.path = path;
  std::string summary_path;
  std::error_code ec;
  if (fs::is_directory(path, ec)) {
    summary_path = (fs::path(path) / "summary.json").string();
    for (const char* name : {"trials.jsonl", "trials.jsonl.gz"}) {
      const std::string p = (fs::path(path) / name).string();
      if (fs::exists(p, ec)) {
        run.trials_path = p;
        break;
      }
    }
  } else if (fs::exists(path, ec)) {
    summary_path = path;
  } else {
    throw InputError(path + ": no such file or directory");
  }
  if (!fs::exists(summary_path, ec))
    throw InputError(summary_path + ": missing (is " + path +
                     " an output folder of rmpbench run?)");
  const nlohmann::json s =
      nlohmann::json::parse(readMaybeGzipFile(summary_path), nullptr, /*allow_exceptions=*/false);
  // A file given for a run that is no summary (its trials.jsonl, one trial record, another
  // JSON): the hint a folder without summary.json gets, not a JSON verdict on it.
  if (summary_path == path && (s.is_discarded() || !s.is_object() || !s.contains("cells")))
    throw InputError(path +
                     ": expected a run's output folder (or its summary.json), got a file (is " +
                     (fs::path(path).has_parent_path() ? fs::path(path).parent_path().string()
                                                       : std::string(".")) +
                     " the output folder of rmpbench run?)");
  if (s.is_discarded()) throw InputError(summary_path + ": not valid JSON");
  checkSummary(s, summary_path);
  run.summary = s;
  if (run.trials_path.empty()) {
    if (need_trials)
      throw InputError(path + ": no trials.jsonl or trials.jsonl.gz (per-trial records needed)");
    return run;
  }
  // The trials the summary summarizes: its experiment hash, its planners, one per planner|world
  // (per sweep point in sweeps: the same world and planner run at every point).
  const std::string hash = s["experiment_hash"].get<std::string>();
  std::set<std::string> planners, keys;
  for (const auto& c : s["cells"]) planners.insert(c["planner"].get<std::string>());
  std::istringstream in(readMaybeGzipFile(run.trials_path));
  std::string line;
  for (size_t n = 1; std::getline(in, line); ++n) {
    if (line.empty()) continue;
    auto j = nlohmann::json::parse(line, nullptr, /*allow_exceptions=*/false);
    if (j.is_discarded() || !isTrialRecord(j)) {  // the one rule of resume and merge
      run.bad_lines.push_back(n);  // cut off by a kill or edited; the summary does not count it
      continue;
    }
    if (j.value("experiment_hash", std::string()) != hash) continue;
    if (!planners.count(j["planner"].get<std::string>())) continue;
    const auto point = j.find("point");
    if (!keys.insert(j["planner"].get<std::string>() + "|" + j["world"].get<std::string>() + "|" +
                     (point == j.end() ? std::string() : point->dump()))
             .second)
      continue;
    run.trials.push_back(std::move(j));
  }
  run.has_trials = true;
  return run;
}

std::string unreadableLinesNote(const RunData& run) {
  if (run.bad_lines.empty()) return "";
  return run.trials_path + ": " + counted(run.bad_lines.size(), "unreadable line") +
         " skipped (the first: line " + std::to_string(run.bad_lines.front()) + ")";
}

namespace {

/// A key that holds a measured time or rate: its name says so (docs/formats.md).
bool isTimingKey(const std::string& k) {
  auto ends = [&](const char* suffix) {
    const std::string s = suffix;
    return k.size() >= s.size() && k.compare(k.size() - s.size(), s.size(), s) == 0;
  };
  return k.find("time") != std::string::npos || k.find("latency") != std::string::npos ||
         ends("_per_s") || ends("_hz") || k == "batch_trials";
}

void dropTimingKeys(nlohmann::json& obj) {
  for (auto it = obj.begin(); it != obj.end();)
    if (isTimingKey(it.key()) && it.key() != "sim_time_s")  // sim time = steps × dt
      it = obj.erase(it);
    else
      ++it;
}

}  // namespace

std::string sweepPointText(const nlohmann::json& point) {
  std::string s;
  if (point.is_object())
    for (const auto& [k, v] : point.items())
      s += (s.empty() ? "" : " ") + k + "=" + (v.is_string() ? v.get<std::string>() : v.dump());
  return s;
}

nlohmann::json withoutTimings(const nlohmann::json& record) {
  nlohmann::json r = record;
  if (!r.is_object()) return r;
  dropTimingKeys(r);
  if (r.contains("stats") && r["stats"].is_object()) dropTimingKeys(r["stats"]);
  return r;
}

}  // namespace rmpbench
