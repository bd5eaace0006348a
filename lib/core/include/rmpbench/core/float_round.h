#pragma once
/// roundToFloat: a double rounded to float and back, the one helper for every place where host
/// code emulates a float hand-over of the device (docs/architecture.md, "Compiler notes").
#include "rmpbench/core/hd.h"

namespace rmpbench {

/// x rounded to the nearest float (ties to even) and widened back to double, as a Vec3f
/// hand-over does on the device. On the host the float goes through a volatile: GCC 12.2 at -O2
/// and -O3 (Debian 12) drops a plain static_cast<double>(static_cast<float>(x)) when its SLP
/// vectorizer pairs two neighbouring elements (a vector double->float->double conversion is
/// folded into a copy), so the rounding silently disappears. tests/core/test_float_round.cpp
/// checks the pattern.
RMPB_HD double roundToFloat(double x) {
#if defined(__CUDA_ARCH__)
  return static_cast<double>(static_cast<float>(x));
#else
  volatile float f = static_cast<float>(x);
  return f;
#endif
}

}  // namespace rmpbench
