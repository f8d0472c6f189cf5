// hal::CanBus over Linux SocketCAN (PF_CAN / CAN_RAW), classic frames only.
#pragma once

#include <cstddef>
#include <cstdint>

#include "auvplan/hal/can_bus.h"
#include "auvplan/port_linux/status.h"

namespace auvplan::port_linux {

/// Counters the hal state does not carry. They only go up.
struct SocketCanStats {
  std::uint32_t rx_frames = 0;             ///< frames returned by receive()
  std::uint32_t rx_rejected = 0;           ///< reads of the wrong size (CAN FD, short)
  std::uint32_t rx_errors = 0;             ///< recvmsg failures other than EAGAIN
  std::uint32_t rx_no_timestamp = 0;       ///< frames without a kernel timestamp
  std::uint32_t tx_frames = 0;             ///< frames the kernel accepted
  std::uint32_t tx_invalid = 0;            ///< frames refused before reaching the kernel
  std::uint32_t bus_off_probes = 0;        ///< link checks made while latched bus-off
  std::uint32_t bus_off_probe_clears = 0;  ///< latches cleared by a probe write the kernel took
};

struct SocketCanOptions {
  /// SO_RCVBUF in bytes; 0 keeps the kernel default. Small values are for tests.
  int rcvbuf_bytes = 0;
  /// Also receive controller error frames (bus-off, error-passive, ...).
  bool error_frames = true;
  /// While latched bus-off, send() checks the link at most this often and,
  /// if the interface is up with carrier, writes the frame as a probe (see
  /// send()). 0 checks on every send (tests).
  std::uint32_t bus_off_probe_ms = 1000;
};

/// One CAN_RAW socket bound to one interface. Non-blocking; not thread-safe
/// (one owner, one thread). Not copyable or movable (the fd is owned).
/// open() is the only call that may take noticeable time; nothing allocates.
// final, and the hal interface has a protected destructor: no deletion
// through a base pointer (clang-tidy 14 does not look at final).
// NOLINTNEXTLINE(cppcoreguidelines-virtual-class-destructor)
class SocketCanBus final : public hal::CanBus {
 public:
  /// Most IDs open() accepts in its filter list (kernel filters, one each).
  static constexpr std::size_t kMaxFilterIds = 64;
  /// Datagrams of the wrong size one receive() call skips before giving up.
  static constexpr int kMaxSkipsPerReceive = 16;
  /// Backoff while the device queue is full (ENOBUFS, which poll cannot see).
  static constexpr std::uint32_t kTxBackoffUs = 200;

  SocketCanBus() = default;
  ~SocketCanBus();
  SocketCanBus(const SocketCanBus&) = delete;
  SocketCanBus& operator=(const SocketCanBus&) = delete;

  /// Opens a non-blocking CAN_RAW socket on `ifname` (e.g. "vcan0") and
  /// receives only extended data frames whose 29-bit ID is in ids[0..n_ids);
  /// n_ids == 0 receives every extended data frame. Standard-ID and remote
  /// frames are never received. Fails (with a message naming the interface
  /// and the errno reason) if PF_CAN is missing, the interface does not
  /// exist, an ID is out of range or n_ids > kMaxFilterIds. Closes a socket
  /// left open by an earlier call first.
  [[nodiscard]] Status open(const char* ifname, const std::uint32_t* ids, std::size_t n_ids,
                            const SocketCanOptions& options = SocketCanOptions());

  /// Takes ownership of `fd`, a socket already set up as open() would (bound
  /// CAN_RAW, filters, SO_TIMESTAMPNS, non-blocking), e.g. one handed over
  /// by a privileged supervisor; `ifname` names its interface (the link
  /// check while bus-off asks about it). Any datagram socket of 16-byte
  /// can_frame records works, which is how the host tests drive this class
  /// without PF_CAN (an AF_UNIX SOCK_SEQPACKET pair). Fails, leaving the bus
  /// closed and `fd` open (the caller still owns it), if fd < 0 or the name
  /// is empty or too long. Closes a socket left open first. O(1).
  [[nodiscard]] Status adopt(int fd, const char* ifname,
                             const SocketCanOptions& options = SocketCanOptions());

  /// Closes the socket (idempotent). send/receive then return kError.
  void close();

  [[nodiscard]] bool is_open() const { return fd_ >= 0; }
  /// The socket, for poll/epoll (EventLoop). -1 when closed.
  [[nodiscard]] int fd() const { return fd_; }
  [[nodiscard]] const char* ifname() const { return ifname_; }

  /// Non-blocking write; with timeout_us > 0 waits (poll POLLOUT, or a short
  /// backoff on ENOBUFS) until the deadline. Frames with len > 8 or an ID
  /// out of range are refused with kError.
  ///
  /// Bus-off: a CAN_ERR_BUSOFF error frame latches state().bus_off, and
  /// send() then returns kBusOff without writing. The latch is cleared by
  /// CAN_ERR_RESTARTED, by a CAN_ERR_CRTL frame saying error-active, or by
  /// the kernel: at most once per bus_off_probe_ms, send() asks for the
  /// interface flags (SIOCGIFFLAGS) and, if it is up with carrier
  /// (IFF_RUNNING; Linux CAN drivers drop carrier while bus-off and raise
  /// it on restart), writes this frame; when the kernel takes it the latch
  /// is cleared and kOk returned. So a lost restart frame (the error-frame
  /// socket may overflow) delays TX by at most bus_off_probe_ms, never for
  /// good. A probe the kernel refuses keeps the latch (kBusOff).
  /// Cost: one write(2), plus waits on a full queue; while latched, one
  /// ioctl(2) and one write(2) per probe period.
  [[nodiscard]] hal::CanStatus send(const hal::CanFrame& frame, std::uint32_t timeout_us) override;

  /// Reads at most one frame (one recvmsg, plus at most kMaxSkipsPerReceive
  /// rejected datagrams). timestamp_ns is the kernel receive time moved to
  /// CLOCK_MONOTONIC; last_rx_realtime_ns() keeps the kernel's own value.
  [[nodiscard]] hal::CanStatus receive(hal::RxFrame& out) override;

  [[nodiscard]] hal::CanBusState state() const override { return state_; }
  [[nodiscard]] const SocketCanStats& stats() const { return stats_; }

  /// Kernel (CLOCK_REALTIME) timestamp of the last frame receive() returned,
  /// as candump prints it; 0 if the kernel gave none.
  [[nodiscard]] std::uint64_t last_rx_realtime_ns() const { return last_rx_realtime_ns_; }

 private:
  void note_error_frame(const hal::CanFrame& frame);
  [[nodiscard]] bool link_running() const;
  void reset(const SocketCanOptions& options);

  int fd_ = -1;
  char ifname_[16] = {};  // IFNAMSIZ
  hal::CanBusState state_;
  SocketCanStats stats_;
  std::uint64_t last_rx_realtime_ns_ = 0;
  std::uint64_t bus_off_probe_ns_ = 0;  // probe period
  std::uint64_t next_probe_ns_ = 0;     // CLOCK_MONOTONIC of the next probe
};

}  // namespace auvplan::port_linux
