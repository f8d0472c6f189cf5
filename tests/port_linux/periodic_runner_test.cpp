#include "auvplan/port_linux/periodic_runner.h"

#include <signal.h>
#include <gtest/gtest.h>

#include <cstddef>
#include <vector>

#include "auvplan/port_linux/monotonic_clock.h"

namespace auvplan::port_linux {
namespace {

// Replays a script of wakeups; past its end it reports stop (so that a
// broken runner cannot loop forever).
struct ScriptedLoop {
  std::vector<Wakeup> script;
  std::size_t next = 0;
  Wakeup wait() {
    if (next < script.size()) return script[next++];
    ++next;
    Wakeup w;
    w.stop = true;
    w.stop_signal = -1;
    return w;
  }
};

Wakeup can_data() {
  Wakeup w;
  w.can_readable = true;
  return w;
}
Wakeup tick(std::uint64_t periods = 1) {
  Wakeup w;
  w.tick = true;
  w.ticks = periods;
  return w;
}

// The daemon under a CAN flood: the socket is readable on almost every
// wakeup. The node must tick once per timer period, not once per wakeup.
TEST(PeriodicRunner, TicksOnTheTimerOnlyNotOnCanData) {
  ScriptedLoop loop;
  for (int period = 0; period < 10; ++period) {
    for (int i = 0; i < 100; ++i) loop.script.push_back(can_data());
    Wakeup t = tick();
    t.can_readable = true;  // both at once: still one tick
    loop.script.push_back(t);
  }
  Wakeup stop;
  stop.stop = true;
  stop.stop_signal = SIGTERM;
  loop.script.push_back(stop);

  unsigned ticks = 0;
  const RunSummary r = run_periodic(loop, [&ticks] { ++ticks; });
  EXPECT_EQ(ticks, 10U);
  EXPECT_EQ(r.ticks_run, 10U);
  EXPECT_EQ(r.wakeups, 10U * 101U + 1U);
  EXPECT_EQ(r.stop_signal, SIGTERM);
  EXPECT_EQ(loop.next, loop.script.size());  // stopped at the stop wakeup
}

TEST(PeriodicRunner, OverrunIsOneTickAndErrorsAreCounted) {
  ScriptedLoop loop;
  loop.script.push_back(tick(5));  // five periods elapsed: no catching up
  Wakeup e;
  e.error = true;
  loop.script.push_back(e);
  loop.script.push_back(Wakeup{});  // timeout / EINTR: nothing
  Wakeup last = tick();
  last.stop = true;  // the tick in the stopping wakeup still runs
  last.stop_signal = SIGINT;
  loop.script.push_back(last);

  unsigned ticks = 0;
  const RunSummary r = run_periodic(loop, [&ticks] { ++ticks; });
  EXPECT_EQ(ticks, 2U);
  EXPECT_EQ(r.poll_errors, 1U);
  EXPECT_EQ(r.wakeups, 4U);
  EXPECT_EQ(r.stop_signal, SIGINT);
}

// With the real EventLoop: ticks follow the timer, and a stop signal ends
// the run.
TEST(PeriodicRunner, RunsOnTheRealEventLoop) {
  EventLoop loop;
  ASSERT_TRUE(loop.init(-1, 2000).ok());  // 2 ms
  const MonotonicClock clock;
  const std::uint64_t start = clock.now_ns();
  unsigned ticks = 0;
  const RunSummary r = run_periodic(loop, [&ticks] {
    if (++ticks == 10) {
      ASSERT_EQ(raise(SIGTERM), 0);  // blocked: goes to the signalfd
    }
  });
  const std::uint64_t elapsed = clock.now_ns() - start;
  EXPECT_EQ(r.stop_signal, SIGTERM);
  EXPECT_EQ(r.ticks_run, 10U);
  EXPECT_GE(elapsed, 9U * 2000000U);  // the tenth tick comes 10 periods after init
}

// The drain after a stop: one task call per tick while busy, bounded.
struct TickCountingLoop {
  unsigned waits = 0;
  unsigned fail_after = 1000;
  bool wait_tick() { return ++waits <= fail_after; }
};

TEST(PeriodicRunner, DrainTicksWhileBusyAndNoLonger) {
  TickCountingLoop loop;
  unsigned ticks = 0;
  // busy for 3 task calls
  EXPECT_EQ(drain_periodic(
                loop, [&ticks] { ++ticks; }, [&ticks] { return ticks < 3; }, 100),
            3U);
  EXPECT_EQ(ticks, 3U);
  EXPECT_EQ(loop.waits, 3U);  // no wait once idle
  // never idle: max_ticks bounds it
  ticks = 0;
  loop.waits = 0;
  EXPECT_EQ(drain_periodic(
                loop, [&ticks] { ++ticks; }, [] { return true; }, 7),
            7U);
  EXPECT_EQ(ticks, 7U);
  // idle at once: no wait, no task
  ticks = 0;
  loop.waits = 0;
  EXPECT_EQ(drain_periodic(
                loop, [&ticks] { ++ticks; }, [] { return false; }, 7),
            0U);
  EXPECT_EQ(loop.waits, 0U);
  // the timer fails: stops
  loop.waits = 0;
  loop.fail_after = 2;
  EXPECT_EQ(drain_periodic(
                loop, [&ticks] { ++ticks; }, [] { return true; }, 7),
            2U);
}

// No timer (never initialised, or tick period 0): wait_tick() fails at once
// and the drain ends without a task call.
TEST(PeriodicRunner, DrainWithoutTimerEndsAtOnce) {
  EventLoop none;
  EXPECT_FALSE(none.wait_tick());
  EventLoop no_tick;
  ASSERT_TRUE(no_tick.init(-1, 0).ok());
  unsigned ticks = 0;
  EXPECT_EQ(drain_periodic(
                no_tick, [&ticks] { ++ticks; }, [] { return true; }, 5),
            0U);
  EXPECT_EQ(ticks, 0U);
}

// With the real EventLoop after a stop: wait() no longer blocks, wait_tick()
// still waits one timer period per call.
TEST(PeriodicRunner, DrainOnTheRealEventLoopWaitsForTheTimer) {
  EventLoop loop;
  ASSERT_TRUE(loop.init(-1, 2000).ok());  // 2 ms
  ASSERT_EQ(raise(SIGTERM), 0);
  const RunSummary r = run_periodic(loop, [] {});
  EXPECT_EQ(r.stop_signal, SIGTERM);
  const MonotonicClock clock;
  const std::uint64_t start = clock.now_ns();
  unsigned ticks = 0;
  EXPECT_EQ(drain_periodic(
                loop, [&ticks] { ++ticks; }, [] { return true; }, 5),
            5U);
  EXPECT_EQ(ticks, 5U);
  EXPECT_GE(clock.now_ns() - start, 4U * 2000000U);
}

}  // namespace
}  // namespace auvplan::port_linux
