#pragma once
/// Parameters declared by name once (type, default, range, doc), then read from experiment JSON
/// or CLI "key=value" strings, validated, and dumped into result files — one declaration feeds
/// the CLI, experiment files, sweeps and logs.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "rmpbench/core/json_check.h"

namespace rmpbench {

enum class ParamType { Bool, Int, Double, String, Choice };

/// One declared parameter. A null default means "optional: unset unless given" (e.g. a preset
/// field override).
struct ParamDecl {
  std::string name;
  ParamType type = ParamType::Double;
  nlohmann::json default_value;  ///< null = optional, no default
  double min = -1e300;           ///< inclusive range for Int/Double
  double max = 1e300;
  std::vector<std::string> choices;  ///< for Choice
  std::string doc;
};

/// Validated parameter values (every declared name present, possibly null if optional).
class ParamValues {
 public:
  ParamValues() = default;
  explicit ParamValues(nlohmann::json values) : v_(std::move(values)) {}
  bool isSet(const std::string& name) const;  ///< present and not null
  double getDouble(const std::string& name) const;
  long long getInt(const std::string& name) const;
  bool getBool(const std::string& name) const;
  std::string getString(const std::string& name) const;
  const nlohmann::json& json() const { return v_; }  ///< all values, for result files

 private:
  nlohmann::json v_ = nlohmann::json::object();
};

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

  const std::vector<ParamDecl>& decls() const { return decls_; }
  const ParamDecl* find(const std::string& name) const;

  /// Reads an object: every key must be declared or listed in `extra_allowed` (which are skipped);
  /// values are type- and range-checked with the JSON path in the error; defaults fill the rest.
  ParamValues parse(const JsonIn& obj, const std::vector<std::string>& extra_allowed = {}) const;
  /// Applies "name=value" overrides (CLI) on top of `base`; errors name the parameter.
  ParamValues override(const ParamValues& base, const std::vector<std::string>& assignments) const;
  /// Declarations as JSON (for `rmpbench planners --json` and docs).
  nlohmann::json describe() const;

 private:
  nlohmann::json check(const ParamDecl& d, const JsonIn& value) const;
  std::vector<ParamDecl> decls_;
};

}  // namespace rmpbench
