// qemu_user_can_probe.c: which SocketCAN calls of port_linux a user-mode
// emulator translates (docs/vcan_testing.md, "An aarch64 node in the VM").
// Each call on its own, its result printed, none depending on the one
// before; a foreign ID sent at the end tells whether the filter took. Built
// for aarch64 and run with qemu_user_can_probe_inside.sh in the vcan VM, next
// to the same program built for x86-64. Not part of CI.
#define _GNU_SOURCE
#include <errno.h>
#include <linux/can.h>
#include <linux/can/raw.h>
#include <linux/can/error.h>
#include <linux/net_tstamp.h>
#include <net/if.h>
#include <stdio.h>
#include <string.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>
#define R(name, expr) do { int rc_ = (expr); printf("%-40s rc=%d %s\n", name, rc_, rc_ < 0 ? strerror(errno) : "ok"); } while (0)
int main(int argc, char** argv) {
  const char* ifn = argc > 1 ? argv[1] : "vcan0";
  int s = socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  printf("%-40s fd=%d %s\n", "socket(PF_CAN,SOCK_RAW|NB|CLOEXEC,RAW)", s, s < 0 ? strerror(errno) : "ok");
  struct ifreq ifr; memset(&ifr, 0, sizeof ifr); strncpy(ifr.ifr_name, ifn, IFNAMSIZ - 1);
  R("ioctl(SIOCGIFINDEX)", ioctl(s, SIOCGIFINDEX, &ifr));
  printf("  ifindex=%d if_nametoindex=%u\n", ifr.ifr_ifindex, if_nametoindex(ifn));
  int ifidx = ifr.ifr_ifindex; R("ioctl(SIOCGIFFLAGS)", ioctl(s, SIOCGIFFLAGS, &ifr));
  struct can_filter f[2] = {{0x18A00013U | CAN_EFF_FLAG, CAN_EFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG}, {0x123, CAN_SFF_MASK}};
  R("setsockopt(SOL_CAN_RAW,CAN_RAW_FILTER)", setsockopt(s, SOL_CAN_RAW, CAN_RAW_FILTER, f, sizeof f));
  can_err_mask_t em = CAN_ERR_BUSOFF | CAN_ERR_CRTL;
  R("setsockopt(SOL_CAN_RAW,CAN_RAW_ERR_FILTER)", setsockopt(s, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &em, sizeof em));
  int one = 1, zero = 0;
  R("setsockopt(SOL_CAN_RAW,CAN_RAW_LOOPBACK)", setsockopt(s, SOL_CAN_RAW, CAN_RAW_LOOPBACK, &one, sizeof one));
  R("setsockopt(SOL_CAN_RAW,CAN_RAW_RECV_OWN_MSGS)", setsockopt(s, SOL_CAN_RAW, CAN_RAW_RECV_OWN_MSGS, &zero, sizeof zero));
  R("setsockopt(SO_TIMESTAMP)", setsockopt(s, SOL_SOCKET, SO_TIMESTAMP, &one, sizeof one));
  R("setsockopt(SO_TIMESTAMPNS)", setsockopt(s, SOL_SOCKET, SO_TIMESTAMPNS, &one, sizeof one));
  int tsf = SOF_TIMESTAMPING_RX_SOFTWARE | SOF_TIMESTAMPING_SOFTWARE;
  R("setsockopt(SO_TIMESTAMPING)", setsockopt(s, SOL_SOCKET, SO_TIMESTAMPING, &tsf, sizeof tsf));
  R("setsockopt(SO_RXQ_OVFL)", setsockopt(s, SOL_SOCKET, SO_RXQ_OVFL, &one, sizeof one));
  int rb = 4096; R("setsockopt(SO_RCVBUF)", setsockopt(s, SOL_SOCKET, SO_RCVBUF, &rb, sizeof rb));
  struct sockaddr_can a; memset(&a, 0, sizeof a); a.can_family = AF_CAN; a.can_ifindex = ifidx;
  R("bind(sockaddr_can)", bind(s, (struct sockaddr*)&a, sizeof a));
  // loopback to ourselves: a second socket sends, this one receives (unfiltered if the filter failed)
  int t = socket(PF_CAN, SOCK_RAW, CAN_RAW); R("bind(sender)", bind(t, (struct sockaddr*)&a, sizeof a));
  struct can_frame fr; memset(&fr, 0, sizeof fr); fr.can_id = 0x18A00013U | CAN_EFF_FLAG; fr.can_dlc = 8; memcpy(fr.data, "\x11\x28\x20\0\0\0\0\0", 8);
  for (int i = 0; i < 3; ++i) R("write(can_frame)", (int)write(t, &fr, sizeof fr));
  usleep(100000);
  char ctrl[256]; struct iovec iov = {&fr, sizeof fr}; struct msghdr m; memset(&m, 0, sizeof m);
  struct sockaddr_can from; m.msg_name = &from; m.msg_namelen = sizeof from; m.msg_iov = &iov; m.msg_iovlen = 1; m.msg_control = ctrl; m.msg_controllen = sizeof ctrl;
  int n = (int)recvmsg(s, &m, MSG_DONTWAIT);
  printf("%-40s rc=%d %s id=%08x dlc=%d ifindex=%d controllen=%zu flags=%x\n", "recvmsg", n, n < 0 ? strerror(errno) : "ok", fr.can_id, fr.can_dlc, from.can_ifindex, (size_t)m.msg_controllen, m.msg_flags);
  struct timespec now; clock_gettime(CLOCK_REALTIME, &now);
  for (struct cmsghdr* c = CMSG_FIRSTHDR(&m); c; c = CMSG_NXTHDR(&m, c)) {
    if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SO_TIMESTAMPNS) { struct timespec ts; memcpy(&ts, CMSG_DATA(c), sizeof ts); printf("  cmsg SO_TIMESTAMPNS %ld.%09ld (now %ld) len=%zu\n", (long)ts.tv_sec, ts.tv_nsec, (long)now.tv_sec, (size_t)c->cmsg_len); }
    else if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SO_TIMESTAMP) { struct timeval tv; memcpy(&tv, CMSG_DATA(c), sizeof tv); printf("  cmsg SO_TIMESTAMP %ld.%06ld len=%zu\n", (long)tv.tv_sec, (long)tv.tv_usec, (size_t)c->cmsg_len); }
    else if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SO_TIMESTAMPING) { struct timespec ts[3]; memcpy(ts, CMSG_DATA(c), sizeof ts); printf("  cmsg SO_TIMESTAMPING %ld.%09ld len=%zu\n", (long)ts[0].tv_sec, ts[0].tv_nsec, (size_t)c->cmsg_len); }
    else if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SO_RXQ_OVFL) { unsigned v; memcpy(&v, CMSG_DATA(c), 4); printf("  cmsg SO_RXQ_OVFL %u len=%zu\n", v, (size_t)c->cmsg_len); }
    else printf("  cmsg level=%d type=%d len=%zu\n", c->cmsg_level, c->cmsg_type, (size_t)c->cmsg_len);
  }
  struct can_frame frs[4]; struct mmsghdr mm[4]; struct iovec iv[4]; char cs[4][128]; memset(mm, 0, sizeof mm);
  for (int i = 0; i < 4; ++i) { iv[i].iov_base = &frs[i]; iv[i].iov_len = sizeof frs[i]; mm[i].msg_hdr.msg_iov = &iv[i]; mm[i].msg_hdr.msg_iovlen = 1; mm[i].msg_hdr.msg_control = cs[i]; mm[i].msg_hdr.msg_controllen = 128; }
  n = recvmmsg(s, mm, 4, MSG_DONTWAIT, NULL);
  printf("%-40s rc=%d %s", "recvmmsg", n, n < 0 ? strerror(errno) : "ok");
  for (int i = 0; i < n; ++i) printf(" [id=%08x len=%u ctl=%zu]", frs[i].can_id, mm[i].msg_len, (size_t)mm[i].msg_hdr.msg_controllen);
  printf("\n");
  struct can_frame other = fr; other.can_id = 0x18A00099U | CAN_EFF_FLAG; R("write(unfiltered id)", (int)write(t, &other, sizeof other));
  usleep(50000); n = (int)recv(s, &fr, sizeof fr, MSG_DONTWAIT);
  printf("%-40s rc=%d %s id=%08x (a working filter gives EAGAIN)\n", "recv after foreign id", n, n < 0 ? strerror(errno) : "got", fr.can_id);
  socklen_t l = sizeof f; R("getsockopt(SOL_CAN_RAW,CAN_RAW_FILTER)", getsockopt(s, SOL_CAN_RAW, CAN_RAW_FILTER, f, &l));
  return 0;
}
