// The checker factory declared in rmpbench/sim/collision.h. It lives here, not in lib/sim, so that
// rmpb_sim does not depend on FCL.
#include <memory>
#include <string>

#include "rmpbench/collision/fcl_checker.h"
#include "rmpbench/core/error.h"
#include "rmpbench/sim/collision.h"
#include "rmpbench/worlds/world.h"

namespace rmpbench {

std::unique_ptr<CollisionChecker> makeCollisionChecker(const World& world,
                                                       const std::string& kind) {
  if (kind == "analytic") return std::make_unique<AnalyticChecker>(world);
  if (kind == "fcl") return std::make_unique<FclChecker>(world);  // InputError if not a union
  if (kind == "auto") {
    if (world.geometry.isUnionOfPrimitives()) return std::make_unique<FclChecker>(world);
    return std::make_unique<AnalyticChecker>(world);
  }
  throw InputError("unknown collision checker '" + kind + "' (known: auto, analytic, fcl)");
}

}  // namespace rmpbench
