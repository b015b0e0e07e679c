// qsmf::hal::socketcan::Bus::send under back-pressure, on a real vcan0 (run through tools/vcan/vcan-run).
// vcan never refuses a frame, so this executable interposes write(): while a test arms a plan,
// CAN_MTU-sized writes on a PF_CAN socket fail with the planned errno for the planned number of
// calls, then go to the real write (dlsym(RTLD_NEXT)). The backend is a static library linked
// into this executable, so its ::write binds to the definition below at link time. nanosleep is
// interposed the same way, only to record the pauses the backend asks for (it still sleeps):
// the doubling is checked on the requested values, never on the wall clock.
// Every test asserts the number of calls the interposer saw, so a bypassed interposer fails.
#include <dlfcn.h>
#include <gtest/gtest.h>
#include <linux/can.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <initializer_list>
#include <memory>
#include <string>
#include <vector>

#include "qsmf/hal/linux/socketcan.hpp"

namespace {

// One step of a plan: fail `count` calls with `err` (count < 0: every call from then on).
struct Step {
  int err = 0;
  int count = 0;
};

// The interposers read this from inside write()/nanosleep(): plain data guarded by `armed`
// (the tests are single-threaded; the atomic keeps the compiler from caching it across calls).
struct Plan {
  std::atomic<bool> armed{false};
  Step steps[4] = {};
  int n_steps = 0;
  int step = 0;       // the step now failing calls
  int done = 0;       // calls failed in that step
  int calls = 0;      // intercepted calls (failed + forwarded)
  int failed = 0;     // calls answered with -1
  int forwarded = 0;  // calls passed to the real write
  int fd = -1;        // the socket seen (-2: more than one)
  long pauses_us[64] = {};
  int n_pauses = 0;
};
Plan g_plan;

using write_fn = ssize_t (*)(int, const void*, size_t);
using nanosleep_fn = int (*)(const timespec*, timespec*);

template <typename Fn> Fn next_symbol(const char* name) {
  void* p = dlsym(RTLD_NEXT, name);
  if (p == nullptr) abort();  // no libc below us: nothing sensible to do in a write()
  Fn f;
  static_assert(sizeof f == sizeof p);
  std::memcpy(&f, &p, sizeof f);  // object to function pointer without a cast warning
  return f;
}

// A CAN socket, told apart from gtest's stdout/stderr (files, pipes, terminals) and the Bus's
// eventfd (not a socket): only sockets answer SO_DOMAIN.
bool is_can_socket(int fd) {
  int domain = -1;
  socklen_t len = sizeof domain;
  return getsockopt(fd, SOL_SOCKET, SO_DOMAIN, &domain, &len) == 0 && domain == PF_CAN;
}

// Decides one intercepted call: 0 forwards it, else the errno to fail it with.
int plan_next(int fd) {
  Plan& p = g_plan;
  ++p.calls;
  p.fd = p.fd == -1 || p.fd == fd ? fd : -2;
  while (p.step < p.n_steps) {
    const Step& s = p.steps[p.step];
    if (s.count < 0 || p.done < s.count) {
      ++p.done;
      ++p.failed;
      return s.err;
    }
    ++p.step;
    p.done = 0;
  }
  ++p.forwarded;
  return 0;
}

}  // namespace

extern "C" ssize_t write(int fd, const void* buf, size_t n) {
  static const write_fn real = next_symbol<write_fn>("write");
  if (g_plan.armed.load(std::memory_order_relaxed) && n == CAN_MTU && is_can_socket(fd)) {
    if (const int err = plan_next(fd); err != 0) {
      errno = err;
      return -1;
    }
  }
  return real(fd, buf, n);
}

extern "C" int nanosleep(const timespec* req, timespec* rem) {
  static const nanosleep_fn real = next_symbol<nanosleep_fn>("nanosleep");
  Plan& p = g_plan;
  if (p.armed.load(std::memory_order_relaxed) && req != nullptr && p.n_pauses < 64)
    p.pauses_us[p.n_pauses++] = long(req->tv_sec) * 1000000 + req->tv_nsec / 1000;
  return real(req, rem);
}

namespace {

namespace sc = qsmf::hal::socketcan;
using qsmf::hal::CanFrame;

void arm(std::initializer_list<Step> steps) {
  Plan& p = g_plan;
  p.armed.store(false);
  p.n_steps = 0;
  for (const Step& s : steps) p.steps[p.n_steps++] = s;
  p.step = p.done = p.calls = p.failed = p.forwarded = p.n_pauses = 0;
  p.fd = -1;
  p.armed.store(true);
}
void disarm() { g_plan.armed.store(false); }

// The pauses send() asks for after `retries` ENOBUFS/EAGAIN: first, 2*first, 4*first, ...
std::vector<long> doubling(long first_us, int retries) {
  std::vector<long> v;
  for (int i = 0; i < retries; ++i) v.push_back(first_us << i);
  return v;
}
std::vector<long> recorded_pauses() {
  return {g_plan.pauses_us, g_plan.pauses_us + g_plan.n_pauses};
}

// Another node on vcan0 that receives the Bus's output identifiers (0x2xx), and never writes.
struct Listener {
  int s = -1;
  Listener() {
    s = socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK, CAN_RAW);
    can_filter flt{0x200, 0x700 | CAN_EFF_FLAG | CAN_RTR_FLAG};
    setsockopt(s, SOL_CAN_RAW, CAN_RAW_FILTER, &flt, sizeof flt);
    sockaddr_can a{};
    a.can_family = AF_CAN;
    a.can_ifindex = int(if_nametoindex("vcan0"));
    ok = s >= 0 && bind(s, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
  }
  ~Listener() { close(s); }
  Listener(const Listener&) = delete;
  Listener& operator=(const Listener&) = delete;
  // The next frame within timeout_ms; false if none (a timeout is an absence, never a measure).
  bool next(can_frame& out, int timeout_ms) {
    pollfd p{s, POLLIN, 0};
    if (poll(&p, 1, timeout_ms) != 1) return false;
    return read(s, &out, sizeof out) == ssize_t(CAN_MTU);
  }
  bool ok = false;
};

CanFrame frame(uint32_t id, uint8_t seed) {
  CanFrame f;
  f.id = id;
  f.len = 8;
  for (int i = 0; i < 8; ++i) f.data[i] = uint8_t(seed + 17 * i);
  return f;
}

// The listener's next frame is exactly f.
void expect_arrives(Listener& l, const CanFrame& f) {
  can_frame got{};
  ASSERT_TRUE(l.next(got, 2000)) << "frame 0x" << std::hex << f.id << " never arrived";
  EXPECT_EQ(got.can_id, f.id);
  ASSERT_EQ(got.len, f.len);
  EXPECT_EQ(std::memcmp(got.data, f.data, f.len), 0);
}

void expect_nothing_more(Listener& l) {
  can_frame got{};
  EXPECT_FALSE(l.next(got, 200)) << "unexpected frame 0x" << std::hex << got.can_id;
}

std::unique_ptr<sc::Bus> open_bus(int retries, int pause_us = 50) {
  sc::Options o;
  o.consume = {{0x100, false}};
  o.enobufs_retries = retries;
  o.enobufs_pause_us = pause_us;
  std::string err;
  auto b = sc::Bus::open(o, err);
  EXPECT_NE(b, nullptr) << err;
  return b;
}

struct Fixture : ::testing::Test {
  void TearDown() override { disarm(); }
};

// Back-pressure errno under test: ENOBUFS (a full qdisc/driver queue) and EAGAIN (a full socket
// send buffer on a non-blocking socket) must be handled alike.
struct BackPressure : Fixture, ::testing::WithParamInterface<int> {};

TEST_P(BackPressure, FewerThanTheRetriesThenSuccessSendsOnce) {
  const int err = GetParam();
  Listener l;
  ASSERT_TRUE(l.ok);
  auto bus = open_bus(8);
  ASSERT_NE(bus, nullptr);
  for (int k : {1, 3, 7}) {
    SCOPED_TRACE("k = " + std::to_string(k));
    const sc::Counters before = bus->counters();
    const CanFrame f = frame(0x200 + uint32_t(k), uint8_t(k));
    arm({{err, k}});
    const bool sent = bus->send(f);
    disarm();
    EXPECT_TRUE(sent);
    EXPECT_EQ(g_plan.calls, k + 1);
    EXPECT_EQ(g_plan.failed, k);
    EXPECT_EQ(g_plan.forwarded, 1);
    EXPECT_GE(g_plan.fd, 0) << "writes on more than one CAN socket";
    EXPECT_EQ(recorded_pauses(), doubling(50, k));
    const sc::Counters& c = bus->counters();
    EXPECT_EQ(c.tx_retries - before.tx_retries, uint64_t(k));
    EXPECT_EQ(c.tx_frames - before.tx_frames, 1u);
    EXPECT_EQ(c.tx_dropped(), 0u);
    expect_arrives(l, f);
  }
  expect_nothing_more(l);  // each frame exactly once
  EXPECT_EQ(bus->state(), sc::LinkState::up);
}

// The boundary: failures on all but the last allowed call still send.
TEST_P(BackPressure, ExactlyTheRetriesThenSuccessSends) {
  Listener l;
  ASSERT_TRUE(l.ok);
  auto bus = open_bus(5, 10);
  ASSERT_NE(bus, nullptr);
  const CanFrame f = frame(0x210, 0x31);
  arm({{GetParam(), 5}});
  const bool sent = bus->send(f);
  disarm();
  EXPECT_TRUE(sent);
  EXPECT_EQ(g_plan.calls, 6);
  EXPECT_EQ(g_plan.forwarded, 1);
  EXPECT_EQ(recorded_pauses(), doubling(10, 5));
  EXPECT_EQ(bus->counters().tx_retries, 5u);
  EXPECT_EQ(bus->counters().tx_frames, 1u);
  EXPECT_EQ(bus->counters().tx_dropped_nobufs, 0u);
  expect_arrives(l, f);
  expect_nothing_more(l);
}

TEST_P(BackPressure, ForeverIsDroppedAfterTheRetriesAndTheBusStillWorks) {
  Listener l;
  ASSERT_TRUE(l.ok);
  auto bus = open_bus(8);
  ASSERT_NE(bus, nullptr);
  const CanFrame lost = frame(0x220, 0x40);
  arm({{GetParam(), -1}});
  const bool sent = bus->send(lost);
  disarm();
  EXPECT_FALSE(sent);
  EXPECT_EQ(g_plan.calls, 9);  // the first call and 8 retries
  EXPECT_EQ(g_plan.forwarded, 0);
  EXPECT_EQ(recorded_pauses(), doubling(50, 8));  // 50 us .. 6.4 ms
  const sc::Counters& c = bus->counters();
  EXPECT_EQ(c.tx_retries, 8u);
  EXPECT_EQ(c.tx_dropped_nobufs, 1u);
  EXPECT_EQ(c.tx_dropped(), 1u);
  EXPECT_EQ(c.tx_frames, 0u);
  EXPECT_EQ(bus->state(), sc::LinkState::up);
  // Not broken: the next send (no back-pressure) goes out, and it is the first frame the
  // listener sees, so the dropped one never reached the bus.
  const CanFrame next = frame(0x221, 0x50);
  arm({});
  EXPECT_TRUE(bus->send(next));
  disarm();
  EXPECT_EQ(g_plan.calls, 1);
  EXPECT_EQ(g_plan.forwarded, 1);
  EXPECT_EQ(c.tx_frames, 1u);
  EXPECT_EQ(c.tx_retries, 8u);
  EXPECT_EQ(c.tx_dropped_nobufs, 1u);
  expect_arrives(l, next);
  expect_nothing_more(l);
}

TEST_P(BackPressure, ZeroRetriesDropsAtOnce) {
  Listener l;
  ASSERT_TRUE(l.ok);
  auto bus = open_bus(0);
  ASSERT_NE(bus, nullptr);
  arm({{GetParam(), 1}});  // one failure only: a retry would have succeeded
  const bool sent = bus->send(frame(0x230, 0x60));
  disarm();
  EXPECT_FALSE(sent);
  EXPECT_EQ(g_plan.calls, 1);
  EXPECT_EQ(g_plan.n_pauses, 0);
  EXPECT_EQ(bus->counters().tx_retries, 0u);
  EXPECT_EQ(bus->counters().tx_dropped_nobufs, 1u);
  EXPECT_EQ(bus->counters().tx_frames, 0u);
  const CanFrame next = frame(0x231, 0x70);
  arm({});
  EXPECT_TRUE(bus->send(next));
  disarm();
  EXPECT_EQ(g_plan.calls, 1);
  expect_arrives(l, next);
  expect_nothing_more(l);
}

// One plan mixing both: the retry budget is shared, not per errno.
TEST_F(Fixture, EnobufsAndEagainShareOneRetryBudget) {
  auto bus = open_bus(4);
  ASSERT_NE(bus, nullptr);
  arm({{ENOBUFS, 2}, {EAGAIN, -1}});
  EXPECT_FALSE(bus->send(frame(0x240, 0)));
  disarm();
  EXPECT_EQ(g_plan.calls, 5);
  EXPECT_EQ(bus->counters().tx_retries, 4u);
  EXPECT_EQ(bus->counters().tx_dropped_nobufs, 1u);
}

INSTANTIATE_TEST_SUITE_P(Errno, BackPressure, ::testing::Values(ENOBUFS, EAGAIN),
                         [](const ::testing::TestParamInfo<int>& i) {
                           return std::string(i.param == ENOBUFS ? "ENOBUFS" : "EAGAIN");
                         });

// EINTR: the write did nothing and is simply made again, without a pause, a retry or a drop.
TEST_F(Fixture, EintrIsRetriedWithoutCountingARetryOrADrop) {
  Listener l;
  ASSERT_TRUE(l.ok);
  auto bus = open_bus(0);  // even with no back-pressure retries allowed
  ASSERT_NE(bus, nullptr);
  const CanFrame f = frame(0x250, 0x80);
  arm({{EINTR, 3}});
  const bool sent = bus->send(f);
  disarm();
  EXPECT_TRUE(sent);
  EXPECT_EQ(g_plan.calls, 4);
  EXPECT_EQ(g_plan.forwarded, 1);
  EXPECT_EQ(g_plan.n_pauses, 0);
  EXPECT_EQ(bus->counters().tx_retries, 0u);
  EXPECT_EQ(bus->counters().tx_dropped(), 0u);
  EXPECT_EQ(bus->counters().tx_frames, 1u);
  expect_arrives(l, f);
  expect_nothing_more(l);
}

// Interrupted calls must not use up the ENOBUFS retry budget either.
TEST_F(Fixture, EintrDoesNotShortenTheBackPressureRetries) {
  auto bus = open_bus(4, 10);
  ASSERT_NE(bus, nullptr);
  arm({{EINTR, 3}, {ENOBUFS, -1}});
  EXPECT_FALSE(bus->send(frame(0x260, 0)));
  disarm();
  EXPECT_EQ(g_plan.calls, 3 + 5);  // 3 interrupted, then the first call and 4 retries
  EXPECT_EQ(recorded_pauses(), doubling(10, 4));
  EXPECT_EQ(bus->counters().tx_retries, 4u);
  EXPECT_EQ(bus->counters().tx_dropped_nobufs, 1u);
  // And interleaved: EINTR between back-pressure failures is not a retry either.
  arm({{ENOBUFS, 1}, {EINTR, 2}, {ENOBUFS, 3}});
  EXPECT_TRUE(bus->send(frame(0x261, 0)));
  disarm();
  EXPECT_EQ(g_plan.calls, 1 + 2 + 3 + 1);
  EXPECT_EQ(bus->counters().tx_retries, 4u + 4u);
  EXPECT_EQ(bus->counters().tx_frames, 1u);
}

// The interposer itself: it leaves non-CAN writes alone even while armed (gtest's output, the
// Bus's eventfd in wake()), and forwards CAN writes when the plan is empty.
TEST_F(Fixture, InterposerTouchesOnlyCanMtuWritesOnCanSockets) {
  int pipefd[2];
  ASSERT_EQ(pipe(pipefd), 0);
  auto bus = open_bus(8);
  ASSERT_NE(bus, nullptr);
  arm({{ENOBUFS, -1}});
  char buf[CAN_MTU] = {};
  const ssize_t to_pipe = write(pipefd[1], buf, sizeof buf);
  bus->wake();  // an 8-byte ::write on the eventfd
  disarm();
  EXPECT_EQ(to_pipe, ssize_t(sizeof buf));
  EXPECT_EQ(g_plan.calls, 0);
  sc::Received r;
  EXPECT_EQ(bus->receive(r, 0), sc::Wait::shutdown);  // the eventfd write went through
  close(pipefd[0]);
  close(pipefd[1]);
}

}  // namespace
