#pragma once
/// Strict JSON readers: every accessor names the JSON path (e.g. "geometry.children[2].radius")
/// in its InputError, rejects wrong types, non-finite numbers and unknown keys.
#include <Eigen/Core>
#include <atomic>
#include <cstddef>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

namespace rmpbench {

/// A JSON value together with its path from the document root, for error messages.
class JsonIn {
 public:
  JsonIn(const nlohmann::json& value, std::string path) : v_(&value), path_(std::move(path)) {}
  const nlohmann::json& value() const { return *v_; }
  const std::string& path() const { return path_; }

  /// Throws unless this is an object whose keys are all in `allowed`.
  void requireObject(std::initializer_list<const char*> allowed) const;
  bool has(const char* key) const;
  /// Child by key; throws if absent.
  JsonIn at(const char* key) const;
  /// Child by index of an array; throws if out of range.
  JsonIn at(size_t index) const;
  size_t arraySize() const;  ///< Throws unless an array.

  double number() const;                                  ///< Finite number.
  double positive() const;                                ///< Finite and > 0.
  double nonNegative() const;                             ///< Finite and >= 0.
  long long integer(long long min, long long max) const;  ///< Integer within [min, max].
  bool boolean() const;
  std::string string() const;
  Eigen::Vector3d vec3() const;  ///< Array of 3 finite numbers.

  [[noreturn]] void fail(const std::string& what) const;  ///< InputError "PATH: what".

 private:
  const nlohmann::json* v_;
  std::string path_;
};

/// Deepest nesting of arrays and objects any JSON input may have (our choice: far above every
/// format's need, far below what recursive readers and writers can take; docs/formats.md).
constexpr int kMaxJsonDepth = 256;
/// Largest JSON input file read (our choice; docs/formats.md).
constexpr unsigned long long kMaxJsonFileBytes = 1ull << 30;

/// A read stopped by the flag of setJsonReadStop (SIGINT/SIGTERM of `run`, `reproduce`): no
/// InputError, so no reader takes it for bad input; the command ends with exit 130.
class ReadStopped : public std::runtime_error {
 public:
  ReadStopped() : std::runtime_error("interrupted while reading a JSON input") {}
};

/// From now on every parse reads `flag` (null: none) every 4096 values, and readJsonFile every
/// 4 MiB, and throws ReadStopped once it is set, so a stop interrupts the read of a large file
/// within milliseconds; smaller documents are read whole. The flag must outlive every parse (the
/// CLI passes its static stop flag).
void setJsonReadStop(const std::atomic<bool>* flag);
/// Throws ReadStopped once the flag of setJsonReadStop is set: for the readers of a large parsed
/// document (a world's obstacles), called every few thousand elements.
void pollReadStop();

/// What a parse did, for tests of its cost: the parser's events (each value, key, start and end
/// of an array or object), each handled in constant time but for the key's look-up in its object.
struct JsonParseStats {
  size_t events = 0;
};

/// Parses text as JSON, in time linear in its length. Every problem is an InputError "SOURCE:
/// PATH: message": a syntax error (with line and column), a number beyond the range of double, a
/// key repeated within one object, nesting deeper than kMaxJsonDepth. `stats` (may be null) is
/// filled on success.
nlohmann::json parseJson(const std::string& text, const std::string& source,
                         JsonParseStats* stats = nullptr);
/// parseJson without exceptions: false (and the message in *why) where parseJson throws.
bool tryParseJson(const std::string& text, nlohmann::json& out, std::string* why = nullptr);
/// Reads and parses a JSON file; a missing file, a directory, a device or FIFO and a file over
/// kMaxJsonFileBytes are InputErrors naming it.
nlohmann::json readJsonFile(const std::string& path);
/// The bytes of a JSON file, read with readJsonFile's checks and errors (and its stop), not
/// parsed: readJsonFile(path) = parseJson(readJsonText(path), path). For a reader that needs the
/// bytes too (a world file's hash, lib/experiment world_files.h).
std::string readJsonText(const std::string& path);

}  // namespace rmpbench
