#include "auvplan/port_linux/boot_epoch.h"

#include <fcntl.h>
#include <sys/random.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace auvplan::port_linux {

namespace boot_epoch_detail {

// "boot counter: STEP: strerror (errno N): PATH" (the reason first: the
// message is cut at Status::kMaxMessage, a long path at its end).
Status io_error(const char* path, const char* step, int err) {
  char buf[96];
  const char* reason = strerror_r(err, buf, sizeof buf);
  return Status::error("boot counter: %s: %s (errno %d): %s", step, reason, err, path);
}

// Reads the whole (small) file; n = bytes read. 1: missing file.
int read_small(const char* path, char* buf, std::size_t cap, std::size_t& n, Status& st) {
  n = 0;
  const int fd = ::open(path, O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    if (errno == ENOENT) return 1;
    st = io_error(path, "open", errno);
    return -1;
  }
  for (;;) {
    const ssize_t r = ::read(fd, buf + n, cap - n);
    if (r < 0 && errno == EINTR) continue;
    if (r < 0) {
      const int err = errno;
      ::close(fd);
      st = io_error(path, "read", err);
      return -1;
    }
    if (r == 0 || n + static_cast<std::size_t>(r) == cap) {
      n += static_cast<std::size_t>(r);
      break;
    }
    n += static_cast<std::size_t>(r);
  }
  ::close(fd);
  return 0;
}

// "123\n" -> 123; false on anything else (empty, sign, junk, >= 2^32).
bool parse_counter(const char* buf, std::size_t n, std::uint32_t& out) {
  while (n > 0 && (buf[n - 1] == '\n' || buf[n - 1] == '\r' || buf[n - 1] == ' ')) --n;
  if (n == 0 || n > 10) return false;
  std::uint64_t v = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (buf[i] < '0' || buf[i] > '9') return false;
    v = v * 10U + static_cast<std::uint64_t>(buf[i] - '0');
  }
  if (v > 0xFFFFFFFFULL) return false;
  out = static_cast<std::uint32_t>(v);
  return true;
}

Status write_counter(const char* path, std::uint32_t value) {
  char tmp[512];
  if (std::snprintf(tmp, sizeof tmp, "%s.tmp", path) >= static_cast<int>(sizeof tmp)) {
    return Status::error("boot counter: path too long: %s", path);
  }
  const int fd = ::open(tmp, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) return io_error(tmp, "create", errno);
  char text[16];
  const int len = std::snprintf(text, sizeof text, "%u\n", value);
  const ssize_t w = ::write(fd, text, static_cast<std::size_t>(len));
  const bool wrote = w == len;
  const int werr = w < 0 ? errno : EIO;  // a short write sets no errno
  const bool synced = wrote && ::fsync(fd) == 0;
  const int serr = errno;
  ::close(fd);
  if (!wrote || !synced) {
    (void)::unlink(tmp);
    return io_error(tmp, wrote ? "fsync" : "write", wrote ? serr : werr);
  }
  if (::rename(tmp, path) != 0) {
    const int err = errno;
    (void)::unlink(tmp);
    return io_error(path, "rename", err);
  }
  return Status::ok_status();
}

}  // namespace boot_epoch_detail

Status boot_epoch(const char* counter_path, std::uint8_t& epoch) {
  namespace d = boot_epoch_detail;
  if (counter_path == nullptr) {
    std::uint8_t b = 0;
    ssize_t r = -1;
    do {
      r = ::getrandom(&b, 1, 0);
    } while (r < 0 && errno == EINTR);
    if (r != 1) return Status::from_errno("boot epoch: getrandom", errno);
    epoch = static_cast<std::uint8_t>(b & 0x0FU);
    return Status::ok_status();
  }
  char buf[64];
  std::size_t n = 0;
  Status st;
  const int rc = d::read_small(counter_path, buf, sizeof buf, n, st);
  if (rc < 0) return st;
  std::uint32_t count = 0;
  if (rc == 0 && !d::parse_counter(buf, n, count)) {
    return Status::error("boot counter: not one decimal number below 2^32: %s", counter_path);
  }
  const std::uint32_t next = count + 1U;  // wraps at 2^32
  st = d::write_counter(counter_path, next);
  if (!st.ok()) return st;
  epoch = static_cast<std::uint8_t>(next & 0x0FU);
  return Status::ok_status();
}

}  // namespace auvplan::port_linux
