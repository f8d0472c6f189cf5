// D* Lite's keys: the lexicographic (k1, k2) priority, and its encoding as
// one order-preserving unsigned integer that the queues store and compare
// (IndexedHeap, BucketQueue, unordered_buckets.h).
#pragma once

#include <cstdint>
#include <cstring>

#include "auvplan/core/geometry.h"

namespace auvplan {

/// Lexicographic priority (k1, k2) as in D* Lite. The comparison evaluates
/// both parts and combines them without branches: k1 ties are rare and
/// unpredictable, and a mispredicted branch costs more than the extra
/// compare (callgrind and perf, docs/performance.md).
struct Key {
  double k1 = kInfinity;
  double k2 = kInfinity;
  friend constexpr bool operator<(const Key& a, const Key& b) noexcept {
    return (a.k1 < b.k1) | ((a.k1 == b.k1) & (a.k2 < b.k2));
  }
};

namespace heap_detail {

constexpr std::uint64_t kSign = 0x8000000000000000ULL;

/// A double as an unsigned integer with the same order: the sign bit is
/// flipped for x >= 0, all bits for x < 0. -0.0 becomes +0.0 first (they
/// compare equal as doubles). NaN has no place in the order (not a key).
inline std::uint64_t order_bits(double x) noexcept {
  const double canonical = x + 0.0;  // -0.0 + 0.0 == +0.0 (round to nearest)
  std::uint64_t u = 0;
  std::memcpy(&u, &canonical, sizeof u);
  const std::uint64_t negative = 0U - (u >> 63U);  // all ones for x < 0
  return u ^ (negative | kSign);
}

inline double from_order_bits(std::uint64_t b) noexcept {
  const std::uint64_t was_negative = 0U - ((b >> 63U) ^ 1U);
  const std::uint64_t u = b ^ (was_negative | kSign);
  double x = 0.0;
  std::memcpy(&x, &u, sizeof x);
  return x;
}

#if defined(__SIZEOF_INT128__)
// (k1, k2) as one 128-bit unsigned value: one compare-and-borrow pair.
__extension__ using KeyBits = unsigned __int128;
inline KeyBits encode(const Key& k) noexcept {
  return (static_cast<KeyBits>(order_bits(k.k1)) << 64U) | order_bits(k.k2);
}
inline Key decode(KeyBits b) noexcept {
  return Key{from_order_bits(static_cast<std::uint64_t>(b >> 64U)),
             from_order_bits(static_cast<std::uint64_t>(b))};
}
inline bool less(KeyBits a, KeyBits b) noexcept { return a < b; }
/// The k1 half, as order bits.
inline std::uint64_t high_bits(KeyBits b) noexcept { return static_cast<std::uint64_t>(b >> 64U); }
/// The k2 half.
inline std::uint64_t low_bits(KeyBits b) noexcept { return static_cast<std::uint64_t>(b); }
inline KeyBits make_bits(std::uint64_t hi, std::uint64_t lo) noexcept {
  return (static_cast<KeyBits>(hi) << 64U) | lo;
}
#else
// 32-bit targets (Cortex-M): the same order on two 64-bit words.
struct KeyBits {
  std::uint64_t hi;
  std::uint64_t lo;
};
inline KeyBits encode(const Key& k) noexcept { return KeyBits{order_bits(k.k1), order_bits(k.k2)}; }
inline Key decode(KeyBits b) noexcept { return Key{from_order_bits(b.hi), from_order_bits(b.lo)}; }
inline bool less(KeyBits a, KeyBits b) noexcept {
  return (a.hi < b.hi) | ((a.hi == b.hi) & (a.lo < b.lo));
}
inline std::uint64_t high_bits(KeyBits b) noexcept { return b.hi; }
inline std::uint64_t low_bits(KeyBits b) noexcept { return b.lo; }
inline KeyBits make_bits(std::uint64_t hi, std::uint64_t lo) noexcept { return KeyBits{hi, lo}; }
#endif

}  // namespace heap_detail

}  // namespace auvplan
