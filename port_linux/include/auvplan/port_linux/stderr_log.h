#pragma once

#include "auvplan/hal/log.h"

namespace auvplan::port_linux {

/// hal::LogSink writing "LEVEL message\n" to stderr with one write(2) per
/// message (lines from several threads do not interleave below PIPE_BUF).
/// Messages below min_level are dropped. No allocation; long messages are
/// truncated to kMaxLine bytes.
// final, and the hal interface has a protected destructor: no deletion
// through a base pointer (clang-tidy 14 does not look at final).
// NOLINTNEXTLINE(cppcoreguidelines-virtual-class-destructor)
class StderrLog final : public hal::LogSink {
 public:
  static constexpr int kMaxLine = 512;

  explicit StderrLog(hal::LogLevel min_level = hal::LogLevel::kInfo) : min_level_(min_level) {}
  void set_min_level(hal::LogLevel level) { min_level_ = level; }
  void write(hal::LogLevel level, const char* message) override;

 private:
  hal::LogLevel min_level_;
};

}  // namespace auvplan::port_linux
