// Fault injection into the port's system calls: this program interposes
// open, read, write, fsync, rename, getrandom, poll, timerfd_settime and
// pthread_sigmask (its own definitions win over libc's for every call made
// through the dynamic symbol table, which includes the port library linked
// into it). Unscripted calls go to the next definition (libc, or a
// sanitizer's interceptor); a test scripts the next calls of one function
// (fail with an errno, or return a given value) just around the port call
// under test. Covered: boot_epoch's read/write/fsync/rename/getrandom
// failures (message, counter file untouched, no temporary left) and
// EventLoop's init and wait/wait_tick failure paths.
#include <dlfcn.h>
#include <fcntl.h>
#include <poll.h>
#include <pthread.h>
#include <signal.h>
#include <sys/random.h>
#include <sys/signalfd.h>
#include <sys/timerfd.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <array>
#include <cerrno>
#include <cstdarg>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <fstream>
#include <sstream>
#include <string>

#include "auvplan/port_linux/boot_epoch.h"
#include "auvplan/port_linux/event_loop.h"

namespace syscall_fault_test {

enum Sys {
  kOpen,
  kRead,
  kWrite,
  kFsync,
  kRename,
  kGetrandom,
  kPoll,
  kTimerSet,
  kSigmask,
  kSysCount
};

// One scripted call: pass to the real function, fail with `err` (-1 and
// errno; pthread_sigmask returns it), or return `ret` (read: after writing
// `value` into the buffer; poll: with `revents` in every entry).
struct Action {
  bool pass = false;
  int err = 0;
  long ret = 0;
  std::uint64_t value = 0;
  short revents = 0;
};

Action pass() {
  Action a;
  a.pass = true;
  return a;
}
Action fail(int err) {
  Action a;
  a.err = err;
  return a;
}
Action give(long ret, std::uint64_t value = 0, short revents = 0) {
  Action a;
  a.ret = ret;
  a.value = value;
  a.revents = revents;
  return a;
}

struct Script {
  std::array<std::deque<Action>, kSysCount> next;
  std::array<int, kSysCount> calls{};
  bool armed = false;  // count and script calls only while the port call runs
};
Script g_script;

// The next scripted action of `s` (counted), or nullptr: call the real one.
const Action* take(Sys s) {
  static Action current;
  if (!g_script.armed) return nullptr;
  ++g_script.calls[s];
  if (g_script.next[s].empty()) return nullptr;
  current = g_script.next[s].front();
  g_script.next[s].pop_front();
  return current.pass ? nullptr : &current;
}

template <class F>
F real(const char* name) {
  void* p = dlsym(RTLD_NEXT, name);
  if (p == nullptr) {
    std::fprintf(stderr, "syscall_fault_test: no next definition of %s\n", name);
    std::abort();
  }
  return reinterpret_cast<F>(p);
}

// Scripts `actions` for `s`, clearing every earlier script and count.
void script(Sys s, std::initializer_list<Action> actions) { g_script.next[s] = actions; }
void reset() {
  for (auto& q : g_script.next) q.clear();
  g_script.calls.fill(0);
  g_script.armed = false;
}
int calls(Sys s) { return g_script.calls[s]; }

// Arms the script for the duration of f() only.
template <class F>
auto armed(F f) {
  g_script.armed = true;
  auto r = f();
  g_script.armed = false;
  return r;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

bool exists(const std::string& path) { return access(path.c_str(), F_OK) == 0; }

}  // namespace syscall_fault_test

namespace sft = syscall_fault_test;

extern "C" int open(const char* file, int oflag, ...) {
  mode_t mode = 0;
  if ((oflag & O_CREAT) != 0) {
    va_list ap;
    va_start(ap, oflag);
    mode = static_cast<mode_t>(va_arg(ap, int));
    va_end(ap);
  }
  if (const sft::Action* a = sft::take(sft::kOpen)) {
    if (a->err != 0) {
      errno = a->err;
      return -1;
    }
    return static_cast<int>(a->ret);
  }
  static const auto next = sft::real<int (*)(const char*, int, ...)>("open");
  return next(file, oflag, mode);
}

extern "C" ssize_t read(int fd, void* buf, size_t nbytes) {
  if (const sft::Action* a = sft::take(sft::kRead)) {
    if (a->err != 0) {
      errno = a->err;
      return -1;
    }
    std::memcpy(buf, &a->value, nbytes < sizeof a->value ? nbytes : sizeof a->value);
    return a->ret;
  }
  static const auto next = sft::real<ssize_t (*)(int, void*, size_t)>("read");
  return next(fd, buf, nbytes);
}

extern "C" ssize_t write(int fd, const void* buf, size_t n) {
  if (const sft::Action* a = sft::take(sft::kWrite)) {
    if (a->err != 0) {
      errno = a->err;
      return -1;
    }
    return a->ret;
  }
  static const auto next = sft::real<ssize_t (*)(int, const void*, size_t)>("write");
  return next(fd, buf, n);
}

extern "C" int fsync(int fd) {
  if (const sft::Action* a = sft::take(sft::kFsync)) {
    errno = a->err;
    return a->err != 0 ? -1 : static_cast<int>(a->ret);
  }
  static const auto next = sft::real<int (*)(int)>("fsync");
  return next(fd);
}

// NOLINTNEXTLINE(readability-inconsistent-declaration-parameter-name): glibc names them old, new
extern "C" int rename(const char* from, const char* to) {
  if (const sft::Action* a = sft::take(sft::kRename)) {
    errno = a->err;
    return a->err != 0 ? -1 : static_cast<int>(a->ret);
  }
  static const auto next = sft::real<int (*)(const char*, const char*)>("rename");
  return next(from, to);
}

extern "C" ssize_t getrandom(void* buffer, size_t length, unsigned flags) {
  if (const sft::Action* a = sft::take(sft::kGetrandom)) {
    if (a->err != 0) {
      errno = a->err;
      return -1;
    }
    std::memcpy(buffer, &a->value, length < sizeof a->value ? length : sizeof a->value);
    return a->ret;
  }
  static const auto next = sft::real<ssize_t (*)(void*, size_t, unsigned)>("getrandom");
  return next(buffer, length, flags);
}

extern "C" int poll(pollfd* fds, nfds_t nfds, int timeout) {
  if (const sft::Action* a = sft::take(sft::kPoll)) {
    if (a->err != 0) {
      errno = a->err;
      return -1;
    }
    for (nfds_t i = 0; i < nfds; ++i) fds[i].revents = a->revents;
    return static_cast<int>(a->ret);
  }
  static const auto next = sft::real<int (*)(pollfd*, nfds_t, int)>("poll");
  return next(fds, nfds, timeout);
}

extern "C" int timerfd_settime(int fd, int flags, const itimerspec* utmr, itimerspec* otmr) {
  if (const sft::Action* a = sft::take(sft::kTimerSet)) {
    errno = a->err;
    return a->err != 0 ? -1 : static_cast<int>(a->ret);
  }
  static const auto next =
      sft::real<int (*)(int, int, const itimerspec*, itimerspec*)>("timerfd_settime");
  return next(fd, flags, utmr, otmr);
}

extern "C" int pthread_sigmask(int how, const sigset_t* newmask, sigset_t* oldmask) noexcept {
  if (const sft::Action* a = sft::take(sft::kSigmask)) return a->err;
  static const auto next = sft::real<int (*)(int, const sigset_t*, sigset_t*)>("pthread_sigmask");
  return next(how, newmask, oldmask);
}

namespace auvplan::port_linux {
namespace {

using sft::armed;
using sft::calls;
using sft::fail;
using sft::give;
using sft::pass;
using sft::script;

class SyscallFault : public ::testing::Test {
 protected:
  void SetUp() override {
    sft::reset();
    char tmpl[] = "/tmp/auvplan-syscall-fault-XXXXXX";
    const char* d = mkdtemp(tmpl);
    ASSERT_NE(d, nullptr);
    dir_ = d;
    path_ = dir_ + "/boot_count";
  }
  void TearDown() override {
    sft::reset();
    std::remove(path_.c_str());
    std::remove((path_ + ".tmp").c_str());
    rmdir(dir_.c_str());
  }
  void write_counter(const char* text) const { std::ofstream(path_) << text; }
  // boot_epoch under the script; the epoch is left 0xEE unless it succeeds.
  Status run(std::uint8_t& epoch) const {
    epoch = 0xEE;
    return armed([&] { return boot_epoch(path_.c_str(), epoch); });
  }
  static bool has(const Status& st, const std::string& s) {
    return std::string(st.message()).find(s) != std::string::npos;
  }

  std::string dir_;
  std::string path_;
};

TEST_F(SyscallFault, BootCounterReadIsRetriedOnEintr) {
  write_counter("41\n");
  script(sft::kRead, {fail(EINTR), fail(EINTR)});
  std::uint8_t e = 0;
  const Status st = run(e);
  ASSERT_TRUE(st.ok()) << st.message();
  EXPECT_EQ(e, 42U % 16U);
  EXPECT_EQ(sft::slurp(path_), "42\n");
  EXPECT_GE(calls(sft::kRead), 4);  // two EINTR, the data, the end of file
}

TEST_F(SyscallFault, BootCounterWriteFsyncOrRenameFailureKeepsTheOldCounter) {
  struct Case {
    sft::Sys sys = sft::kOpen;
    sft::Action action;
    const char* step = "";   // in the message
    int err = 0;             // errno in the message
    bool names_tmp = false;  // the message names PATH.tmp (else PATH)
  };
  const Case cases[] = {
      {sft::kWrite, fail(ENOSPC), "write", ENOSPC, true},
      {sft::kWrite, give(1), "write", EIO, true},  // short write: EIO, not a stale errno
      {sft::kFsync, fail(EIO), "fsync", EIO, true},
      {sft::kRename, fail(EXDEV), "rename", EXDEV, false},
      {sft::kOpen, pass(), "create", EACCES, true},  // read's open passes, create fails
  };
  for (const Case& c : cases) {
    sft::reset();
    write_counter("7\n");
    script(c.sys, {c.action});
    if (c.sys == sft::kOpen) script(sft::kOpen, {pass(), fail(EACCES)});
    std::uint8_t e = 0;
    const Status st = run(e);
    SCOPED_TRACE(c.step);
    ASSERT_FALSE(st.ok());
    EXPECT_TRUE(has(st, std::string("boot counter: ") + c.step + ": ")) << st.message();
    EXPECT_TRUE(has(st, "(errno " + std::to_string(c.err) + ")")) << st.message();
    EXPECT_TRUE(has(st, c.names_tmp ? path_ + ".tmp" : path_)) << st.message();
    EXPECT_EQ(e, 0xEEU) << "epoch written on failure";
    EXPECT_EQ(sft::slurp(path_), "7\n") << "counter changed on failure";
    EXPECT_FALSE(sft::exists(path_ + ".tmp")) << "temporary left behind";
  }
  // and the next run, without faults, continues from the kept counter
  sft::reset();
  std::uint8_t e = 0;
  ASSERT_TRUE(run(e).ok());
  EXPECT_EQ(e, 8U);
  EXPECT_EQ(sft::slurp(path_), "8\n");
}

TEST_F(SyscallFault, BootCounterOpenErrorOtherThanMissingIsReported) {
  write_counter("3\n");
  script(sft::kOpen, {fail(EACCES)});
  std::uint8_t e = 0;
  const Status st = run(e);
  ASSERT_FALSE(st.ok());
  EXPECT_TRUE(has(st, "boot counter: open: ")) << st.message();
  EXPECT_TRUE(has(st, "(errno " + std::to_string(EACCES) + "): " + path_)) << st.message();
  EXPECT_EQ(e, 0xEEU);
  EXPECT_EQ(sft::slurp(path_), "3\n");
  EXPECT_EQ(calls(sft::kWrite), 0) << "wrote after a failed read";
}

TEST_F(SyscallFault, RandomEpochRetriesEintrAndReportsFailure) {
  std::uint8_t e = 0xEE;
  script(sft::kGetrandom, {fail(EINTR), give(1, 0xA7)});
  Status st = armed([&] { return boot_epoch(nullptr, e); });
  ASSERT_TRUE(st.ok()) << st.message();
  EXPECT_EQ(e, 0x07U);  // the low four bits of the random byte
  EXPECT_EQ(calls(sft::kGetrandom), 2);

  for (const sft::Action& a : {fail(ENOSYS), give(0)}) {
    sft::reset();
    e = 0xEE;
    script(sft::kGetrandom, {a});
    st = armed([&] { return boot_epoch(nullptr, e); });
    ASSERT_FALSE(st.ok());
    EXPECT_TRUE(has(st, "boot epoch: getrandom: ")) << st.message();
    EXPECT_EQ(e, 0xEEU);
  }
}

// ---- EventLoop

int lowest_free_fd() {
  const int fd = dup(0);
  EXPECT_GE(fd, 0);
  ::close(fd);
  return fd;
}

bool blocked(int sig) {
  sigset_t m;
  sigemptyset(&m);
  sigprocmask(SIG_SETMASK, nullptr, &m);
  return sigismember(&m, sig) == 1;
}

TEST_F(SyscallFault, EventLoopInitFailuresNameTheCallLeakNothingAndRestoreTheMask) {
  const bool term_before = blocked(SIGTERM);
  const int free_fd = lowest_free_fd();
  EventLoop loop;
  script(sft::kSigmask, {fail(EINVAL)});
  Status st = armed([&] { return loop.init(-1, 1000); });
  ASSERT_FALSE(st.ok());
  EXPECT_TRUE(has(st, "event loop: pthread_sigmask(SIGINT|SIGTERM): ")) << st.message();
  EXPECT_TRUE(has(st, "(errno " + std::to_string(EINVAL) + ")")) << st.message();
  EXPECT_EQ(blocked(SIGTERM), term_before);
  EXPECT_FALSE(loop.wait_tick()) << "no timer after a failed init";

  sft::reset();
  script(sft::kTimerSet, {fail(ENOMEM)});
  st = armed([&] { return loop.init(-1, 1000); });
  ASSERT_FALSE(st.ok());
  EXPECT_TRUE(has(st, "event loop: timerfd_settime: ")) << st.message();
  EXPECT_EQ(lowest_free_fd(), free_fd) << "a descriptor leaked";
  EXPECT_EQ(blocked(SIGTERM), term_before) << "mask not restored";
  EXPECT_FALSE(loop.wait_tick());

  sft::reset();
  ASSERT_TRUE(loop.init(-1, 1000).ok());  // and it recovers
  EXPECT_TRUE(blocked(SIGTERM));
  EXPECT_TRUE(loop.wait_tick());
  loop.close();
  EXPECT_EQ(blocked(SIGTERM), term_before);
}

TEST_F(SyscallFault, WaitTickRetriesEintrAndEagainAndFailsOnErrors) {
  EventLoop loop;
  ASSERT_TRUE(loop.init(-1, 1000).ok());  // 1 ms
  // EINTR from poll, then EINTR and EAGAIN from read: retried, then a
  // real tick
  script(sft::kPoll, {fail(EINTR), pass(), pass(), pass()});
  script(sft::kRead, {fail(EINTR), fail(EAGAIN)});
  EXPECT_TRUE(armed([&] { return loop.wait_tick(); }));
  EXPECT_EQ(calls(sft::kPoll), 4);
  EXPECT_EQ(calls(sft::kRead), 3);

  // three expirations at once: two missed ticks
  sft::reset();
  const std::uint64_t missed = loop.missed_ticks();
  script(sft::kPoll, {give(1, 0, POLLIN)});
  script(sft::kRead, {give(8, 3)});
  EXPECT_TRUE(armed([&] { return loop.wait_tick(); }));
  EXPECT_EQ(loop.missed_ticks(), missed + 2U);

  struct Case {
    const char* what = "";
    sft::Action poll;
    bool scripted_read = false;
    sft::Action read;
  };
  const Case cases[] = {
      {"poll fails", fail(EBADF), false, {}},
      {"poll times out", give(0), false, {}},
      {"POLLERR without POLLIN", give(1, 0, POLLERR), false, {}},
      {"read fails", give(1, 0, POLLIN), true, fail(EIO)},
      {"short read", give(1, 0, POLLIN), true, give(4, 1)},
      {"zero expirations", give(1, 0, POLLIN), true, give(8, 0)},
  };
  for (const Case& c : cases) {
    sft::reset();
    script(sft::kPoll, {c.poll});
    if (c.scripted_read) script(sft::kRead, {c.read});
    EXPECT_FALSE(armed([&] { return loop.wait_tick(); })) << c.what;
    EXPECT_EQ(calls(sft::kPoll), 1) << c.what << ": retried";
    EXPECT_EQ(loop.missed_ticks(), missed + 2U) << c.what;
  }
}

TEST_F(SyscallFault, WaitIgnoresFailedTimerAndSignalReads) {
  int p[2] = {-1, -1};
  ASSERT_EQ(pipe(p), 0);
  EventLoop loop;
  ASSERT_TRUE(loop.init(p[0], 1000000).ok());  // CAN fd, timer and signals polled
  // all three ready; the timer read fails, the signalfd read is short
  script(sft::kPoll, {give(3, 0, POLLIN)});
  script(sft::kRead, {fail(EIO), give(4, 0)});
  Wakeup w = armed([&] { return loop.wait(0); });
  EXPECT_TRUE(w.can_readable);
  EXPECT_FALSE(w.tick);
  EXPECT_FALSE(w.stop);
  EXPECT_FALSE(w.error);
  EXPECT_EQ(calls(sft::kRead), 2);  // one per fd that fired, none for the CAN fd

  // a timer read of zero expirations is no tick either
  sft::reset();
  script(sft::kPoll, {give(3, 0, POLLIN)});
  script(sft::kRead, {give(8, 0), give(4, 0)});
  w = armed([&] { return loop.wait(0); });
  EXPECT_FALSE(w.tick);
  EXPECT_FALSE(w.stop);
  EXPECT_EQ(loop.missed_ticks(), 0U);
  ::close(p[0]);
  ::close(p[1]);
}

}  // namespace
}  // namespace auvplan::port_linux
