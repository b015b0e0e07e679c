// The per-frame path allocates nothing after start-up: a counting global operator new is armed
// after a warm-up, and 100 000 more frames (valid, malformed, with status and stale ticks) go
// through the node. Built twice: without QSMF_ALLOC_LIVE the frames come from memory and the
// outputs go to a candump LogWriter (the --replay / --log path); with it (run through vcan-run)
// they are sent on vcan0 by a second socket and go through hal::socketcan::Bus::receive and send, the
// live path of qsmf-node.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <fstream>
#include <new>
#include <string>

#include "config.hpp"
#include "node.hpp"
#include "qsmf/hal/encode.hpp"
#include "qsmf/hal/host/candump_log.hpp"
#ifdef QSMF_ALLOC_LIVE
#include <linux/can.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/socket.h>
#include <unistd.h>

#include "qsmf/hal/linux/socketcan.hpp"
#endif

namespace {
std::atomic<bool> g_armed{false};
std::atomic<long> g_allocs{0};
void* counted(std::size_t n) {
  if (g_armed.load(std::memory_order_relaxed)) g_allocs.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
}  // namespace

void* operator new(std::size_t n) { return counted(n); }
void* operator new[](std::size_t n) { return counted(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  if (g_armed.load(std::memory_order_relaxed)) g_allocs.fetch_add(1, std::memory_order_relaxed);
  return std::malloc(n == 0 ? 1 : n);
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace {

using qsmf::hal::CanFrame;

struct Frames {
  uint32_t count = 0x7FFFFF00u;
  uint8_t alive_e = 0, alive_u = 0;
  uint32_t k = 0;
  // The k-th frame of a stream of encoder and ultrasonic frames with every 97th one broken.
  CanFrame next() {
    ++k;
    if (k % 10 == 0) {
      qsmf::hal::UltrasonicMsg m;
      m.echo_us = (k % 70 == 0) ? qsmf::hal::no_echo : uint16_t(2000 + k % 300);
      m.timestamp_us = uint16_t(k * 1000u);
      m.alive = alive_u++;
      return qsmf::hal::encode(qsmf::hal::default_ultrasonic_id, m);
    }
    qsmf::hal::EncoderMsg m;
    count += 7u + k % 5u;
    m.count = count;
    m.timestamp_us = uint16_t(k * 1000u);
    m.alive = alive_e++;
    CanFrame f = qsmf::hal::encode(qsmf::hal::default_encoder_id, m);
    if (k % 97 == 0) f.data[7] ^= 0x10;  // bad CRC
    if (k % 89 == 0) f.len = 5;          // wrong length
    return f;
  }
};

std::unique_ptr<qsmf::node::Node> make_node() {
  qsmf::node::NodeConfig cfg;
  std::string err;
  EXPECT_TRUE(qsmf::node::load_config(QSMF_EXAMPLE_CONF, cfg, err)) << err;
  cfg.status_period_ms = 10;  // status bursts often, so they are on the measured path too
  auto n = qsmf::node::Node::create(cfg, QSMF_EXAMPLE_CONF, err);
  EXPECT_NE(n, nullptr) << err;
  return n;
}

// Writes what the node emits as candump log lines (the --write / --log path).
struct LogSink final : qsmf::node::Sink {
  qsmf::hal::LogWriter& w;
  long n = 0;
  explicit LogSink(qsmf::hal::LogWriter& lw) : w(lw) {}
  void emit(const CanFrame& f, int64_t t) override {
    uint64_t s = 0;
    uint32_t us = 0;
    qsmf::hal::LogWriter::split_ns(uint64_t(t), s, us);
    w.write(s, us, "vcan0", f);
    ++n;
  }
};

#ifndef QSMF_ALLOC_LIVE
TEST(NodeAlloc, PerFramePathAllocatesNothingAfterStartup) {
  auto node = make_node();
  ASSERT_NE(node, nullptr);
  std::ofstream devnull("/dev/null");
  qsmf::hal::LogWriter w(devnull);
  LogSink sink(w);
  Frames gen;
  int64_t t = 1700000000LL * 1000000000LL;
  node->start(t);
  for (int i = 0; i < 1000; ++i, t += 1000000) {  // warm-up: buffers reach their size
    node->on_tick(t, sink);
    node->on_frame(gen.next(), t, sink);
  }
  g_armed = true;
  for (int i = 0; i < 100000; ++i, t += 1000000) {
    node->on_tick(t, sink);
    node->on_frame(gen.next(), t, sink);
    if (i % 5000 == 0) t += 200000000;  // 200 ms silences: stale outputs
  }
  g_armed = false;
  EXPECT_EQ(g_allocs.load(), 0) << "allocations on the per-frame path";
  EXPECT_TRUE(node->counters().balanced());
  EXPECT_GT(node->counters().rejected_total(), 1000u);
  EXPECT_GT(node->counters().stale, 0u);
  EXPECT_GT(node->counters().status, 1000u);
  EXPECT_GT(sink.n, 100000);
}

TEST(NodeAlloc, TheCounterSeesAllocations) {  // the test above could not pass by accident
  g_allocs = 0;
  g_armed = true;
  std::string* s = new std::string(100, 'x');
  g_armed = false;
  delete s;
  EXPECT_GE(g_allocs.load(), 1);
  g_allocs = 0;
}
#else
struct BusSink final : qsmf::node::Sink {
  qsmf::hal::socketcan::Bus& bus;
  LogSink& log;
  BusSink(qsmf::hal::socketcan::Bus& b, LogSink& l) : bus(b), log(l) {}
  void emit(const CanFrame& f, int64_t t) override {
    bus.send(f);
    log.emit(f, t);
  }
};

int sender_socket() {
  const int s = socket(PF_CAN, SOCK_RAW, CAN_RAW);
  if (s < 0) return -1;
  setsockopt(s, SOL_CAN_RAW, CAN_RAW_FILTER, nullptr, 0);  // send-only
  sockaddr_can a{};
  a.can_family = AF_CAN;
  a.can_ifindex = int(if_nametoindex("vcan0"));
  if (bind(s, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) return -1;
  return s;
}

bool send_raw(int s, const CanFrame& f) {
  can_frame c{};
  c.can_id = qsmf::hal::pack_can_id(f);
  c.len = f.len;
  for (int i = 0; i < f.len; ++i) c.data[i] = f.data[i];
  return write(s, &c, CAN_MTU) == ssize_t(CAN_MTU);
}

TEST(NodeAllocLive, ReceiveFilterPublishOnVcanAllocatesNothing) {
  auto node = make_node();
  ASSERT_NE(node, nullptr);
  qsmf::hal::socketcan::Options o;
  o.interface = "vcan0";
  o.consume = node->input_ids();
  o.own_outputs = node->output_ids();
  o.rcvbuf_bytes = 1 << 22;
  std::string err;
  auto bus = qsmf::hal::socketcan::Bus::open(o, err);
  ASSERT_NE(bus, nullptr) << err;
  const int tx = sender_socket();
  ASSERT_GE(tx, 0) << "cannot open a sender socket on vcan0";
  std::ofstream devnull("/dev/null");
  qsmf::hal::LogWriter w(devnull);
  LogSink log(w);
  BusSink sink(*bus, log);
  Frames gen;
  qsmf::hal::socketcan::Received rx;
  node->start(0);
  long got = 0;
  // Sends a chunk, then reads until the chunk is in (the queue never overflows).
  auto run = [&](int chunks) {
    for (int c = 0; c < chunks; ++c) {
      for (int i = 0; i < 100; ++i) ASSERT_TRUE(send_raw(tx, gen.next()));
      for (int i = 0; i < 100; ++i) {
        ASSERT_EQ(bus->receive(rx, 2000), qsmf::hal::socketcan::Wait::frame);
        node->on_frame(rx.frame, rx.kernel_ns, sink);
        node->on_tick(rx.kernel_ns, sink);
        ++got;
      }
    }
  };
  run(10);  // warm-up
  g_armed = true;
  run(1000);
  g_armed = false;
  close(tx);
  EXPECT_EQ(g_allocs.load(), 0) << "allocations on the live per-frame path";
  EXPECT_EQ(got, 101000);
  EXPECT_EQ(bus->counters().rx_overflow, 0u);
  EXPECT_EQ(bus->counters().rx_frames, uint64_t(got));
  EXPECT_GT(bus->counters().tx_frames, 90000u);
  EXPECT_TRUE(node->counters().balanced());
}
#endif

}  // namespace
