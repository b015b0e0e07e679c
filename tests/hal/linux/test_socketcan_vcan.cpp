// qsmf::hal::socketcan::Bus on a real vcan0 (run through tools/vcan/vcan-run): every item of the
// SocketCAN hygiene list in socketcan.hpp, checked against the kernel's behaviour.
#include <gtest/gtest.h>
#include <linux/can.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <time.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <string>

#include "qsmf/hal/linux/socketcan.hpp"

namespace {

namespace sc = qsmf::hal::socketcan;
using qsmf::hal::CanFrame;
using qsmf::hal::FrameId;

int64_t now_ns(clockid_t c) {
  timespec ts{};
  clock_gettime(c, &ts);
  return int64_t(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}

void sh(const char* cmd) { ASSERT_EQ(std::system(cmd), 0) << cmd; }

// A plain second socket playing another node on the bus (raw can_id word, so it can send what a
// CanFrame-based API would refuse).
struct Peer {
  int s = -1;
  Peer() {
    s = socket(PF_CAN, SOCK_RAW, CAN_RAW);
    setsockopt(s, SOL_CAN_RAW, CAN_RAW_FILTER, nullptr, 0);
    sockaddr_can a{};
    a.can_family = AF_CAN;
    a.can_ifindex = int(if_nametoindex("vcan0"));
    bind(s, reinterpret_cast<sockaddr*>(&a), sizeof a);
  }
  ~Peer() { close(s); }
  bool send(uint32_t can_id, uint8_t len, uint8_t fill = 0) {
    can_frame c{};
    c.can_id = can_id;
    c.len = len;
    for (int i = 0; i < len; ++i) c.data[i] = uint8_t(fill + i);
    return write(s, &c, CAN_MTU) == ssize_t(CAN_MTU);
  }
};

std::unique_ptr<sc::Bus> open_bus(sc::Options o = {}) {
  if (o.consume.empty()) o.consume = {{0x100, false}, {0x1234567, true}};
  std::string err;
  auto b = sc::Bus::open(o, err);
  EXPECT_NE(b, nullptr) << err;
  return b;
}

TEST(SocketCan, KernelFilterPassesExactlyTheConsumedIds) {
  auto bus = open_bus();
  Peer p;
  ASSERT_TRUE(p.send(0x101, 1));                           // other id
  ASSERT_TRUE(p.send(0x100 | CAN_RTR_FLAG, 0));            // remote frame on a consumed id
  ASSERT_TRUE(p.send(0x100 | CAN_EFF_FLAG, 2));            // 29-bit 0x00000100
  ASSERT_TRUE(p.send(0x1234567, 3));                       // 11-bit view of the 29-bit id (masked)
  ASSERT_TRUE(p.send(0x100, 8, 0x10));                     // consumed
  ASSERT_TRUE(p.send(0x1234567 | CAN_EFF_FLAG, 4, 0x20));  // consumed, 29-bit
  sc::Received r;
  const int64_t t0 = now_ns(CLOCK_REALTIME);
  ASSERT_EQ(bus->receive(r, 1000), sc::Wait::frame);
  EXPECT_EQ(r.frame.id, 0x100u);
  EXPECT_FALSE(r.frame.extended);
  EXPECT_EQ(r.frame.len, 8);
  EXPECT_EQ(r.frame.data[7], 0x17);
  // SO_TIMESTAMPNS: a kernel receive time on the realtime clock, just before we looked.
  EXPECT_GT(r.kernel_ns, t0 - 5000000000LL);
  EXPECT_LE(r.kernel_ns, now_ns(CLOCK_REALTIME));
  ASSERT_EQ(bus->receive(r, 1000), sc::Wait::frame);
  EXPECT_EQ(r.frame.id, 0x1234567u);
  EXPECT_TRUE(r.frame.extended);
  EXPECT_EQ(r.frame.len, 4);
  EXPECT_EQ(bus->receive(r, 100), sc::Wait::timeout);
  EXPECT_EQ(bus->counters().rx_frames, 2u);
}

TEST(SocketCan, ErrorFramesAreDeliveredAndCountedByClass) {
  auto bus = open_bus();
  Peer p;
  ASSERT_TRUE(p.send(CAN_ERR_FLAG | 0x004, 8));                  // controller
  ASSERT_TRUE(p.send(CAN_ERR_FLAG | 0x008 | 0x040 | 0x080, 8));  // protocol, bus-off, bus-error
  sc::Received r;
  ASSERT_EQ(bus->receive(r, 1000), sc::Wait::frame);
  EXPECT_TRUE(r.frame.error);
  ASSERT_EQ(bus->receive(r, 1000), sc::Wait::frame);
  EXPECT_TRUE(r.frame.error);
  const auto& c = bus->counters();
  EXPECT_EQ(c.rx_error_frames, 2u);
  EXPECT_EQ(c.error_class[2], 1u);
  EXPECT_EQ(c.error_class[3], 1u);
  EXPECT_EQ(c.error_class[6], 1u);
  EXPECT_EQ(c.error_class[7], 1u);
  EXPECT_EQ(c.error_class[0] + c.error_class[1] + c.error_class[4] + c.error_class[5], 0u);
  EXPECT_STREQ(qsmf::hal::error_classes[6].name, "bus-off");
  sc::Options o;
  o.error_frames = false;
  auto quiet = open_bus(o);
  ASSERT_TRUE(p.send(CAN_ERR_FLAG | 0x004, 8));
  EXPECT_EQ(quiet->receive(r, 100), sc::Wait::timeout);  // off unless CAN_RAW_ERR_FILTER is set
}

TEST(SocketCan, OwnOutputIdsAreNeverHandedUp) {
  sc::Options o;
  o.consume = {{0x100, false}, {0x201, false}};  // a list that (wrongly) includes our output
  o.own_outputs = {{0x201, false}};
  auto bus = open_bus(o);
  Peer p;
  ASSERT_TRUE(p.send(0x201, 8));
  ASSERT_TRUE(p.send(0x100, 8));
  sc::Received r;
  ASSERT_EQ(bus->receive(r, 1000), sc::Wait::frame);
  EXPECT_EQ(r.frame.id, 0x100u);
  EXPECT_EQ(bus->counters().rx_own, 1u);
  // Our own sends are not looped back to our socket at all.
  CanFrame f;
  f.id = 0x100;
  f.len = 2;
  ASSERT_TRUE(bus->send(f));
  EXPECT_EQ(bus->receive(r, 100), sc::Wait::timeout);
  EXPECT_EQ(bus->counters().tx_frames, 1u);
}

TEST(SocketCan, SendWritesExactlyOneFrameAPeerReads) {
  auto bus = open_bus();
  const int s = socket(PF_CAN, SOCK_RAW, CAN_RAW);
  can_filter flt{0x201, CAN_SFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG};
  setsockopt(s, SOL_CAN_RAW, CAN_RAW_FILTER, &flt, sizeof flt);
  sockaddr_can a{};
  a.can_family = AF_CAN;
  a.can_ifindex = int(if_nametoindex("vcan0"));
  ASSERT_EQ(bind(s, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
  CanFrame f;
  f.id = 0x201;
  f.len = 8;
  for (int i = 0; i < 8; ++i) f.data[i] = uint8_t(0xA0 + i);
  ASSERT_TRUE(bus->send(f));
  canfd_frame got{};
  EXPECT_EQ(read(s, &got, sizeof got), ssize_t(CAN_MTU));
  EXPECT_EQ(got.can_id, 0x201u);
  EXPECT_EQ(got.len, 8);
  EXPECT_EQ(got.data[7], 0xA7);
  close(s);
  CanFrame fd = f;
  fd.fd = true;
  EXPECT_FALSE(bus->send(fd));  // FD on a classical socket: refused and counted, not truncated
  EXPECT_EQ(bus->counters().tx_dropped_other, 1u);
}

TEST(SocketCan, RxQueueOverflowIsCountedExactly) {
  sc::Options o;
  o.rcvbuf_bytes = 4096;  // the kernel's minimum: a few frames
  auto bus = open_bus(o);
  Peer p;
  const int n = 300;
  for (int i = 0; i < n; ++i) ASSERT_TRUE(p.send(0x100, 8, uint8_t(i)));
  sc::Received r;
  long got = 0;
  while (bus->receive(r, 200) == sc::Wait::frame) ++got;
  ASSERT_TRUE(p.send(0x100, 8));  // the drop count arrives with the next frame read
  ASSERT_EQ(bus->receive(r, 1000), sc::Wait::frame);
  ++got;
  EXPECT_GT(bus->counters().rx_overflow, 0u);
  EXPECT_EQ(uint64_t(got) + bus->counters().rx_overflow, uint64_t(n + 1));
}

sc::Bus* g_bus = nullptr;
extern "C" void wake_handler(int) { g_bus->wake(); }
extern "C" void noop_handler(int) {}

void arm_timer(void (*h)(int), long ms) {
  struct sigaction sa {};
  sa.sa_handler = h;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGALRM, &sa, nullptr);
  itimerval it{};
  it.it_value.tv_sec = ms / 1000;
  it.it_value.tv_usec = (ms % 1000) * 1000;
  setitimer(ITIMER_REAL, &it, nullptr);
}

TEST(SocketCan, WakeFromASignalHandlerEndsAnEndlessWaitAndStaysSet) {
  auto bus = open_bus();
  g_bus = bus.get();
  arm_timer(wake_handler, 100);
  sc::Received r;
  EXPECT_EQ(bus->receive(r, -1), sc::Wait::shutdown);
  EXPECT_EQ(bus->receive(r, 0), sc::Wait::shutdown);  // sticky
  g_bus = nullptr;
}

// After wake(), receive() only says shutdown, but what the kernel already queued can still be read,
// in order, without waiting; an own-output frame among them is still dropped and counted.
TEST(SocketCan, QueuedFramesAreReadAfterShutdownWithoutWaiting) {
  sc::Options o;
  o.own_outputs = {{0x201, false}};
  o.consume = {{0x100, false}, {0x201, false}};
  auto bus = open_bus(o);
  Peer p;
  for (uint8_t k = 0; k < 5; ++k) ASSERT_TRUE(p.send(0x100, 8, uint8_t(0x10 * k)));
  ASSERT_TRUE(p.send(0x201, 8));
  ASSERT_TRUE(p.send(0x100, 8, 0x50));
  bus->wake();
  sc::Received r;
  EXPECT_EQ(bus->receive(r, 1000), sc::Wait::shutdown);
  for (uint8_t k = 0; k < 6; ++k) {
    ASSERT_EQ(bus->receive_queued(r), sc::Wait::frame) << "frame " << int(k);
    EXPECT_EQ(r.frame.id, 0x100u);
    EXPECT_EQ(r.frame.data[0], uint8_t(0x10 * k)) << "in order";
  }
  EXPECT_EQ(bus->receive_queued(r), sc::Wait::timeout);  // dry (and never waits: it would hang)
  EXPECT_EQ(bus->counters().rx_frames, 6u);
  EXPECT_EQ(bus->counters().rx_own, 1u);
  EXPECT_EQ(bus->receive(r, 0), sc::Wait::shutdown);  // still sticky
}

extern "C" void interrupt_handler(int) { g_bus->interrupt(); }

// interrupt() (a SIGHUP's reload): an endless wait returns interrupted, once, and the next wait
// times out as usual; set_filters() then changes what the kernel passes from now on while the
// frames already queued stay queued, in order.
TEST(SocketCan, InterruptEndsOneWaitAndNewFiltersKeepTheQueue) {
  auto bus = open_bus();
  g_bus = bus.get();
  arm_timer(interrupt_handler, 100);
  sc::Received r;
  EXPECT_EQ(bus->receive(r, -1), sc::Wait::interrupted);
  EXPECT_EQ(bus->receive(r, 50), sc::Wait::timeout);  // once per call, not sticky
  g_bus = nullptr;

  Peer p;
  for (uint8_t k = 0; k < 3; ++k) ASSERT_TRUE(p.send(0x100, 8, uint8_t(0x10 * k)));
  std::string err;
  ASSERT_TRUE(bus->set_filters({{0x300, false}}, {}, err)) << err;
  ASSERT_TRUE(p.send(0x100, 8, 0x70));  // no longer consumed
  ASSERT_TRUE(p.send(0x300, 8, 0x80));  // newly consumed
  for (uint8_t k = 0; k < 3; ++k) {
    ASSERT_EQ(bus->receive(r, 1000), sc::Wait::frame) << "queued frame " << int(k);
    EXPECT_EQ(r.frame.id, 0x100u);
    EXPECT_EQ(r.frame.data[0], uint8_t(0x10 * k));
  }
  ASSERT_EQ(bus->receive(r, 1000), sc::Wait::frame);
  EXPECT_EQ(r.frame.id, 0x300u);
  EXPECT_EQ(bus->receive(r, 100), sc::Wait::timeout);
  EXPECT_EQ(bus->counters().rx_frames, 4u);
}

TEST(SocketCan, EintrDoesNotEndTheWaitEarly) {
  auto bus = open_bus();
  arm_timer(noop_handler, 50);
  sc::Received r;
  const int64_t t0 = now_ns(CLOCK_MONOTONIC);
  EXPECT_EQ(bus->receive(r, 300), sc::Wait::timeout);
  EXPECT_GE(now_ns(CLOCK_MONOTONIC) - t0, 290000000);
}

TEST(SocketCan, LinkDownKeepsTheSocketAndRecovers) {
  auto bus = open_bus();
  Peer p;
  sc::Received r;
  sh("ip link set vcan0 down");
  EXPECT_EQ(bus->receive(r, 300), sc::Wait::timeout);  // ENETDOWN is taken, not returned
  EXPECT_EQ(bus->state(), sc::LinkState::down);
  CanFrame f;
  f.id = 0x300;
  f.len = 1;
  EXPECT_FALSE(bus->send(f));
  EXPECT_EQ(bus->counters().tx_dropped_down, 1u);
  sh("ip link set vcan0 up");
  EXPECT_EQ(bus->receive(r, 300), sc::Wait::timeout);  // SIOCGIFFLAGS sees IFF_UP again
  EXPECT_EQ(bus->state(), sc::LinkState::up);
  // The peer's first write returns the link-down event the kernel left pending on its socket.
  EXPECT_FALSE(p.send(0x100, 3));
  EXPECT_EQ(errno, ENETDOWN);
  ASSERT_TRUE(p.send(0x100, 3));
  ASSERT_EQ(bus->receive(r, 1000), sc::Wait::frame);
  EXPECT_EQ(r.frame.len, 3);
  EXPECT_GE(bus->counters().link_down, 1u);
  EXPECT_GE(bus->counters().link_up, 1u);
  EXPECT_TRUE(bus->send(f));  // our socket's pending event was taken by receive()
}

TEST(SocketCan, DeletedInterfaceIsFoundAgainAndRebound) {
  auto bus = open_bus();
  sc::Received r;
  sh("ip link del vcan0");
  EXPECT_EQ(bus->receive(r, 300), sc::Wait::timeout);
  EXPECT_EQ(bus->state(), sc::LinkState::gone);
  CanFrame f;
  f.id = 0x300;
  f.len = 1;
  EXPECT_FALSE(bus->send(f));
  EXPECT_GE(bus->counters().tx_dropped_nodev, 1u);
  sh("ip link add dev vcan0 type vcan && ip link set up vcan0");
  EXPECT_EQ(bus->receive(r, 400), sc::Wait::timeout);
  EXPECT_EQ(bus->state(), sc::LinkState::up);
  EXPECT_EQ(bus->counters().gone, 1u);
  EXPECT_EQ(bus->counters().reopened, 1u);
  Peer p;  // on the new interface
  ASSERT_TRUE(p.send(0x100, 5));
  ASSERT_EQ(bus->receive(r, 1000), sc::Wait::frame);
  EXPECT_EQ(r.frame.len, 5);
  EXPECT_TRUE(bus->send(f));
}

// What the kernel had queued when the interface was deleted is still handed up, in order, before
// the bus is gone: a node that lags behind its bus loses none of it. The outputs it publishes
// meanwhile are dropped and counted, and do not close the old socket before it is read dry.
TEST(SocketCan, FramesQueuedBeforeDeletionAreStillRead) {
  auto bus = open_bus();
  {
    Peer p;
    for (uint8_t k = 0; k < 20; ++k) ASSERT_TRUE(p.send(0x100, 8, uint8_t(0x10 + k)));
  }
  sh("ip link del vcan0");
  sc::Received r;
  CanFrame out;
  out.id = 0x300;
  out.len = 1;
  for (uint8_t k = 0; k < 20; ++k) {
    ASSERT_EQ(bus->receive(r, 300), sc::Wait::frame) << "frame " << int(k);
    EXPECT_EQ(r.frame.data[0], uint8_t(0x10 + k)) << "in order";
    EXPECT_FALSE(bus->send(out));
  }
  EXPECT_EQ(bus->receive(r, 100), sc::Wait::timeout);  // read dry: the old socket is closed
  EXPECT_EQ(bus->state(), sc::LinkState::gone);
  EXPECT_EQ(bus->counters().rx_frames, 20u);
  EXPECT_EQ(bus->counters().gone, 1u);
  EXPECT_EQ(bus->counters().tx_dropped_nodev, 20u);
  sh("ip link add dev vcan0 type vcan && ip link set up vcan0");
  EXPECT_EQ(bus->receive(r, 400), sc::Wait::timeout);
  EXPECT_EQ(bus->state(), sc::LinkState::up);
  EXPECT_EQ(bus->counters().reopened, 1u);
}

TEST(SocketCan, OpenNamesTheInterfaceAndTheReason) {
  sc::Options o;
  o.interface = "nosuchcan0";
  std::string err;
  EXPECT_EQ(sc::Bus::open(o, err), nullptr);
  EXPECT_EQ(err, "nosuchcan0: no such interface (if_nametoindex): No such device");
  o.interface = "a-name-that-is-far-too-long";
  EXPECT_EQ(sc::Bus::open(o, err), nullptr);
  EXPECT_EQ(err, "interface name 'a-name-that-is-far-too-long' must have 1 to 15 characters");
}

}  // namespace
