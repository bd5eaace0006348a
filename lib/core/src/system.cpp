#include "rmpbench/core/system.h"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <sstream>
#include <thread>

#include "rmpbench/core/error.h"

#ifndef RMPBENCH_VERSION_STRING
#define RMPBENCH_VERSION_STRING "unknown"
#endif

namespace rmpbench {

uint64_t availableMemoryBytes() {
  std::ifstream in("/proc/meminfo");
  std::string key;
  uint64_t kb = 0;
  std::string unit;
  while (in >> key >> kb >> unit) {
    if (key == "MemAvailable:") return kb * 1024ULL;
  }
  return 0;
}

namespace {
/// "23.0 GiB", "8.99e+03 PiB": bytes in the largest binary unit that keeps the number >= 1.
std::string binaryBytes(double bytes) {
  static const char* const units[] = {"B", "KiB", "MiB", "GiB", "TiB", "PiB"};
  int u = 0;
  while (u < 5 && bytes >= 1024.0) {
    bytes /= 1024.0;
    ++u;
  }
  char buf[48];
  std::snprintf(buf, sizeof buf, bytes < 1e4 ? "%.1f %s" : "%.3g %s", bytes, units[u]);
  return buf;
}
}  // namespace

void checkAllocation(uint64_t bytes, const std::string& what) {
  const uint64_t avail = availableMemoryBytes();
  if (avail != 0 && static_cast<double>(bytes) > 0.8 * static_cast<double>(avail)) {
    std::ostringstream ss;
    ss << what << ": needs " << binaryBytes(static_cast<double>(bytes)) << " but only "
       << binaryBytes(static_cast<double>(avail))
       << " of memory is available (use a larger voxel size)";
    throw ResourceError(ss.str());
  }
}

std::string hostName() {
  char buf[256] = {0};
  if (::gethostname(buf, sizeof(buf) - 1) != 0) return "unknown";
  return buf;
}

std::string utcNowIso8601() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof(buf), "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

std::string buildVersion() { return RMPBENCH_VERSION_STRING; }

unsigned hardwareThreads() {
  const unsigned n = std::thread::hardware_concurrency();
  return n == 0 ? 1 : n;
}

double monotonicSeconds() {
  using namespace std::chrono;
  return duration<double>(steady_clock::now().time_since_epoch()).count();
}

}  // namespace rmpbench
