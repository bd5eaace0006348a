#pragma once
/// Internal to rmpb_policy: the floating-point mode of a CPU ray-policy evaluation. Round to
/// nearest, flush-to-zero and denormals-are-zero for the scope, whatever the caller set: results
/// do not depend on the caller's mode, and tiny values (q², e² of far hits, below 1.2e-38)
/// become 0 instead of taking the CPU's slow denormal path. Restores the caller's mode on exit
/// and keeps the exception flags raised inside.
#include <xmmintrin.h>

namespace rmpbench::detail {

class FixedFpMode {
 public:
  FixedFpMode() : saved_(_mm_getcsr()) { _mm_setcsr((saved_ & ~kRoundingBits) | kFtzDaz); }
  ~FixedFpMode() { _mm_setcsr(saved_ | (_mm_getcsr() & kExceptionFlags)); }
  FixedFpMode(const FixedFpMode&) = delete;
  FixedFpMode& operator=(const FixedFpMode&) = delete;

 private:
  static constexpr unsigned kRoundingBits = 0x6000u;    // RC field; 0 = nearest-even
  static constexpr unsigned kFtzDaz = 0x8040u;          // FTZ | DAZ
  static constexpr unsigned kExceptionFlags = 0x003Fu;  // sticky IE DE ZE OE UE PE
  unsigned saved_;
};

}  // namespace rmpbench::detail
