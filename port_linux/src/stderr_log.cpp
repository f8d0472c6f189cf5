#include "auvplan/port_linux/stderr_log.h"

#include <poll.h>
#include <unistd.h>

#include <cerrno>
#include <cinttypes>
#include <cstdio>

namespace auvplan::port_linux {
namespace {

const char* level_name(hal::LogLevel level) {
  switch (level) {
    case hal::LogLevel::kDebug: return "DEBUG";
    case hal::LogLevel::kInfo: return "INFO ";
    case hal::LogLevel::kWarn: return "WARN ";
    case hal::LogLevel::kError: return "ERROR";
  }
  return "?????";
}

}  // namespace

// Formats into the next free slot; false (nothing queued) when none is free.
bool StderrLog::push(hal::LogLevel level, const char* message) {
  if (count_ == kSlots) return false;
  int at = head_ + count_;
  if (at >= kSlots) at -= kSlots;
  Slot& slot = ring_[at];
  int n = std::snprintf(slot.text, sizeof slot.text, "%s %s\n", level_name(level),
                        message != nullptr ? message : "(null)");
  if (n < 0) return true;  // an encoding error: nothing to write, nothing lost
  if (n >= kMaxLine) {     // truncated: keep the newline
    n = kMaxLine - 1;
    slot.text[n - 1] = '\n';
  }
  slot.length = n;
  ++count_;
  return true;
}

// Queues the "N log lines dropped" line once there is room for it and
// something after it (or the ring is empty): the gap is reported where it is.
bool StderrLog::report_gap() {
  if (unreported_ == 0) return true;
  if (kSlots - count_ < 2) return false;
  char text[64];
  std::snprintf(text, sizeof text, "%" PRIu64 " log lines dropped", unreported_);
  if (!push(hal::LogLevel::kWarn, text)) return false;
  unreported_ = 0;
  return true;
}

void StderrLog::write(hal::LogLevel level, const char* message) {
  if (level < min_level_) return;
  // lines after a gap wait until the gap's report is queued before them
  if (!report_gap() || !push(level, message)) {
    ++unreported_;
    ++dropped_total_;
  }
}

int StderrLog::drain(int max_lines) {
  int written = 0;
  while (written < max_lines) {
    if (count_ == 0) {
      // an empty ring with a gap still to report: the report is the last line
      if (unreported_ == 0 || !report_gap()) break;
    }
    // every round below writes or discards one line, or ends the call
    pollfd p{fd_, POLLOUT, 0};
    const int ready = ::poll(&p, 1, 0);
    if (ready <= 0 || (p.revents & POLLOUT) == 0) {
      if (ready > 0 && (p.revents & (POLLERR | POLLHUP | POLLNVAL)) != 0) {
        // nowhere to write to: discard the line rather than keep it forever
        ++write_errors_;
        sent_ = 0;
        head_ = head_ + 1 == kSlots ? 0 : head_ + 1;
        --count_;
        continue;
      }
      break;  // not writable now (or EINTR): the next drain() goes on
    }
    const Slot& slot = ring_[head_];
    const ssize_t n = ::write(fd_, slot.text + sent_, static_cast<size_t>(slot.length - sent_));
    if (n < 0) {
      if (errno == EINTR || errno == EAGAIN || errno == EWOULDBLOCK) break;
      ++write_errors_;
    } else if (sent_ + n < slot.length) {
      sent_ += static_cast<int>(n);  // partial: the rest in the next drain()
      break;
    } else {
      ++written;
    }
    sent_ = 0;
    head_ = head_ + 1 == kSlots ? 0 : head_ + 1;
    --count_;
  }
  return written;
}

}  // namespace auvplan::port_linux
