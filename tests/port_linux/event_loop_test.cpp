#include "auvplan/port_linux/event_loop.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/time.h>
#include <unistd.h>
#include <gtest/gtest.h>

#include <cerrno>
#include <cstring>
#include <string>

#include "auvplan/port_linux/monotonic_clock.h"

namespace auvplan::port_linux {
namespace {

// A pipe stands in for the CAN socket: poll treats both fds alike.
struct Pipe {
  int fds[2] = {-1, -1};
  Pipe() { EXPECT_EQ(pipe(fds), 0); }
  ~Pipe() {
    ::close(fds[0]);
    ::close(fds[1]);
  }
};

TEST(EventLoop, TimesOutWithNothingSet) {
  EventLoop loop;
  ASSERT_TRUE(loop.init(-1, 0).ok());
  const Wakeup w = loop.wait(10);
  EXPECT_FALSE(w.can_readable || w.tick || w.stop || w.error);
}

TEST(EventLoop, TicksPeriodically) {
  EventLoop loop;
  ASSERT_TRUE(loop.init(-1, 5000).ok());  // 5 ms
  const MonotonicClock clock;
  const std::uint64_t start = clock.now_ns();
  std::uint64_t ticks = 0;
  for (int i = 0; i < 100 && ticks < 4; ++i) {
    const Wakeup w = loop.wait(1000);
    ASSERT_FALSE(w.error);
    if (w.tick) ticks += w.ticks;
  }
  EXPECT_GE(ticks, 4U);
  EXPECT_GE(clock.now_ns() - start, 4U * 5000000U - 1000000U);
}

TEST(EventLoop, ReportsReadableFd) {
  Pipe p;
  EventLoop loop;
  ASSERT_TRUE(loop.init(p.fds[0], 0).ok());
  EXPECT_FALSE(loop.wait(0).can_readable);
  ASSERT_EQ(write(p.fds[1], "x", 1), 1);
  const Wakeup w = loop.wait(1000);
  EXPECT_TRUE(w.can_readable);
  EXPECT_FALSE(w.stop);
}

TEST(EventLoop, StopsOnSigtermAndStaysStopped) {
  EventLoop loop;
  ASSERT_TRUE(loop.init(-1, 0).ok());
  ASSERT_EQ(raise(SIGTERM), 0);  // blocked by init(): queued for the signalfd
  const Wakeup w = loop.wait(1000);
  EXPECT_TRUE(w.stop);
  EXPECT_EQ(w.stop_signal, SIGTERM);
  const Wakeup again = loop.wait(-1);  // must not block
  EXPECT_TRUE(again.stop);
}

TEST(EventLoop, StopsOnSigint) {
  EventLoop loop;
  ASSERT_TRUE(loop.init(-1, 1000000).ok());
  ASSERT_EQ(raise(SIGINT), 0);
  const Wakeup w = loop.wait(1000);
  EXPECT_TRUE(w.stop);
  EXPECT_EQ(w.stop_signal, SIGINT);
}

TEST(EventLoop, CloseRestoresTheSignalMask) {
  sigset_t before;
  ASSERT_EQ(pthread_sigmask(SIG_SETMASK, nullptr, &before), 0);
  ASSERT_EQ(sigismember(&before, SIGTERM), 0);
  {
    EventLoop loop;
    ASSERT_TRUE(loop.init(-1, 0).ok());
    sigset_t during;
    ASSERT_EQ(pthread_sigmask(SIG_SETMASK, nullptr, &during), 0);
    EXPECT_EQ(sigismember(&during, SIGTERM), 1);
  }
  sigset_t after;
  ASSERT_EQ(pthread_sigmask(SIG_SETMASK, nullptr, &after), 0);
  EXPECT_EQ(sigismember(&after, SIGTERM), 0);
}

// Lowers RLIMIT_NOFILE's soft limit for one scope.
class FdLimit {
 public:
  explicit FdLimit(rlim_t soft) {
    EXPECT_EQ(getrlimit(RLIMIT_NOFILE, &saved_), 0);
    rlimit r = saved_;
    r.rlim_cur = soft;
    EXPECT_EQ(setrlimit(RLIMIT_NOFILE, &r), 0) << std::strerror(errno);
  }
  ~FdLimit() { setrlimit(RLIMIT_NOFILE, &saved_); }
  FdLimit(const FdLimit&) = delete;
  FdLimit& operator=(const FdLimit&) = delete;

 private:
  rlimit saved_{};
};

// The lowest free descriptor number: every one below it is in use.
rlim_t lowest_free_fd() {
  const int fd = dup(0);
  EXPECT_GE(fd, 0);
  ::close(fd);
  return static_cast<rlim_t>(fd);
}

bool sigint_blocked() {
  sigset_t m;
  sigemptyset(&m);
  pthread_sigmask(SIG_SETMASK, nullptr, &m);
  return sigismember(&m, SIGINT) == 1;
}

TEST(EventLoop, OutOfDescriptorsNamesTheCallAndRestoresTheMask) {
  const bool int_blocked_before = sigint_blocked();
  {
    EventLoop loop;
    const rlim_t free_fd = lowest_free_fd();
    {
      FdLimit limit(free_fd);  // no new descriptor at all
      const Status st = loop.init(-1, 1000);
      ASSERT_FALSE(st.ok());
      EXPECT_NE(std::string(st.message()).find("event loop: signalfd: "), std::string::npos)
          << st.message();
      EXPECT_NE(std::string(st.message()).find("(errno " + std::to_string(EMFILE) + ")"),
                std::string::npos)
          << st.message();
    }
    EXPECT_EQ(sigint_blocked(), int_blocked_before);
    {
      FdLimit limit(free_fd + 1);  // the signalfd, not the timerfd
      const Status st = loop.init(-1, 1000);
      ASSERT_FALSE(st.ok());
      EXPECT_NE(std::string(st.message()).find("event loop: timerfd_create(CLOCK_MONOTONIC): "),
                std::string::npos)
          << st.message();
    }
    EXPECT_EQ(lowest_free_fd(), free_fd) << "a descriptor leaked";
    EXPECT_EQ(sigint_blocked(), int_blocked_before);
    ASSERT_TRUE(loop.init(-1, 1000).ok());  // and it recovers
  }
}

TEST(EventLoop, HungUpOrInvalidCanFdIsAnError) {
  int fds[2] = {-1, -1};
  ASSERT_EQ(pipe(fds), 0);
  ::close(fds[1]);  // the writer is gone: POLLHUP
  EventLoop loop;
  ASSERT_TRUE(loop.init(fds[0], 0).ok());
  Wakeup w = loop.wait(1000);
  EXPECT_TRUE(w.error);
  // A closed descriptor (high, so the loop's own new ones cannot reuse it):
  // POLLNVAL.
  const int closed = fcntl(fds[0], F_DUPFD_CLOEXEC, 900);
  ASSERT_GE(closed, 900);
  ::close(closed);
  ::close(fds[0]);
  ASSERT_TRUE(loop.init(closed, 0).ok());
  w = loop.wait(1000);
  EXPECT_TRUE(w.error);
  EXPECT_FALSE(w.can_readable);
}

TEST(EventLoop, PollFailureIsAnErrorAndEintrIsNot) {
  Pipe p;
  EventLoop loop;
  ASSERT_TRUE(loop.init(p.fds[0], 1000000).ok());  // three descriptors to poll
  {
    FdLimit limit(2);  // poll(2): nfds over RLIMIT_NOFILE is EINVAL
    const Wakeup w = loop.wait(0);
    EXPECT_TRUE(w.error);
  }
  struct sigaction sa {};
  struct sigaction old {};
  sa.sa_handler = [](int) {};
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;  // no SA_RESTART: poll returns EINTR
  ASSERT_EQ(sigaction(SIGALRM, &sa, &old), 0);
  itimerval t{};
  t.it_value.tv_usec = 20000;
  ASSERT_EQ(setitimer(ITIMER_REAL, &t, nullptr), 0);
  const Wakeup w = loop.wait(5000);
  EXPECT_FALSE(w.error);
  EXPECT_FALSE(w.tick);
  EXPECT_FALSE(w.stop);
  sigaction(SIGALRM, &old, nullptr);
}

}  // namespace
}  // namespace auvplan::port_linux
