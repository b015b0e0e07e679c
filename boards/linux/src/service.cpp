#include "service.hpp"

#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <time.h>
#include <unistd.h>

#include <climits>
#include <cstddef>

namespace qsmf::node {

int64_t monotonic_coarse_ns() {
  // The coarse clock (a few ms resolution) is enough for a watchdog of seconds and costs a
  // memory read, so the loop can look at it on every pass without a system call.
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC_COARSE, &ts);
  return int64_t(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}

namespace {

// A decimal unsigned number, nothing else; false if malformed or out of range.
bool parse_u64(const char* s, uint64_t& out) {
  if (s == nullptr || *s == '\0') return false;
  uint64_t v = 0;
  for (const char* p = s; *p != '\0'; ++p) {
    if (*p < '0' || *p > '9') return false;
    const uint64_t d = uint64_t(*p - '0');
    if (v > (UINT64_MAX - d) / 10) return false;
    v = v * 10 + d;
  }
  out = v;
  return true;
}

}  // namespace

bool Service::open_from_environment(std::string& error) {
  const char* path = getenv("NOTIFY_SOCKET");
  if (path == nullptr || *path == '\0') return true;  // not run by a service manager
  sockaddr_un sa{};
  const size_t n = strlen(path);
  if ((path[0] != '/' && path[0] != '@') || n >= sizeof sa.sun_path) {
    error = "NOTIFY_SOCKET='" + std::string(path) +
            "': expected an absolute socket path or @abstract-name shorter than " +
            std::to_string(sizeof sa.sun_path) + " bytes";
    return false;
  }
  uint64_t usec = 0;
  const char* wd = getenv("WATCHDOG_USEC");
  if (wd != nullptr) {
    if (!parse_u64(wd, usec) || usec == 0 || usec > uint64_t(INT64_MAX / 1000)) {
      error =
          "WATCHDOG_USEC='" + std::string(wd) + "': expected a whole number of microseconds > 0";
      return false;
    }
    const char* pid = getenv("WATCHDOG_PID");
    uint64_t p = 0;
    if (pid != nullptr && !parse_u64(pid, p)) {
      error = "WATCHDOG_PID='" + std::string(pid) + "': expected a process id";
      return false;
    }
    if (pid != nullptr && p != uint64_t(getpid())) usec = 0;  // the watchdog is another process's
  }
  memcpy(addr_, path, n);
  if (addr_[0] == '@') addr_[0] = '\0';  // abstract namespace
  addr_len_ = unsigned(offsetof(sockaddr_un, sun_path) + n);
  fd_ = socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd_ < 0) {
    error = std::string("socket(AF_UNIX) for NOTIFY_SOCKET: ") + strerror(errno);
    return false;
  }
  watchdog_ns_ = int64_t(usec) * 1000;
  next_ns_ = monotonic_coarse_ns() + (watchdog_ns_ > 0 ? watchdog_ns_ / 2 : status_ns_);
  return true;
}

Service::~Service() {
  if (fd_ >= 0) close(fd_);
}

bool Service::send(const char* text) {
  if (fd_ < 0) return false;
  sockaddr_un sa{};
  sa.sun_family = AF_UNIX;
  memcpy(sa.sun_path, addr_, addr_len_ - offsetof(sockaddr_un, sun_path));
  const ssize_t r = sendto(fd_, text, strlen(text), MSG_DONTWAIT | MSG_NOSIGNAL,
                           reinterpret_cast<const sockaddr*>(&sa), socklen_t(addr_len_));
  if (r < 0) {
    ++dropped_;
    return false;
  }
  ++sent_;
  return true;
}

void Service::ready(const char* status) {
  char msg[512];
  snprintf(msg, sizeof msg, "READY=1\nSTATUS=%s", status);
  send(msg);
}

void Service::reloading() {
  char msg[96];
  snprintf(msg, sizeof msg, "RELOADING=1\nMONOTONIC_USEC=%lld",
           static_cast<long long>(monotonic_coarse_ns() / 1000));
  send(msg);
}

void Service::stopping() { send("STOPPING=1\nSTATUS=stopping: reading the frames still queued"); }

void Service::tick(int64_t now_mono_ns, const char* status) {
  if (!due(now_mono_ns)) return;
  char msg[512];
  snprintf(msg, sizeof msg, "%sSTATUS=%s", watchdog_ns_ > 0 ? "WATCHDOG=1\n" : "", status);
  send(msg);
  next_ns_ = now_mono_ns + (watchdog_ns_ > 0 ? watchdog_ns_ / 2 : status_ns_);
}

}  // namespace qsmf::node
