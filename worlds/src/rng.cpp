#include "rmpbench/worlds/rng.h"

#include <cmath>

#include "rmpbench/core/error.h"

namespace rmpbench {

namespace {
__extension__ typedef unsigned __int128 U128;  // GCC/Clang
inline uint64_t rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
}  // namespace

uint64_t splitMix64(uint64_t& state) {
  uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

Rng::Rng(uint64_t seed) {
  // The seeding Vigna recommends: four SplitMix64 outputs (never all zero in practice).
  uint64_t sm = seed;
  for (uint64_t& s : s_) s = splitMix64(sm);
}

Rng Rng::fromState(uint64_t s0, uint64_t s1, uint64_t s2, uint64_t s3) {
  RMPB_CHECK((s0 | s1 | s2 | s3) != 0);
  Rng r(0);
  r.s_[0] = s0;
  r.s_[1] = s1;
  r.s_[2] = s2;
  r.s_[3] = s3;
  return r;
}

uint64_t Rng::next() {
  const uint64_t result = rotl(s_[1] * 5, 7) * 9;
  const uint64_t t = s_[1] << 17;
  s_[2] ^= s_[0];
  s_[3] ^= s_[1];
  s_[1] ^= s_[2];
  s_[0] ^= s_[3];
  s_[2] ^= t;
  s_[3] = rotl(s_[3], 45);
  return result;
}

double Rng::uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

double Rng::uniform(double lo, double hi) {
  const double x = lo + (hi - lo) * uniform();
  return x < hi ? x : lo;  // rounding can reach hi when hi - lo is large: fold back
}

double Rng::normal(double mean, double stddev) {
  if (has_spare_) {
    has_spare_ = false;
    return mean + stddev * spare_;
  }
  double u, v, s;
  do {
    u = 2.0 * uniform() - 1.0;
    v = 2.0 * uniform() - 1.0;
    s = u * u + v * v;
  } while (s >= 1.0 || s == 0.0);
  const double m = std::sqrt(-2.0 * std::log(s) / s);
  spare_ = v * m;
  has_spare_ = true;
  return mean + stddev * (u * m);
}

uint64_t Rng::below(uint64_t n) {
  RMPB_CHECK(n > 0);
  // Lemire, "Fast random integer generation in an interval" (2019): multiply-shift with
  // rejection of the biased low part.
  U128 m = static_cast<U128>(next()) * n;
  uint64_t low = static_cast<uint64_t>(m);
  if (low < n) {
    const uint64_t threshold = (0 - n) % n;
    while (low < threshold) {
      m = static_cast<U128>(next()) * n;
      low = static_cast<uint64_t>(m);
    }
  }
  return static_cast<uint64_t>(m >> 64);
}

uint64_t Rng::derive(uint64_t seed, uint64_t index) {
  // Two SplitMix64 finalizer rounds: mix(seed ^ mix(index)); distinct indices give unrelated
  // seeds, and derive(s, i) never equals s for practical purposes.
  uint64_t a = index;
  const uint64_t mixed_index = splitMix64(a);
  uint64_t b = seed ^ mixed_index;
  return splitMix64(b);
}

}  // namespace rmpbench
