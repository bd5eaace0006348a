#pragma once
/// "1 trial", "2 trials", "0 trials": a count with its noun in the right number, for every count
/// a message prints (regular plurals: the noun + "s").
#include <string>

namespace rmpbench {

template <typename N>
std::string counted(N n, const std::string& noun) {
  return std::to_string(n) + " " + noun + (n == 1 ? "" : "s");
}

}  // namespace rmpbench
