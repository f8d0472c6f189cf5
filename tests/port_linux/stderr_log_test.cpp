#include "auvplan/port_linux/stderr_log.h"

#include <fcntl.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <cerrno>
#include <string>

namespace auvplan::port_linux {
// Named after the file: event_loop_test.cpp has its own Pipe, and a unity
// build puts both files in one translation unit.
namespace stderr_log_test {

// A pipe whose read end never blocks; closes both ends.
struct LogPipe {
  int r = -1;
  int w = -1;
  LogPipe() {
    int fds[2] = {-1, -1};
    if (::pipe2(fds, O_CLOEXEC) == 0) {
      r = fds[0];
      w = fds[1];
      (void)::fcntl(r, F_SETFL, O_NONBLOCK);
    }
  }
  ~LogPipe() {
    if (r >= 0) ::close(r);
    if (w >= 0) ::close(w);
  }
  LogPipe(const LogPipe&) = delete;
  LogPipe& operator=(const LogPipe&) = delete;
  std::string read_all() const {
    std::string out;
    char buf[4096];
    for (;;) {
      const ssize_t n = ::read(r, buf, sizeof buf);
      if (n <= 0) break;
      out.append(buf, static_cast<std::size_t>(n));
    }
    return out;
  }
};

TEST(StderrLog, WritesLevelAndMessageAndFiltersByLevel) {
  StderrLog log(hal::LogLevel::kInfo);
  hal::LogSink& sink = log;
  testing::internal::CaptureStderr();
  sink.write(hal::LogLevel::kDebug, "hidden");
  sink.write(hal::LogLevel::kWarn, "queue at 90%");
  sink.write(hal::LogLevel::kError, nullptr);
  EXPECT_EQ(log.drain(), 2);
  const std::string out = testing::internal::GetCapturedStderr();
  EXPECT_EQ(out, "WARN  queue at 90%\nERROR (null)\n");
}

TEST(StderrLog, NamesEveryLevel) {
  StderrLog log(hal::LogLevel::kDebug);
  testing::internal::CaptureStderr();
  log.write(hal::LogLevel::kDebug, "a");
  log.write(hal::LogLevel::kInfo, "b");
  log.write(hal::LogLevel::kWarn, "c");
  log.write(hal::LogLevel::kError, "d");
  log.write(static_cast<hal::LogLevel>(9), "e");  // not a level: marked, still written
  EXPECT_EQ(log.drain(), 5);
  EXPECT_EQ(testing::internal::GetCapturedStderr(),
            "DEBUG a\nINFO  b\nWARN  c\nERROR d\n????? e\n");
}

TEST(StderrLog, TruncatesLongMessagesKeepingTheNewline) {
  StderrLog log(hal::LogLevel::kDebug);
  const std::string longer(2000, 'z');
  testing::internal::CaptureStderr();
  log.write(hal::LogLevel::kDebug, longer.c_str());
  EXPECT_EQ(log.drain(), 1);
  const std::string out = testing::internal::GetCapturedStderr();
  ASSERT_EQ(out.size(), static_cast<std::size_t>(StderrLog::kMaxLine - 1));
  EXPECT_EQ(out.back(), '\n');
  EXPECT_EQ(out.rfind("DEBUG ", 0), 0U);
}

// write() (the node's tick) never touches the fd; drain() (the port) does.
TEST(StderrLog, WriteOnlyQueuesAndDrainWritesInOrder) {
  LogPipe p;
  ASSERT_GE(p.w, 0);
  StderrLog log(hal::LogLevel::kDebug, p.w);
  log.write(hal::LogLevel::kInfo, "one");
  log.write(hal::LogLevel::kWarn, "two");
  log.write(hal::LogLevel::kError, "three");
  EXPECT_EQ(log.pending(), 3);
  EXPECT_EQ(p.read_all(), "");
  EXPECT_EQ(log.drain(2), 2);  // bounded by its argument
  EXPECT_EQ(log.pending(), 1);
  EXPECT_EQ(log.drain(), 1);
  EXPECT_EQ(log.drain(), 0);
  EXPECT_EQ(p.read_all(), "INFO  one\nWARN  two\nERROR three\n");
  EXPECT_EQ(log.dropped(), 0U);
}

// A full ring drops new lines, counts them, and reports the gap where it
// is: after the lines queued before it, before the lines queued after it.
TEST(StderrLog, OverflowIsCountedAndReportedInPlace) {
  LogPipe p;
  ASSERT_GE(p.w, 0);
  StderrLog log(hal::LogLevel::kInfo, p.w);  // the pipe holds the whole ring
  std::string expected;
  for (int i = 0; i < StderrLog::kSlots + 10; ++i) {
    const std::string m = "line " + std::to_string(i);
    log.write(hal::LogLevel::kInfo, m.c_str());
    if (i < StderrLog::kSlots) expected += "INFO  " + m + "\n";
  }
  EXPECT_EQ(log.pending(), StderrLog::kSlots);
  EXPECT_EQ(log.dropped(), 10U);
  // one slot frees up: not enough for the report and a line, so still dropped
  EXPECT_EQ(log.drain(1), 1);
  log.write(hal::LogLevel::kInfo, "lost too");
  EXPECT_EQ(log.dropped(), 11U);
  log.write(hal::LogLevel::kDebug, "filtered lines are not drops");
  EXPECT_EQ(log.drain(2), 2);
  log.write(hal::LogLevel::kInfo, "after");
  EXPECT_EQ(log.dropped(), 11U);
  while (log.drain() > 0) {
  }
  expected += "WARN  11 log lines dropped\nINFO  after\n";
  EXPECT_EQ(p.read_all(), expected);

  // a gap at the very end is reported by drain() alone
  for (int i = 0; i < StderrLog::kSlots + 3; ++i) log.write(hal::LogLevel::kInfo, "x");
  while (log.drain() > 0) {
  }
  const std::string tail = p.read_all();
  EXPECT_EQ(tail.size(), StderrLog::kSlots * std::string("INFO  x\n").size() +
                             std::string("WARN  3 log lines dropped\n").size());
  EXPECT_NE(tail.find("WARN  3 log lines dropped\n"), std::string::npos);
  EXPECT_EQ(tail.rfind("WARN  3 log lines dropped\n"),
            tail.size() - std::string("WARN  3 log lines dropped\n").size());
  EXPECT_EQ(log.dropped(), 14U);
}

// drain() on a full pipe returns at once and keeps the lines for later
// (a blocking write end: the old StderrLog would have blocked here).
TEST(StderrLog, DrainDoesNotBlockOnAFullPipe) {
  LogPipe p;
  ASSERT_GE(p.w, 0);
  // fill the pipe through a non-blocking phase, then make the end blocking
  ASSERT_EQ(::fcntl(p.w, F_SETFL, O_NONBLOCK), 0);
  const std::string chunk(4096, 'f');
  std::size_t filled = 0;
  for (;;) {
    const ssize_t n = ::write(p.w, chunk.data(), chunk.size());
    if (n <= 0) break;
    filled += static_cast<std::size_t>(n);
  }
  ASSERT_EQ(errno, EAGAIN);
  ASSERT_EQ(::fcntl(p.w, F_SETFL, 0), 0);
  StderrLog log(hal::LogLevel::kDebug, p.w);
  log.write(hal::LogLevel::kWarn, "waits");
  ::alarm(10);  // a blocking drain() would hang the test: fail it instead
  EXPECT_EQ(log.drain(), 0);
  ::alarm(0);
  EXPECT_EQ(log.pending(), 1);
  EXPECT_EQ(p.read_all().size(), filled);
  EXPECT_EQ(log.drain(), 1);
  EXPECT_EQ(p.read_all(), "WARN  waits\n");
}

// An fd that cannot be written to loses its lines (counted), never loops.
TEST(StderrLog, BadFdDiscardsLinesAndCountsThem) {
  int fds[2] = {-1, -1};
  ASSERT_EQ(::pipe(fds), 0);
  ::close(fds[0]);
  ::close(fds[1]);  // fds[1] is now a closed descriptor (POLLNVAL)
  StderrLog log(hal::LogLevel::kDebug, fds[1]);
  log.write(hal::LogLevel::kInfo, "a");
  log.write(hal::LogLevel::kInfo, "b");
  EXPECT_EQ(log.drain(), 0);
  EXPECT_EQ(log.pending(), 0);
  EXPECT_EQ(log.write_errors(), 2U);
}

}  // namespace stderr_log_test
}  // namespace auvplan::port_linux
