#pragma once
/// Portable deterministic random numbers: SplitMix64 seeding a xoshiro256** engine, with our own
/// uniform and normal transforms (std:: distributions differ between standard libraries).
#include <cstdint>

namespace rmpbench {

class Rng {
 public:
  explicit Rng(uint64_t seed);
  uint64_t next();                          ///< xoshiro256**
  double uniform();                         ///< [0, 1), 53 random bits
  double uniform(double lo, double hi);     ///< [lo, hi)
  double normal(double mean, double stddev);  ///< Box–Muller (Marsaglia polar), cached pair
  uint64_t below(uint64_t n);               ///< uniform integer in [0, n), unbiased
  /// An independent stream for sub-task `index` (e.g. trial k of seed s).
  static uint64_t derive(uint64_t seed, uint64_t index);

 private:
  uint64_t s_[4];
  bool has_spare_ = false;
  double spare_ = 0.0;
};

}  // namespace rmpbench
