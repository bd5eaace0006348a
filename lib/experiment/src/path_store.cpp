// Stored paths: float64 xyz triples → zlib → base64, and back (docs/formats.md "Stored paths").
#include "rmpbench/experiment/path_store.h"

#include <zlib.h>

#include <cstdint>
#include <cstring>

#include "rmpbench/core/counted.h"
#include "rmpbench/core/error.h"

namespace rmpbench {

namespace {

constexpr const char* kEncoding = "zlib-base64-f64le-xyz";
constexpr const char* kAlphabet =
    "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

std::string base64(const std::string& in) {
  std::string out;
  out.reserve((in.size() + 2) / 3 * 4);
  for (size_t i = 0; i < in.size(); i += 3) {
    uint32_t v = static_cast<unsigned char>(in[i]) << 16;
    if (i + 1 < in.size()) v |= static_cast<unsigned char>(in[i + 1]) << 8;
    if (i + 2 < in.size()) v |= static_cast<unsigned char>(in[i + 2]);
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += i + 1 < in.size() ? kAlphabet[(v >> 6) & 63] : '=';
    out += i + 2 < in.size() ? kAlphabet[v & 63] : '=';
  }
  return out;
}

bool unbase64(const std::string& in, std::string& out) {
  if (in.size() % 4 != 0) return false;
  int value[256];
  for (int& v : value) v = -1;
  for (int i = 0; i < 64; ++i) value[static_cast<unsigned char>(kAlphabet[i])] = i;
  out.clear();
  for (size_t i = 0; i < in.size(); i += 4) {
    uint32_t v = 0;
    int pad = 0;
    for (int k = 0; k < 4; ++k) {
      const unsigned char c = in[i + k];
      if (c == '=' && i + 4 == in.size() && k >= 2) {
        ++pad;
        v <<= 6;
        continue;
      }
      if (value[c] < 0 || pad > 0) return false;
      v = (v << 6) | static_cast<uint32_t>(value[c]);
    }
    out += static_cast<char>((v >> 16) & 255);
    if (pad < 2) out += static_cast<char>((v >> 8) & 255);
    if (pad < 1) out += static_cast<char>(v & 255);
  }
  return true;
}

void putF64(std::string& s, double x) {
  uint64_t u;
  std::memcpy(&u, &x, 8);
  for (int b = 0; b < 8; ++b) s += static_cast<char>((u >> (8 * b)) & 255);
}

double getF64(const unsigned char* p) {
  uint64_t u = 0;
  for (int b = 0; b < 8; ++b) u |= static_cast<uint64_t>(p[b]) << (8 * b);
  double x;
  std::memcpy(&x, &u, 8);
  return x;
}

}  // namespace

nlohmann::json encodePath(const std::vector<Eigen::Vector3d>& path_m) {
  std::string raw;
  raw.reserve(24 * path_m.size());
  for (const Eigen::Vector3d& p : path_m)
    for (int i = 0; i < 3; ++i) putF64(raw, p[i]);
  uLongf size = compressBound(raw.size());
  std::string packed(size, '\0');
  if (compress2(reinterpret_cast<Bytef*>(packed.data()), &size,
                reinterpret_cast<const Bytef*>(raw.data()), raw.size(), 6) != Z_OK)
    throw ResourceError("zlib: cannot compress a path of " + std::to_string(path_m.size()) +
                        " points");
  packed.resize(size);
  return {{"encoding", kEncoding}, {"points", path_m.size()}, {"data", base64(packed)}};
}

std::vector<Eigen::Vector3d> decodePath(const nlohmann::json& field, const std::string& where) {
  if (!field.is_object() || !field.contains("encoding") || !field.contains("points") ||
      !field.contains("data") || !field["data"].is_string() ||
      !field["points"].is_number_integer() || field["points"].get<long long>() < 0)
    throw InputError(where + ": not a stored path (expected encoding, points, data)");
  if (field["encoding"] != kEncoding)
    throw InputError(where + ".encoding: '" + field["encoding"].dump() + "' is not " + kEncoding);
  const size_t n = field["points"].get<size_t>();
  if (n > (size_t{1} << 26)) throw InputError(where + ".points: too large");
  std::string packed;
  if (!unbase64(field["data"].get<std::string>(), packed))
    throw InputError(where + ".data: not base64");
  std::string raw(24 * n, '\0');
  uLongf size = raw.size();
  if (uncompress(reinterpret_cast<Bytef*>(raw.data()), &size,
                 reinterpret_cast<const Bytef*>(packed.data()), packed.size()) != Z_OK ||
      size != raw.size())
    throw InputError(where + ".data: does not inflate to " + counted(n, "point"));
  std::vector<Eigen::Vector3d> out(n);
  const auto* p = reinterpret_cast<const unsigned char*>(raw.data());
  for (size_t i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) out[i][k] = getF64(p + 24 * i + 8 * k);
  return out;
}

}  // namespace rmpbench
