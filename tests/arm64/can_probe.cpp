// can_probe: which SocketCAN calls work for this program, one line each. Built by the arm64
// build (not a test) to see what qemu-user passes through for an emulated program on vcan0:
//   tools/vcan/vcan-run -- build/arm64/tests/arm64/emulated/qsmf-can-probe vcan0
// (docs/install.md has the answer for Debian 12's qemu-user-static 7.2).
#include <errno.h>
#include <linux/can.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <stdio.h>
#include <string.h>
#include <sys/socket.h>
#include <unistd.h>

namespace {

int failures = 0;

void report(const char* what, int rc) {
  if (rc < 0) ++failures;
  printf("%-40s %s\n", what, rc < 0 ? strerror(errno) : "ok");
}

}  // namespace

int main(int argc, char** argv) {
  const char* ifname = argc > 1 ? argv[1] : "vcan0";
  const int fd = socket(PF_CAN, SOCK_RAW, CAN_RAW);
  report("socket(PF_CAN, SOCK_RAW, CAN_RAW)", fd);
  if (fd < 0) return 1;
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = int(if_nametoindex(ifname));
  report("if_nametoindex", addr.can_ifindex == 0 ? -1 : 0);
  report("bind", bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr));
  const can_filter flt{0x123, CAN_SFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG};
  report("setsockopt(CAN_RAW_FILTER)",
         setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, &flt, sizeof flt));
  const can_err_mask_t err = CAN_ERR_MASK;
  report("setsockopt(CAN_RAW_ERR_FILTER)",
         setsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err, sizeof err));
  const int one = 1;
  report("setsockopt(CAN_RAW_FD_FRAMES)",
         setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &one, sizeof one));
  report("setsockopt(SO_TIMESTAMPNS)",
         setsockopt(fd, SOL_SOCKET, SO_TIMESTAMPNS, &one, sizeof one));
  report("setsockopt(SO_RXQ_OVFL)", setsockopt(fd, SOL_SOCKET, SO_RXQ_OVFL, &one, sizeof one));
  // Loopback: our own frame comes back to a second socket on the same interface.
  const int rx = socket(PF_CAN, SOCK_RAW, CAN_RAW);
  report("bind (second socket)", bind(rx, reinterpret_cast<sockaddr*>(&addr), sizeof addr));
  report("setsockopt(SO_TIMESTAMPNS) (second)",
         setsockopt(rx, SOL_SOCKET, SO_TIMESTAMPNS, &one, sizeof one));
  can_frame f{};
  f.can_id = 0x123;
  f.len = 2;
  f.data[0] = 0xAB;
  report("write(CAN_MTU)", write(fd, &f, CAN_MTU) == CAN_MTU ? 0 : -1);
  pollfd p{rx, POLLIN, 0};
  report("poll", poll(&p, 1, 1000) == 1 ? 0 : -1);
  canfd_frame in{};
  iovec iov{&in, sizeof in};
  char ctrl[256];
  msghdr m{};
  m.msg_iov = &iov;
  m.msg_iovlen = 1;
  m.msg_control = ctrl;
  m.msg_controllen = sizeof ctrl;
  const ssize_t n = recvmsg(rx, &m, 0);
  report("recvmsg", n == CAN_MTU && in.can_id == 0x123 && in.data[0] == 0xAB ? 0 : -1);
  bool ts = false;
  for (cmsghdr* c = CMSG_FIRSTHDR(&m); c != nullptr; c = CMSG_NXTHDR(&m, c))
    ts = ts || (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SO_TIMESTAMPNS);
  report("SO_TIMESTAMPNS control message", ts ? 0 : -1);
  printf("%d call(s) failed\n", failures);
  return failures == 0 ? 0 : 1;
}
