// qsmf::node::Service (boards/linux/src/service.hpp): the sd_notify messages, read back from a
// unix datagram socket bound by the test as $NOTIFY_SOCKET, and the refusals of malformed
// variables. The live node's use of it is tested on vcan0 (test_node_service.py).
#include <gtest/gtest.h>
#include <stdlib.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cstddef>
#include <string>

#include "service.hpp"

namespace {

using qsmf::node::Service;

// An abstract-namespace datagram socket named after the test process, and the environment that
// points the node at it.
struct Listener {
  int fd = -1;
  std::string name = "@qsmf-test-notify-" + std::to_string(getpid());
  Listener() {
    fd = socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
    sockaddr_un sa{};
    sa.sun_family = AF_UNIX;
    name.copy(sa.sun_path, name.size());
    sa.sun_path[0] = '\0';
    const socklen_t len = socklen_t(offsetof(sockaddr_un, sun_path) + name.size());
    EXPECT_EQ(bind(fd, reinterpret_cast<sockaddr*>(&sa), len), 0);
    setenv("NOTIFY_SOCKET", name.c_str(), 1);
    unsetenv("WATCHDOG_USEC");
    unsetenv("WATCHDOG_PID");
  }
  ~Listener() {
    close(fd);
    unsetenv("NOTIFY_SOCKET");
    unsetenv("WATCHDOG_USEC");
    unsetenv("WATCHDOG_PID");
  }
  std::string next() {  // "" when nothing is there
    char buf[1024];
    const ssize_t n = recv(fd, buf, sizeof buf, 0);
    return n > 0 ? std::string(buf, size_t(n)) : std::string();
  }
};

TEST(Service, WithoutNotifySocketItSendsNothing) {
  unsetenv("NOTIFY_SOCKET");
  Service s;
  std::string err;
  ASSERT_TRUE(s.open_from_environment(err)) << err;
  EXPECT_FALSE(s.enabled());
  s.ready("x");
  s.tick(INT64_MAX - 1, "x");
  EXPECT_EQ(s.sent(), 0u);
  EXPECT_EQ(s.next_due_ns(), INT64_MAX);
}

TEST(Service, ReadyReloadStopping) {
  Listener l;
  Service s;
  std::string err;
  ASSERT_TRUE(s.open_from_environment(err)) << err;
  ASSERT_TRUE(s.enabled());
  s.ready("in 0");
  EXPECT_EQ(l.next(), "READY=1\nSTATUS=in 0");
  s.reloading();
  const std::string r = l.next();
  EXPECT_EQ(r.rfind("RELOADING=1\nMONOTONIC_USEC=", 0), 0u) << r;
  s.stopping();
  EXPECT_EQ(l.next().rfind("STOPPING=1\n", 0), 0u);
  EXPECT_EQ(s.sent(), 3u);
  EXPECT_EQ(s.dropped(), 0u);
}

TEST(Service, WatchdogAtHalfTheIntervalWithStatus) {
  Listener l;
  setenv("WATCHDOG_USEC", "400000", 1);
  Service s;
  std::string err;
  ASSERT_TRUE(s.open_from_environment(err)) << err;
  EXPECT_EQ(s.watchdog_interval_ns(), 400000000);
  const int64_t t = s.next_due_ns();
  EXPECT_FALSE(s.due(t - 1));
  s.tick(t - 1, "early");
  EXPECT_EQ(l.next(), "");
  ASSERT_TRUE(s.due(t));
  s.tick(t, "in 5 filtered 4");
  EXPECT_EQ(l.next(), "WATCHDOG=1\nSTATUS=in 5 filtered 4");
  EXPECT_EQ(s.next_due_ns(), t + 200000000);  // half of WATCHDOG_USEC, from when it was sent
}

TEST(Service, WatchdogOfAnotherProcessIsNotOurs) {
  Listener l;
  setenv("WATCHDOG_USEC", "400000", 1);
  setenv("WATCHDOG_PID", std::to_string(getpid() + 1).c_str(), 1);
  Service s;
  std::string err;
  ASSERT_TRUE(s.open_from_environment(err)) << err;
  EXPECT_EQ(s.watchdog_interval_ns(), 0);
  s.tick(s.next_due_ns(), "in 1");
  EXPECT_EQ(l.next(), "STATUS=in 1");  // status only, every second
}

TEST(Service, WatchdogPidOurs) {
  Listener l;
  setenv("WATCHDOG_USEC", "2000000", 1);
  setenv("WATCHDOG_PID", std::to_string(getpid()).c_str(), 1);
  Service s;
  std::string err;
  ASSERT_TRUE(s.open_from_environment(err)) << err;
  EXPECT_EQ(s.watchdog_interval_ns(), 2000000000);
}

TEST(Service, MalformedVariablesAreRefusedByName) {
  Listener l;
  struct Case {
    const char* var;
    const char* value;
    const char* says;
  };
  const Case cases[] = {
      {"WATCHDOG_USEC", "abc", "WATCHDOG_USEC='abc'"},
      {"WATCHDOG_USEC", "0", "WATCHDOG_USEC='0'"},
      {"WATCHDOG_USEC", "-5", "WATCHDOG_USEC='-5'"},
      {"WATCHDOG_USEC", "99999999999999999999999", "WATCHDOG_USEC='9"},
      {"NOTIFY_SOCKET", "relative/path", "NOTIFY_SOCKET='relative/path'"},
      {"NOTIFY_SOCKET", nullptr, "NOTIFY_SOCKET='/"},  // too long
  };
  for (const Case& c : cases) {
    setenv("NOTIFY_SOCKET", l.name.c_str(), 1);
    unsetenv("WATCHDOG_USEC");
    if (c.value != nullptr)
      setenv(c.var, c.value, 1);
    else
      setenv(c.var, ("/" + std::string(200, 'x')).c_str(), 1);
    Service s;
    std::string err;
    EXPECT_FALSE(s.open_from_environment(err)) << c.var;
    EXPECT_NE(err.find(c.says), std::string::npos) << err;
  }
  unsetenv("WATCHDOG_USEC");
  setenv("NOTIFY_SOCKET", l.name.c_str(), 1);
  setenv("WATCHDOG_USEC", "100000", 1);
  setenv("WATCHDOG_PID", "12x", 1);
  Service s;
  std::string err;
  EXPECT_FALSE(s.open_from_environment(err));
  EXPECT_NE(err.find("WATCHDOG_PID='12x'"), std::string::npos) << err;
}

TEST(Service, AListenerGoneIsCountedNotFatal) {
  std::string name;
  {
    Listener l;
    name = l.name;
  }
  setenv("NOTIFY_SOCKET", name.c_str(), 1);
  Service s;
  std::string err;
  ASSERT_TRUE(s.open_from_environment(err)) << err;
  s.ready("x");
  EXPECT_EQ(s.sent(), 0u);
  EXPECT_EQ(s.dropped(), 1u);
  unsetenv("NOTIFY_SOCKET");
}

}  // namespace
