// The daemon's scheduling policy: one task tick per elapsed timer period and
// nothing else. Header only; Loop is EventLoop or a test double.
#pragma once

#include <cstdint>

#include "auvplan/port_linux/event_loop.h"

namespace auvplan::port_linux {

/// How run_periodic() ended.
struct RunSummary {
  int stop_signal = 0;            ///< the signal that stopped the loop
  std::uint64_t wakeups = 0;      ///< Loop::wait() calls
  std::uint64_t ticks_run = 0;    ///< task calls
  std::uint64_t poll_errors = 0;  ///< wakeups with Wakeup::error
};

/// Calls `task()` once for each wakeup that reports a tick (also when the
/// wakeup says several periods elapsed: an overrun is not caught up, so the
/// work per period stays bounded) until a wakeup reports stop; a tick in the
/// stopping wakeup still runs. A wakeup for CAN data alone does not tick:
/// the task drains the socket by its own per-tick budget, and the kernel
/// buffer holds what arrives in between. So the task runs at most once per
/// timer period, whatever the bus does. Loop: `Wakeup wait()`. No allocation.
template <class Loop, class Task>
RunSummary run_periodic(Loop& loop, Task&& task) {
  RunSummary r;
  for (;;) {
    const Wakeup w = loop.wait();
    ++r.wakeups;
    if (w.error) ++r.poll_errors;
    if (w.tick) {
      task();
      ++r.ticks_run;
    }
    if (w.stop) {
      r.stop_signal = w.stop_signal;
      return r;
    }
  }
}

/// After run_periodic() returned on a stop: calls `task()` once per tick
/// period (Loop: `bool wait_tick()`, blocking) while `busy()` is true, at
/// most max_ticks times, so that work in flight (a plan half published)
/// ends before the process does. Returns the ticks run; stops early when
/// wait_tick() fails. Worst case max_ticks periods. No allocation.
template <class Loop, class Task, class Busy>
std::uint64_t drain_periodic(Loop& loop, Task&& task, Busy&& busy, std::uint64_t max_ticks) {
  std::uint64_t n = 0;
  while (n < max_ticks && busy()) {
    if (!loop.wait_tick()) break;
    task();
    ++n;
  }
  return n;
}

}  // namespace auvplan::port_linux
