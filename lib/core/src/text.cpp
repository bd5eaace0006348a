#include "rmpbench/core/text.h"

#include <cstdio>
#include <cstdlib>

namespace rmpbench {

std::string gText(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", x);
  return buf;
}

std::string gTextExact(double x) {
  char buf[32];
  for (int precision = 6; precision <= 17; ++precision) {  // the shortest exact form
    std::snprintf(buf, sizeof buf, "%.*g", precision, x);
    if (std::strtod(buf, nullptr) == x) break;
  }
  return buf;
}

}  // namespace rmpbench
