#include <gtest/gtest.h>

#include "rmpbench/core/error.h"
#include "rmpbench/policy/presets.h"

using namespace rmpbench;

TEST(Presets, PaperReferenceAndPrintedDifferAsSpecified) {
  const PolicyParams paper = policyPreset("paper"), printed = policyPreset("paper-printed"),
                     ref = policyPreset("reference"), lidar = policyPreset("lidar-paper");
  EXPECT_FLOAT_EQ(paper.alpha, 10);
  EXPECT_FLOAT_EQ(paper.beta, 15);
  EXPECT_FLOAT_EQ(paper.eta_rep, 88);
  EXPECT_FLOAT_EQ(paper.nu_rep_m, 1.4f);
  EXPECT_FLOAT_EQ(paper.eta_damp, 140);
  EXPECT_FLOAT_EQ(paper.nu_damp_m, 1.2f);
  EXPECT_FLOAT_EQ(paper.radius_m, 2.4f);
  EXPECT_EQ(paper.metric, MetricKind::Full);
  EXPECT_TRUE(paper.normalize_by_rays);
  EXPECT_EQ(printed.metric, MetricKind::Damp);
  EXPECT_FLOAT_EQ(ref.nu_rep_m, 1.2f);
  EXPECT_DOUBLE_EQ(ref.zero_threshold, 1e-3);
  EXPECT_FALSE(lidar.normalize_by_rays);
  EXPECT_FLOAT_EQ(lidar.radius_m, 1.3f);
}

TEST(Presets, OverridesApplyOneByOne) {
  ParamSchema s;
  declarePolicyParams(s);
  const nlohmann::json j = {{"preset", "reference"}, {"alpha", 3.5}, {"metric", "damp"}};
  const PolicyParams p = policyParamsFrom(s.parse(JsonIn(j, "planner")));
  EXPECT_FLOAT_EQ(p.alpha, 3.5f);
  EXPECT_EQ(p.metric, MetricKind::Damp);
  EXPECT_FLOAT_EQ(p.nu_rep_m, 1.2f);  // rest from the preset
  const ParamValues cli = s.override(s.parse(JsonIn(j, "planner")), {"beta=2", "radius_m=1.5"});
  const PolicyParams q = policyParamsFrom(cli);
  EXPECT_FLOAT_EQ(q.beta, 2.f);
  EXPECT_FLOAT_EQ(q.radius_m, 1.5f);
}

TEST(Presets, BadInputNamesTheField) {
  ParamSchema s;
  declarePolicyParams(s);
  try {
    policyPreset("nope");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("preset"), std::string::npos);
  }
  const nlohmann::json bad = {{"preset", "paper"}, {"alhpa", 1}};
  try {
    s.parse(JsonIn(bad, "planners[0]"));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("planners[0].alhpa"), std::string::npos);
  }
  const nlohmann::json neg = {{"radius_m", -1}};
  EXPECT_THROW(s.parse(JsonIn(neg, "p")), InputError);
  EXPECT_THROW(s.override(s.parse(JsonIn(nlohmann::json::object(), "p")), {"beta=abc"}),
               InputError);
}
