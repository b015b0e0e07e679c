#pragma once
// qsmf::node::Service: what the node tells its service manager, over the sd_notify protocol
// (sd_notify(3)): one datagram per message on the AF_UNIX socket named by $NOTIFY_SOCKET (a path,
// or "@name" in the abstract namespace), "KEY=value" lines. Without $NOTIFY_SOCKET every call
// does nothing, so the node runs the same by hand, in tests and under systemd.
//   ready()            READY=1 once the bus socket is bound (Type=notify)
//   reloading()/ready() RELOADING=1 ... READY=1 around a SIGHUP reload
//   stopping()         STOPPING=1 when a stop was asked for
//   tick(now)          WATCHDOG=1 every half of $WATCHDOG_USEC (when $WATCHDOG_PID is unset or
//                      ours), and STATUS= with the frame counters at the same pace (every
//                      status_interval without a watchdog)
// Written here, not with libsystemd: the protocol is one sendto() per message, the node then
// needs no libsystemd at build or run time (the arm64 cross build has no arm64 libsystemd-dev),
// and nothing on the loop allocates or blocks (MSG_DONTWAIT; a full socket drops the message,
// as sd_notify does).
#include <stdint.h>

#include <string>

namespace qsmf::node {

class Service {
 public:
  // Reads $NOTIFY_SOCKET, $WATCHDOG_USEC and $WATCHDOG_PID. A malformed value is an error
  // (error says which variable and why) and the node should not start.
  bool open_from_environment(std::string& error);
  ~Service();

  bool enabled() const { return fd_ >= 0; }
  int64_t watchdog_interval_ns() const { return watchdog_ns_; }  // 0: no watchdog

  void ready(const char* status);
  void reloading();
  void stopping();
  // Monotonic nanoseconds at which tick() next has something to send (INT64_MAX: never).
  int64_t next_due_ns() const { return enabled() ? next_ns_ : INT64_MAX; }
  // Sends WATCHDOG=1 (if asked for) and STATUS=<status> when due; status is only formatted
  // (by the caller, into its own buffer) when this returns true from due().
  bool due(int64_t now_mono_ns) const { return enabled() && now_mono_ns >= next_ns_; }
  void tick(int64_t now_mono_ns, const char* status);

  // For the tests: every message sent, counted.
  uint64_t sent() const { return sent_; }
  uint64_t dropped() const { return dropped_; }

 private:
  bool send(const char* text);

  int fd_ = -1;
  char addr_[110] = {};  // sockaddr_un path (abstract: leading NUL), its length below
  unsigned addr_len_ = 0;
  int64_t watchdog_ns_ = 0;
  int64_t status_ns_ = 1000000000;  // STATUS= every second without a watchdog
  int64_t next_ns_ = INT64_MAX;
  uint64_t sent_ = 0, dropped_ = 0;
};

int64_t monotonic_coarse_ns();

}  // namespace qsmf::node
