// Single-threaded wait on the CAN socket, a periodic tick and the stop
// signals, built on poll(2) + timerfd + signalfd.
#pragma once

#include <signal.h>

#include <cstdint>

#include "auvplan/port_linux/status.h"

namespace auvplan::port_linux {

/// What woke wait(). Several can be set at once; none is set on a timeout.
struct Wakeup {
  bool can_readable = false;  ///< the CAN fd has data: drain it with receive()
  bool tick = false;          ///< at least one tick period elapsed
  bool stop = false;          ///< SIGINT or SIGTERM arrived
  bool error = false;         ///< poll failed, or an fd reported POLLERR/POLLHUP
  std::uint64_t ticks = 0;    ///< periods elapsed since the last tick (> 1: overrun)
  int stop_signal = 0;        ///< the signal that set stop
};

/// Owns a timerfd and a signalfd. init() blocks SIGINT and SIGTERM in the
/// calling thread (call it before starting other threads so they inherit the
/// mask); close() restores the previous mask. Not thread-safe. No allocation.
class EventLoop {
 public:
  EventLoop() = default;
  ~EventLoop();
  EventLoop(const EventLoop&) = delete;
  EventLoop& operator=(const EventLoop&) = delete;

  /// can_fd may be -1 (tick and stop only). tick_period_us == 0 disables the
  /// tick. Fails with a message naming the failed call and errno.
  [[nodiscard]] Status init(int can_fd, std::uint32_t tick_period_us);
  void close();

  /// Blocks until something fires or timeout_ms passes (-1: no timeout).
  /// One poll(2) plus at most one read per fd that fired. EINTR returns an
  /// empty Wakeup. Once a stop was seen, later calls report stop at once.
  [[nodiscard]] Wakeup wait(int timeout_ms = -1);

  /// Blocks until the next tick period elapses (the timer only: neither the
  /// CAN socket nor the signals are watched, so it also blocks after a stop,
  /// unlike wait()). false if there is no timer or poll/read fails; EINTR is
  /// retried. For the bounded drain after a stop (drain_periodic). O(1).
  [[nodiscard]] bool wait_tick();

  /// Ticks lost to overruns so far (sum of ticks - 1 over all wakeups).
  [[nodiscard]] std::uint64_t missed_ticks() const { return missed_ticks_; }

 private:
  int can_fd_ = -1;
  int timer_fd_ = -1;
  int signal_fd_ = -1;
  bool stopped_ = false;
  int stop_signal_ = 0;
  bool mask_saved_ = false;
  sigset_t old_mask_{};
  std::uint64_t missed_ticks_ = 0;
};

}  // namespace auvplan::port_linux
