#pragma once
/// FNV-1a 64 of a byte string: the one hash of experiment identities, world-file contents, shard
/// assignment and planner-name seeds (docs/formats.md: experiment_hash, world file hashes,
/// --shard).
#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>

namespace rmpbench {

inline uint64_t fnv1a64(std::string_view bytes) {
  uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : bytes) h = (h ^ c) * 1099511628211ULL;
  return h;
}

/// fnv1a64 as 16 lower-case hex digits.
inline std::string fnv1aHex(std::string_view bytes) {
  char buf[17];
  std::snprintf(buf, sizeof(buf), "%016llx", static_cast<unsigned long long>(fnv1a64(bytes)));
  return buf;
}

}  // namespace rmpbench
