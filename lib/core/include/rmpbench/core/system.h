#pragma once
/// Machine facts for result files and allocation checks.
#include <cstdint>
#include <string>

namespace rmpbench {

/// Bytes of memory the OS reports available now (MemAvailable); 0 if unknown.
uint64_t availableMemoryBytes();
/// Throws ResourceError naming `what` if `bytes` exceeds 80 % of the available memory.
void checkAllocation(uint64_t bytes, const std::string& what);
std::string hostName();
std::string utcNowIso8601();  ///< "2026-12-13T19:45:17Z"
std::string buildVersion();   ///< project version + git commit at configure time
unsigned hardwareThreads();   ///< >= 1
/// Seconds on a monotonic clock (for wall-time measurements).
double monotonicSeconds();

}  // namespace rmpbench
