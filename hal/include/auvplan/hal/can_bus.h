// CAN bus interface seen by the portable node. Plain types only: no
// platform header crosses this boundary.
#pragma once

#include <cstdint>

namespace auvplan::hal {

/// One classic CAN frame (at most 8 data bytes).
struct CanFrame {
  static constexpr std::uint8_t kExtended = 1U << 0;  ///< 29-bit identifier
  static constexpr std::uint8_t kRemote = 1U << 1;    ///< remote request
  static constexpr std::uint8_t kError = 1U << 2;     ///< controller error frame
  static constexpr std::uint32_t kMaxExtendedId = 0x1FFFFFFFU;

  std::uint32_t id = 0;    ///< identifier without flag bits
  std::uint8_t flags = 0;  ///< kExtended | kRemote | kError
  std::uint8_t len = 0;    ///< data length, 0..8
  std::uint8_t data[8] = {};
};

/// A received frame with the time the controller (or kernel) saw it.
struct RxFrame {
  CanFrame frame;
  std::uint64_t timestamp_ns = 0;  ///< monotonic-comparable receive time
};

enum class CanStatus : std::uint8_t {
  kOk,          ///< done
  kWouldBlock,  ///< nothing to receive / TX queue full (non-blocking call)
  kTimeout,     ///< deadline passed before the frame was queued
  kBusOff,      ///< controller is bus-off; nothing was sent
  kError,       ///< any other driver failure
};

/// Stable lower-case name ("ok", "would_block", "timeout", "bus_off",
/// "error") for logs, as auvplan::status_name is for auvplan::Status;
/// docs/design.md maps the two. O(1).
constexpr const char* can_status_name(CanStatus status) noexcept {
  switch (status) {
    case CanStatus::kOk: return "ok";
    case CanStatus::kWouldBlock: return "would_block";
    case CanStatus::kTimeout: return "timeout";
    case CanStatus::kBusOff: return "bus_off";
    case CanStatus::kError: return "error";
  }
  return "unknown";
}

/// Controller health. Counters only go up.
struct CanBusState {
  bool error_passive = false;
  bool bus_off = false;
  std::uint32_t rx_overflows = 0;  ///< frames the driver/kernel dropped
  std::uint32_t error_frames = 0;  ///< controller error frames seen
  std::uint32_t tx_failures = 0;   ///< sends that returned an error
};

/// Implemented by a port (port_linux::SocketCanBus) or a test fake.
/// Not thread-safe: one owner calls it from one thread.
class CanBus {
 public:
  /// Queues `frame`. timeout_us == 0 means non-blocking (kWouldBlock when the
  /// TX queue is full); otherwise waits at most timeout_us. O(1).
  [[nodiscard]] virtual CanStatus send(const CanFrame& frame, std::uint32_t timeout_us) = 0;

  /// Non-blocking: kOk with one frame in `out`, or kWouldBlock. Controller
  /// error frames update state() and are also returned with kError flag set.
  [[nodiscard]] virtual CanStatus receive(RxFrame& out) = 0;

  /// Current controller state and counters. O(1).
  [[nodiscard]] virtual CanBusState state() const = 0;

 protected:
  // Not deletable through the interface: no virtual destructor, so a
  // port's vtable has no deleting destructor and needs no operator delete
  // (no heap on bare metal). Ports are final classes owned by value.
  CanBus() = default;
  ~CanBus() = default;
  CanBus(const CanBus&) = default;
  CanBus& operator=(const CanBus&) = default;
  CanBus(CanBus&&) = default;
  CanBus& operator=(CanBus&&) = default;
};

}  // namespace auvplan::hal
