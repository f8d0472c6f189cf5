#pragma once

#include <cstdint>

namespace auvplan::hal {

enum class LogLevel : std::uint8_t { kDebug, kInfo, kWarn, kError };

/// Where the portable code writes human-readable messages. write() takes a
/// NUL-terminated string it does not keep; it must not block for long.
class LogSink {
 public:
  virtual void write(LogLevel level, const char* message) = 0;

 protected:
  // Not deletable through the interface: no virtual destructor, so a
  // port's vtable has no deleting destructor and needs no operator delete
  // (no heap on bare metal). Ports are final classes owned by value.
  LogSink() = default;
  ~LogSink() = default;
  LogSink(const LogSink&) = default;
  LogSink& operator=(const LogSink&) = default;
  LogSink(LogSink&&) = default;
  LogSink& operator=(LogSink&&) = default;
};

}  // namespace auvplan::hal
