#pragma once
/// Parameters declared by name once (type, default, range, unit, doc), then read from experiment
/// JSON or CLI "key=value" strings, validated, and dumped into result files — one declaration
/// feeds the CLI, experiment files, sweeps and logs. Options structs declare their parameters
/// with a visitor (declare.h); param_archive.h turns that into ParamDecls here.
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "rmpbench/core/declare.h"
#include "rmpbench/core/json_check.h"

namespace rmpbench {

enum class ParamType { Bool, Int, Double, String, Choice };

/// One declared parameter. A null default means "optional: unset unless given"; declarations
/// made from a struct always have a value.
struct ParamDecl {
  std::string name;
  ParamType type = ParamType::Double;
  nlohmann::json default_value;                           ///< null = optional, no default
  double min = -std::numeric_limits<double>::infinity();  ///< range for Int/Double
  double max = std::numeric_limits<double>::infinity();
  std::vector<std::string> choices;  ///< for Choice
  std::string doc;
  bool min_open = false;  ///< min excluded
  bool max_open = false;  ///< max excluded
  std::string unit;       ///< "m", "s", "vox", ... or empty
  /// For a preset choice: {preset name: {parameter: value, ...}}; parse() fills every parameter
  /// that is not given from the chosen preset. Null for ordinary parameters.
  nlohmann::json presets;

  Range range() const { return Range{min, max, min_open, max_open}; }
};

/// Validated parameter values: every declared name present and resolved (a preset's values
/// filled in), plus the subset that was given explicitly (so an override of the preset
/// re-resolves).
class ParamValues {
 public:
  ParamValues() = default;
  /// Values taken as given (all of them explicit).
  explicit ParamValues(nlohmann::json values) : v_(values), given_(std::move(values)) {}
  ParamValues(nlohmann::json values, nlohmann::json given)
      : v_(std::move(values)), given_(std::move(given)) {}
  bool isSet(const std::string& name) const;  ///< present and not null
  double getDouble(const std::string& name) const;
  long long getInt(const std::string& name) const;
  bool getBool(const std::string& name) const;
  std::string getString(const std::string& name) const;
  const nlohmann::json& json() const { return v_; }       ///< all values, for result files
  const nlohmann::json& given() const { return given_; }  ///< the explicitly given subset

 private:
  nlohmann::json v_ = nlohmann::json::object();
  nlohmann::json given_ = nlohmann::json::object();
};

/// A rule across parameters that their ranges cannot state, broken (lidar's min_range_m <
/// max_range_m): the parameter blamed (of the pair, the one given explicitly), its value and the
/// rule with the other value, as {"min_range_m", "10 m", "must be < max_range_m 1 m"}. Whoever
/// read the values names where they came from: "e.json: planners[2].min_range_m: 10 m must be <
/// max_range_m 1 m", "--set min_range_m=10: must be < max_range_m 1 m".
struct ParamConflict {
  std::string param, value, rule;
};

/// "[0, 10]", "(0, inf]", ... as printed in range errors and `rmpbench planners`.
std::string formatRange(const Range& range);
/// InputError "PATH: must be in RANGE, got X" unless x is finite and inside the range: the one
/// range check of schema parsing and of struct validation (validateParams).
void checkInRange(const std::string& path, double x, const Range& range);

/// The declared parameters of one component (a planner, the simulator, a map).
class ParamSchema {
 public:
  ParamSchema& add(ParamDecl decl);
  /// Convenience declarations.
  ParamSchema& addDouble(const std::string& name, nlohmann::json def, double min, double max,
                         const std::string& doc);
  ParamSchema& addInt(const std::string& name, nlohmann::json def, long long min, long long max,
                      const std::string& doc);
  ParamSchema& addBool(const std::string& name, bool def, const std::string& doc);
  ParamSchema& addString(const std::string& name, nlohmann::json def, const std::string& doc);
  ParamSchema& addChoice(const std::string& name, const std::string& def,
                         std::vector<std::string> choices, const std::string& doc);
  /// A preset choice: `presets` maps each preset name to a full value set ({param: value}) of
  /// parameters declared in this schema (before or after); `def` is the default preset.
  ParamSchema& addPresets(const std::string& name, const std::string& def,
                          std::vector<std::pair<std::string, nlohmann::json>> presets,
                          const std::string& doc);

  const std::vector<ParamDecl>& decls() const { return decls_; }
  const ParamDecl* find(const std::string& name) const;
  /// Replaces the doc and unit of the declared `name`: for a planner that shares a declaration
  /// (the policy table) but uses the parameter otherwise (esdf's radius_m: no rays; its lengths
  /// act in its `units`). The name must be declared.
  ParamSchema& redescribe(const std::string& name, std::string doc, std::string unit);

  /// Reads an object: every key must be declared or listed in `extra_allowed` (which are skipped);
  /// values are type- and range-checked with the JSON path in the error; the chosen presets and
  /// then the defaults fill the rest, so every value is resolved.
  ParamValues parse(const JsonIn& obj, const std::vector<std::string>& extra_allowed = {}) const;
  /// Applies "name=value" overrides (CLI) on top of `base`; errors name the parameter. A new
  /// preset re-resolves every parameter that was not given explicitly.
  ParamValues override(const ParamValues& base, const std::vector<std::string>& assignments) const;
  /// Resolves explicitly given, already checked values: presets, then defaults.
  ParamValues resolve(nlohmann::json given) const;
  /// Declarations as JSON (for `rmpbench planners --json` and docs): name, type, default, range,
  /// unit, doc, choices, presets.
  nlohmann::json describe() const;
  /// The schema a describe() output describes (describe() of the result equals the input).
  static ParamSchema fromDescription(const nlohmann::json& description);

 private:
  nlohmann::json check(const ParamDecl& d, const JsonIn& value) const;
  std::vector<ParamDecl> decls_;
};

/// A named group of parameters that dotted names address: "sim", "map", a planner type.
struct ParamSection {
  std::string name;
  const ParamSchema* schema = nullptr;
};
/// Where a dotted name ("rmp-ray.eta_rep", "sim.dt_s", "map.voxel_size") is declared.
struct ParamRef {
  std::string section;
  const ParamSchema* schema = nullptr;
  const ParamDecl* decl = nullptr;
};
/// The one of `names` nearest to `name` by edit distance (a swap of neighbours is one edit), if it
/// is near enough to be the likely typo (at most 1 edit for names of up to 4 characters, else at
/// most a third of the name's length, and the only name that near); "" otherwise. For "did you
/// mean" hints.
std::string nearestName(const std::string& name, const std::vector<std::string>& names);

/// "(did you mean 'gpu'? expected cpu|gpu|auto)" for a `value` not among `names` (the hint only
/// where nearestName finds one): the tail of an unknown-value message.
std::string expectedOneOf(const std::string& value, const std::vector<std::string>& names);

/// "unknown parameter (did you mean 'alpha'? known: a, b, ...)" for `name` among `schema`'s.
std::string unknownParameter(const std::string& name, const ParamSchema& schema);

/// Finds the declaration of `dotted` (split at its last '.', so section names may contain dots);
/// InputError naming the unknown section or parameter and what is known, with a did-you-mean
/// where nearestName finds one ("sim.dt_z: unknown parameter of sim (did you mean 'dt_s'? known:
/// ...)").
ParamRef findParam(const std::vector<ParamSection>& sections, const std::string& dotted);

}  // namespace rmpbench
