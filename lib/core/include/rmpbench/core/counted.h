#pragma once
/// "1 trial", "2 trials", "0 trials": a count with its noun in the right number, for every count
/// a message prints. Regular plurals add "s"; an irregular one is given ("1 box", "2 boxes":
/// counted(n, "box", "boxes")).
#include <string>

namespace rmpbench {

template <typename N>
std::string counted(N n, const std::string& noun, const std::string& plural) {
  return std::to_string(n) + " " + (n == 1 ? noun : plural);
}

template <typename N>
std::string counted(N n, const std::string& noun) {
  return counted(n, noun, noun + "s");
}

}  // namespace rmpbench
