// bench::sampleStates (determinism, prefix property, clearance window) and `rmpbench bench`
// as a user runs it: options, exit codes and the JSON shape of a short CPU run
// (docs/formats.md "Bench JSON"). Correctness only: no timing thresholds.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "../run_child.h"
#include "rmpbench/bench/fixtures.h"
#include "rmpbench/bench/states.h"
#include "rmpbench/core/error.h"
#include "rmpbench/map/voxel_map.h"
#include "rmpbench/worlds/generator.h"

namespace fs = std::filesystem;
using namespace rmpbench;

namespace {

struct Scene {
  World world;
  VoxelMap map;
};

const Scene& scene() {
  static const Scene s = [] {
    Scene r;
    GeneratorConfig g;
    g.obstacles = 50;
    g.seed = 3;
    r.world = generateWorld(g);
    MapOptions mo;
    mo.voxel_size_m = 0.4;
    r.map = buildMap(r.world, mo);
    return r;
  }();
  return s;
}

TEST(SampleStates, DeterministicAndInsideTheClearanceWindow) {
  const Scene& s = scene();
  bench::StateSampling cfg;
  const bench::BenchStates a = bench::sampleStates(s.world, s.map.esdfView(), 300, cfg);
  const bench::BenchStates b = bench::sampleStates(s.world, s.map.esdfView(), 300, cfg);
  ASSERT_EQ(a.size(), 300u);
  ASSERT_EQ(a.v_mps.size(), 300u);
  const Aabb in = s.world.interior();
  const FieldView f = s.map.esdfView();
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a.x_m[i].x, b.x_m[i].x);
    EXPECT_EQ(a.x_m[i].y, b.x_m[i].y);
    EXPECT_EQ(a.x_m[i].z, b.x_m[i].z);
    EXPECT_EQ(a.v_mps[i].z, b.v_mps[i].z);
    EXPECT_TRUE(in.contains(Eigen::Vector3d(a.x_m[i].x, a.x_m[i].y, a.x_m[i].z))) << i;
    const float d = f.nearest(a.x_m[i].x, a.x_m[i].y, a.x_m[i].z);
    EXPECT_GT(d, cfg.min_clearance_m) << i;
    EXPECT_LT(d, cfg.max_clearance_m) << i;
    for (float v : {a.v_mps[i].x, a.v_mps[i].y, a.v_mps[i].z}) {
      EXPECT_GE(v, -cfg.max_speed_mps);
      EXPECT_LT(v, cfg.max_speed_mps);
    }
  }
}

TEST(SampleStates, AShortDrawIsThePrefixOfALongOne) {
  const Scene& s = scene();
  const bench::BenchStates a = bench::sampleStates(s.world, s.map.esdfView(), 16);
  const bench::BenchStates b = bench::sampleStates(s.world, s.map.esdfView(), 64);
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a.x_m[i].x, b.x_m[i].x) << i;
    EXPECT_EQ(a.v_mps[i].y, b.v_mps[i].y) << i;
  }
  bench::StateSampling other;
  other.seed = 43;
  const bench::BenchStates c = bench::sampleStates(s.world, s.map.esdfView(), 16, other);
  EXPECT_NE(a.x_m[0].x, c.x_m[0].x);
}

TEST(SampleStates, EmptyWindowIsAnInputError) {
  const Scene& s = scene();
  bench::StateSampling cfg;
  cfg.min_clearance_m = 3;
  cfg.max_clearance_m = 2;
  EXPECT_THROW(bench::sampleStates(s.world, s.map.esdfView(), 4, cfg), InputError);
  cfg.min_clearance_m = 50;  // a window no free voxel reaches
  cfg.max_clearance_m = 60;
  EXPECT_THROW(bench::sampleStates(s.world, s.map.esdfView(), 1, cfg), InputError);
}

using rmpbench::test::Result;

class BenchCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = (fs::temp_directory_path() /
            ("rmpbench_bench_" + std::to_string(::getpid()) + "_" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name()))
               .string();
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  static std::string slurp(const std::string& p) { return rmpbench::test::slurp(p); }
  /// The binary: RMPBENCH_BENCH_BIN (e.g. the device machine's copy) or the build's rmpbench.
  static const char* bin() {
    const char* env = std::getenv("RMPBENCH_BENCH_BIN");
    return env && *env ? env : RMPBENCH_BIN;
  }
  Result run(std::vector<std::string> args) const {
    args.insert(args.begin(), "bench");
    return rmpbench::test::runChild(bin(), args, dir_);
  }
  nlohmann::json readJson(const std::string& p) const { return nlohmann::json::parse(slurp(p)); }

  std::string dir_;
};

// The short CPU run: one voxel size, two ray counts, two repetitions.
TEST_F(BenchCli, CpuRunWritesTheDocumentedJson) {
  const std::string out = dir_ + "/bench.json";
  const Result r = run({"--device", "cpu", "--quick", "--voxel-size", "0.4", "--rays", "16", "64",
                        "--repetitions", "2", "--min-time", "0.002", "--json", out});
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = readJson(out);
  EXPECT_EQ(j.at("format_version"), 2);
  EXPECT_EQ(j.at("command"), "rmpbench bench");
  EXPECT_EQ(j.at("device_kind"), "cpu");
  EXPECT_EQ(j.at("devices"), nlohmann::json::array({"cpu"}));
  EXPECT_FALSE(j.contains("gpu"));
  EXPECT_FALSE(j.contains("errors"));
  for (const char* k : {"commit", "date", "host"}) EXPECT_TRUE(j.at(k).is_string()) << k;
  EXPECT_EQ(j.at("world").at("obstacles"), 100);
  EXPECT_EQ(j.at("world").at("seed"), 1);
  EXPECT_EQ(j.at("voxel_sizes_m"), nlohmann::json::array({0.4}));
  EXPECT_EQ(j.at("states").at("seed"), 42);
  EXPECT_EQ(j.at("harness").at("repetitions"), 2);
  for (const char* k : {"version", "build_type", "cxx_compiler", "cxx_flags"})
    EXPECT_TRUE(j.at("build").at(k).is_string()) << k;
  EXPECT_TRUE(j.at("host_cpu").at("model").is_string());
  EXPECT_TRUE(j.at("timing").is_object());

  // What scripts/report_paper.py reads: cpu.single_query[] {voxel_m, rays, rate_hz}.
  const nlohmann::json& cpu = j.at("cpu");
  EXPECT_TRUE(cpu.at("device").is_string());
  const nlohmann::json& sq = cpu.at("single_query");
  ASSERT_EQ(sq.size(), 2u);
  for (size_t i = 0; i < 2; ++i) {
    const nlohmann::json& row = sq[i];
    EXPECT_EQ(row.at("voxel_m"), 0.4);
    EXPECT_EQ(row.at("rays"), i == 0 ? 16 : 64);
    EXPECT_FALSE(row.contains("mode"));
    EXPECT_EQ(row.at("repetitions"), 2);
    EXPECT_GT(row.at("iterations").get<long long>(), 0);
    const double med = row.at("median_s"), hz = row.at("rate_hz");
    EXPECT_GT(med, 0);
    EXPECT_DOUBLE_EQ(hz, 1.0 / med);
    EXPECT_DOUBLE_EQ(row.at("ray_policies_per_s").get<double>(), row.at("rays").get<int>() / med);
    const double hit = row.at("hit_fraction");
    EXPECT_GT(hit, 0);  // every state has clearance below the policy radius
    EXPECT_LE(hit, 1);
  }
  const nlohmann::json& mb = cpu.at("map_build");
  ASSERT_EQ(mb.size(), 1u);
  EXPECT_EQ(mb[0].at("voxel_m"), 0.4);
  EXPECT_EQ(mb[0].at("voxels"), 26 * 26 * 26);  // the reference world is 10.4 m a side
  EXPECT_GT(mb[0].at("total_s").get<double>(), 0);
  EXPECT_GE(mb[0].at("threads").get<int>(), 1);
}

TEST_F(BenchCli, AutoRecordsTheGpuOrWhyItWasSkipped) {
  const std::string out = dir_ + "/bench.json";
  // Only the CPU cases match the filter, so this stays short with or without a GPU.
  const Result r =
      run({"--device", "auto", "--voxel-size", "0.4", "--rays", "16", "--no-maps", "--repetitions",
           "1", "--min-time", "0.002", "--filter", "^cpu/", "--json", out});
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = readJson(out);
  EXPECT_EQ(j.at("devices").at(0), "cpu");
  ASSERT_EQ(j.at("cpu").at("single_query").size(), 1u);
  EXPECT_FALSE(j.at("cpu").contains("map_build"));
  if (j.at("device_kind") == "gpu") {
    EXPECT_TRUE(j.at("gpu").at("device").is_string());
    EXPECT_TRUE(j.at("gpu").at("clocks").is_object());
  } else {
    EXPECT_TRUE(j.at("gpu_skipped").is_string());
    EXPECT_NE(r.err.find("GPU cases skipped"), std::string::npos) << r.err;
    EXPECT_FALSE(j.contains("gpu"));
  }
}

TEST_F(BenchCli, GpuWithoutAGpuIsAResourceError) {
  const std::string out = dir_ + "/bench.json";
  const Result r = run({"--device", "gpu", "--no-maps", "--quick", "--voxel-size", "0.4", "--rays",
                        "16", "--filter", "gpu/single_query/plain", "--repetitions", "1",
                        "--min-time", "0.001", "--json", out});
  if (r.code == 0) {
    EXPECT_EQ(readJson(out).at("device_kind"), "gpu");  // a GPU is here
    return;
  }
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_NE(r.err.find("--device gpu: no CUDA GPU available"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

// The GPU cases on a short run: skipped without a GPU (failed under RMPBENCH_REQUIRE_GPU=1).
TEST_F(BenchCli, GpuRunWritesTheDocumentedJson) {
  const std::string out = dir_ + "/bench.json";
  const Result r = run({"--device", "gpu", "--quick", "--voxel-size", "0.4", "--rays", "16",
                        "--repetitions", "2", "--min-time", "0.002", "--json", out});
  if (r.code == 3 && r.err.find("no CUDA GPU available") != std::string::npos) {
    const char* req = std::getenv("RMPBENCH_REQUIRE_GPU");
    if (req && std::string(req) == "1") FAIL() << "RMPBENCH_REQUIRE_GPU=1 but: " << r.err;
    GTEST_SKIP() << "no GPU: " << r.err;
  }
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = readJson(out);
  EXPECT_EQ(j.at("device_kind"), "gpu");
  EXPECT_EQ(j.at("devices"), nlohmann::json::array({"gpu"}));
  EXPECT_FALSE(j.contains("cpu"));
  const nlohmann::json& g = j.at("gpu");
  for (const char* k : {"device", "cuda_driver", "cuda_runtime", "compute_capability"})
    EXPECT_TRUE(g.at(k).is_string()) << k;
  EXPECT_GT(g.at("multiprocessors").get<int>(), 0);
  EXPECT_TRUE(g.at("clocks").at("source").is_string());
  EXPECT_TRUE(g.at("clocks_after").is_object());
  EXPECT_TRUE(j.at("build").at("cuda_architectures").is_string());
  std::set<std::string> modes;
  for (const nlohmann::json& row : g.at("single_query")) {
    modes.insert(row.at("mode").get<std::string>());
    EXPECT_EQ(row.at("rays"), 16);
    EXPECT_DOUBLE_EQ(row.at("rate_hz").get<double>(), 1.0 / row.at("median_s").get<double>());
  }
  EXPECT_EQ(modes, (std::set<std::string>{"plain", "graph", "persistent"}));
  ASSERT_EQ(g.at("batched").size(), 2u);
  EXPECT_EQ(g.at("batched")[0].at("states"), 4096);
  EXPECT_EQ(g.at("batched")[1].at("rays"), 65536);
  const nlohmann::json& mb = g.at("map_build");
  ASSERT_EQ(mb.size(), 2u);
  EXPECT_EQ(mb[0].at("voxels"), 26 * 26 * 26);
  EXPECT_EQ(mb[1].at("grid"), nlohmann::json::array({256, 256, 256}));
  EXPECT_GT(mb[1].at("esdf_ms").get<double>(), 0);
}

TEST_F(BenchCli, BadOptionsNameTheOption) {
  struct Case {
    std::vector<std::string> args;
    std::string needle;
  };
  const std::vector<Case> cases = {
      {{"--protocol"}, "--protocol"},  // removed: the paper protocol is an experiment file
      {{"--voxel-size", "0"}, "--voxel-size"},
      {{"--voxel-size", "abc"}, "--voxel-size"},
      {{"--rays", "0"}, "--rays"},
      {{"--repetitions", "0"}, "--repetitions"},
      {{"--min-time", "-1"}, "--min-time"},
      {{"--device", "tpu"}, "--device"},
  };
  for (const Case& c : cases) {
    const Result r = run(c.args);
    EXPECT_EQ(r.code, 2) << c.args[0] << ": " << r.err;
    EXPECT_NE(r.err.find(c.needle), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
}

// Google Benchmark's "***WARNING*** Library was built as DEBUG" is about Debian's libbenchmark
// build, not rmpbench's: bench shows one note saying so instead (docs/formats.md "Bench JSON").
// Where the library is a release build there is neither line.
TEST_F(BenchCli, LibraryDebugWarningBecomesOneNote) {
  const Result r = run({"--device", "cpu", "--quick", "--no-maps", "--voxel-size", "0.4", "--rays",
                        "16", "--repetitions", "1", "--min-time", "0.001"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err.find("***WARNING*** Library was built as DEBUG"), std::string::npos) << r.err;
  const std::string note =
      "rmpbench: note: the benchmark library (Debian's libbenchmark package) "
      "was built without NDEBUG";
  const size_t at = r.err.find(note);
  if (at == std::string::npos) return;  // a release build of the library: nothing to explain
  EXPECT_EQ(r.err.find(note, at + 1), std::string::npos) << "one note";
  EXPECT_NE(r.err.find("the cases are rmpbench's code, built Release"), std::string::npos) << r.err;
}

}  // namespace
