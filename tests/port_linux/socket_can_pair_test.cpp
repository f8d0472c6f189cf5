// SocketCanBus on a stand-in kernel: this host has no PF_CAN, so the bus
// adopts one end of an AF_UNIX SOCK_SEQPACKET pair (datagrams with
// boundaries, like CAN_RAW) and the test plays the kernel on the other end:
// it writes struct can_frame records (data and error frames) and reads what
// the bus sent. The interface name given to adopt() is what the bus-off
// link check asks SIOCGIFFLAGS about: "lo" is up with carrier, a missing
// name reads as no carrier (as a CAN interface in bus-off).
#include "auvplan/port_linux/socket_can_bus.h"

#include <fcntl.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <cerrno>
#include <csignal>
#include <cstring>

namespace auvplan::port_linux {
namespace {

struct Pair {
  int bus = -1;     // given to SocketCanBus (owned by it after adopt)
  int kernel = -1;  // the test's end
  Pair() {
    int fds[2] = {-1, -1};
    EXPECT_EQ(::socketpair(AF_UNIX, SOCK_SEQPACKET | SOCK_NONBLOCK | SOCK_CLOEXEC, 0, fds), 0)
        << std::strerror(errno);
    bus = fds[0];
    kernel = fds[1];
  }
  ~Pair() {
    if (kernel >= 0) ::close(kernel);
  }
  Pair(const Pair&) = delete;
  Pair& operator=(const Pair&) = delete;

  void put(canid_t id, const std::uint8_t* data = nullptr, std::uint8_t len = 0) const {
    can_frame f{};
    f.can_id = id;
    f.len = len;
    if (len != 0) std::memcpy(f.data, data, len);
    ASSERT_EQ(::write(kernel, &f, sizeof f), static_cast<ssize_t>(sizeof f));
  }
  void put_error(canid_t err_class, std::uint8_t ctrl = 0) const {
    const std::uint8_t data[8] = {0, ctrl, 0, 0, 0, 0, 0, 0};
    put(CAN_ERR_FLAG | err_class, data, 8);
  }
  /// Frames the bus wrote since the last call.
  int drain() const {
    int n = 0;
    can_frame f{};
    while (::read(kernel, &f, sizeof f) == static_cast<ssize_t>(sizeof f)) ++n;
    return n;
  }
};

hal::CanFrame data_frame(std::uint32_t id) {
  hal::CanFrame f;
  f.id = id;
  f.flags = hal::CanFrame::kExtended;
  f.len = 2;
  f.data[0] = 0xAB;
  f.data[1] = 0xCD;
  return f;
}

void sleep_ms(long ms) {
  const timespec ts{ms / 1000, (ms % 1000) * 1000000L};
  ::nanosleep(&ts, nullptr);
}

// Reads every queued frame (error frames update the bus state).
int pump(SocketCanBus& bus) {
  int n = 0;
  hal::RxFrame rx;
  while (bus.receive(rx) == hal::CanStatus::kOk) ++n;
  return n;
}

SocketCanOptions probe_every(std::uint32_t ms) {
  SocketCanOptions o;
  o.bus_off_probe_ms = ms;
  return o;
}

TEST(SocketCanPair, SendsAndReceivesFramesWithKernelTimestamps) {
  Pair p;
  const int one = 1;
  // qemu-user (the aarch64 test run) has no SO_TIMESTAMPNS: no stamps there.
  const bool stamps = setsockopt(p.bus, SOL_SOCKET, SO_TIMESTAMPNS, &one, sizeof one) == 0;
  const int stamps_errno = stamps ? ENOPROTOOPT : errno;
  EXPECT_EQ(stamps_errno, ENOPROTOOPT);
  SocketCanBus bus;
  ASSERT_TRUE(bus.adopt(p.bus, "lo").ok());
  ASSERT_TRUE(bus.is_open());
  EXPECT_STREQ(bus.ifname(), "lo");

  ASSERT_EQ(bus.send(data_frame(0x18DA0001U), 0), hal::CanStatus::kOk);
  can_frame got{};
  ASSERT_EQ(::read(p.kernel, &got, sizeof got), static_cast<ssize_t>(sizeof got));
  EXPECT_EQ(got.can_id, 0x18DA0001U | CAN_EFF_FLAG);
  EXPECT_EQ(got.len, 2);
  EXPECT_EQ(got.data[1], 0xCD);

  hal::CanFrame std_rtr;
  std_rtr.id = 0x123;
  std_rtr.flags = hal::CanFrame::kRemote;
  ASSERT_EQ(bus.send(std_rtr, 1000), hal::CanStatus::kOk);
  ASSERT_EQ(::read(p.kernel, &got, sizeof got), static_cast<ssize_t>(sizeof got));
  EXPECT_EQ(got.can_id, 0x123U | CAN_RTR_FLAG);

  const std::uint8_t payload[3] = {1, 2, 3};
  p.put(0x18DA0002U | CAN_EFF_FLAG, payload, 3);
  p.put(0x7FFU);
  p.put(0x10U | CAN_RTR_FLAG);
  hal::RxFrame rx;
  ASSERT_EQ(bus.receive(rx), hal::CanStatus::kOk);
  EXPECT_EQ(rx.frame.id, 0x18DA0002U);
  EXPECT_EQ(rx.frame.flags, hal::CanFrame::kExtended);
  EXPECT_EQ(rx.frame.len, 3);
  EXPECT_EQ(rx.frame.data[2], 3);
  if (stamps) {
    EXPECT_NE(bus.last_rx_realtime_ns(), 0U);  // SO_TIMESTAMPNS from the kernel
  }
  timespec now{};
  clock_gettime(CLOCK_MONOTONIC, &now);
  const std::uint64_t mono = static_cast<std::uint64_t>(now.tv_sec) * 1000000000ULL +
                             static_cast<std::uint64_t>(now.tv_nsec);
  EXPECT_LE(rx.timestamp_ns, mono);
  EXPECT_GT(rx.timestamp_ns + 5000000000ULL, mono);  // moved onto CLOCK_MONOTONIC
  ASSERT_EQ(bus.receive(rx), hal::CanStatus::kOk);
  EXPECT_EQ(rx.frame.id, 0x7FFU);
  EXPECT_EQ(rx.frame.flags, 0);
  ASSERT_EQ(bus.receive(rx), hal::CanStatus::kOk);
  EXPECT_EQ(rx.frame.flags, hal::CanFrame::kRemote);
  EXPECT_EQ(bus.receive(rx), hal::CanStatus::kWouldBlock);
  EXPECT_EQ(bus.stats().rx_frames, 3U);
  EXPECT_EQ(bus.stats().tx_frames, 2U);
  EXPECT_EQ(bus.stats().rx_no_timestamp, stamps ? 0U : 3U);
}

TEST(SocketCanPair, RejectsWrongSizedDatagramsAndInvalidFrames) {
  Pair p;
  SocketCanBus bus;
  ASSERT_TRUE(bus.adopt(p.bus, "lo").ok());
  const unsigned char shortbuf[5] = {};
  ASSERT_EQ(::write(p.kernel, shortbuf, sizeof shortbuf), 5);
  canfd_frame fd{};
  fd.can_id = 0x18DA0001U | CAN_EFF_FLAG;
  fd.len = 12;
  ASSERT_EQ(::write(p.kernel, &fd, sizeof fd), static_cast<ssize_t>(sizeof fd));
  can_frame bad_len{};
  bad_len.can_id = 0x18DA0001U | CAN_EFF_FLAG;
  bad_len.len = 9;
  ASSERT_EQ(::write(p.kernel, &bad_len, sizeof bad_len), static_cast<ssize_t>(sizeof bad_len));
  p.put(0x18DA0003U | CAN_EFF_FLAG);
  hal::RxFrame rx;
  ASSERT_EQ(bus.receive(rx), hal::CanStatus::kOk);  // skips the three bad ones
  EXPECT_EQ(rx.frame.id, 0x18DA0003U);
  EXPECT_EQ(bus.stats().rx_rejected, 3U);
  EXPECT_EQ(bus.stats().rx_no_timestamp, 1U);  // no SO_TIMESTAMPNS on this socket
  EXPECT_EQ(bus.last_rx_realtime_ns(), 0U);

  // More bad datagrams than one receive() skips: it gives up for now.
  for (int i = 0; i <= SocketCanBus::kMaxSkipsPerReceive; ++i) {
    ASSERT_EQ(::write(p.kernel, shortbuf, sizeof shortbuf), 5);
  }
  p.put(0x18DA0004U | CAN_EFF_FLAG);
  EXPECT_EQ(bus.receive(rx), hal::CanStatus::kWouldBlock);
  ASSERT_EQ(bus.receive(rx), hal::CanStatus::kOk);
  EXPECT_EQ(rx.frame.id, 0x18DA0004U);

  hal::CanFrame f = data_frame(0x20000000U);  // not a 29-bit ID
  EXPECT_EQ(bus.send(f, 0), hal::CanStatus::kError);
  f = data_frame(0x800U);
  f.flags = 0;  // not an 11-bit ID
  EXPECT_EQ(bus.send(f, 0), hal::CanStatus::kError);
  f = data_frame(0x1U);
  f.len = 9;
  EXPECT_EQ(bus.send(f, 0), hal::CanStatus::kError);
  f = data_frame(0x1U);
  f.flags = hal::CanFrame::kError;  // error frames are the controller's
  EXPECT_EQ(bus.send(f, 0), hal::CanStatus::kError);
  EXPECT_EQ(bus.stats().tx_invalid, 4U);
  EXPECT_EQ(bus.state().tx_failures, 4U);
  EXPECT_EQ(p.drain(), 0);
}

TEST(SocketCanPair, FullQueueWouldBlockOrTimesOut) {
  Pair p;
  SocketCanBus bus;
  ASSERT_TRUE(bus.adopt(p.bus, "lo").ok());
  int sent = 0;
  while (bus.send(data_frame(0x18DA0001U), 0) == hal::CanStatus::kOk) {
    ASSERT_LT(++sent, 100000);
  }
  EXPECT_GT(sent, 0);
  EXPECT_EQ(bus.send(data_frame(0x18DA0001U), 0), hal::CanStatus::kWouldBlock);
  EXPECT_EQ(bus.send(data_frame(0x18DA0001U), 2000), hal::CanStatus::kTimeout);
  EXPECT_EQ(bus.state().tx_failures, 1U);  // the time-out; kWouldBlock is no failure
  EXPECT_EQ(p.drain(), sent);
  EXPECT_EQ(bus.send(data_frame(0x18DA0001U), 2000), hal::CanStatus::kOk);

  std::signal(SIGPIPE, SIG_IGN);    // AF_UNIX raises it; CAN_RAW never does
  ::shutdown(p.kernel, SHUT_RDWR);  // the "interface" goes away: EPIPE
  EXPECT_EQ(bus.send(data_frame(0x18DA0001U), 0), hal::CanStatus::kError);
  EXPECT_EQ(bus.state().tx_failures, 2U);
}

TEST(SocketCanPair, ErrorFramesDriveTheState) {
  Pair p;
  SocketCanBus bus;
  ASSERT_TRUE(bus.adopt(p.bus, "lo").ok());
  p.put_error(CAN_ERR_CRTL, CAN_ERR_CRTL_TX_PASSIVE);
  hal::RxFrame rx;
  ASSERT_EQ(bus.receive(rx), hal::CanStatus::kOk);
  EXPECT_EQ(rx.frame.flags, hal::CanFrame::kError);
  EXPECT_EQ(rx.frame.id, static_cast<std::uint32_t>(CAN_ERR_CRTL));
  EXPECT_TRUE(bus.state().error_passive);
  EXPECT_FALSE(bus.state().bus_off);
  p.put_error(CAN_ERR_CRTL, CAN_ERR_CRTL_RX_PASSIVE);
  p.put_error(CAN_ERR_BUSOFF);
  EXPECT_EQ(pump(bus), 2);
  EXPECT_TRUE(bus.state().bus_off);
  EXPECT_EQ(bus.send(data_frame(0x18DA0001U), 0), hal::CanStatus::kBusOff);
  EXPECT_EQ(bus.send(data_frame(0x18DA0001U), 5000), hal::CanStatus::kBusOff);
  EXPECT_EQ(p.drain(), 0);
  p.put_error(CAN_ERR_RESTARTED);
  EXPECT_EQ(pump(bus), 1);
  EXPECT_FALSE(bus.state().bus_off);
  EXPECT_TRUE(bus.state().error_passive);
  EXPECT_EQ(bus.send(data_frame(0x18DA0001U), 0), hal::CanStatus::kOk);
  p.put_error(CAN_ERR_CRTL, CAN_ERR_CRTL_ACTIVE);
  EXPECT_EQ(pump(bus), 1);
  EXPECT_FALSE(bus.state().error_passive);
  EXPECT_EQ(bus.state().error_frames, 5U);
  EXPECT_EQ(p.drain(), 1);
}

// The regression: the restart frame is lost (the error-frame socket may
// overflow), so only the latch's own recovery can end the silence. The old
// bus returned kBusOff forever here.
TEST(SocketCanPair, BusOffEndsWhenTheKernelTakesAProbeAfterTheRestartFrameIsLost) {
  Pair p;
  SocketCanBus bus;
  ASSERT_TRUE(bus.adopt(p.bus, "lo", probe_every(30)).ok());
  p.put_error(CAN_ERR_BUSOFF);
  EXPECT_EQ(pump(bus), 1);
  ASSERT_TRUE(bus.state().bus_off);
  // Within the probe period: refused without writing or asking the kernel.
  EXPECT_EQ(bus.send(data_frame(0x18DA0001U), 0), hal::CanStatus::kBusOff);
  EXPECT_EQ(bus.stats().bus_off_probes, 0U);
  EXPECT_EQ(p.drain(), 0);
  // Afterwards: "lo" has carrier, the probe write goes through.
  hal::CanStatus st = hal::CanStatus::kBusOff;
  for (int i = 0; i < 200 && st == hal::CanStatus::kBusOff; ++i) {
    sleep_ms(5);
    st = bus.send(data_frame(0x18DA0001U), 0);
  }
  EXPECT_EQ(st, hal::CanStatus::kOk);
  EXPECT_FALSE(bus.state().bus_off);
  EXPECT_EQ(bus.stats().bus_off_probes, 1U);
  EXPECT_EQ(bus.stats().bus_off_probe_clears, 1U);
  EXPECT_EQ(p.drain(), 1);
  EXPECT_EQ(bus.send(data_frame(0x18DA0001U), 0), hal::CanStatus::kOk);
  EXPECT_EQ(p.drain(), 1);
}

// Error-active after a restart also ends bus-off (old bus: latched on).
TEST(SocketCanPair, ErrorActiveEndsBusOff) {
  Pair p;
  SocketCanBus bus;
  ASSERT_TRUE(bus.adopt(p.bus, "lo", probe_every(60000)).ok());
  p.put_error(CAN_ERR_BUSOFF);
  p.put_error(CAN_ERR_CRTL, CAN_ERR_CRTL_ACTIVE);
  EXPECT_EQ(pump(bus), 2);
  EXPECT_FALSE(bus.state().bus_off);
  EXPECT_EQ(bus.send(data_frame(0x18DA0001U), 0), hal::CanStatus::kOk);
  EXPECT_EQ(p.drain(), 1);
}

// A probe the kernel refuses (queue full) keeps the latch; the next one,
// once there is room, clears it.
TEST(SocketCanPair, RefusedProbeKeepsBusOff) {
  Pair p;
  SocketCanBus bus;
  ASSERT_TRUE(bus.adopt(p.bus, "lo", probe_every(0)).ok());
  int sent = 0;
  while (bus.send(data_frame(0x18DA0001U), 0) == hal::CanStatus::kOk) ASSERT_LT(++sent, 100000);
  p.put_error(CAN_ERR_BUSOFF);
  EXPECT_EQ(pump(bus), 1);
  EXPECT_EQ(bus.send(data_frame(0x18DA0001U), 0), hal::CanStatus::kBusOff);
  EXPECT_EQ(bus.send(data_frame(0x18DA0001U), 1000), hal::CanStatus::kBusOff);
  EXPECT_TRUE(bus.state().bus_off);
  EXPECT_EQ(bus.stats().bus_off_probes, 2U);
  EXPECT_EQ(bus.stats().bus_off_probe_clears, 0U);
  EXPECT_EQ(p.drain(), sent);
  EXPECT_EQ(bus.send(data_frame(0x18DA0001U), 0), hal::CanStatus::kOk);
  EXPECT_FALSE(bus.state().bus_off);
  EXPECT_EQ(bus.stats().bus_off_probe_clears, 1U);
}

// No carrier (here: the link check cannot find the interface, as it reads
// an interface without IFF_RUNNING): the probe writes nothing.
TEST(SocketCanPair, NoProbeWriteWithoutCarrier) {
  Pair p;
  SocketCanBus bus;
  ASSERT_TRUE(bus.adopt(p.bus, "nocan7", probe_every(0)).ok());
  p.put_error(CAN_ERR_BUSOFF);
  EXPECT_EQ(pump(bus), 1);
  for (int i = 0; i < 5; ++i)
    EXPECT_EQ(bus.send(data_frame(0x18DA0001U), 0), hal::CanStatus::kBusOff);
  EXPECT_EQ(bus.stats().bus_off_probes, 5U);
  EXPECT_EQ(p.drain(), 0);
  p.put_error(CAN_ERR_RESTARTED);
  EXPECT_EQ(pump(bus), 1);
  EXPECT_EQ(bus.send(data_frame(0x18DA0001U), 0), hal::CanStatus::kOk);
  EXPECT_EQ(p.drain(), 1);
}

TEST(SocketCanPair, AdoptRefusesBadArgumentsAndReopens) {
  Pair p;
  SocketCanBus bus;
  EXPECT_FALSE(bus.adopt(-1, "lo").ok());
  EXPECT_FALSE(bus.adopt(p.bus, "").ok());
  EXPECT_FALSE(bus.adopt(p.bus, nullptr).ok());
  const Status long_name = bus.adopt(p.bus, "a_name_that_is_far_too_long");
  ASSERT_FALSE(long_name.ok());
  EXPECT_NE(std::strstr(long_name.message(), "longer than"), nullptr);
  EXPECT_FALSE(bus.is_open());
  EXPECT_NE(::fcntl(p.bus, F_GETFD), -1);  // still the caller's
  ASSERT_TRUE(bus.adopt(p.bus, "lo").ok());
  EXPECT_EQ(bus.fd(), p.bus);
  bus.close();
  EXPECT_FALSE(bus.is_open());
  EXPECT_EQ(::fcntl(p.bus, F_GETFD), -1);  // closed by the bus
}

}  // namespace
}  // namespace auvplan::port_linux
