#pragma once

#include <cstdint>

#include "auvplan/hal/clock.h"

namespace auvplan::port_linux {

/// hal::Clock on CLOCK_MONOTONIC (the clock SocketCanBus maps kernel
/// timestamps onto). One vDSO call; thread-safe; no allocation.
// final, and the hal interface has a protected destructor: no deletion
// through a base pointer (clang-tidy 14 does not look at final).
// NOLINTNEXTLINE(cppcoreguidelines-virtual-class-destructor)
class MonotonicClock final : public hal::Clock {
 public:
  [[nodiscard]] std::uint64_t now_ns() const override;
};

}  // namespace auvplan::port_linux
