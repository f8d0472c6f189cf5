#include "auvplan/port_linux/socket_can_bus.h"

#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <sys/uio.h>
#include <time.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace auvplan::port_linux {
namespace {

constexpr std::uint64_t kNsPerSec = 1000000000ULL;

std::uint64_t clock_ns(clockid_t id) {
  timespec ts{};
  clock_gettime(id, &ts);
  return static_cast<std::uint64_t>(ts.tv_sec) * kNsPerSec + static_cast<std::uint64_t>(ts.tv_nsec);
}

bool valid_for_send(const hal::CanFrame& f) {
  if (f.len > 8) return false;
  if ((f.flags & hal::CanFrame::kError) != 0) return false;
  const std::uint32_t max_id =
      (f.flags & hal::CanFrame::kExtended) != 0 ? hal::CanFrame::kMaxExtendedId : CAN_SFF_MASK;
  return f.id <= max_id;
}

// Timestamp and drop counter from recvmsg's control messages. Bounded by the
// size of the control buffer (a handful of headers at most).
void parse_control(msghdr& msg, std::uint64_t& realtime_ns, bool& have_drops,
                   std::uint32_t& drops) {
  for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
    if (c->cmsg_level != SOL_SOCKET) continue;
    if (c->cmsg_type == SO_TIMESTAMPNS) {
      timespec ts{};
      std::memcpy(&ts, CMSG_DATA(c), sizeof ts);
      realtime_ns = static_cast<std::uint64_t>(ts.tv_sec) * kNsPerSec +
                    static_cast<std::uint64_t>(ts.tv_nsec);
    } else if (c->cmsg_type == SO_RXQ_OVFL) {
      std::memcpy(&drops, CMSG_DATA(c), sizeof drops);
      have_drops = true;
    }
  }
}

}  // namespace

SocketCanBus::~SocketCanBus() { close(); }

void SocketCanBus::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

void SocketCanBus::reset(const SocketCanOptions& options) {
  close();
  state_ = hal::CanBusState();
  stats_ = SocketCanStats();
  last_rx_realtime_ns_ = 0;
  ifname_[0] = '\0';
  bus_off_probe_ns_ = std::uint64_t{options.bus_off_probe_ms} * 1000000U;
  next_probe_ns_ = 0;
}

Status SocketCanBus::adopt(int fd, const char* ifname, const SocketCanOptions& options) {
  reset(options);
  if (fd < 0) return Status::error("CAN: adopt: invalid socket %d", fd);
  if (ifname == nullptr || ifname[0] == '\0') return Status::error("CAN: empty interface name");
  const std::size_t name_len = std::strlen(ifname);
  if (name_len >= sizeof ifname_) {
    return Status::error("CAN %s: interface name longer than %zu characters", ifname,
                         sizeof ifname_ - 1);
  }
  std::memcpy(ifname_, ifname, name_len + 1);
  fd_ = fd;
  return Status::ok_status();
}

Status SocketCanBus::open(const char* ifname, const std::uint32_t* ids, std::size_t n_ids,
                          const SocketCanOptions& options) {
  reset(options);

  if (ifname == nullptr || ifname[0] == '\0') return Status::error("CAN: empty interface name");
  const std::size_t name_len = std::strlen(ifname);
  if (name_len >= sizeof ifname_) {
    return Status::error("CAN %s: interface name longer than %zu characters", ifname,
                         sizeof ifname_ - 1);
  }
  if (n_ids > kMaxFilterIds) {
    return Status::error("CAN %s: %zu filter IDs, at most %zu supported", ifname, n_ids,
                         kMaxFilterIds);
  }
  if (n_ids > 0 && ids == nullptr) return Status::error("CAN %s: ids is null", ifname);
  can_filter filters[kMaxFilterIds];
  for (std::size_t i = 0; i < n_ids; ++i) {
    if (ids[i] > hal::CanFrame::kMaxExtendedId) {
      return Status::error("CAN %s: filter ID 0x%X is not a 29-bit ID", ifname, ids[i]);
    }
    filters[i].can_id = ids[i] | CAN_EFF_FLAG;
    filters[i].can_mask = CAN_EFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG;
  }
  if (n_ids == 0) {  // every extended data frame
    filters[0].can_id = CAN_EFF_FLAG;
    filters[0].can_mask = CAN_EFF_FLAG | CAN_RTR_FLAG;
  }
  const std::size_t n_filters = n_ids == 0 ? 1 : n_ids;

  char what[96];
  const int fd = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd < 0) {
    const int err = errno;
    std::snprintf(what, sizeof what,
                  "CAN %s: socket(PF_CAN, CAN_RAW) failed (no SocketCAN in this kernel?)", ifname);
    return Status::from_errno(what, err);
  }
  // From here on, every failure closes fd.
  auto fail = [&](const char* step) {
    const int err = errno;
    ::close(fd);
    std::snprintf(what, sizeof what, "CAN %s: %s", ifname, step);
    return Status::from_errno(what, err);
  };

  const unsigned int ifindex = if_nametoindex(ifname);
  if (ifindex == 0) return fail("no such interface");

  const auto filters_size = static_cast<socklen_t>(n_filters * sizeof(can_filter));
  if (setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, filters, filters_size) != 0) {
    return fail("setsockopt(CAN_RAW_FILTER)");
  }
  can_err_mask_t err_mask = 0;
  if (options.error_frames) err_mask = CAN_ERR_BUSOFF | CAN_ERR_CRTL | CAN_ERR_RESTARTED;
  if (setsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof err_mask) != 0) {
    return fail("setsockopt(CAN_RAW_ERR_FILTER)");
  }
  const int one = 1;
  if (setsockopt(fd, SOL_SOCKET, SO_TIMESTAMPNS, &one, sizeof one) != 0) {
    return fail("setsockopt(SO_TIMESTAMPNS)");
  }
  if (setsockopt(fd, SOL_SOCKET, SO_RXQ_OVFL, &one, sizeof one) != 0) {
    return fail("setsockopt(SO_RXQ_OVFL)");
  }
  if (options.rcvbuf_bytes > 0 && setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &options.rcvbuf_bytes,
                                             sizeof options.rcvbuf_bytes) != 0) {
    return fail("setsockopt(SO_RCVBUF)");
  }

  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = static_cast<int>(ifindex);
  if (bind(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) return fail("bind");

  std::memcpy(ifname_, ifname, name_len + 1);
  fd_ = fd;
  return Status::ok_status();
}

hal::CanStatus SocketCanBus::send(const hal::CanFrame& frame, std::uint32_t timeout_us) {
  if (fd_ < 0) return hal::CanStatus::kError;
  if (!valid_for_send(frame)) {
    ++stats_.tx_invalid;
    ++state_.tx_failures;
    return hal::CanStatus::kError;
  }
  if (state_.bus_off) {
    // Latched by an error frame: probe at most once per period (header).
    const std::uint64_t now = clock_ns(CLOCK_MONOTONIC);
    if (now < next_probe_ns_) return hal::CanStatus::kBusOff;
    next_probe_ns_ = now + bus_off_probe_ns_;
    ++stats_.bus_off_probes;
    if (!link_running()) return hal::CanStatus::kBusOff;  // no carrier: still bus-off
  }

  can_frame raw{};
  raw.can_id = frame.id;
  if ((frame.flags & hal::CanFrame::kExtended) != 0) raw.can_id |= CAN_EFF_FLAG;
  if ((frame.flags & hal::CanFrame::kRemote) != 0) raw.can_id |= CAN_RTR_FLAG;
  raw.len = frame.len;
  std::memcpy(raw.data, frame.data, frame.len);

  const std::uint64_t deadline_ns =
      timeout_us == 0 ? 0 : clock_ns(CLOCK_MONOTONIC) + std::uint64_t{timeout_us} * 1000U;
  // Each pass either writes or waits ~min(remaining, kTxBackoffUs) or more,
  // so the deadline ends the loop; the attempt cap is a second, named bound.
  const std::uint32_t max_attempts = timeout_us / kTxBackoffUs + 2U;
  for (std::uint32_t attempt = 0; attempt < max_attempts; ++attempt) {
    const ssize_t n = ::write(fd_, &raw, sizeof raw);
    if (n == static_cast<ssize_t>(sizeof raw)) {
      ++stats_.tx_frames;
      if (state_.bus_off) {  // the probe went through: the controller is back
        state_.bus_off = false;
        ++stats_.bus_off_probe_clears;
      }
      return hal::CanStatus::kOk;
    }
    const int err = n < 0 ? errno : EIO;
    if (state_.bus_off) return hal::CanStatus::kBusOff;  // probe refused: stay latched
    const bool queue_full = err == EAGAIN || err == EWOULDBLOCK || err == ENOBUFS;
    if (!queue_full) {
      ++state_.tx_failures;
      return hal::CanStatus::kError;
    }
    if (timeout_us == 0) return hal::CanStatus::kWouldBlock;
    const std::uint64_t now = clock_ns(CLOCK_MONOTONIC);
    if (now >= deadline_ns) break;
    std::uint64_t wait_us = (deadline_ns - now + 999U) / 1000U;
    if (err == ENOBUFS && wait_us > kTxBackoffUs) wait_us = kTxBackoffUs;  // poll can't see it
    const timespec wait_ts{static_cast<time_t>(wait_us / 1000000U),
                           static_cast<long>((wait_us % 1000000U) * 1000U)};
    if (err == ENOBUFS) {
      ::ppoll(nullptr, 0, &wait_ts, nullptr);
    } else {
      pollfd p{fd_, POLLOUT, 0};
      ::ppoll(&p, 1, &wait_ts, nullptr);
    }
  }
  ++state_.tx_failures;
  return hal::CanStatus::kTimeout;
}

hal::CanStatus SocketCanBus::receive(hal::RxFrame& out) {
  if (fd_ < 0) return hal::CanStatus::kError;
  for (int skip = 0; skip <= kMaxSkipsPerReceive; ++skip) {
    // Large enough to see (and reject) a CAN FD frame instead of truncating it.
    alignas(canfd_frame) unsigned char buf[CANFD_MTU];
    iovec iov{buf, sizeof buf};
    alignas(cmsghdr) unsigned char
        control[CMSG_SPACE(sizeof(timespec)) + CMSG_SPACE(sizeof(std::uint32_t)) + 64];
    msghdr msg{};
    msg.msg_iov = &iov;
    msg.msg_iovlen = 1;
    msg.msg_control = control;
    msg.msg_controllen = sizeof control;

    const ssize_t n = ::recvmsg(fd_, &msg, MSG_DONTWAIT);
    if (n < 0) {
      if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) {
        return hal::CanStatus::kWouldBlock;
      }
      ++stats_.rx_errors;
      return hal::CanStatus::kError;
    }
    std::uint64_t realtime_ns = 0;
    bool have_drops = false;
    std::uint32_t drops = 0;
    parse_control(msg, realtime_ns, have_drops, drops);
    // The kernel's drop count is cumulative for the socket; keep the largest.
    if (have_drops && drops > state_.rx_overflows) state_.rx_overflows = drops;

    if (n != static_cast<ssize_t>(CAN_MTU) || (msg.msg_flags & MSG_TRUNC) != 0) {
      ++stats_.rx_rejected;  // CAN FD (CANFD_MTU) or malformed
      continue;
    }
    can_frame raw{};
    std::memcpy(&raw, buf, sizeof raw);
    if (raw.len > 8) {
      ++stats_.rx_rejected;
      continue;
    }

    hal::CanFrame& f = out.frame;
    f = hal::CanFrame();
    if ((raw.can_id & CAN_ERR_FLAG) != 0) {
      f.id = raw.can_id & CAN_ERR_MASK;
      f.flags = hal::CanFrame::kError;
    } else if ((raw.can_id & CAN_EFF_FLAG) != 0) {
      f.id = raw.can_id & CAN_EFF_MASK;
      f.flags = hal::CanFrame::kExtended;
    } else {
      f.id = raw.can_id & CAN_SFF_MASK;
    }
    if ((raw.can_id & CAN_RTR_FLAG) != 0)
      f.flags = static_cast<std::uint8_t>(f.flags | hal::CanFrame::kRemote);
    f.len = raw.len;
    std::memcpy(f.data, raw.data, raw.len);

    // Kernel stamps are CLOCK_REALTIME; shift them onto the monotonic clock
    // with the current offset (error: any clock step between rx and now).
    const std::uint64_t mono_now = clock_ns(CLOCK_MONOTONIC);
    if (realtime_ns != 0) {
      const std::uint64_t real_now = clock_ns(CLOCK_REALTIME);
      const std::uint64_t age = real_now > realtime_ns ? real_now - realtime_ns : 0;
      out.timestamp_ns = mono_now > age ? mono_now - age : 0;
    } else {
      ++stats_.rx_no_timestamp;
      out.timestamp_ns = mono_now;
    }
    last_rx_realtime_ns_ = realtime_ns;

    if ((f.flags & hal::CanFrame::kError) != 0) note_error_frame(f);
    ++stats_.rx_frames;
    return hal::CanStatus::kOk;
  }
  return hal::CanStatus::kWouldBlock;  // more may be queued; poll will say so
}

bool SocketCanBus::link_running() const {
  ifreq ifr{};
  std::memcpy(ifr.ifr_name, ifname_, sizeof ifname_);
  if (::ioctl(fd_, SIOCGIFFLAGS, &ifr) != 0) return false;
  const auto flags = static_cast<unsigned int>(ifr.ifr_flags);
  return (flags & IFF_UP) != 0U && (flags & IFF_RUNNING) != 0U;
}

void SocketCanBus::note_error_frame(const hal::CanFrame& f) {
  ++state_.error_frames;
  if ((f.id & CAN_ERR_BUSOFF) != 0) {
    if (!state_.bus_off) {
      // The first probe comes one period after the bus-off, not at once.
      next_probe_ns_ = clock_ns(CLOCK_MONOTONIC) + bus_off_probe_ns_;
    }
    state_.bus_off = true;
  }
  if ((f.id & CAN_ERR_RESTARTED) != 0) state_.bus_off = false;
  if ((f.id & CAN_ERR_CRTL) != 0 && f.len > 1) {
    const std::uint8_t ctrl = f.data[1];
    if ((ctrl & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE)) != 0) {
      state_.error_passive = true;
    }
    // Error-active is the state after a restart: not bus-off either.
    if ((ctrl & CAN_ERR_CRTL_ACTIVE) != 0) {
      state_.error_passive = false;
      state_.bus_off = false;
    }
  }
}

}  // namespace auvplan::port_linux
