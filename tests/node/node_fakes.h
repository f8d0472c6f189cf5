// Hand-written HAL fakes for the node tests. Fixed arrays only, so the
// allocation-counting test can use them too.
#pragma once

#include <cstddef>
#include <cstdint>

#include <auvplan/hal/can_bus.h>
#include <auvplan/hal/clock.h>
#include <auvplan/hal/log.h>

namespace auvplan::node::testing {

/// Scripted RX queue, captured TX, injectable send failures and bus state.
class FakeCanBus final : public hal::CanBus {
 public:
  static constexpr std::size_t kRxCapacity = 4096;
  static constexpr std::size_t kTxCapacity = 8192;

  /// Queues a frame for receive(); false when the script is full.
  bool inject(const hal::CanFrame& f, std::uint64_t t_ns = 0) {
    if (rx_size_ == kRxCapacity) return false;
    rx_[(rx_head_ + rx_size_) % kRxCapacity] = hal::RxFrame{f, t_ns};
    ++rx_size_;
    return true;
  }
  [[nodiscard]] std::size_t rx_pending() const { return rx_size_; }

  hal::CanStatus send(const hal::CanFrame& frame, std::uint32_t /*timeout_us*/) override {
    ++send_calls;
    if (state_.bus_off) return hal::CanStatus::kBusOff;
    if (fail_sends > 0) {
      --fail_sends;
      ++state_.tx_failures;
      return hal::CanStatus::kError;
    }
    if (tx_room == 0) return hal::CanStatus::kWouldBlock;
    if (tx_room > 0) --tx_room;
    if (tx_size_ < kTxCapacity) tx_[tx_size_++] = frame;
    return hal::CanStatus::kOk;
  }

  hal::CanStatus receive(hal::RxFrame& out) override {
    if (rx_size_ == 0) return hal::CanStatus::kWouldBlock;
    out = rx_[rx_head_];
    rx_head_ = (rx_head_ + 1) % kRxCapacity;
    --rx_size_;
    ++receive_calls;
    return hal::CanStatus::kOk;
  }

  hal::CanBusState state() const override { return state_; }

  // ---- test controls
  /// Back to a new bus's state: empty queues, no faults, counters 0. The
  /// arrays are not cleared (only queued entries are ever read), so a
  /// fuzz target can reuse one bus per input cheaply. O(1).
  void reset() {
    rx_head_ = 0;
    rx_size_ = 0;
    tx_size_ = 0;
    state_ = hal::CanBusState{};
    tx_room = -1;
    fail_sends = 0;
    send_calls = 0;
    receive_calls = 0;
  }
  hal::CanBusState& bus_state() { return state_; }
  [[nodiscard]] std::size_t tx_size() const { return tx_size_; }
  [[nodiscard]] const hal::CanFrame& tx(std::size_t i) const { return tx_[i]; }
  void clear_tx() { tx_size_ = 0; }

  int tx_room = -1;    ///< frames accepted before kWouldBlock; -1: unlimited
  int fail_sends = 0;  ///< next sends fail with kError
  std::uint32_t send_calls = 0;
  std::uint32_t receive_calls = 0;

 private:
  hal::RxFrame rx_[kRxCapacity] = {};
  std::size_t rx_head_ = 0;
  std::size_t rx_size_ = 0;
  hal::CanFrame tx_[kTxCapacity] = {};
  std::size_t tx_size_ = 0;
  hal::CanBusState state_;
};

/// Time moves only when told (plus step_ns per now_ns() call, to give the
/// planner step a measurable duration).
class FakeClock final : public hal::Clock {
 public:
  std::uint64_t now_ns() const override {
    const std::uint64_t t = now_;
    now_ += step_ns;
    return t;
  }
  void advance_ms(std::uint64_t ms) { now_ += ms * 1000000ULL; }
  void set_ns(std::uint64_t t) { now_ = t; }
  std::uint64_t step_ns = 0;

 private:
  mutable std::uint64_t now_ = 1000000000ULL;
};

/// Counts lines per level; keeps the last one.
class CountingLog final : public hal::LogSink {
 public:
  void write(hal::LogLevel level, const char* message) override {
    ++lines[static_cast<int>(level)];
    std::size_t i = 0;
    for (; message[i] != '\0' && i + 1 < sizeof(last); ++i) last[i] = message[i];
    last[i] = '\0';
  }
  std::uint32_t lines[4] = {};
  char last[128] = {};
};

}  // namespace auvplan::node::testing
