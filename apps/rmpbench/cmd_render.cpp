// PLACEHOLDER until its owner lands the real command.
#include "commands.h"
#include "rmpbench/core/error.h"

namespace rmpbench::cli {
void addRenderCommand(CLI::App& sub, Action& action) {
  sub.allow_extras();
  action = [] () -> int { throw InputError("'render' is not implemented in this build yet"); };
}
}  // namespace rmpbench::cli
