#pragma once
/// Validators for command-line values with readable messages, one wording for every option
/// (docs/architecture.md "Errors"): "--dt: 1e-9 s is outside [1e-05, 10] s", "--threads: -1 is
/// outside [0, 4096]", "--voxel-size: 0 m is not > 0". CLI11's own ranges (CLI::Range) print
/// "Value 1e-9 not in range 0.000010 to 10.000000", limits such as the largest double in full
/// (310 digits), and an unsigned option takes "-1" as 2^64 - 1: every numeric option of every
/// command is checked by one of these instead. CLI11 prefixes the option's name. Below them, the
/// checks across options (distinctOutputFiles, replacedRunRecord), the parameter schema's errors
/// with the option named (overrideNamingOption, overrideFromOption) and the shared GPU note
/// (noteGpuSkipped).
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "rmpbench/core/error.h"
#include "rmpbench/core/params.h"
#include "rmpbench/experiment/runner.h"

namespace rmpbench::cli {

/// The values a number option takes: [lo, hi], or with an open end, (lo, hi) or (lo, hi]. An
/// infinite hi is no upper bound ("> 0").
struct Interval {
  double lo, hi;
  bool open_lo = false, open_hi = false;
};
inline Interval closedInterval(double lo, double hi) { return {lo, hi, false, false}; }
inline Interval openInterval(double lo, double hi) { return {lo, hi, true, true}; }
inline Interval aboveUpTo(double lo, double hi) { return {lo, hi, true, false}; }  ///< (lo, hi]

namespace check_detail {
inline std::string fmt(double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g", x);
  return buf;
}
/// Whole string is a finite number; sets *out.
inline bool readNumber(const std::string& s, double* out) {
  if (s.empty()) return false;
  char* end = nullptr;
  errno = 0;
  *out = std::strtod(s.c_str(), &end);
  return *end == '\0' && errno != ERANGE && std::isfinite(*out);
}
/// " s" for unit "s", "" for none.
inline std::string withUnit(const std::string& unit) { return unit.empty() ? "" : " " + unit; }
/// "[1e-05, 10] s", "(0, 1)", "> 0 m".
inline std::string text(const Interval& r, const std::string& unit) {
  if (std::isinf(r.hi)) return (r.open_lo ? "> " : ">= ") + fmt(r.lo) + withUnit(unit);
  return (r.open_lo ? "(" : "[") + fmt(r.lo) + ", " + fmt(r.hi) + (r.open_hi ? ")" : "]") +
         withUnit(unit);
}
inline bool contains(const Interval& r, double x) {
  return (r.open_lo ? x > r.lo : x >= r.lo) && (r.open_hi ? x < r.hi : x <= r.hi);
}
}  // namespace check_detail

/// A finite number in `range`, in `unit` (a word such as "s", "m", "m/s", "deg"; "" for none):
/// "1e-9 s is outside [1e-05, 10] s", "0 m is not > 0". The value is echoed as typed (printed
/// back with %.10g, 10.000000000000002 would read "10 s is outside [1e-05, 10] s"). `what` names
/// the element of a multi-value option ("elevation 90 deg is outside (-90, 90) deg").
inline CLI::Validator numberIn(Interval range, const std::string& unit = "",
                               const std::string& what = "") {
  using namespace check_detail;
  const std::string of = what.empty() ? "" : what + " ";
  return CLI::Validator(
      [range, unit, of](std::string& s) -> std::string {
        double x = 0;
        if (!readNumber(s, &x))
          return "expected " + of + "a finite number " +
                 std::string(std::isinf(range.hi) ? "" : "in ") + text(range, unit) + ", got '" +
                 s + "'";
        if (contains(range, x)) return {};
        const std::string value = of + s + withUnit(unit);
        if (std::isinf(range.hi)) return value + " is not " + text(range, "");
        return value + " is outside " + text(range, unit);
      },
      of + (std::isinf(range.hi) ? "" : "in ") + text(range, unit));
}

/// A finite number in [lo, hi] `unit`.
inline CLI::Validator numberIn(double lo, double hi, const std::string& unit = "") {
  return numberIn(closedInterval(lo, hi), unit);
}

/// A finite number > 0 `unit`; `what` as for numberIn.
inline CLI::Validator positiveNumber(const std::string& unit = "", const std::string& what = "") {
  return numberIn(openInterval(0, std::numeric_limits<double>::infinity()), unit, what);
}

/// Any finite number (a coordinate, an angle): CLI11 alone says "Could not convert: --target =
/// 1,1,x".
inline CLI::Validator finiteNumber() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        double x = 0;
        return check_detail::readNumber(s, &x) ? "" : "expected a finite number, got '" + s + "'";
      },
      "finite");
}

/// An integer in [lo, hi] (decimal digits, optional leading '-'): "-1 is outside [0, 4096]";
/// `what` names the element of a multi-value option ("height 100 is outside [240, 4096]").
inline CLI::Validator integerIn(long long lo, long long hi, const std::string& what = "") {
  return CLI::Validator(
      [lo, hi, what](std::string& s) -> std::string {
        const std::string range = "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
        char* end = nullptr;
        errno = 0;
        const long long v = std::strtoll(s.c_str(), &end, 10);
        const std::string of = what.empty() ? "" : " " + what;
        if (s.empty() || *end != '\0' || errno == ERANGE)
          return "expected" + of + " an integer in " + range + ", got '" + s + "'";
        if (v < lo || v > hi)
          return (what.empty() ? "" : what + " ") + s + " is outside " + range;  // as typed
        return {};
      },
      (what.empty() ? "" : what + " ") + "integer in [" + std::to_string(lo) + ", " +
          std::to_string(hi) + "]");
}

/// A seed: an integer in [0, 2^64 - 1]; a negative one is an error, not 2^64 - 1.
inline CLI::Validator seedValue() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        const std::string what =
            "expected an integer in [0, 18446744073709551615], got '" + s + "'";
        if (s.empty() || s.find_first_not_of("0123456789") != std::string::npos) return what;
        errno = 0;
        (void)std::strtoull(s.c_str(), nullptr, 10);
        return errno == ERANGE ? what : std::string{};
      },
      "integer in [0, 2^64-1]");
}

/// A path that is not the empty string (an empty -o once surfaced as ": cannot create directory").
/// For the output directories of run, merge and reproduce.
inline CLI::Validator nonEmptyPath() {
  return CLI::Validator(
      [](std::string& s) -> std::string { return s.empty() ? "must not be empty" : ""; }, "PATH");
}

/// The path of an output file: not empty, not an existing directory, not ending in '/', and in
/// an existing folder (written atomically, such a path once failed after the work with "rename
/// failed: Is a directory" or "cannot write: No such file or directory", naming no option).
/// Every option that names a file to write uses this one.
inline CLI::Validator outputFile() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        if (s.empty()) return "must not be empty";
        std::error_code ec;
        if (std::filesystem::is_directory(s, ec))
          return s + " is a directory, expected a file path";
        if (s.back() == '/') return s + " ends in '/', expected a file path";
        std::string folder = std::filesystem::path(s).parent_path().string();
        if (folder.empty()) folder = ".";
        if (!std::filesystem::is_directory(folder, ec))
          return folder + " is not a directory (the folder of " + s + ")";
        return {};
      },
      "FILE");
}

namespace check_detail {
/// The directory entry that writing `p` replaces: outputs are written atomically (a rename onto
/// the name), so the folder is resolved (".", "..", linked folders) and the name kept as given (a
/// link there, symbolic or hard, is replaced, not written through).
inline std::filesystem::path writtenEntry(const std::string& p) {
  namespace fs = std::filesystem;
  const fs::path path(p);
  const fs::path folder = path.parent_path().empty() ? fs::path(".") : path.parent_path();
  std::error_code ec;
  const fs::path real = fs::canonical(folder, ec);
  return (ec ? fs::absolute(folder, ec).lexically_normal() : real) / path.filename();
}
}  // namespace check_detail

/// Whether writing the output `out` replaces the input file `in` (named alike, through linked
/// folders, or `in` a link to it): the input would be gone after the command.
inline bool overwritesInput(const std::string& out, const std::string& in) {
  const std::filesystem::path entry = check_detail::writtenEntry(out);
  std::error_code ec;
  const std::filesystem::path target = std::filesystem::canonical(in, ec);
  return entry == check_detail::writtenEntry(in) || (!ec && entry == target);
}

// The record files of a run folder are the runner's runRecordFiles() (runner.h): what `run` and
// `merge` write there and `export`, `render --run`, `compare`, `merge` and `run --resume` read.
// Reserved here whether or not the folder holds each yet (a trials.jsonl.gz beside a
// trials.jsonl would be read in its place where the other is gone).

/// The record file of the run `run` that writing `out` replaces, "" if none: of a run folder,
/// one of its runRecordFiles() (named alike, through linked folders, or a link to one); of a
/// file (a summary.json as `compare` takes it), that file. Other files in the folder are not the
/// run's (`render --run OUT -o OUT/o100-s7.png` and `export OUT --csv -o OUT/trials.csv` are
/// fine; docs/architecture.md "Errors").
inline std::string replacedRunRecord(const std::string& out, const std::string& run) {
  std::error_code ec;
  if (!std::filesystem::is_directory(run, ec)) return overwritesInput(out, run) ? run : "";
  for (const std::string& name : runRecordFiles()) {
    const std::string record = (std::filesystem::path(run) / name).string();
    if (overwritesInput(out, record)) return record;
  }
  return {};
}

/// The record file of a run that writing `out` replaces, "" if none: `out` is named as one of
/// runRecordFiles() (through linked folders too) in a folder that holds a run, i.e. at least two
/// of them (a run writes experiment.json and trials.jsonl at once; a committed run keeps
/// experiment.json, summary.json and trials.jsonl.gz). Once `world -o RUN/trials.jsonl` replaced
/// a run's trials with a world file and exited 0. A folder with one such file (a world written as
/// experiment.json) holds no run.
inline std::string recordOfARun(const std::string& out) {
  namespace fs = std::filesystem;
  const fs::path entry = check_detail::writtenEntry(out);
  const auto& names = runRecordFiles();
  if (std::find(names.begin(), names.end(), entry.filename().string()) == names.end()) return {};
  int held = 0;
  std::error_code ec;
  for (const std::string& name : names) held += fs::exists(entry.parent_path() / name, ec) ? 1 : 0;
  return held >= 2 ? out : std::string();
}

/// The output-file options of one command name distinct files, none of them an input file of
/// the command nor a record file of a run folder it reads: two outputs naming one file once
/// wrote one over the other and exited 0, an output naming the input world wrote over it,
/// `export RUN --csv -o RUN/trials.jsonl` replaced the run's trials with a CSV table, and no
/// output replaces a record file of any run folder (recordOfARun: "--output R/summary.json would
/// replace a record file of the run in R (write the output elsewhere)"). Every command that
/// writes a file calls this, with its outputs at least. Checked
/// once the line is read (CLI11's final callback of `sub`, so at most one call per command),
/// after outputFile() has checked each: "--esdf-npy e.npy and --tsdf-npy ./e.npy are the same
/// file (give each output its own)", "--esdf-npy w.json is the input world w.json (write the
/// output elsewhere)", "--out R/trials.jsonl would replace R/trials.jsonl, a record file of the
/// input run R (write the output elsewhere)". Options not given are skipped; files are compared
/// as writtenEntry(), overwritesInput() and replacedRunRecord() say.
inline void distinctOutputFiles(CLI::App& sub, std::vector<CLI::Option*> outputs,
                                std::vector<CLI::Option*> inputs = {},
                                std::vector<CLI::Option*> runs = {}) {
  sub.final_callback([outputs, inputs, runs]() {
    using Given = std::vector<std::pair<const CLI::Option*, std::string>>;
    auto given = [](const std::vector<CLI::Option*>& options) {
      Given out;
      for (const CLI::Option* o : options)
        if (o->count() > 0) out.emplace_back(o, o->as<std::string>());
      return out;
    };
    const Given outs = given(outputs), ins = given(inputs), run_dirs = given(runs);
    for (size_t i = 0; i < outs.size(); ++i) {
      const std::string& a = outs[i].second;
      for (const auto& [run_option, run] : run_dirs)
        if (const std::string record = replacedRunRecord(a, run); !record.empty()) {
          const std::string named =  // "--run OUT", or a positional's value alone
              (run_option->get_name().rfind("-", 0) == 0 ? run_option->get_name() + " " : "") + run;
          throw CLI::ValidationError(
              outs[i].first->get_name() + " " + a +
              (record == run
                   ? " is the input run " + named
                   : " would replace " + record + ", a record file of the input run " + named) +
              " (write the output elsewhere)");
        }
      if (!recordOfARun(a).empty()) {
        const std::string folder = std::filesystem::path(a).parent_path().string();
        throw CLI::ValidationError(
            outs[i].first->get_name() + " " + a + " would replace a record file of the run in " +
            (folder.empty() ? "." : folder) + " (write the output elsewhere)");
      }
      for (const auto& [in_option, in] : ins)
        if (overwritesInput(a, in))
          throw CLI::ValidationError(outs[i].first->get_name() + " " + a + " is the input " +
                                     in_option->get_name() + " " + in +
                                     " (write the output elsewhere)");
      for (size_t j = i + 1; j < outs.size(); ++j) {
        const std::string& b = outs[j].second;
        if (check_detail::writtenEntry(a) != check_detail::writtenEntry(b)) continue;
        throw CLI::ValidationError(outs[i].first->get_name() + " " + a + " and " +
                                   outs[j].first->get_name() + " " + b +
                                   " are the same file (give each output its own)");
      }
    }
  });
}

/// `assignments` (name=value, as --set, --sim and --planner TYPE:... give them) over `base`, by the
/// schema's own checks, with the option named first: the schema says "eta_rep: must be in [0,
/// 1e+06], got -1", the user reads "--set eta_rep: must be in [0, 1e+06], got -1".
inline ParamValues overrideNamingOption(const ParamSchema& schema, const ParamValues& base,
                                        const std::vector<std::string>& assignments,
                                        const std::string& option) {
  try {
    return schema.override(base, assignments);
  } catch (const InputError& e) {
    throw UsageError(option + " " + e.what());
  }
}

/// The value of an option that sets one parameter of the schema (lidar's --sensor and --preset),
/// by the schema's checks, the option named in place of the parameter: "--sensor: unknown value
/// 'x' (expected os1-64|os0-128|generic)", not "lidar.sensor: ...".
inline ParamValues overrideFromOption(const ParamSchema& schema, const ParamValues& base,
                                      const std::string& param, const std::string& value,
                                      const std::string& option) {
  try {
    return schema.override(base, {param + "=" + value});
  } catch (const InputError& e) {
    const std::string m = e.what();
    throw UsageError(option + ": " +
                     (m.rfind(param + ": ", 0) == 0 ? m.substr(param.size() + 2) : m));
  }
}

/// The note of a command asked for `--device auto` on a host without a usable GPU (bench,
/// lidar --bench): one line on stderr, the same words for every command.
inline void noteGpuSkipped(const std::string& why) {
  std::fprintf(stderr, "rmpbench: note: GPU cases skipped: %s\n", why.c_str());
}

}  // namespace rmpbench::cli
