#pragma once

#include <unistd.h>

#include <cstdint>

#include "auvplan/hal/log.h"

namespace auvplan::port_linux {

/// hal::LogSink for stderr (or any fd) that never writes from write():
/// write() formats "LEVEL message\n" into a fixed ring of kSlots lines (no
/// heap, no system call), and the port calls drain() outside the node's
/// tick (auvplan-node: after each tick) to hand the lines to the fd, one
/// write(2) per line, only while poll(2) says the fd is writable. When the
/// ring is full, new lines are dropped and counted; the gap shows in the
/// output as "WARN  N log lines dropped" where the lines went missing.
/// Messages below min_level are not kept; longer ones are truncated to
/// kMaxLine bytes (newline kept). Not thread-safe: write() and drain() run
/// on one thread (the daemon's event loop).
// final, and the hal interface has a protected destructor: no deletion
// through a base pointer (clang-tidy 14 does not look at final).
// NOLINTNEXTLINE(cppcoreguidelines-virtual-class-destructor)
class StderrLog final : public hal::LogSink {
 public:
  static constexpr int kMaxLine = 512;
  static constexpr int kSlots = 64;  ///< lines the ring holds (32 KiB)

  explicit StderrLog(hal::LogLevel min_level = hal::LogLevel::kInfo, int fd = STDERR_FILENO)
      : min_level_(min_level), fd_(fd) {}
  void set_min_level(hal::LogLevel level) { min_level_ = level; }

  /// Queues one line. O(kMaxLine): one snprintf into a slot; never blocks,
  /// never calls the OS. A full ring drops the line (dropped()).
  void write(hal::LogLevel level, const char* message) override;

  /// Writes queued lines to the fd, oldest first: at most `max_lines`
  /// lines, each one poll(fd, POLLOUT, 0) and one write(2) of at most
  /// kMaxLine bytes, so it does not block on a pipe or terminal that is
  /// full: it stops (as on EINTR or a partial write) and leaves the rest
  /// for the next call. A line the fd refuses (POLLERR/POLLHUP, or a write
  /// error other than EINTR/EAGAIN) is discarded and counted in
  /// write_errors(). Returns the lines written. At most max_lines + 1
  /// poll/write pairs.
  int drain(int max_lines = kSlots);

  /// Lines waiting in the ring. O(1).
  [[nodiscard]] int pending() const { return count_; }
  /// Lines dropped because the ring was full, since construction. O(1).
  [[nodiscard]] std::uint64_t dropped() const { return dropped_total_; }
  /// Lines the fd refused. O(1).
  [[nodiscard]] std::uint64_t write_errors() const { return write_errors_; }

 private:
  struct Slot {
    int length = 0;
    char text[kMaxLine] = {};
  };
  bool push(hal::LogLevel level, const char* message);
  bool report_gap();

  hal::LogLevel min_level_;
  int fd_;
  Slot ring_[kSlots];
  int head_ = 0;                  ///< oldest queued line
  int count_ = 0;                 ///< queued lines
  int sent_ = 0;                  ///< bytes of the oldest line already written (partial write)
  std::uint64_t unreported_ = 0;  ///< dropped lines not yet reported in the output
  std::uint64_t dropped_total_ = 0;
  std::uint64_t write_errors_ = 0;
};

}  // namespace auvplan::port_linux
