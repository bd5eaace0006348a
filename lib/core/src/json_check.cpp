#include "rmpbench/core/json_check.h"

#include <cmath>
#include <fstream>
#include <sstream>

#include "rmpbench/core/error.h"

namespace rmpbench {

namespace {
const char* typeName(const nlohmann::json& v) { return v.type_name(); }
std::string joinPath(const std::string& base, const std::string& key) {
  return base.empty() ? key : base + "." + key;
}
}  // namespace

void JsonIn::fail(const std::string& what) const {
  throw InputError((path_.empty() ? std::string("<root>") : path_) + ": " + what);
}

void JsonIn::requireObject(std::initializer_list<const char*> allowed) const {
  if (!v_->is_object()) fail(std::string("expected an object, got ") + typeName(*v_));
  for (auto it = v_->begin(); it != v_->end(); ++it) {
    bool ok = false;
    for (const char* a : allowed) ok = ok || it.key() == a;
    if (!ok) {
      std::string list;
      for (const char* a : allowed) list += std::string(list.empty() ? "" : ", ") + a;
      throw InputError(joinPath(path_, it.key()) + ": unknown key (allowed: " + list + ")");
    }
  }
}

bool JsonIn::has(const char* key) const { return v_->is_object() && v_->contains(key); }

JsonIn JsonIn::at(const char* key) const {
  if (!v_->is_object()) fail(std::string("expected an object, got ") + typeName(*v_));
  auto it = v_->find(key);
  if (it == v_->end()) throw InputError(joinPath(path_, key) + ": missing required key");
  return JsonIn(*it, joinPath(path_, key));
}

JsonIn JsonIn::at(size_t index) const {
  if (!v_->is_array()) fail(std::string("expected an array, got ") + typeName(*v_));
  if (index >= v_->size()) fail("index " + std::to_string(index) + " out of range");
  return JsonIn((*v_)[index], path_ + "[" + std::to_string(index) + "]");
}

size_t JsonIn::arraySize() const {
  if (!v_->is_array()) fail(std::string("expected an array, got ") + typeName(*v_));
  return v_->size();
}

double JsonIn::number() const {
  if (!v_->is_number()) fail(std::string("expected a number, got ") + typeName(*v_));
  const double x = v_->get<double>();
  if (!std::isfinite(x)) fail("expected a finite number");
  return x;
}

double JsonIn::positive() const {
  const double x = number();
  if (!(x > 0)) fail("must be > 0, got " + v_->dump());
  return x;
}

double JsonIn::nonNegative() const {
  const double x = number();
  if (!(x >= 0)) fail("must be >= 0, got " + v_->dump());
  return x;
}

long long JsonIn::integer(long long min, long long max) const {
  if (!v_->is_number_integer()) {
    if (v_->is_number_float()) {
      const double d = v_->get<double>();
      if (std::isfinite(d) && d == std::floor(d) && std::fabs(d) < 9e15) {
        const auto i = static_cast<long long>(d);
        if (i < min || i > max)
          fail("must be in [" + std::to_string(min) + ", " + std::to_string(max) + "], got " +
               v_->dump());
        return i;
      }
    }
    fail(std::string("expected an integer, got ") + (v_->is_number() ? v_->dump() : typeName(*v_)));
  }
  long long i = 0;
  if (v_->is_number_unsigned()) {
    const auto u = v_->get<unsigned long long>();
    if (u > static_cast<unsigned long long>(max)) fail("too large: " + v_->dump());
    i = static_cast<long long>(u);
  } else {
    i = v_->get<long long>();
  }
  if (i < min || i > max)
    fail("must be in [" + std::to_string(min) + ", " + std::to_string(max) + "], got " +
         v_->dump());
  return i;
}

bool JsonIn::boolean() const {
  if (!v_->is_boolean()) fail(std::string("expected true/false, got ") + typeName(*v_));
  return v_->get<bool>();
}

std::string JsonIn::string() const {
  if (!v_->is_string()) fail(std::string("expected a string, got ") + typeName(*v_));
  return v_->get<std::string>();
}

Eigen::Vector3d JsonIn::vec3() const {
  if (!v_->is_array() || v_->size() != 3) fail("expected an array of 3 numbers");
  return Eigen::Vector3d(at(size_t{0}).number(), at(1).number(), at(2).number());
}

nlohmann::json parseJson(const std::string& text, const std::string& source) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(source + ": malformed JSON at byte " + std::to_string(e.byte));
  }
}

nlohmann::json readJsonFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return parseJson(ss.str(), path);
}

}  // namespace rmpbench
