#pragma once

#include <cstdint>

namespace auvplan::hal {

/// Monotonic time source. now_ns() never goes backwards; O(1); callable
/// from the planner thread (not necessarily from an interrupt).
class Clock {
 public:
  [[nodiscard]] virtual std::uint64_t now_ns() const = 0;

 protected:
  // Not deletable through the interface: no virtual destructor, so a
  // port's vtable has no deleting destructor and needs no operator delete
  // (no heap on bare metal). Ports are final classes owned by value.
  Clock() = default;
  ~Clock() = default;
  Clock(const Clock&) = default;
  Clock& operator=(const Clock&) = default;
  Clock(Clock&&) = default;
  Clock& operator=(Clock&&) = default;
};

}  // namespace auvplan::hal
