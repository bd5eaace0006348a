// Stored paths (path_store.h, the runner's "output": {"paths": true}) and the render legend.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>

#include "rmpbench/core/error.h"
#include "rmpbench/experiment/experiment.h"
#include "rmpbench/experiment/path_store.h"
#include "rmpbench/experiment/runner.h"
#include "rmpbench/sim/metrics.h"
#ifdef RMPBENCH_TEST_RENDER
#include "rmpbench/render/legend.h"
#endif

namespace rmpbench {
namespace {

bool sameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

TEST(PathStore, RoundTripIsBitExact) {
  std::vector<Eigen::Vector3d> p = {{1.0, 2.0, 3.0},
                                    {-0.0, 1e-310, 6.02214076e23},
                                    {std::nextafter(1.0, 2.0), -7.5, 0.1 + 0.2},
                                    {std::numeric_limits<double>::max(), -1e-5, 9.0}};
  for (int i = 0; i < 500; ++i) p.push_back({0.01 * i, std::sin(0.1 * i), std::cos(0.1 * i)});
  const nlohmann::json j = encodePath(p);
  EXPECT_EQ(j["encoding"], "zlib-base64-f64le-xyz");
  EXPECT_EQ(j["points"], p.size());
  // Compressed: smaller than the raw 24 bytes per point would be in base64.
  EXPECT_LT(j["data"].get<std::string>().size(), 4 * (24 * p.size()) / 3);
  const auto back = decodePath(nlohmann::json::parse(j.dump()), "path");
  ASSERT_EQ(back.size(), p.size());
  for (size_t i = 0; i < p.size(); ++i)
    for (int k = 0; k < 3; ++k) EXPECT_TRUE(sameBits(back[i][k], p[i][k])) << i << "," << k;
}

TEST(PathStore, EmptyPathRoundTrips) { EXPECT_TRUE(decodePath(encodePath({}), "path").empty()); }

TEST(PathStore, MalformedFieldsAreInputErrorsNamingThePlace) {
  nlohmann::json good = encodePath({{1, 2, 3}, {4, 5, 6}});
  auto expectError = [](const nlohmann::json& j, const std::string& part) {
    try {
      decodePath(j, "t.path");
      ADD_FAILURE() << "no error for " << j.dump();
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
  };
  expectError(nlohmann::json::array(), "t.path");
  nlohmann::json j = good;
  j["encoding"] = "gzip";
  expectError(j, "t.path.encoding");
  j = good;
  j["points"] = 3;
  expectError(j, "t.path.data");
  j = good;
  j["data"] = "not*base64";
  expectError(j, "t.path.data");
  for (const int n : {1, 3}) {  // the count in the right number (once "1 points")
    j = good;
    j["points"] = n;
    try {
      decodePath(j, "t.path");
      ADD_FAILURE() << "no error for " << j.dump();
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()),
                "t.path.data: does not inflate to " + std::string(n == 1 ? "1 point" : "3 points"));
    }
  }
}

std::string scratch(const std::string& name) {
  const auto p = std::filesystem::temp_directory_path() /
                 ("rmpbench_report_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(p);
  return p.string();
}

nlohmann::json experimentDoc(bool paths) {
  nlohmann::json doc = nlohmann::json::parse(R"({
      "name": "paths",
      "world": {"generator": "reference", "obstacles": [0, 25], "seeds": [0]},
      "map": {"voxel_size": 0.2},
      "planners": [{"name": "rmp", "type": "rmp-ray", "rays": 16}]})");
  if (paths) doc["output"] = nlohmann::json::parse(R"({"paths": true})");
  return doc;
}

TEST(StoredPaths, OffByDefaultAndTheResolvedExperimentIsUnchanged) {
  const ExperimentConfig plain = parseExperiment(experimentDoc(false), "e");
  nlohmann::json off = experimentDoc(false);
  off["output"] = nlohmann::json::parse(R"({"paths": false})");
  const ExperimentConfig explicit_off = parseExperiment(off, "e");
  EXPECT_FALSE(plain.keep_paths);
  EXPECT_EQ(resolvedExperiment(plain), resolvedExperiment(explicit_off));
  EXPECT_FALSE(resolvedExperiment(plain).contains("output"));
  const ExperimentConfig on = parseExperiment(experimentDoc(true), "e");
  EXPECT_TRUE(on.keep_paths);
  EXPECT_NE(experimentHash(resolvedExperiment(on)), experimentHash(resolvedExperiment(plain)));
  nlohmann::json bad = experimentDoc(false);
  bad["output"] = nlohmann::json::parse(R"({"path": true})");
  EXPECT_THROW(parseExperiment(bad, "e"), InputError);
}

TEST(StoredPaths, EveryTrialKeepsItsPathWhenAsked) {
  for (bool paths : {false, true}) {
    RunOptions ro;
    ro.out_dir = scratch(paths ? "on" : "off");
    ro.threads = 1;
    ro.progress = false;
    runExperiment(parseExperiment(experimentDoc(paths), "e"), ro);
    const auto trials = readTrials(ro.out_dir + "/trials.jsonl");
    ASSERT_EQ(trials.size(), 2u);
    for (const auto& t : trials) {
      ASSERT_EQ(t.contains("path"), paths) << t.dump();
      if (!paths) continue;
      const auto p = decodePath(t["path"], "path");
      ASSERT_GE(p.size(), 2u);
      // The stored path is the one the metrics were computed on, bit for bit.
      EXPECT_EQ(pathLength(p), t["path_length_m"].get<double>());
      EXPECT_EQ(smoothness(p), t["smoothness"].get<double>());
    }
    std::filesystem::remove_all(ro.out_dir);
  }
}

#ifdef RMPBENCH_TEST_RENDER
TEST(Legend, DrawsSwatchesAndTextInTheCornerOnly) {
  Image img;
  img.width = 400;
  img.height = 300;
  img.rgba.assign(400 * 300 * 4, 255);
  drawLegend(img, {{"start", {0.1f, 0.75f, 0.15f}}, {"rmp-64 (success)", {0.1f, 0.35f, 0.9f}}});
  int blue = 0, dark = 0, changed_far = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const auto p = img.pixel(x, y);
      if (p[2] > 200 && p[0] < 60) ++blue;
      if (p[0] < 80 && p[1] < 80 && p[2] < 80) ++dark;
      if ((x > 300 || y > 150) && (p[0] != 255 || p[1] != 255 || p[2] != 255)) ++changed_far;
    }
  EXPECT_GT(blue, 20);   // the swatch
  EXPECT_GT(dark, 100);  // swatch borders and the glyphs of 21 characters
  EXPECT_EQ(changed_far, 0);
}

TEST(Legend, TooManyEntriesAreSummarized) {
  Image img;
  img.width = 200;
  img.height = 80;  // room for three lines
  img.rgba.assign(200 * 80 * 4, 255);
  std::vector<LegendEntry> many(12, LegendEntry{"x", {1, 0, 0}});
  drawLegend(img, many);  // must not write outside the image (checked under ASan)
  int red = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) red += img.pixel(x, y)[1] < 50 && img.pixel(x, y)[0] > 200;
  EXPECT_GT(red, 0);
}
#endif

}  // namespace
}  // namespace rmpbench
