#include "rmpbench/sim/trial.h"

namespace rmpbench {

const char* outcomeName(Outcome o) {
  switch (o) {
    case Outcome::Success:
      return "success";
    case Outcome::Collision:
      return "collision";
    case Outcome::Stuck:
      return "stuck";
    case Outcome::Timeout:
      return "timeout";
    case Outcome::NoSolution:
      return "no_solution";
  }
  return "unknown";
}

}  // namespace rmpbench
