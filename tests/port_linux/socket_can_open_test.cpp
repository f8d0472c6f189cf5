// SocketCanBus::open() on a host without PF_CAN: this program interposes
// socket(2), setsockopt(2) and bind(2) (its own definitions win over libc's
// for every call in the executable). A PF_CAN socket becomes one end of an
// AF_UNIX SOCK_SEQPACKET pair; the CAN-level options and the bind are
// recorded (and can be made to fail, one step at a time); SOL_SOCKET
// options go to the kernel. So the test sees exactly what open() asks of
// the kernel (filters, error mask, options, address), that every failing
// step gives a message naming the interface, the step and errno and leaks
// no descriptor, and that an opened bus talks through the pair.
#include <fcntl.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/socket.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <cerrno>
#include <cstring>
#include <string>
#include <vector>

#include "auvplan/port_linux/socket_can_bus.h"

namespace {

enum class Step { kNone, kSocket, kFilter, kErrFilter, kTimestamp, kRxqOvfl, kRcvbuf, kBind };

struct FakeKernel {
  Step fail = Step::kNone;
  int fail_errno = 0;
  int can_fd = -1;   // the bus's end
  int peer_fd = -1;  // the test's end
  std::vector<can_filter> filters;
  can_err_mask_t err_mask = 0;
  bool err_mask_set = false;
  std::vector<int> sol_socket_options;
  sockaddr_can bound{};
  bool was_bound = false;
  bool timestamps = false;  // the real kernel took SO_TIMESTAMPNS
};
FakeKernel g_kernel;

int fail_with(int err) {
  errno = err;
  return -1;
}

}  // namespace

extern "C" int socket(int domain, int type, int protocol) {
  if (domain != PF_CAN) return static_cast<int>(::syscall(SYS_socket, domain, type, protocol));
  EXPECT_EQ(type, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC);
  EXPECT_EQ(protocol, CAN_RAW);
  if (g_kernel.fail == Step::kSocket) return fail_with(g_kernel.fail_errno);
  int fds[2] = {-1, -1};
  if (::syscall(SYS_socketpair, AF_UNIX, SOCK_SEQPACKET | SOCK_NONBLOCK | SOCK_CLOEXEC, 0, fds) !=
      0) {
    return -1;
  }
  g_kernel.can_fd = fds[0];
  g_kernel.peer_fd = fds[1];
  return fds[0];
}

extern "C" int setsockopt(int fd, int level, int name, const void* value, socklen_t len) {
  if (fd != g_kernel.can_fd) {
    return static_cast<int>(::syscall(SYS_setsockopt, fd, level, name, value, len));
  }
  if (level == SOL_CAN_RAW && name == CAN_RAW_FILTER) {
    if (g_kernel.fail == Step::kFilter) return fail_with(g_kernel.fail_errno);
    const auto* f = static_cast<const can_filter*>(value);
    g_kernel.filters.assign(f, f + len / sizeof(can_filter));
    return 0;
  }
  if (level == SOL_CAN_RAW && name == CAN_RAW_ERR_FILTER) {
    if (g_kernel.fail == Step::kErrFilter) return fail_with(g_kernel.fail_errno);
    EXPECT_EQ(len, sizeof(can_err_mask_t));
    std::memcpy(&g_kernel.err_mask, value, sizeof g_kernel.err_mask);
    g_kernel.err_mask_set = true;
    return 0;
  }
  if (level == SOL_SOCKET) {
    if ((name == SO_TIMESTAMPNS && g_kernel.fail == Step::kTimestamp) ||
        (name == SO_RXQ_OVFL && g_kernel.fail == Step::kRxqOvfl) ||
        (name == SO_RCVBUF && g_kernel.fail == Step::kRcvbuf)) {
      return fail_with(g_kernel.fail_errno);
    }
    g_kernel.sol_socket_options.push_back(name);
    const long rc = ::syscall(SYS_setsockopt, fd, level, name, value, len);
    // qemu-user (the aarch64 test run) knows no SO_TIMESTAMPNS / SO_RXQ_OVFL:
    // the stand-in takes them anyway, without kernel timestamps.
    if (rc != 0 && errno == ENOPROTOOPT && name != SO_RCVBUF) return 0;
    if (rc == 0 && name == SO_TIMESTAMPNS) g_kernel.timestamps = true;
    return static_cast<int>(rc);
  }
  ADD_FAILURE() << "unexpected setsockopt level " << level << " name " << name;
  return fail_with(ENOPROTOOPT);
}

extern "C" int bind(int fd, const sockaddr* addr, socklen_t len) {
  if (fd != g_kernel.can_fd) return static_cast<int>(::syscall(SYS_bind, fd, addr, len));
  if (g_kernel.fail == Step::kBind) return fail_with(g_kernel.fail_errno);
  EXPECT_EQ(len, sizeof(sockaddr_can));
  std::memcpy(&g_kernel.bound, addr, sizeof g_kernel.bound);
  g_kernel.was_bound = true;
  return 0;
}

namespace auvplan::port_linux {
namespace {

void reset_kernel(Step fail = Step::kNone, int err = 0) {
  if (g_kernel.peer_fd >= 0) ::close(g_kernel.peer_fd);
  g_kernel = FakeKernel();
  g_kernel.fail = fail;
  g_kernel.fail_errno = err;
}

bool fd_open(int fd) { return fd >= 0 && ::fcntl(fd, F_GETFD) != -1; }

TEST(SocketCanOpen, AsksTheKernelForFiltersErrorMaskTimestampsAndTheInterface) {
  reset_kernel();
  const std::uint32_t ids[] = {0x18DA0001U, 0x18A00020U};
  SocketCanOptions o;
  o.rcvbuf_bytes = 4096;
  SocketCanBus bus;
  const Status st = bus.open("lo", ids, 2, o);
  ASSERT_TRUE(st.ok()) << st.message();
  EXPECT_TRUE(bus.is_open());
  EXPECT_EQ(bus.fd(), g_kernel.can_fd);
  EXPECT_STREQ(bus.ifname(), "lo");
  ASSERT_EQ(g_kernel.filters.size(), 2U);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(g_kernel.filters[i].can_id, ids[i] | CAN_EFF_FLAG);
    // all 29 ID bits, and extended data frames only (no standard, no RTR)
    EXPECT_EQ(g_kernel.filters[i].can_mask, CAN_EFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG);
  }
  EXPECT_TRUE(g_kernel.err_mask_set);
  EXPECT_EQ(g_kernel.err_mask,
            static_cast<can_err_mask_t>(CAN_ERR_BUSOFF | CAN_ERR_CRTL | CAN_ERR_RESTARTED));
  EXPECT_EQ(g_kernel.sol_socket_options,
            (std::vector<int>{SO_TIMESTAMPNS, SO_RXQ_OVFL, SO_RCVBUF}));
  ASSERT_TRUE(g_kernel.was_bound);
  EXPECT_EQ(g_kernel.bound.can_family, AF_CAN);
  EXPECT_EQ(g_kernel.bound.can_ifindex, static_cast<int>(if_nametoindex("lo")));

  // The opened bus works through the pair: a frame each way.
  hal::CanFrame f;
  f.id = 0x18A00020U;
  f.flags = hal::CanFrame::kExtended;
  f.len = 1;
  f.data[0] = 7;
  ASSERT_EQ(bus.send(f, 0), hal::CanStatus::kOk);
  can_frame got{};
  ASSERT_EQ(::read(g_kernel.peer_fd, &got, sizeof got), static_cast<ssize_t>(sizeof got));
  EXPECT_EQ(got.can_id, 0x18A00020U | CAN_EFF_FLAG);
  can_frame in{};
  in.can_id = 0x18DA0001U | CAN_EFF_FLAG;
  in.len = 0;
  ASSERT_EQ(::write(g_kernel.peer_fd, &in, sizeof in), static_cast<ssize_t>(sizeof in));
  hal::RxFrame rx;
  ASSERT_EQ(bus.receive(rx), hal::CanStatus::kOk);
  EXPECT_EQ(rx.frame.id, 0x18DA0001U);
  if (g_kernel.timestamps) {
    EXPECT_NE(bus.last_rx_realtime_ns(), 0U);  // from the kernel
  }

  // Opening again closes the first socket.
  const int first = g_kernel.can_fd;
  const int first_peer = g_kernel.peer_fd;
  g_kernel.peer_fd = -1;
  ASSERT_TRUE(bus.open("lo", ids, 1).ok());
  char byte = 0;
  EXPECT_EQ(::read(first_peer, &byte, 1), 0) << "the first socket is still open";
  EXPECT_NE(g_kernel.can_fd, -1);
  static_cast<void>(first);
  ::close(first_peer);
}

TEST(SocketCanOpen, NoIdsMeansEveryExtendedDataFrameAndNoErrorFramesWhenAsked) {
  reset_kernel();
  SocketCanOptions o;
  o.error_frames = false;
  SocketCanBus bus;
  ASSERT_TRUE(bus.open("lo", nullptr, 0, o).ok());
  ASSERT_EQ(g_kernel.filters.size(), 1U);
  EXPECT_EQ(g_kernel.filters[0].can_id, CAN_EFF_FLAG);
  EXPECT_EQ(g_kernel.filters[0].can_mask, CAN_EFF_FLAG | CAN_RTR_FLAG);
  EXPECT_EQ(g_kernel.err_mask, 0U);
  EXPECT_EQ(g_kernel.sol_socket_options, (std::vector<int>{SO_TIMESTAMPNS, SO_RXQ_OVFL}));
}

TEST(SocketCanOpen, EveryFailingStepNamesItselfAndLeaksNoDescriptor) {
  const struct {
    Step step;
    int err;
    const char* words;
  } cases[] = {
      {Step::kSocket, EAFNOSUPPORT, "socket(PF_CAN, CAN_RAW) failed"},
      {Step::kFilter, EINVAL, "setsockopt(CAN_RAW_FILTER)"},
      {Step::kErrFilter, EINVAL, "setsockopt(CAN_RAW_ERR_FILTER)"},
      {Step::kTimestamp, ENOPROTOOPT, "setsockopt(SO_TIMESTAMPNS)"},
      {Step::kRxqOvfl, ENOPROTOOPT, "setsockopt(SO_RXQ_OVFL)"},
      {Step::kRcvbuf, ENOMEM, "setsockopt(SO_RCVBUF)"},
      {Step::kBind, ENODEV, "bind"},
  };
  const std::uint32_t ids[] = {0x18DA0001U};
  for (const auto& c : cases) {
    reset_kernel(c.step, c.err);
    SocketCanOptions o;
    o.rcvbuf_bytes = 2048;
    SocketCanBus bus;
    const Status st = bus.open("lo", ids, 1, o);
    ASSERT_FALSE(st.ok()) << c.words;
    const std::string msg = st.message();
    EXPECT_EQ(msg.rfind("CAN lo: ", 0), 0U) << msg;
    EXPECT_NE(msg.find(c.words), std::string::npos) << msg;
    EXPECT_NE(msg.find(std::strerror(c.err)), std::string::npos) << msg;
    EXPECT_NE(msg.find("(errno " + std::to_string(c.err) + ")"), std::string::npos) << msg;
    EXPECT_FALSE(bus.is_open()) << c.words;
    if (c.step != Step::kSocket) {
      EXPECT_FALSE(fd_open(g_kernel.can_fd)) << c.words << ": fd leaked";
    }
  }
  // An interface that does not exist fails after socket(), which is closed.
  reset_kernel();
  SocketCanBus bus;
  const Status st = bus.open("nocan7", ids, 1);
  ASSERT_FALSE(st.ok());
  EXPECT_NE(std::string(st.message()).find("CAN nocan7: no such interface"), std::string::npos)
      << st.message();
  EXPECT_FALSE(fd_open(g_kernel.can_fd));
  reset_kernel();
}

}  // namespace
}  // namespace auvplan::port_linux
