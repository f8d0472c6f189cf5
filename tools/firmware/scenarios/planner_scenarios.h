// The planner scenarios run both on an emulated Cortex-M7 (qemu-system-arm
// -M mps2-an500, tools/firmware/qemu/) and on the host (the twin program in
// tools/firmware/host/), from this one portable source: the paper's 3D map
// with its two pop-ups on the path, and a seeded random 2D map with pop-ups,
// each planned in plain (greedy steering) and lattice mode. Every plan and
// replan prints one line with the status, the expansions, the exact path
// cost (the hex of the double's bits) and an FNV-1a hash of the path cells;
// the two builds must print the same lines, byte for byte.
//
// No heap, no exceptions, no I/O: lines go out through a callback, memory
// is the caller's.
#pragma once

#include <cstddef>
#include <cstdint>

namespace auvplan::fw {

/// What the caller sees of a run. Every callback may be null.
struct ScenarioHooks {
  void* ctx = nullptr;
  /// One output line, without the newline.
  void (*line)(void* ctx, const char* text) = nullptr;
  /// Just before and just after every plan() call (first plans and replans),
  /// for an instruction or cycle counter. `plan` is 0 for the first plan,
  /// 1.. for the replans, -1 for the closing fresh plan (search only: the
  /// distance field is built by then).
  void (*plan_begin)(void* ctx) = nullptr;
  void (*plan_end)(void* ctx, const char* scenario, int plan, std::uint64_t expansions) = nullptr;
};

/// A 32-bit PRNG with a fixed definition (SplitMix32 finaliser over a Weyl
/// sequence), so that every target draws the same numbers. O(1) per draw.
class SeededRandom {
 public:
  explicit constexpr SeededRandom(std::uint32_t seed) noexcept : state_(seed) {}
  /// The next 32-bit value. O(1).
  constexpr std::uint32_t next() noexcept {
    state_ += 0x9E3779B9U;
    std::uint32_t z = state_;
    z = (z ^ (z >> 16U)) * 0x85EBCA6BU;
    z = (z ^ (z >> 13U)) * 0xC2B2AE35U;
    return z ^ (z >> 16U);
  }
  /// Uniform in [0, n) for n >= 1 (multiply-shift; no modulo bias worth
  /// naming at these n). O(1).
  constexpr std::int32_t below(std::int32_t n) noexcept {
    return static_cast<std::int32_t>(
        (static_cast<std::uint64_t>(next()) * static_cast<std::uint32_t>(n)) >> 32U);
  }

 private:
  std::uint32_t state_;
};

/// FNV-1a (32-bit) over the bytes of `value`, little-endian whatever the
/// target. O(1).
constexpr std::uint32_t fnv1a_add(std::uint32_t hash, std::uint32_t value) noexcept {
  for (int b = 0; b < 4; ++b) {
    hash ^= (value >> (8U * static_cast<std::uint32_t>(b))) & 0xFFU;
    hash *= 16777619U;
  }
  return hash;
}
constexpr std::uint32_t kFnvOffset = 2166136261U;

/// Names of the scenarios run_scenarios() knows, in the order it runs them.
constexpr const char* kScenarioNames[] = {"paper3d-lattice", "paper3d-plain", "random2d-lattice",
                                          "random2d-plain"};
constexpr int kScenarioCount = 4;

/// Arena bytes the largest scenario needs (planner storage and the route
/// buffer). O(1).
std::size_t scenario_arena_bytes() noexcept;

/// Bytes a CostModel planner (plain or lattice, default capacities, the
/// scenarios' r_max of 3) takes on a side x side (x side in 3D) map: its
/// arena plus the planner object, on the target it is compiled for. O(1).
std::size_t planner_footprint(int dim, bool lattice, std::int32_t side) noexcept;

/// Runs the scenario named `only` (nullptr: all, in kScenarioNames order),
/// each in `memory` (reused from one scenario to the next), printing its
/// lines through `hooks`. Returns the number of plans that did not end in
/// kOk plus the scenarios that could not run (short arena, unknown name);
/// each failure also prints a line saying why. Bounded: every map is fixed
/// and every plan() ends (D* Lite on a finite graph); about 1.9 x 10^5
/// expansions in all (4.7 x 10^8 M7 instructions).
int run_scenarios(void* memory, std::size_t bytes, const ScenarioHooks& hooks,
                  const char* only = nullptr) noexcept;

}  // namespace auvplan::fw
