// Result of a port_linux set-up call: ok, or a human-readable reason that
// names the resource and the errno text. Fixed size, no heap. Why it is not
// auvplan::Status: docs/design.md, "Status vocabularies".
#pragma once

#include <cstddef>

namespace auvplan::port_linux {

class [[nodiscard]] Status {
 public:
  static constexpr std::size_t kMaxMessage = 160;

  /// A success value (empty message).
  static Status ok_status() { return Status(); }

  /// A failure with a printf-style message, truncated to kMaxMessage - 1.
  [[gnu::format(printf, 1, 2)]] static Status error(const char* format, ...);

  /// A failure "<what>: <strerror(errno_value)>".
  static Status from_errno(const char* what, int errno_value);

  [[nodiscard]] bool ok() const { return ok_; }
  /// "" when ok(); never nullptr.
  [[nodiscard]] const char* message() const { return message_; }
  /// "ok" or "error", the short name beside auvplan::status_name and
  /// hal::can_status_name (docs/design.md, "Status vocabularies"). O(1).
  [[nodiscard]] const char* name() const { return ok_ ? "ok" : "error"; }

 private:
  bool ok_ = true;
  char message_[kMaxMessage] = {};
};

}  // namespace auvplan::port_linux
