// The visitor declarations of every options struct: struct → JSON → struct round trips, preset
// resolution, override isolation, one range set for the schema and ChompOptimizer::setOptions.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "chomp/chomp_optimizer.h"
#include "chomp/chomp_params.h"
#include "rmpbench/core/error.h"
#include "rmpbench/core/param_archive.h"
#include "rmpbench/map/voxel_map.h"
#include "rmpbench/planners/planner.h"
#include "rmpbench/policy/presets.h"
#include "rmpbench/sim/sim_settings.h"

namespace rmpbench {
namespace {

using nlohmann::json;

/// Moves every declared field to an in-range value other than its current one: numbers to a
/// point inside the range, flags flipped, choices to the next alternative.
class Perturb {
 public:
  template <class T>
  void field(const char*, T& member, Range r, const char*, const char*) {
    double lo = std::isfinite(r.min) ? r.min : -1e3, hi = std::isfinite(r.max) ? r.max : 1e3;
    lo = std::max(lo, std::min(hi, static_cast<double>(member) - 1e3));
    hi = std::min(hi, std::max(lo, static_cast<double>(member) + 1e3));
    double x = lo + 0.37 * (hi - lo);
    if (std::is_integral<T>::value) x = std::round(x);
    if (static_cast<T>(x) == member) x = lo + 0.61 * (hi - lo);
    member = static_cast<T>(x);
  }
  void flag(const char*, bool& member, const char*) { member = !member; }
  template <class E>
  void choice(const char*, E& member, ChoiceList<E> options, const char*) {
    for (auto it = options.begin(); it != options.end(); ++it)
      if (it->value == member) {
        member = (it + 1 == options.end() ? options.begin() : it + 1)->value;
        return;
      }
  }
};

template <class T>
T perturbed(T x) {
  Perturb p;
  visitParams(p, x);
  return x;
}

/// toJson → parse through the schema → paramsFrom gives back every declared field; a perturbed
/// struct differs from the default in every field (so a reader that drops or swaps a field, or a
/// writer that loses one, fails).
template <class T>
void expectRoundTrip(const T& defaults) {
  const json d = toJson(defaults);
  const T changed = perturbed(defaults);
  const json c = toJson(changed);
  ASSERT_EQ(c.size(), d.size());
  for (auto it = d.begin(); it != d.end(); ++it)
    EXPECT_NE(c.at(it.key()), it.value()) << it.key() << " was not perturbed";
  const ParamSchema schema = schemaOf(defaults);
  const T back = paramsFrom<T>(schema.parse(JsonIn(c, "x")), defaults);
  EXPECT_EQ(toJson(back), c);
  EXPECT_EQ(toJson(fromJson<T>(c, "x")), c);
  // Nothing given: the defaults themselves.
  EXPECT_EQ(toJson(paramsFrom<T>(schema.parse(JsonIn(json::object(), "x")), defaults)), d);
}

TEST(Declare, EveryStructRoundTripsThroughJson) {
  expectRoundTrip(SimSettings{});
  expectRoundTrip(RaycastSettings{});
  expectRoundTrip(MapOptions{});
  expectRoundTrip(chomp::ChompOptions{});
  for (const auto& name : policyPresetNames()) expectRoundTrip(policyPreset(name));
}

TEST(Declare, StructFieldsLandInTheirMembers) {
  // The round trip above is symmetric; this pins the mapping name → member for a few fields.
  const json j = {{"dt_s", 0.01}, {"integrator", "euler"}, {"stuck_window_steps", 7}};
  const SimSettings s = fromJson<SimSettings>(j, "sim");
  EXPECT_EQ(s.dt_s, 0.01);
  EXPECT_EQ(s.integrator, Integrator::Euler);
  EXPECT_EQ(s.stuck_window_steps, 7);
  EXPECT_EQ(s.max_steps, SimSettings{}.max_steps);
  const MapOptions m = fromJson<MapOptions>({{"voxel_size", 0.1}}, "map");
  EXPECT_EQ(m.voxel_size_m, 0.1);
  const RaycastSettings r = fromJson<RaycastSettings>({{"lookup", "trilinear"}}, "");
  EXPECT_TRUE(r.trilinear);
  const RaycastParams rp =
      toRaycastParams(fromJson<RaycastSettings>({{"surface_eps_vox", 0.5}}), 2.f, 0.2);
  EXPECT_FLOAT_EQ(rp.surface_eps_m, 0.1f);
  EXPECT_FLOAT_EQ(rp.min_step_m, 0.02f);
  EXPECT_FLOAT_EQ(rp.max_length_m, 2.f);
}

TEST(Declare, FloatsAreWrittenAsTheirShortestDecimal) {
  const json p = toJson(policyPreset("paper"));
  EXPECT_EQ(p.at("nu_rep_m").dump(), "1.4");
  EXPECT_EQ(p.at("c_attractor").dump(), "0.2");
  EXPECT_EQ(p.at("metric"), "full");
  // ... and read back to the same float.
  EXPECT_EQ(fromJson<PolicyParams>(p).nu_rep_m, 1.4f);
}

TEST(Declare, EveryPresetResolvesWithNoNull) {
  // esdf has presets of its own (reference, paper, metres: policy values and form,
  // docs/method.md §1.8): each resolves with no null to the values its table gives.
  {
    const ParamSchema& schema = PlannerRegistry::instance().get("esdf").schema;
    const ParamDecl* preset = schema.find("preset");
    ASSERT_NE(preset, nullptr);
    for (const auto& name : preset->choices) {
      const ParamValues v = schema.parse(JsonIn(json{{"preset", name}}, "p"));
      for (const auto& d : schema.decls()) {
        ASSERT_TRUE(v.json().contains(d.name)) << name << " " << d.name;
        EXPECT_FALSE(v.json().at(d.name).is_null()) << name << " " << d.name;
      }
      for (const auto& [key, value] : preset->presets.at(name).items())
        EXPECT_EQ(v.json().at(key), value) << name << " " << key;
    }
  }
  for (const char* type : {"rmp-ray"}) {
    const ParamSchema& schema = PlannerRegistry::instance().get(type).schema;
    for (const auto& name : policyPresetNames()) {
      const ParamValues v = schema.parse(JsonIn(json{{"preset", name}}, "p"));
      for (const auto& d : schema.decls()) {
        ASSERT_TRUE(v.json().contains(d.name)) << type << " " << name << " " << d.name;
        EXPECT_FALSE(v.json().at(d.name).is_null()) << type << " " << name << " " << d.name;
      }
      // Every policy field holds the preset's value, and reads back as the preset.
      const json preset = toJson(policyPreset(name));
      for (auto it = preset.begin(); it != preset.end(); ++it)
        EXPECT_EQ(v.json().at(it.key()), it.value()) << name << " " << it.key();
      EXPECT_EQ(toJson(policyParamsFrom(v)), preset) << name;
    }
  }
}

TEST(Declare, SchemaDefaultsAreTheDefaultPreset) {
  ParamSchema lidar;
  declarePolicyParams(lidar, "lidar-paper");
  const json v = lidar.parse(JsonIn(json::object(), "")).json();
  EXPECT_EQ(v.at("preset"), "lidar-paper");
  EXPECT_EQ(v.at("normalize_by_rays"), false);
  EXPECT_EQ(lidar.find("radius_m")->default_value, 1.3);
}

TEST(Declare, AnOverrideChangesOnlyItsField) {
  const ParamSchema& schema = PlannerRegistry::instance().get("rmp-ray").schema;
  const ParamValues base = schema.parse(JsonIn(json{{"preset", "reference"}}, "p"));
  const ParamValues over = schema.override(base, {"eta_rep=50"});
  for (auto it = base.json().begin(); it != base.json().end(); ++it)
    if (it.key() == "eta_rep") {
      EXPECT_EQ(over.json().at("eta_rep"), 50.0);
    } else {
      EXPECT_EQ(over.json().at(it.key()), it.value()) << it.key();
    }
  // A field given in the file overrides the preset and nothing else.
  const ParamValues given = schema.parse(JsonIn(json{{"preset", "reference"}, {"alpha", 3}}, "p"));
  for (auto it = base.json().begin(); it != base.json().end(); ++it)
    if (it.key() != "alpha") {
      EXPECT_EQ(given.json().at(it.key()), it.value()) << it.key();
    }
  EXPECT_EQ(given.json().at("alpha"), 3.0);
  // Choosing another preset by override re-resolves the fields not given, keeps those given.
  const ParamValues printed = schema.override(given, {"preset=paper-printed"});
  EXPECT_EQ(printed.json().at("metric"), "damp");
  EXPECT_EQ(printed.json().at("nu_rep_m"), 1.4);  // paper-printed's, not reference's 1.2
  EXPECT_EQ(printed.json().at("alpha"), 3.0);
}

/// Values just inside and just outside a declared bound (none if the bound is infinite).
struct Probe {
  double inside, outside;
};
std::vector<Probe> probes(const ParamDecl& d) {
  std::vector<Probe> out;
  const bool integer = d.type == ParamType::Int;
  auto step = [&](double x) { return integer ? 1.0 : std::max(1e-9, std::fabs(x) * 1e-9); };
  if (std::isfinite(d.min))
    out.push_back(d.min_open ? Probe{d.min + step(d.min), d.min}
                             : Probe{d.min, d.min - step(d.min)});
  if (std::isfinite(d.max))
    out.push_back(d.max_open ? Probe{d.max - step(d.max), d.max}
                             : Probe{d.max, d.max + step(d.max)});
  return out;
}

bool setOptionsAccepts(const chomp::ChompOptions& o) {
  chomp::ChompOptimizer opt(chomp::ChompOptions{});
  opt.setOptions(o);  // setOptions may throw InputError
  return true;
}

TEST(Declare, ChompSchemaAndSetOptionsShareOneRangeSet) {
  const ParamSchema& schema = PlannerRegistry::instance().get("chomp").schema;
  int checked = 0;
  for (const auto& d : schema.decls()) {
    if (d.type != ParamType::Int && d.type != ParamType::Double) continue;
    for (const Probe& p : probes(d)) {
      const json inside = {{d.name, d.type == ParamType::Int
                                        ? json(static_cast<long long>(p.inside))
                                        : json(p.inside)}};
      const json outside = {{d.name, d.type == ParamType::Int
                                         ? json(static_cast<long long>(p.outside))
                                         : json(p.outside)}};
      EXPECT_NO_THROW(schema.parse(JsonIn(inside, "chomp"))) << inside;
      EXPECT_THROW(schema.parse(JsonIn(outside, "chomp")), InputError) << outside;
      // The same values straight into the struct (no schema) and through setOptions.
      const chomp::ChompOptions in = paramsFrom<chomp::ChompOptions>(ParamValues(inside));
      const chomp::ChompOptions out = paramsFrom<chomp::ChompOptions>(ParamValues(outside));
      EXPECT_NO_THROW(setOptionsAccepts(in)) << inside;
      try {
        setOptionsAccepts(out);
        ADD_FAILURE() << "setOptions accepted " << outside;
      } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("chomp." + d.name), std::string::npos) << e.what();
      }
      ++checked;
    }
  }
  EXPECT_GE(checked, 15);  // 9 numeric parameters, most with two finite bounds
}

TEST(Declare, ValidateNamesTheFieldAndRejectsNaN) {
  SimSettings s;
  s.dt_s = std::numeric_limits<double>::quiet_NaN();
  try {
    validateParams(s, "sim.");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("sim.dt_s"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("finite"), std::string::npos) << e.what();
  }
  s = SimSettings{};
  s.max_steps = 0;
  EXPECT_THROW(validateParams(s, "sim."), InputError);
  EXPECT_NO_THROW(validateParams(SimSettings{}, "sim."));
}

}  // namespace
}  // namespace rmpbench
