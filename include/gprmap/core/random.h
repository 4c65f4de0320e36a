#pragma once
/// \file
/// A seeded random number generator whose sequences are the same on every platform and compiler
/// (xoshiro256** seeded through splitmix64; the distributions are written here, not taken from
/// <random>, whose distributions differ between standard libraries). Not thread safe: one per
/// thread or task.

#include <cstdint>

namespace gprmap {

class Rng {
 public:
  explicit Rng(std::uint64_t seed);
  /// Next 64 random bits.
  std::uint64_t next();
  /// Uniform in [0, 1).
  double uniform();
  /// Uniform in [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// Uniform integer in [lo, hi] (inclusive).
  int integer(int lo, int hi);
  /// Standard normal (Box-Muller).
  double normal();

 private:
  std::uint64_t s_[4];
};

}  // namespace gprmap
