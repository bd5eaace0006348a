#pragma once
/// Validators for command-line values with readable messages ("must be an integer in [0, 4096],
/// got -1"): CLI11's own ranges print limits such as the largest double in full (310 digits),
/// and an unsigned option takes "-1" as 2^64 - 1. CLI11 prefixes the option's name.
#include <CLI/CLI.hpp>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

namespace rmpbench::cli {

namespace check_detail {
inline std::string fmt(double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g", x);
  return buf;
}
/// Whole string is a finite number; sets *out.
inline bool readNumber(const std::string& s, double* out) {
  if (s.empty()) return false;
  char* end = nullptr;
  errno = 0;
  *out = std::strtod(s.c_str(), &end);
  return *end == '\0' && errno != ERANGE && std::isfinite(*out);
}
}  // namespace check_detail

/// A finite number in [lo, hi].
inline CLI::Validator numberIn(double lo, double hi) {
  return CLI::Validator(
      [lo, hi](std::string& s) -> std::string {
        using namespace check_detail;
        double x = 0;
        if (!readNumber(s, &x)) return "expected a finite number, got '" + s + "'";
        if (!(x >= lo && x <= hi)) return "must be in [" + fmt(lo) + ", " + fmt(hi) + "], got " + s;
        return {};
      },
      "in [" + check_detail::fmt(lo) + ", " + check_detail::fmt(hi) + "]");
}

/// A finite number > 0.
inline CLI::Validator positiveNumber() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        double x = 0;
        if (!check_detail::readNumber(s, &x)) return "expected a finite number, got '" + s + "'";
        if (!(x > 0)) return "must be > 0, got " + s;
        return {};
      },
      "> 0");
}

/// An integer in [lo, hi] (decimal digits, optional leading '-').
inline CLI::Validator integerIn(long long lo, long long hi) {
  return CLI::Validator(
      [lo, hi](std::string& s) -> std::string {
        const std::string range = "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
        char* end = nullptr;
        errno = 0;
        const long long v = std::strtoll(s.c_str(), &end, 10);
        if (s.empty() || *end != '\0' || errno == ERANGE)
          return "expected an integer in " + range + ", got '" + s + "'";
        if (v < lo || v > hi) return "must be an integer in " + range + ", got " + s;
        return {};
      },
      "integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
}

/// A seed: an integer in [0, 2^64 - 1]; a negative one is an error, not 2^64 - 1.
inline CLI::Validator seedValue() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        const std::string what =
            "expected an integer in [0, 18446744073709551615], got '" + s + "'";
        if (s.empty() || s.find_first_not_of("0123456789") != std::string::npos) return what;
        errno = 0;
        (void)std::strtoull(s.c_str(), nullptr, 10);
        return errno == ERANGE ? what : std::string{};
      },
      "integer in [0, 2^64-1]");
}

/// A path that is not the empty string (an empty -o once surfaced as ": cannot create directory").
/// For the output directories of run, merge and reproduce.
inline CLI::Validator nonEmptyPath() {
  return CLI::Validator(
      [](std::string& s) -> std::string { return s.empty() ? "must not be empty" : ""; }, "PATH");
}

/// The path of an output file: not empty, not an existing directory and not ending in '/'
/// (written atomically, such a path once failed after the work with "rename failed: Is a
/// directory", naming no option). Every option that names a file to write uses this one.
inline CLI::Validator outputFile() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        if (s.empty()) return "must not be empty";
        std::error_code ec;
        if (std::filesystem::is_directory(s, ec))
          return s + " is a directory, expected a file path";
        if (s.back() == '/') return s + " ends in '/', expected a file path";
        return {};
      },
      "FILE");
}

}  // namespace rmpbench::cli
