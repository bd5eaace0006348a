#include "rmpbench/core/params.h"

#include <cmath>
#include <sstream>

#include "rmpbench/core/error.h"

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
}  // namespace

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
  return add({name, ParamType::Double, std::move(def), min, max, {}, doc});
}
ParamSchema& ParamSchema::addInt(const std::string& name, nlohmann::json def, long long min,
                                 long long max, const std::string& doc) {
  return add({name,
              ParamType::Int,
              std::move(def),
              static_cast<double>(min),
              static_cast<double>(max),
              {},
              doc});
}
ParamSchema& ParamSchema::addBool(const std::string& name, bool def, const std::string& doc) {
  return add({name, ParamType::Bool, def, 0, 1, {}, doc});
}
ParamSchema& ParamSchema::addString(const std::string& name, nlohmann::json def,
                                    const std::string& doc) {
  return add({name, ParamType::String, std::move(def), 0, 0, {}, doc});
}
ParamSchema& ParamSchema::addChoice(const std::string& name, const std::string& def,
                                    std::vector<std::string> choices, const std::string& doc) {
  return add({name, ParamType::Choice, def, 0, 0, std::move(choices), doc});
}

const ParamDecl* ParamSchema::find(const std::string& name) const {
  for (const auto& d : decls_)
    if (d.name == name) return &d;
  return nullptr;
}

nlohmann::json ParamSchema::check(const ParamDecl& d, const JsonIn& value) const {
  switch (d.type) {
    case ParamType::Bool:
      return value.boolean();
    case ParamType::Int:
      return value.integer(static_cast<long long>(d.min), static_cast<long long>(d.max));
    case ParamType::Double: {
      const double x = value.number();
      if (x < d.min || x > d.max) {
        std::ostringstream ss;
        ss << "must be in [" << d.min << ", " << d.max << "], got " << x;
        value.fail(ss.str());
      }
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

ParamValues ParamSchema::parse(const JsonIn& obj, const std::vector<std::string>& extra) const {
  if (!obj.value().is_object()) obj.fail("expected an object");
  nlohmann::json out = nlohmann::json::object();
  for (auto it = obj.value().begin(); it != obj.value().end(); ++it) {
    const ParamDecl* d = find(it.key());
    if (d == nullptr) {
      bool skip = false;
      for (const auto& e : extra) skip = skip || e == it.key();
      if (skip) continue;
      std::string list;
      for (const auto& dd : decls_) list += (list.empty() ? "" : ", ") + dd.name;
      throw InputError((obj.path().empty() ? "" : obj.path() + ".") + it.key() +
                       ": unknown parameter (known: " + list + ")");
    }
    out[d->name] = check(*d, obj.at(it.key().c_str()));
  }
  for (const auto& d : decls_)
    if (!out.contains(d.name)) out[d.name] = d.default_value;
  return ParamValues(std::move(out));
}

ParamValues ParamSchema::override(const ParamValues& base,
                                  const std::vector<std::string>& assignments) const {
  nlohmann::json out = base.json();
  for (const auto& a : assignments) {
    const auto eq = a.find('=');
    if (eq == std::string::npos || eq == 0)
      throw InputError("override '" + a + "': expected name=value");
    const std::string name = a.substr(0, eq), text = a.substr(eq + 1);
    const ParamDecl* d = find(name);
    if (d == nullptr) throw InputError(name + ": unknown parameter");
    nlohmann::json raw;
    if (d->type == ParamType::String || d->type == ParamType::Choice) {
      raw = text;
    } else {
      try {
        raw = nlohmann::json::parse(text);
      } catch (const nlohmann::json::parse_error&) {
        throw InputError(name + ": cannot parse value '" + text + "' as " + typeName(d->type));
      }
    }
    out[name] = check(*d, JsonIn(raw, name));
  }
  return ParamValues(std::move(out));
}

nlohmann::json ParamSchema::describe() const {
  nlohmann::json arr = nlohmann::json::array();
  for (const auto& d : decls_) {
    nlohmann::json j = {
        {"name", d.name}, {"type", typeName(d.type)}, {"default", d.default_value}, {"doc", d.doc}};
    if (d.type == ParamType::Int || d.type == ParamType::Double) {
      j["min"] = d.min;
      j["max"] = d.max;
    }
    if (d.type == ParamType::Choice) j["choices"] = d.choices;
    arr.push_back(j);
  }
  return arr;
}

}  // namespace rmpbench
