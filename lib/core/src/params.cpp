#include "rmpbench/core/params.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "rmpbench/core/error.h"
#include "rmpbench/core/param_archive.h"
#include "rmpbench/core/text.h"

namespace rmpbench {

namespace {
const nlohmann::json& getOrThrow(const nlohmann::json& v, const std::string& name) {
  auto it = v.find(name);
  if (it == v.end() || it->is_null()) throw InputError("parameter '" + name + "' is not set");
  return *it;
}
const char* typeName(ParamType t) {
  switch (t) {
    case ParamType::Bool:
      return "bool";
    case ParamType::Int:
      return "int";
    case ParamType::Double:
      return "double";
    case ParamType::String:
      return "string";
    case ParamType::Choice:
      return "choice";
  }
  return "?";
}
ParamType typeFromName(const std::string& s) {
  for (ParamType t :
       {ParamType::Bool, ParamType::Int, ParamType::Double, ParamType::String, ParamType::Choice})
    if (s == typeName(t)) return t;
  throw InputError("type: unknown parameter type '" + s + "'");
}
std::string number(double x) { return gTextExact(x); }  // the shortest exact form
std::string joinKey(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}
}  // namespace

namespace param_detail {
double floatForJson(float x) {
  if (!std::isfinite(x)) return static_cast<double>(x);
  char buf[32];
  for (int precision = 6; precision < 9; ++precision) {
    std::snprintf(buf, sizeof buf, "%.*g", precision, static_cast<double>(x));
    const double d = std::strtod(buf, nullptr);
    if (static_cast<float>(d) == x) return d;
  }
  return static_cast<double>(x);  // 9 digits always round-trip
}
}  // namespace param_detail

std::string formatRange(const Range& r) {
  // An infinite bound is never reached by a finite value: printed open.
  return std::string(r.min_open || std::isinf(r.min) ? "(" : "[") + number(r.min) + ", " +
         number(r.max) + (r.max_open || std::isinf(r.max) ? ")" : "]");
}

void checkInRange(const std::string& path, double x, const Range& r) {
  if (!std::isfinite(x)) throw InputError(path + ": expected a finite number, got " + number(x));
  if (!r.contains(x))
    throw InputError(path + ": must be in " + formatRange(r) + ", got " + number(x));
}

bool ParamValues::isSet(const std::string& name) const {
  auto it = v_.find(name);
  return it != v_.end() && !it->is_null();
}
double ParamValues::getDouble(const std::string& name) const {
  return getOrThrow(v_, name).get<double>();
}
long long ParamValues::getInt(const std::string& name) const {
  return getOrThrow(v_, name).get<long long>();
}
bool ParamValues::getBool(const std::string& name) const {
  return getOrThrow(v_, name).get<bool>();
}
std::string ParamValues::getString(const std::string& name) const {
  return getOrThrow(v_, name).get<std::string>();
}

ParamSchema& ParamSchema::add(ParamDecl decl) {
  RMPB_CHECK(find(decl.name) == nullptr);
  decls_.push_back(std::move(decl));
  return *this;
}
ParamSchema& ParamSchema::addDouble(const std::string& name, nlohmann::json def, double min,
                                    double max, const std::string& doc) {
  ParamDecl d;
  d.name = name;
  d.type = ParamType::Double;
  d.default_value = std::move(def);
  d.min = min;
  d.max = max;
  d.doc = doc;
  return add(std::move(d));
}
ParamSchema& ParamSchema::addInt(const std::string& name, nlohmann::json def, long long min,
                                 long long max, const std::string& doc) {
  ParamDecl d;
  d.name = name;
  d.type = ParamType::Int;
  d.default_value = std::move(def);
  d.min = static_cast<double>(min);
  d.max = static_cast<double>(max);
  d.doc = doc;
  return add(std::move(d));
}
ParamSchema& ParamSchema::addBool(const std::string& name, bool def, const std::string& doc) {
  ParamDecl d;
  d.name = name;
  d.type = ParamType::Bool;
  d.default_value = def;
  d.min = 0;
  d.max = 1;
  d.doc = doc;
  return add(std::move(d));
}
ParamSchema& ParamSchema::addString(const std::string& name, nlohmann::json def,
                                    const std::string& doc) {
  ParamDecl d;
  d.name = name;
  d.type = ParamType::String;
  d.default_value = std::move(def);
  d.min = d.max = 0;
  d.doc = doc;
  return add(std::move(d));
}
ParamSchema& ParamSchema::addChoice(const std::string& name, const std::string& def,
                                    std::vector<std::string> choices, const std::string& doc) {
  ParamDecl d;
  d.name = name;
  d.type = ParamType::Choice;
  d.default_value = def;
  d.min = d.max = 0;
  d.choices = std::move(choices);
  d.doc = doc;
  return add(std::move(d));
}
ParamSchema& ParamSchema::addPresets(const std::string& name, const std::string& def,
                                     std::vector<std::pair<std::string, nlohmann::json>> presets,
                                     const std::string& doc) {
  ParamDecl d;
  d.name = name;
  d.type = ParamType::Choice;
  d.default_value = def;
  d.min = d.max = 0;
  d.doc = doc;
  d.presets = nlohmann::json::object();
  for (auto& [preset, values] : presets) {
    RMPB_CHECK(values.is_object() && !values.contains(name));
    d.choices.push_back(preset);
    d.presets[preset] = std::move(values);
  }
  RMPB_CHECK(d.presets.contains(def));
  return add(std::move(d));
}

const ParamDecl* ParamSchema::find(const std::string& name) const {
  for (const auto& d : decls_)
    if (d.name == name) return &d;
  return nullptr;
}

ParamSchema& ParamSchema::redescribe(const std::string& name, std::string doc, std::string unit) {
  for (auto& d : decls_)
    if (d.name == name) {
      d.doc = std::move(doc);
      d.unit = std::move(unit);
      return *this;
    }
  RMPB_CHECK(false && "redescribe: no such parameter");
  return *this;
}

nlohmann::json ParamSchema::check(const ParamDecl& d, const JsonIn& value) const {
  switch (d.type) {
    case ParamType::Bool:
      return value.boolean();
    case ParamType::Int: {
      const long long i = value.integer(-(1LL << 62), 1LL << 62);
      checkInRange(value.path(), static_cast<double>(i), d.range());
      return i;
    }
    case ParamType::Double: {
      const double x = value.number();
      checkInRange(value.path(), x, d.range());
      return x;
    }
    case ParamType::String:
      return value.string();
    case ParamType::Choice: {
      const std::string s = value.string();
      for (const auto& c : d.choices)
        if (c == s) return s;
      std::string list;
      for (const auto& c : d.choices) list += (list.empty() ? "" : "|") + c;
      value.fail("unknown value '" + s + "' (expected " + list + ")");
    }
  }
  return nullptr;
}

ParamValues ParamSchema::resolve(nlohmann::json given) const {
  nlohmann::json out = given;
  // Presets first: each chosen preset fills the parameters that were not given.
  for (const auto& d : decls_) {
    if (d.presets.is_null()) continue;
    if (!out.contains(d.name)) out[d.name] = d.default_value;
    const auto& set = d.presets.at(out[d.name].get<std::string>());
    for (auto it = set.begin(); it != set.end(); ++it)
      if (!out.contains(it.key()) && find(it.key()) != nullptr) out[it.key()] = it.value();
  }
  for (const auto& d : decls_)
    if (!out.contains(d.name)) out[d.name] = d.default_value;
  return ParamValues(std::move(out), std::move(given));
}

ParamValues ParamSchema::parse(const JsonIn& obj, const std::vector<std::string>& extra) const {
  if (!obj.value().is_object()) obj.fail("expected an object");
  nlohmann::json given = nlohmann::json::object();
  for (auto it = obj.value().begin(); it != obj.value().end(); ++it) {
    const ParamDecl* d = find(it.key());
    if (d == nullptr) {
      bool skip = false;
      for (const auto& e : extra) skip = skip || e == it.key();
      if (skip) continue;
      throw InputError(joinKey(obj.path(), it.key()) + ": " + unknownParameter(it.key(), *this));
    }
    given[d->name] = check(*d, obj.at(it.key().c_str()));
  }
  return resolve(std::move(given));
}

ParamValues ParamSchema::override(const ParamValues& base,
                                  const std::vector<std::string>& assignments) const {
  nlohmann::json given = base.given();
  for (const auto& a : assignments) {
    const auto eq = a.find('=');
    if (eq == std::string::npos || eq == 0) throw InputError("'" + a + "': expected name=value");
    const std::string name = a.substr(0, eq), text = a.substr(eq + 1);
    const ParamDecl* d = find(name);
    // The list of known names, as an experiment file's unknown key gets (once no list).
    if (d == nullptr) throw InputError(name + ": " + unknownParameter(name, *this));
    nlohmann::json raw;
    if (d->type == ParamType::String || d->type == ParamType::Choice) {
      raw = text;
    } else if (!tryParseJson(text, raw, nullptr) || raw.is_string() || raw.is_null() ||
               raw.is_object() || raw.is_array() ||
               (d->type != ParamType::Bool && raw.is_boolean())) {
      // In the parameter's words, not the JSON parser's ("cannot parse value 'abc' as double
      // (malformed JSON at line 1, column 1: ...)" once): what it takes and what was typed.
      const char* what = d->type == ParamType::Bool  ? "true or false"
                         : d->type == ParamType::Int ? "an integer"
                                                     : "a number";
      char* end = nullptr;
      const double x = std::strtod(text.c_str(), &end);
      if (d->type != ParamType::Bool && !text.empty() && *end == '\0' && std::isinf(x) &&
          text.find_first_of("iI") == std::string::npos)  // 1e400: a number, beyond double
        throw InputError(name + ": " + text + " is out of range (beyond +-1.8e308)");
      throw InputError(name + ": expected " + what + ", got '" + text + "'");
    }
    given[name] = check(*d, JsonIn(raw, name));
  }
  return resolve(std::move(given));
}

nlohmann::json ParamSchema::describe() const {
  nlohmann::json arr = nlohmann::json::array();
  for (const auto& d : decls_) {
    nlohmann::json j = {
        {"name", d.name}, {"type", typeName(d.type)}, {"default", d.default_value}, {"doc", d.doc}};
    if (d.type == ParamType::Int || d.type == ParamType::Double) {
      // Infinite bounds are left out (JSON has no infinity).
      if (std::isfinite(d.min)) j["min"] = d.min;
      if (std::isfinite(d.max)) j["max"] = d.max;
      if (d.min_open) j["min_exclusive"] = true;
      if (d.max_open) j["max_exclusive"] = true;
      j["range"] = formatRange(d.range());
    }
    if (!d.unit.empty()) j["unit"] = d.unit;
    if (d.type == ParamType::Choice) j["choices"] = d.choices;
    if (!d.presets.is_null()) j["presets"] = d.presets;
    arr.push_back(j);
  }
  return arr;
}

ParamSchema ParamSchema::fromDescription(const nlohmann::json& description) {
  ParamSchema s;
  const JsonIn arr(description, "");
  for (size_t i = 0; i < arr.arraySize(); ++i) {
    const JsonIn e = arr.at(i);
    e.requireObject({"name", "type", "default", "doc", "min", "max", "min_exclusive",
                     "max_exclusive", "range", "unit", "choices", "presets"});
    ParamDecl d;
    d.name = e.at("name").string();
    d.type = typeFromName(e.at("type").string());
    d.default_value = e.at("default").value();
    d.doc = e.at("doc").string();
    if (d.type == ParamType::Bool) {
      d.min = 0;
      d.max = 1;
    } else if (d.type != ParamType::Int && d.type != ParamType::Double) {
      d.min = d.max = 0;
    }
    if (e.has("min")) d.min = e.at("min").number();
    if (e.has("max")) d.max = e.at("max").number();
    if (e.has("min_exclusive")) d.min_open = e.at("min_exclusive").boolean();
    if (e.has("max_exclusive")) d.max_open = e.at("max_exclusive").boolean();
    if (e.has("unit")) d.unit = e.at("unit").string();
    if (e.has("choices"))
      for (size_t c = 0; c < e.at("choices").arraySize(); ++c)
        d.choices.push_back(e.at("choices").at(c).string());
    if (e.has("presets")) d.presets = e.at("presets").value();
    s.add(std::move(d));
  }
  return s;
}

std::string nearestName(const std::string& name, const std::vector<std::string>& names) {
  const size_t limit = name.size() <= 4 ? 1 : name.size() / 3;
  std::string best;
  size_t best_d = limit + 1;
  bool tie = false;
  for (const auto& n : names) {
    // Edit distance with a swap of two neighbours as one edit (optimal string alignment): the
    // usual typos, "alhpa", are one edit away.
    const size_t a = name.size(), b = n.size();
    std::vector<std::vector<size_t>> m(a + 1, std::vector<size_t>(b + 1));
    for (size_t i = 0; i <= a; ++i) m[i][0] = i;
    for (size_t j = 0; j <= b; ++j) m[0][j] = j;
    for (size_t i = 1; i <= a; ++i)
      for (size_t j = 1; j <= b; ++j) {
        m[i][j] = std::min({m[i - 1][j] + 1, m[i][j - 1] + 1,
                            m[i - 1][j - 1] + (name[i - 1] == n[j - 1] ? 0 : 1)});
        if (i > 1 && j > 1 && name[i - 1] == n[j - 2] && name[i - 2] == n[j - 1])
          m[i][j] = std::min(m[i][j], m[i - 2][j - 2] + 1);
      }
    const size_t d = m[a][b];
    if (d < best_d) {
      best = n;
      best_d = d;
      tie = false;
    } else if (d == best_d && n != best) {
      tie = true;
    }
  }
  return best_d <= limit && !tie ? best : std::string{};
}

std::string expectedOneOf(const std::string& value, const std::vector<std::string>& names) {
  std::string list;
  for (const auto& n : names) list += (list.empty() ? "" : "|") + n;
  const std::string near = nearestName(value, names);
  return "(" + (near.empty() ? "" : "did you mean '" + near + "'? ") + "expected " + list + ")";
}

std::string unknownParameter(const std::string& name, const ParamSchema& schema) {
  std::vector<std::string> names;
  std::string list;
  for (const auto& d : schema.decls()) {
    names.push_back(d.name);
    list += (list.empty() ? "" : ", ") + d.name;
  }
  const std::string near = nearestName(name, names);
  return "unknown parameter (" + (near.empty() ? "" : "did you mean '" + near + "'? ") +
         "known: " + list + ")";
}

ParamRef findParam(const std::vector<ParamSection>& sections, const std::string& dotted) {
  const auto dot = dotted.rfind('.');
  if (dot == std::string::npos || dot == 0 || dot + 1 == dotted.size())
    throw InputError(dotted + ": expected section.parameter (e.g. sim.dt_s)");
  const std::string section = dotted.substr(0, dot), name = dotted.substr(dot + 1);
  // With a did-you-mean where nearestName finds one, as unknownParameter gives a file's key.
  auto hint = [](const std::string& typed, const std::vector<std::string>& names) {
    const std::string near = nearestName(typed, names);
    return near.empty() ? std::string() : "did you mean '" + near + "'? ";
  };
  std::string known;
  std::vector<std::string> section_names;
  for (const auto& s : sections) {
    known += (known.empty() ? "" : ", ") + s.name;
    section_names.push_back(s.name);
    if (s.name != section) continue;
    RMPB_CHECK(s.schema != nullptr);
    const ParamDecl* d = s.schema->find(name);
    if (d == nullptr) {
      std::string list;
      std::vector<std::string> names;
      for (const auto& dd : s.schema->decls()) {
        list += (list.empty() ? "" : ", ") + dd.name;
        names.push_back(dd.name);
      }
      throw InputError(dotted + ": unknown parameter of " + section + " (" + hint(name, names) +
                       "known: " + list + ")");
    }
    return ParamRef{section, s.schema, d};
  }
  throw InputError(dotted + ": unknown section '" + section + "' (" + hint(section, section_names) +
                   "known: " + known + ")");
}

}  // namespace rmpbench
