#include "auvplan/port_linux/stderr_log.h"

#include <gtest/gtest.h>

#include <string>

namespace auvplan::port_linux {
namespace {

TEST(StderrLog, WritesLevelAndMessageAndFiltersByLevel) {
  StderrLog log(hal::LogLevel::kInfo);
  hal::LogSink& sink = log;
  testing::internal::CaptureStderr();
  sink.write(hal::LogLevel::kDebug, "hidden");
  sink.write(hal::LogLevel::kWarn, "queue at 90%");
  sink.write(hal::LogLevel::kError, nullptr);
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
  EXPECT_EQ(testing::internal::GetCapturedStderr(),
            "DEBUG a\nINFO  b\nWARN  c\nERROR d\n????? e\n");
}

TEST(StderrLog, TruncatesLongMessagesKeepingTheNewline) {
  StderrLog log(hal::LogLevel::kDebug);
  const std::string longer(2000, 'z');
  testing::internal::CaptureStderr();
  log.write(hal::LogLevel::kDebug, longer.c_str());
  const std::string out = testing::internal::GetCapturedStderr();
  ASSERT_EQ(out.size(), static_cast<std::size_t>(StderrLog::kMaxLine - 1));
  EXPECT_EQ(out.back(), '\n');
  EXPECT_EQ(out.rfind("DEBUG ", 0), 0U);
}

}  // namespace
}  // namespace auvplan::port_linux
