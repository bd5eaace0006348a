#pragma once
/// Visitors over a struct's one parameter declaration (declare.h): the ParamSchema it declares,
/// reading validated ParamValues into it, writing it as resolved JSON, range-checking it. Host
/// only (JSON); the structs' headers stay free of it.
#include <nlohmann/json.hpp>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "rmpbench/core/declare.h"
#include "rmpbench/core/error.h"
#include "rmpbench/core/params.h"

namespace rmpbench {

namespace param_detail {

/// A float as the shortest decimal that reads back as the same float (1.4f → 1.4, not
/// 1.399999976...), so resolved files show the declared values.
double floatForJson(float x);

template <class T>
constexpr ParamType numericType() {
  return std::is_integral<T>::value ? ParamType::Int : ParamType::Double;
}

/// Appends one ParamDecl per declared field; the defaults are the visited struct's values.
class SchemaArchive {
 public:
  explicit SchemaArchive(ParamSchema& schema) : schema_(schema) {}
  template <class T>
  void field(const char* name, T& member, Range r, const char* unit, const char* doc) {
    static_assert(std::is_arithmetic<T>::value && !std::is_same<T, bool>::value,
                  "field() takes numbers; use flag() for bool and choice() for enums");
    ParamDecl d;
    d.name = name;
    d.type = numericType<T>();
    d.default_value = jsonOf(member);
    d.min = r.min;
    d.max = r.max;
    d.min_open = r.min_open;
    d.max_open = r.max_open;
    d.unit = unit;
    d.doc = doc;
    schema_.add(std::move(d));
  }
  void flag(const char* name, bool& member, const char* doc) { schema_.addBool(name, member, doc); }
  template <class E>
  void choice(const char* name, E& member, ChoiceList<E> options, const char* doc) {
    ParamDecl d;
    d.name = name;
    d.type = ParamType::Choice;
    for (const auto& o : options) {
      d.choices.push_back(o.name);
      if (o.value == member) d.default_value = o.name;
    }
    RMPB_CHECK(!d.default_value.is_null());  // the struct's value must be one of the choices
    d.min = d.max = 0;
    d.doc = doc;
    schema_.add(std::move(d));
  }

  template <class T>
  static nlohmann::json jsonOf(const T& x) {
    if (std::is_same<T, float>::value) return floatForJson(static_cast<float>(x));
    return x;
  }

 private:
  ParamSchema& schema_;
};

/// Reads every set value of a ParamValues into the struct (the schema has checked them).
class ReadArchive {
 public:
  explicit ReadArchive(const ParamValues& values) : v_(values) {}
  template <class T>
  void field(const char* name, T& member, Range, const char*, const char*) {
    if (!v_.isSet(name)) return;
    if (std::is_integral<T>::value)
      member = static_cast<T>(v_.getInt(name));
    else
      member = static_cast<T>(v_.getDouble(name));
  }
  void flag(const char* name, bool& member, const char*) {
    if (v_.isSet(name)) member = v_.getBool(name);
  }
  template <class E>
  void choice(const char* name, E& member, ChoiceList<E> options, const char*) {
    if (!v_.isSet(name)) return;
    const std::string s = v_.getString(name);
    for (const auto& o : options)
      if (s == o.name) {
        member = o.value;
        return;
      }
    throw InputError(std::string(name) + ": unknown value '" + s + "'");
  }

 private:
  const ParamValues& v_;
};

/// Writes every declared field as JSON (choices by name).
class WriteArchive {
 public:
  explicit WriteArchive(nlohmann::json& out) : out_(out) {}
  template <class T>
  void field(const char* name, T& member, Range, const char*, const char*) {
    out_[name] = SchemaArchive::jsonOf(member);
  }
  void flag(const char* name, bool& member, const char*) { out_[name] = member; }
  template <class E>
  void choice(const char* name, E& member, ChoiceList<E> options, const char*) {
    for (const auto& o : options)
      if (o.value == member) {
        out_[name] = o.name;
        return;
      }
    RMPB_CHECK(false);  // a value outside the declared choices
  }

 private:
  nlohmann::json& out_;
};

/// Range-checks every declared number with checkInRange, the schema's own check.
class ValidateArchive {
 public:
  explicit ValidateArchive(std::string prefix) : prefix_(std::move(prefix)) {}
  template <class T>
  void field(const char* name, T& member, Range r, const char*, const char*) {
    checkInRange(prefix_ + name, static_cast<double>(member), r);
  }
  void flag(const char*, bool&, const char*) {}
  template <class E>
  void choice(const char* name, E& member, ChoiceList<E> options, const char*) {
    for (const auto& o : options)
      if (o.value == member) return;
    throw InputError(prefix_ + name + ": not one of the declared choices");
  }

 private:
  std::string prefix_;
};

template <class T, class = void>
struct HasParams : std::false_type {};
template <class T>
struct HasParams<T, decltype(visitParams(std::declval<SchemaArchive&>(), std::declval<T&>()))>
    : std::true_type {};

}  // namespace param_detail

/// True for structs with a visitParams declaration.
template <class T>
constexpr bool kHasParams = param_detail::HasParams<T>::value;

/// Appends T's declarations to `schema`, with the values of `defaults` as defaults.
template <class T, class = std::enable_if_t<kHasParams<T>>>
void declareParams(ParamSchema& schema, T defaults = T{}) {
  param_detail::SchemaArchive a(schema);
  visitParams(a, defaults);
}

/// The schema of T alone (defaults = T{}).
template <class T, class = std::enable_if_t<kHasParams<T>>>
ParamSchema schemaOf(const T& defaults = T{}) {
  ParamSchema s;
  declareParams(s, defaults);
  return s;
}

/// `base` with every declared value that `values` sets read into it.
template <class T, class = std::enable_if_t<kHasParams<T>>>
T paramsFrom(const ParamValues& values, T base = T{}) {
  param_detail::ReadArchive a(values);
  visitParams(a, base);
  return base;
}

/// The declared fields of `x` as a JSON object (every value present, choices by name).
template <class T, class = std::enable_if_t<kHasParams<T>>>
nlohmann::json toJson(const T& x) {
  nlohmann::json out = nlohmann::json::object();
  param_detail::WriteArchive a(out);
  T copy = x;
  visitParams(a, copy);
  return out;
}

/// Reads a JSON object of T's parameters (unknown keys, wrong types, NaN and out-of-range
/// values are InputErrors naming `path`.key); unset fields keep T{}'s values.
template <class T, class = std::enable_if_t<kHasParams<T>>>
T fromJson(const nlohmann::json& j, const std::string& path = "") {
  return paramsFrom<T>(schemaOf<T>().parse(JsonIn(j, path)));
}

/// InputError "PREFIXname: must be in RANGE, got X" for the first declared value of `x` outside
/// its declared range (the same ranges and check that parsing applies).
template <class T, class = std::enable_if_t<kHasParams<T>>>
void validateParams(const T& x, const std::string& prefix = "") {
  param_detail::ValidateArchive a(prefix);
  T copy = x;
  visitParams(a, copy);
}

}  // namespace rmpbench
