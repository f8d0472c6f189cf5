// The benchmarks' seeded generator: SplitMix64, so that every platform and
// standard library builds the same maps from the same seed.
#pragma once

#include <cstdint>

namespace auvplan::bench {

/// Seed of every benchmark map (plus a per-workload offset).
inline constexpr std::uint64_t kSeed = 20240611U;

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30U)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27U)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31U);
  }
  /// Uniform in [0, 1), 53 bits.
  double uniform() { return static_cast<double>(next() >> 11U) * 0x1.0p-53; }
  /// Uniform in [0, n) for n > 0 (modulo bias below 2^-32 for the sizes used).
  std::int32_t below(std::int32_t n) {
    return static_cast<std::int32_t>(next() % static_cast<std::uint64_t>(n));
  }

 private:
  std::uint64_t state_;
};

}  // namespace auvplan::bench
