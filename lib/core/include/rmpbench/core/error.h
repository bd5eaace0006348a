#pragma once
/// Error kinds: InputError for bad user input (CLI, JSON, files) — caught by the CLI and
/// printed as one line; RMPB_CHECK for invariants that must always hold (aborts with context).
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>

namespace rmpbench {

/// Bad user input: the message names the offending field or file and is printed as one line.
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& what) : std::runtime_error(what) {}
};

/// A command-line error found after the parse (a combination of options, --shard 0/4, a --filter
/// that matches no case): an InputError whose message names the option, or the command, first.
/// The CLI ends its line with the --help to read, as it does the parser's own errors; a plain
/// InputError (a file, a field) gets none (docs/architecture.md "Errors").
class UsageError : public InputError {
 public:
  using InputError::InputError;
};

/// A resource the run needs is missing (no GPU, not enough memory): also a one-line error.
class ResourceError : public std::runtime_error {
 public:
  explicit ResourceError(const std::string& what) : std::runtime_error(what) {}
};

[[noreturn]] inline void checkFailed(const char* expr, const char* file, int line) {
  std::fprintf(stderr, "rmpbench: internal check failed: %s at %s:%d\n", expr, file, line);
  std::abort();
}

}  // namespace rmpbench

/// Invariant that must always hold, in release builds too.
#define RMPB_CHECK(expr) \
  ((expr) ? static_cast<void>(0) : ::rmpbench::checkFailed(#expr, __FILE__, __LINE__))
