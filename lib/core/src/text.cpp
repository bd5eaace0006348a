#include "rmpbench/core/text.h"

#include <cstdio>

namespace rmpbench {

std::string gText(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", x);
  return buf;
}

}  // namespace rmpbench
