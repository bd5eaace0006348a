// ParamSchema: the printed description round-trips, errors name the JSON path, experiment files
// parse to fully resolved values, every declared parameter is named in docs/, and dotted names
// find their declaration.
#include <gtest/gtest.h>

#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>

#include "rmpbench/core/error.h"
#include "rmpbench/core/param_archive.h"
#include "rmpbench/experiment/experiment.h"
#include "rmpbench/map/voxel_map.h"
#include "rmpbench/planners/planner.h"
#include "rmpbench/sim/sim_settings.h"

namespace rmpbench {
namespace {

using nlohmann::json;

ParamSchema simSchema() {
  ParamSchema s;
  declareSimParams(s);
  return s;
}

/// Every schema a user can address: each planner type, "sim", "map".
struct AllSchemas {
  ParamSchema sim = simSchema();
  ParamSchema map = schemaOf(MapOptions{});
  std::vector<ParamSection> sections() const {
    std::vector<ParamSection> out;
    for (const auto& t : PlannerRegistry::instance().types()) out.push_back({t.type, &t.schema});
    out.push_back({"sim", &sim});
    out.push_back({"map", &map});
    return out;
  }
};

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(ParamSchema, PrintedDescriptionRoundTrips) {
  const AllSchemas all;
  for (const ParamSection& s : all.sections()) {
    // As `rmpbench planners --json` prints it, and read back.
    const json printed = json::parse(s.schema->describe().dump(2));
    const ParamSchema back = ParamSchema::fromDescription(printed);
    EXPECT_EQ(back.describe(), s.schema->describe()) << s.name;
    // The printed defaults, given explicitly, parse to the schema's own resolved defaults.
    json defaults = json::object();
    for (const auto& p : printed) {
      ASSERT_FALSE(p.at("default").is_null()) << s.name << "." << p.at("name");
      defaults[p.at("name").get<std::string>()] = p.at("default");
    }
    const json resolved = s.schema->parse(JsonIn(json::object(), s.name)).json();
    EXPECT_EQ(s.schema->parse(JsonIn(defaults, s.name)).json(), resolved) << s.name;
    EXPECT_EQ(back.parse(JsonIn(json::object(), s.name)).json(), resolved) << s.name;
  }
}

TEST(ParamSchema, DescriptionCarriesUnitRangeAndPresets) {
  const json d = PlannerRegistry::instance().get("rmp-ray").schema.describe();
  const auto field = [&](const std::string& name) {
    for (const auto& p : d)
      if (p.at("name") == name) return p;
    return json();
  };
  EXPECT_EQ(field("nu_rep_m").at("unit"), "m");
  EXPECT_EQ(field("nu_rep_m").at("default"), 1.4);
  EXPECT_EQ(field("rays").at("range"), "[1, 16777216]");
  EXPECT_EQ(field("preset").at("presets").size(), 5u);
  EXPECT_EQ(field("preset").at("presets").at("reference").at("nu_rep_m"), 1.2);
  const json map = schemaOf(MapOptions{}).describe();
  EXPECT_EQ(map.at(0).at("range"), "(0, inf)");
  EXPECT_TRUE(map.at(0).at("min_exclusive").get<bool>());
}

TEST(ParamSchema, ErrorsNameThePath) {
  const ParamSchema& rmp = PlannerRegistry::instance().get("rmp-ray").schema;
  std::string e = errorOf([&] { rmp.parse(JsonIn(json{{"alhpa", 1}}, "planners[0]")); });
  EXPECT_NE(e.find("planners[0].alhpa: unknown parameter"), std::string::npos) << e;
  e = errorOf([&] { rmp.parse(JsonIn(json{{"rays", "many"}}, "planners[0]")); });
  EXPECT_NE(e.find("planners[0].rays: expected an integer"), std::string::npos) << e;
  e = errorOf([&] { rmp.parse(JsonIn(json{{"metric", 3}}, "planners[0]")); });
  EXPECT_NE(e.find("planners[0].metric: expected a string"), std::string::npos) << e;
  e = errorOf([&] { rmp.parse(JsonIn(json{{"rays", 0}}, "planners[0]")); });
  EXPECT_NE(e.find("planners[0].rays: must be in [1, 16777216], got 0"), std::string::npos) << e;
  const ParamSchema sim = simSchema();
  for (double bad :
       {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    e = errorOf([&] { sim.parse(JsonIn(json{{"dt_s", bad}}, "sim")); });
    EXPECT_NE(e.find("sim.dt_s: expected a finite number"), std::string::npos) << e;
  }
  e = errorOf([&] { sim.override(sim.parse(JsonIn(json::object(), "sim")), {"dt_s=nan"}); });
  EXPECT_NE(e.find("dt_s"), std::string::npos) << e;
  e = errorOf([&] { sim.override(sim.parse(JsonIn(json::object(), "sim")), {"dt_s=20"}); });
  EXPECT_NE(e.find("dt_s: must be in [1e-05, 10], got 20"), std::string::npos) << e;
}

// An override's value in the parameter's words, not the JSON parser's (once "cannot parse value
// 'abc' as double (malformed JSON at line 1, column 1: ...)"), and an unknown name with the list
// of known ones and the nearest (once "unknown parameter" alone).
TEST(ParamSchema, OverrideErrorsInTheParametersWords) {
  const ParamSchema& rmp = PlannerRegistry::instance().get("rmp-ray").schema;
  const ParamValues base = rmp.parse(JsonIn(json::object(), "p"));
  auto over = [&](const std::string& a) { return errorOf([&] { rmp.override(base, {a}); }); };
  EXPECT_EQ(over("eta_rep=abc"), "eta_rep: expected a number, got 'abc'");
  EXPECT_EQ(over("eta_rep=true"), "eta_rep: expected a number, got 'true'");
  EXPECT_EQ(over("eta_rep="), "eta_rep: expected a number, got ''");
  EXPECT_EQ(over("eta_rep=1e400"), "eta_rep: 1e400 is out of range (beyond +-1.8e308)");
  EXPECT_EQ(over("rays=x"), "rays: expected an integer, got 'x'");
  EXPECT_NE(over("rays=1.5").find("rays: expected an integer, got 1.5"), std::string::npos);
  std::string e = over("eta_rpe=1");
  EXPECT_EQ(e.rfind("eta_rpe: unknown parameter (did you mean 'eta_rep'? known: ", 0), 0u) << e;
  EXPECT_NE(e.find("eta_rep, "), std::string::npos) << e;
  e = over("zzzzzzzz=1");
  EXPECT_EQ(e.rfind("zzzzzzzz: unknown parameter (known: ", 0), 0u) << e;
  // The file path gives the same hint.
  e = errorOf([&] { rmp.parse(JsonIn(json{{"alhpa", 1}}, "planners[0]")); });
  EXPECT_NE(e.find("planners[0].alhpa: unknown parameter (did you mean 'alpha'? known: "),
            std::string::npos)
      << e;
}

TEST(ParamSchema, NearestNameIsTheOneLikelyTypo) {
  EXPECT_EQ(nearestName("alhpa", {"alpha", "beta"}), "alpha");
  EXPECT_EQ(nearestName("eta_rpe", {"eta_rep", "eta_damp"}), "eta_rep");
  EXPECT_EQ(nearestName("xyz", {"alpha", "beta"}), "");
  EXPECT_EQ(nearestName("ab", {"ac", "ad"}), "");  // two as near: no guess
  EXPECT_EQ(nearestName("rays", {"rays2"}), "rays2");
  EXPECT_EQ(nearestName("x", {}), "");
}

// Each planner's parameter text says what the parameter does for that planner: esdf shares the
// policy table but has no rays and its lengths act in `units` (voxels by default), once "also
// the max ray length", "divide each A_obs by N" and "1.2 m"; lidar's rays are beams.
TEST(ParamSchema, PlannerDocsAreThePlannersOwn) {
  auto decl = [](const std::string& type, const std::string& name) {
    const ParamDecl* d = PlannerRegistry::instance().get(type).schema.find(name);
    EXPECT_NE(d, nullptr) << type << "." << name;
    return d ? *d : ParamDecl{};
  };
  for (const char* n : {"radius_m", "nu_rep_m", "nu_damp_m"}) {
    EXPECT_EQ(decl("esdf", n).unit, "") << n << ": in `units`, not metres";
    EXPECT_NE(decl("esdf", n).doc.find("`units`"), std::string::npos) << n;
    EXPECT_EQ(decl("esdf", n).doc.find("ray"), std::string::npos) << n;
  }
  EXPECT_NE(decl("esdf", "normalize_by_rays").doc.find("no effect"), std::string::npos);
  EXPECT_EQ(decl("lidar", "radius_m").doc.find("ray length"), std::string::npos);
  EXPECT_NE(decl("lidar", "normalize_by_rays").doc.find("beam count"), std::string::npos);
  EXPECT_EQ(decl("rmp-ray", "radius_m").unit, "m");
  EXPECT_NE(decl("rmp-ray", "radius_m").doc.find("max ray length"), std::string::npos);
}

TEST(ParamSchema, ExperimentErrorsNameThePath) {
  const json base = {{"world", {{"obstacles", 10}, {"seeds", 1}}},
                     {"planners", {{{"type", "rmp-ray"}}}}};
  json doc = base;
  doc["map"] = {{"voxle_size", 0.1}};
  std::string e = errorOf([&] { parseExperiment(doc, "x.json"); });
  EXPECT_NE(e.find("x.json: map.voxle_size: unknown parameter"), std::string::npos) << e;
  doc["map"] = {{"voxel_size", 0}};
  e = errorOf([&] { parseExperiment(doc, "x.json"); });
  EXPECT_NE(e.find("map.voxel_size: must be in (0, inf)"), std::string::npos) << e;
  doc = base;
  doc["planners"][0]["eta_rep"] = std::numeric_limits<double>::quiet_NaN();
  e = errorOf([&] { parseExperiment(doc, "x.json"); });
  EXPECT_NE(e.find("planners[0].eta_rep: expected a finite number"), std::string::npos) << e;
  doc = base;
  doc["sim"] = {{"dt", 0.1}};
  e = errorOf([&] { parseExperiment(doc, "x.json"); });
  EXPECT_NE(e.find("sim.dt: unknown parameter"), std::string::npos) << e;
}

// Every value of the resolved sim, map and planner parameters is set (never null) and each planner
// holds every parameter its type declares.
void expectFullyResolved(const ExperimentConfig& cfg, const std::string& path) {
  const auto noNull = [&](const json& values, const std::string& what) {
    ASSERT_TRUE(values.is_object()) << path << " " << what;
    for (auto it = values.begin(); it != values.end(); ++it)
      EXPECT_FALSE(it.value().is_null()) << path << " " << what << "." << it.key();
  };
  noNull(cfg.sim_values, "sim");
  noNull(cfg.map_values, "map");
  EXPECT_EQ(cfg.map_values.at("voxel_size"), cfg.map.voxel_size_m) << path;
  for (const auto& p : cfg.planners) {
    noNull(p.params.json(), p.name);
    EXPECT_EQ(p.params.json().size(), PlannerRegistry::instance().get(p.type).schema.decls().size())
        << path << " " << p.name;
  }
}

TEST(ParamSchema, EveryExperimentFileParsesFullyResolved) {
  int files = 0;
  for (const auto& entry :
       std::filesystem::directory_iterator(std::string(RMPBENCH_SOURCE_DIR) + "/experiments")) {
    if (entry.path().extension() != ".json") continue;
    ++files;
    expectFullyResolved(loadExperiment(entry.path().string()), entry.path().string());
  }
  EXPECT_GE(files, 4);
}

// The paper protocol (`rmpbench reproduce`'s experiments/paper/ and
// experiments/paper_protocol.json): the step budget decides, as in the published code
// (docs/method.md §5.2), and every parameter is resolved like the top-level files above.
TEST(ParamSchema, PaperProtocolFilesLetTheStepBudgetDecide) {
  std::vector<std::string> paths = {std::string(RMPBENCH_SOURCE_DIR) +
                                    "/experiments/paper_protocol.json"};
  for (const auto& entry : std::filesystem::directory_iterator(std::string(RMPBENCH_SOURCE_DIR) +
                                                               "/experiments/paper")) {
    if (entry.path().extension() == ".json" && entry.path().filename() != "protocol.json")
      paths.push_back(entry.path().string());
  }
  ASSERT_GE(paths.size(), 6u);
  for (const std::string& path : paths) {
    const ExperimentConfig cfg = loadExperiment(path);
    EXPECT_FALSE(cfg.sim.stop_on_stuck) << path;
    EXPECT_EQ(cfg.sim_values.at("stop_on_stuck"), false) << path;
    expectFullyResolved(cfg, path);
  }
}

TEST(ParamSchema, RmpVsEsdfResolvesToItsPresets) {
  const ExperimentConfig cfg =
      loadExperiment(std::string(RMPBENCH_SOURCE_DIR) + "/experiments/rmp_vs_esdf.json");
  for (const auto& p : cfg.planners) {
    if (p.name == "rmp-32-reference") {
      EXPECT_EQ(p.params.json().at("nu_rep_m"), 1.2);
    }
    if (p.name == "rmp-32-printed") {
      EXPECT_EQ(p.params.json().at("metric"), "damp");
    }
    if (p.name == "rmp-8") {
      EXPECT_EQ(p.params.json().at("rays"), 64);
      EXPECT_EQ(p.params.json().at("eta_rep"), 88.0);
      EXPECT_EQ(p.params.given(), (json{{"rays", 64}}));
    }
    if (p.name == "esdf") {  // the default preset: the published code's form
      EXPECT_EQ(p.params.json().at("preset"), "reference");
      EXPECT_EQ(p.params.json().at("units"), "voxels");
      EXPECT_EQ(p.params.json().at("lookup"), "nearest");
    }
    if (p.name == "esdf-metres") {
      EXPECT_EQ(p.params.json().at("units"), "metres");
      EXPECT_EQ(p.params.json().at("lookup"), "trilinear");
    }
  }
  EXPECT_EQ(cfg.map_values.at("voxel_size"), 0.2);
}

TEST(ParamSchema, EveryDeclaredParameterIsDocumented) {
  // docs/ is the reference a user has (the repository stands alone): every parameter a user can
  // set appears there in backticks, alone or inside a code span (e.g. `sim.dt_s` or
  // `rays: 4096`), so a new declaration without a line in docs/ fails here.
  std::string docs;
  for (const char* file : {"method.md", "formats.md", "architecture.md", "reproduce.md"}) {
    std::ifstream in(std::string(RMPBENCH_SOURCE_DIR) + "/docs/" + file);
    ASSERT_TRUE(in) << file;
    docs += std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  std::vector<std::string> spans;
  for (size_t a = docs.find('`'); a != std::string::npos; a = docs.find('`', a + 1)) {
    const size_t b = docs.find('`', a + 1);
    if (b == std::string::npos) break;
    spans.push_back(docs.substr(a + 1, b - a - 1));
    a = b;
  }
  const auto isNameChar = [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
  };
  const auto inSomeSpan = [&](const std::string& name) {
    for (const std::string& s : spans)
      for (size_t k = s.find(name); k != std::string::npos; k = s.find(name, k + 1)) {
        const bool left = k == 0 || !isNameChar(s[k - 1]);
        const bool right = k + name.size() == s.size() || !isNameChar(s[k + name.size()]);
        if (left && right) return true;
      }
    return false;
  };
  AllSchemas all;
  int checked = 0;
  for (const ParamSection& section : all.sections())
    for (const ParamDecl& d : section.schema->decls()) {
      ++checked;
      EXPECT_TRUE(inSomeSpan(d.name)) << section.name << "." << d.name
                                      << " is declared but docs/*.md never name it in backticks";
    }
  EXPECT_GT(checked, 60) << "the schemas were not all visited";
}

TEST(ParamSchema, DottedNamesFindTheirDeclaration) {
  const AllSchemas all;
  const auto sections = all.sections();
  ParamRef r = findParam(sections, "rmp-ray.eta_rep");
  EXPECT_EQ(r.section, "rmp-ray");
  EXPECT_EQ(r.decl->name, "eta_rep");
  EXPECT_EQ(r.decl->default_value, 88.0);
  EXPECT_EQ(r.schema, &PlannerRegistry::instance().get("rmp-ray").schema);
  r = findParam(sections, "sim.dt_s");
  EXPECT_EQ(r.decl->unit, "s");
  EXPECT_EQ(r.schema, &all.sim);
  EXPECT_EQ(findParam(sections, "map.voxel_size").decl->default_value, 0.2);
  EXPECT_EQ(findParam(sections, "chomp.lambda").decl->default_value, 1000.0);
  // Section names may contain dots: the parameter is what follows the last one.
  const ParamSchema sim = simSchema();
  const std::vector<ParamSection> dotted = {{"rmp.32", &sim}, {"rmp", &all.map}};
  EXPECT_EQ(findParam(dotted, "rmp.32.dt_s").section, "rmp.32");
  std::string e = errorOf([&] { findParam(sections, "sim.dt"); });
  EXPECT_NE(e.find("sim.dt: unknown parameter of sim (known: integrator, dt_s"), std::string::npos)
      << e;
  e = errorOf([&] { findParam(sections, "rmp.eta_rep"); });
  EXPECT_NE(e.find("unknown section 'rmp'"), std::string::npos) << e;
  EXPECT_NE(e.find("rmp-ray"), std::string::npos) << e;
  EXPECT_THROW(findParam(sections, "dt_s"), InputError);
  EXPECT_THROW(findParam(sections, "sim."), InputError);
}

}  // namespace
}  // namespace rmpbench
