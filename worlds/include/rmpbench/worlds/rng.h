#pragma once
/// Portable deterministic random numbers: SplitMix64 seeding a xoshiro256** engine, with our own
/// uniform and normal transforms (std:: distributions differ between standard libraries).
#include <cstdint>

namespace rmpbench {

/// One SplitMix64 step (Steele, Lea, Flood 2014; Vigna's splitmix64.c): advances `state`.
uint64_t splitMix64(uint64_t& state);

/// Integer outputs are identical everywhere. uniform() is exact (53-bit integer times 2^-53);
/// normal() uses only IEEE-754 +,-,*,/ and std::sqrt (correctly rounded) plus std::log, so it is
/// bit-identical on any machine whose libm log agrees (glibc's log is correctly rounded in
/// practice; other libms may differ in the last bit).
class Rng {
 public:
  explicit Rng(uint64_t seed);
  /// An engine with the raw xoshiro256** state (not all zero), for reference-vector tests.
  static Rng fromState(uint64_t s0, uint64_t s1, uint64_t s2, uint64_t s3);
  uint64_t next();                            ///< xoshiro256**
  double uniform();                           ///< [0, 1), 53 random bits
  double uniform(double lo, double hi);       ///< [lo, hi)
  double normal(double mean, double stddev);  ///< Box–Muller (Marsaglia polar), cached pair
  uint64_t below(uint64_t n);                 ///< uniform integer in [0, n), unbiased
  /// An independent stream for sub-task `index` (e.g. trial k of seed s).
  static uint64_t derive(uint64_t seed, uint64_t index);

 private:
  uint64_t s_[4];
  bool has_spare_ = false;
  double spare_ = 0.0;
};

}  // namespace rmpbench
