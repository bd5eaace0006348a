// rmpbench bench: a front end over the benchmark fixtures of bench/fixtures (Google Benchmark):
// single-query policy evaluation rate vs rays (CPU: one core; GPU: per launch mode), batched
// GPU throughput, map build times, on one world and the states of one sampler. Prints Google
// Benchmark's table and (with --json) writes the bench JSON (docs/formats.md "Bench JSON"):
// medians over repetitions plus device, drivers, clocks, commit, build flags and date.
// The paper protocol is an experiment file (experiments/paper_protocol.json, `rmpbench run`).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "cli_checks.h"
#include "commands.h"
#include "rmpbench/bench/fixtures.h"
#include "rmpbench/core/atomic_file.h"
#include "rmpbench/core/counted.h"
#include "rmpbench/core/error.h"
#include "rmpbench/core/system.h"
#include "rmpbench/policy/presets.h"

namespace rmpbench::cli {
namespace {

/// The error of a --filter that selects no benchmark case, with a hint.
UsageError noCaseMatches(const std::string& spec, const std::string& hint) {
  return UsageError("--filter: '" + spec + "' matches no case (" + hint + ")");
}

/// The Google Benchmark filter that runs exactly the cases whose name (as the JSON rows carry it,
/// cpu/single_query/voxel_m:0.2/rays:1024) `spec` selects: a POSIX extended regular expression
/// searched anywhere in the name, or with a leading '-' the cases it does not match. The
/// library's own names carry suffixes (/min_time:0.050/repeats:3/manual_time), so its filter
/// would miss 'rays:1024$' and print a line of its own; it gets the selected names instead,
/// anchored. InputError naming --filter for a spec that does not compile or selects no case.
/// `spec` as the regular expression it is (without a leading '-'); false if it does not compile.
bool compileFilter(const std::string& spec, std::regex* re) {
  const bool negative = !spec.empty() && spec[0] == '-';
  try {
    *re = std::regex(negative ? spec.substr(1) : spec, std::regex_constants::extended);
  } catch (const std::regex_error&) {
    return false;
  }
  return true;
}

/// --filter's check when the line is read, before any case is registered or note printed (a
/// GPU note once came before this error): "'(' is not a valid regular expression".
CLI::Validator filterExpression() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        std::regex re;
        return compileFilter(s, &re) ? "" : "'" + s + "' is not a valid regular expression";
      },
      "REGEX");
}

/// `gpu_skipped`: why the GPU cases were not registered ("" if they were or were not asked for),
/// named in the hint of a filter that matches nothing, as the cases it might have meant.
std::string casesFilter(const std::string& spec, const std::vector<std::string>& names,
                        const std::string& gpu_skipped) {
  const bool negative = !spec.empty() && spec[0] == '-';
  std::regex re;
  if (!compileFilter(spec, &re))
    throw UsageError("--filter: '" + spec + "' is not a valid regular expression");
  std::string alternatives;
  for (const std::string& n : names) {
    if (std::regex_search(n, re) == negative) continue;
    alternatives += alternatives.empty() ? "" : "|";
    for (char ch : n) {  // names are [a-z0-9_:./]; escape whatever is special in ERE
      if (std::string_view(".[]{}()\\*+?^$|").find(ch) != std::string_view::npos)
        alternatives += '\\';
      alternatives += ch;
    }
  }
  if (alternatives.empty())
    throw noCaseMatches(
        spec, "names like cpu/single_query/voxel_m:0.2/rays:1024" +
                  (gpu_skipped.empty() ? std::string() : "; no GPU cases: " + gpu_skipped));
  return "^(" + alternatives + ")(/|$)";
}

struct BenchOptions {
  std::string device = "auto";
  std::string json_path;
  bool quick = false;
  int obstacles = 100;
  uint64_t seed = 1;
  std::vector<double> voxel_sizes_m;
  std::vector<int> rays;
  int repetitions = 0;    // 0: the config's (5, --quick 3)
  double min_time_s = 0;  // 0: the config's (0.2 s, --quick 0.05 s)
  bool no_maps = false;
  std::string filter;
};

/// The note in place of Google Benchmark's "Library was built as DEBUG" warning, for rmpbench
/// built as `build_type`.
std::string libraryDebugNote(const std::string& build_type) {
  std::string note =
      "rmpbench: note: the benchmark library (Debian's libbenchmark package) was built without "
      "NDEBUG, hence its DEBUG warning; the cases are rmpbench's code, built " +
      (build_type.empty() ? std::string("(unknown)") : build_type);
  if (build_type != "Release" && build_type != "RelWithDebInfo")
    note += ": build rmpbench as Release (scripts/build.sh) for timings";
  return note + " (docs/formats.md)";
}

/// Keeps every run (each repetition and the aggregates) and shows Google Benchmark's table of
/// the aggregates only (of the runs themselves when there is one repetition).
class Collector : public benchmark::BenchmarkReporter {
 public:
  explicit Collector(bool aggregates_only)
      : console_(benchmark::ConsoleReporter::OO_Tabular), aggregates_only_(aggregates_only) {}
  /// The library's context (machine, caches, load) as it prints it, but for its line
  /// "***WARNING*** Library was built as DEBUG. Timings may be affected.": that is the build of
  /// Debian's libbenchmark package (compiled without NDEBUG), not of rmpbench, whose cases are
  /// timed in our own code. One note says so, with our build type (docs/formats.md "Bench JSON").
  bool ReportContext(const Context& c) override {
    std::ostringstream context;
    console_.SetErrorStream(&context);
    const bool ok = console_.ReportContext(c);
    console_.SetErrorStream(&std::cerr);
    std::istringstream lines(context.str());
    for (std::string line; std::getline(lines, line);) {
      if (line.find("Library was built as DEBUG") != std::string::npos) {
        std::fprintf(stderr, "%s\n",
                     libraryDebugNote(bench::buildFacts().value("build_type", "")).c_str());
        continue;
      }
      std::fprintf(stderr, "%s\n", line.c_str());
    }
    return ok;
  }
  void ReportRuns(const std::vector<Run>& runs) override {
    std::vector<Run> shown;
    for (const Run& r : runs) {
      runs_.push_back(r);
      if (!aggregates_only_ || r.run_type == Run::RT_Aggregate || r.error_occurred)
        shown.push_back(r);
    }
    if (!shown.empty()) console_.ReportRuns(shown);
  }
  void Finalize() override { console_.Finalize(); }
  const std::vector<Run>& runs() const { return runs_; }

 private:
  benchmark::ConsoleReporter console_;
  bool aggregates_only_;
  std::vector<Run> runs_;
};

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/// The repetitions of one case: seconds per iteration and counters of each.
struct CaseRuns {
  std::vector<double> seconds, cpu_seconds;
  std::map<std::string, std::vector<double>> counters;
  std::vector<long long> iterations;
  std::string error;
};

nlohmann::json caseRow(const bench::CaseInfo& info, const CaseRuns& r) {
  const double med = median(r.seconds);
  double mean = 0, var = 0;
  for (double s : r.seconds) mean += s / r.seconds.size();
  for (double s : r.seconds) var += (s - mean) * (s - mean);
  const double cv =
      r.seconds.size() > 1 && mean > 0 ? std::sqrt(var / (r.seconds.size() - 1)) / mean : 0.0;
  auto counter = [&](const char* k) {
    auto it = r.counters.find(k);
    return it == r.counters.end() ? 0.0 : median(it->second);
  };
  nlohmann::json j;
  j["name"] = "";  // filled by the caller
  j["voxel_m"] = info.voxel_m;
  if (info.kind == "single_query" || info.kind == "batched") {
    j["rays"] = info.rays;
    if (!info.mode.empty()) j[info.kind == "batched" ? "math" : "mode"] = info.mode;
    if (info.kind == "batched") j["states"] = info.states;
    j["median_s"] = med;
    if (info.device == "cpu") j["cpu_median_s"] = median(r.cpu_seconds);  // shared machines
    if (info.kind == "single_query") j["rate_hz"] = 1.0 / med;
    j["ray_policies_per_s"] = static_cast<double>(info.rays) * std::max(1, info.states) / med;
    if (r.counters.count("hit_fraction")) j["hit_fraction"] = counter("hit_fraction");
  } else if (info.device == "cpu") {  // map_build
    j["voxels"] = std::llround(counter("voxels"));
    j["total_s"] = med;
    j["occupancy_s"] = counter("occupancy_s");
    j["esdf_s"] = counter("esdf_s");
    j["threads"] = std::lround(counter("threads"));
  } else {
    const long nx = std::lround(counter("nx")), ny = std::lround(counter("ny")),
               nz = std::lround(counter("nz"));
    j["voxel_m"] = counter("voxel_m");  // the 256³ case: the world's longest side / 256
    if (info.grid_side > 0) j["grid"] = {nx, ny, nz};
    j["voxels"] = std::llround(counter("voxels"));
    j["total_ms"] = med * 1e3;
    j["occupancy_ms"] = counter("occupancy_ms");
    j["esdf_ms"] = counter("esdf_ms");
  }
  j["cv"] = cv;
  j["repetitions"] = r.seconds.size();
  j["iterations"] = r.iterations.empty() ? 0 : r.iterations.front();
  return j;
}

int runBench(const BenchOptions& o) {
  const bool want_cpu = o.device != "gpu", want_gpu = o.device != "cpu";
  bench::BenchConfig c = o.quick ? bench::quickConfig() : bench::BenchConfig{};
  c.obstacles = o.obstacles;
  c.world_seed = o.seed;
  if (!o.voxel_sizes_m.empty()) c.voxel_sizes_m = o.voxel_sizes_m;
  if (!o.rays.empty()) c.rays = o.rays;
  if (o.repetitions > 0) c.repetitions = o.repetitions;
  if (o.min_time_s > 0) c.min_time_s = o.min_time_s;
  c.map_builds = !o.no_maps;

  std::vector<std::string> names;
  std::string gpu_why;
  bool gpu_ran = false;
  if (want_gpu) {
    gpu_ran = bench::registerGpuBenchmarks(c, &names, &gpu_why);
    if (!gpu_ran && o.device == "gpu") throw ResourceError("--device gpu: " + gpu_why);
  }
  if (want_cpu) {
    const std::vector<std::string> n = bench::registerCpuBenchmarks(c);
    names.insert(names.end(), n.begin(), n.end());
  }
  // The selection's errors come first and alone; only then the note of skipped GPU cases.
  const std::string spec = o.filter.empty() ? std::string(".") : o.filter;
  const std::string selected = casesFilter(spec, names, want_gpu && !gpu_ran ? gpu_why : "");
  if (want_gpu && !gpu_ran) noteGpuSkipped(gpu_why);

  nlohmann::json j;
  j["format_version"] = 2;
  j["command"] = "rmpbench bench";
  j["commit"] = buildVersion();
  j["date"] = utcNowIso8601();
  j["host"] = hostName();
  j["device_kind"] = gpu_ran ? "gpu" : "cpu";
  nlohmann::json devices = nlohmann::json::array();
  if (want_cpu) devices.push_back("cpu");
  if (gpu_ran) devices.push_back("gpu");
  j["devices"] = devices;
  if (want_gpu && !gpu_ran) j["gpu_skipped"] = gpu_why;
  j["quick"] = o.quick;
  j["world"] = {{"generator", "reference"}, {"obstacles", c.obstacles}, {"seed", c.world_seed}};
  j["preset"] = c.preset;
  j["voxel_sizes_m"] = c.voxel_sizes_m;
  const double radius = policyPreset(c.preset).radius_m;
  int drawn = c.single_states;
  for (const auto& b : c.batches) drawn = std::max(drawn, b.second);
  j["states"] = {{"sampler", "bench::sampleStates (bench/fixtures/src/states.cpp)"},
                 {"seed", c.sampling.seed},
                 {"drawn", drawn},
                 {"single_query_states", c.single_states},
                 {"clearance_m", {c.sampling.min_clearance_m, radius}},
                 {"velocity_component_mps", {-c.sampling.max_speed_mps, c.sampling.max_speed_mps}},
                 {"positions", "uniform in the world interior"}};
  j["harness"] = {{"library", "Google Benchmark"},
                  {"repetitions", c.repetitions},
                  {"min_time_s", c.min_time_s},
                  {"statistic", "median over repetitions of the time per iteration"},
                  {"filter", o.filter}};
  j["timing"] = {
      {"cpu_single_query", "one RayPolicyCpu::evaluate on one core, Google Benchmark's timer"},
      {"cpu_map_build", "buildMap (occupancy + signed ESDF) on every hardware thread, wall clock"},
      {"gpu_single_query",
       "host wall clock around one blocking query (launch or doorbell, reduce, read back), "
       "manual time, after 100 warm-up queries"},
      {"gpu_batched", "CUDA events around one batched launch on the stream, manual time"},
      {"gpu_map_build", "CUDA events of GpuMap::build (occupancy, EDT, TSDF), manual time"}};
  j["build"] = bench::buildFacts();
  j["host_cpu"] = bench::cpuFacts();
  if (gpu_ran) j["gpu"] = bench::gpuFacts();  // device, drivers, clocks before the run

  // The GPU objects the cases keep go before the CUDA runtime does, also on an exception.
  struct ReleaseGpu {
    ~ReleaseGpu() { bench::releaseGpuResources(); }
  } release_gpu;
  Collector rep(c.repetitions > 1);
  // What the library says of its filter (it matched nothing, it did not compile) is not shown:
  // the case selection is ours and its errors are one line naming --filter.
  std::ostringstream library_errors;
  rep.SetErrorStream(&library_errors);
  if (benchmark::RunSpecifiedBenchmarks(&rep, selected) == 0)  // not expected
    throw std::runtime_error("--filter: the benchmark library ran none of the selected cases");
  std::fputs(library_errors.str().c_str(), stderr);

  std::map<std::string, CaseRuns> by_case;
  for (const benchmark::BenchmarkReporter::Run& r : rep.runs()) {
    if (r.run_type != benchmark::BenchmarkReporter::Run::RT_Iteration) continue;
    CaseRuns& cr = by_case[r.run_name.function_name];
    if (r.error_occurred) {
      cr.error = r.error_message;
      continue;
    }
    cr.seconds.push_back(r.real_accumulated_time / static_cast<double>(r.iterations));
    cr.cpu_seconds.push_back(r.cpu_accumulated_time / static_cast<double>(r.iterations));
    cr.iterations.push_back(static_cast<long long>(r.iterations));
    for (const auto& [k, v] : r.counters) cr.counters[k].push_back(v.value);
  }
  nlohmann::json errors = nlohmann::json::array();
  nlohmann::json parts = {{"cpu", nlohmann::json::object()}, {"gpu", nlohmann::json::object()}};
  const auto& cases = bench::registeredCases();
  for (const std::string& name : names) {
    auto ci = cases.find(name);
    auto cr = by_case.find(name);
    if (ci == cases.end() || cr == by_case.end()) continue;  // filtered out
    if (!cr->second.error.empty() || cr->second.seconds.empty()) {
      errors.push_back({{"name", name}, {"error", cr->second.error}});
      continue;
    }
    nlohmann::json row = caseRow(ci->second, cr->second);
    row["name"] = name;
    nlohmann::json& part = parts[ci->second.device];
    if (!part.contains(ci->second.kind)) part[ci->second.kind] = nlohmann::json::array();
    part[ci->second.kind].push_back(row);
  }
  if (gpu_ran) {
    bench::releaseGpuResources();
    for (auto& [k, v] : parts["gpu"].items()) j["gpu"][k] = v;
    j["gpu"]["clocks_after"] = bench::gpuClocks();
  }
  if (want_cpu) {
    j["cpu"] = parts["cpu"];
    // Single queries run on one core; map_build rows say how many threads built the maps.
    j["cpu"]["device"] = j["host_cpu"]["model"].get<std::string>() + ", 1 core";
  }
  if (!errors.empty()) j["errors"] = errors;
  if (!o.json_path.empty()) writeFileAtomic(o.json_path, j.dump(2) + "\n");
  if (!errors.empty())
    throw ResourceError(counted(errors.size(), "benchmark case") + " failed, first " +
                        errors[0]["name"].get<std::string>() + ": " +
                        errors[0]["error"].get<std::string>());
  return 0;
}

}  // namespace

void addBenchCommand(CLI::App& sub, Action& action) {
  auto o = std::make_shared<BenchOptions>();
  sub.add_option("--device", o->device,
                 "cpu | gpu | auto (default: the CPU, and the GPU if one is usable)")
      ->check(CLI::IsMember({"cpu", "gpu", "auto"}));
  distinctOutputFiles(
      sub, {sub.add_option("--json", o->json_path, "write the results as JSON to this file")
                ->check(outputFile())});
  sub.add_flag("--quick", o->quick, "fewer ray counts, repetitions and shorter runs");
  sub.add_option("--voxel-size", o->voxel_sizes_m,
                 "voxel sizes of the maps [m], one or more (default 0.2 0.05)")
      ->expected(1, 16)
      ->check(numberIn(0.01, 2.0, "m"));
  sub.add_option("--rays", o->rays,
                 "ray counts of the single-query cases, one or more (default 16 ... 262144; "
                 "--quick 16 1024 65536)")
      ->expected(1, 32)
      ->check(integerIn(1, 1 << 22));
  sub.add_option("--repetitions", o->repetitions,
                 "Google Benchmark repetitions per case; the JSON keeps their median (default 5, "
                 "--quick 3)")
      ->check(integerIn(1, 1000));
  sub.add_option("--min-time", o->min_time_s,
                 "minimum seconds per repetition (default 0.2, --quick 0.05)")
      ->check(numberIn(0.001, 60, "s"));
  sub.add_flag("--no-maps", o->no_maps, "skip the map build cases");
  sub.add_option("--filter", o->filter,
                 "regular expression over case names (cpu/single_query/voxel_m:0.2/rays:1024, ...)")
      ->check(filterExpression());
  sub.add_option("--obstacles", o->obstacles, "obstacles of the reference world (default 100)")
      ->check(integerIn(0, 1000));
  sub.add_option("--seed", o->seed, "seed of the reference world (default 1)")->check(seedValue());
  action = [o]() -> int { return runBench(*o); };
}

}  // namespace rmpbench::cli
