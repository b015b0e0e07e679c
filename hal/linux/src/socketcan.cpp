// SocketCAN backend: see socketcan.hpp for the hygiene list this follows.
#include "qsmf/hal/linux/socketcan.hpp"

#include <errno.h>
#include <fcntl.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <stdio.h>
#include <string.h>
#include <sys/eventfd.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include <atomic>
#include <cstring>

namespace qsmf::hal::socketcan {

namespace {

int64_t monotonic_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return int64_t(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}

void sleep_us(int us) {
  timespec ts{us / 1000000, long(us % 1000000) * 1000};
  while (nanosleep(&ts, &ts) != 0 && errno == EINTR) {}
}

// The kernel filter for one consumed identifier: exact id, exact format, no remote frames.
can_filter filter_for(hal::FrameId id) {
  can_filter f{};
  if (id.extended) {
    f.can_id = (id.id & CAN_EFF_MASK) | CAN_EFF_FLAG;
    f.can_mask = CAN_EFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG;
  } else {
    f.can_id = id.id & CAN_SFF_MASK;
    f.can_mask = CAN_SFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG;
  }
  return f;
}

// The error classes of hal/error_class.hpp are the kernel's bits.
constexpr bool error_classes_match_kernel() {
  constexpr uint32_t kernel[hal::error_class_count] = {
      CAN_ERR_TX_TIMEOUT, CAN_ERR_LOSTARB, CAN_ERR_CRTL,     CAN_ERR_PROT,      CAN_ERR_TRX,
      CAN_ERR_ACK,        CAN_ERR_BUSOFF,  CAN_ERR_BUSERROR, CAN_ERR_RESTARTED, CAN_ERR_CNT};
  for (uint8_t b = 0; b < hal::error_class_count; ++b)
    if (hal::error_classes[b].bit != kernel[b]) return false;
  return true;
}
static_assert(error_classes_match_kernel(),
              "hal/error_class.hpp must list the CAN_ERR_* class bits of linux/can/error.h");

// What one recvmsg's control messages carry.
struct Control {
  int64_t kernel_ns = 0;  // SO_TIMESTAMPNS; 0 if the kernel gave none
  bool have_overflow = false;
  uint32_t overflow = 0;  // SO_RXQ_OVFL: the socket's cumulative drop counter
};

Control read_control(msghdr& msg) {
  Control ctl;
  for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
    if (c->cmsg_level != SOL_SOCKET) continue;
    if (c->cmsg_type == SO_TIMESTAMPNS) {
      timespec t{};
      std::memcpy(&t, CMSG_DATA(c), sizeof t);
      ctl.kernel_ns = int64_t(t.tv_sec) * 1000000000 + t.tv_nsec;
    } else if (c->cmsg_type == SO_RXQ_OVFL) {
      std::memcpy(&ctl.overflow, CMSG_DATA(c), sizeof ctl.overflow);
      ctl.have_overflow = true;
    }
  }
  return ctl;
}

// One recvmsg without waiting: the bytes read (or -1 with errno) and, on success, the control
// messages.
ssize_t receive_one(int fd, canfd_frame& raw, Control& ctl) {
  iovec iov{&raw, sizeof raw};
  alignas(cmsghdr) char control[CMSG_SPACE(sizeof(timespec)) + CMSG_SPACE(sizeof(uint32_t))];
  msghdr msg{};
  msg.msg_iov = &iov;
  msg.msg_iovlen = 1;
  msg.msg_control = control;
  msg.msg_controllen = sizeof control;
  const ssize_t got = recvmsg(fd, &msg, MSG_DONTWAIT);
  if (got >= 0) ctl = read_control(msg);
  return got;
}

// Exactly CAN_MTU or CANFD_MTU bytes with a length that fits: false for anything else.
bool to_can_frame(const canfd_frame& raw, ssize_t got, hal::CanFrame& f) {
  const bool fd_frame = got == ssize_t(CANFD_MTU);
  if ((got != ssize_t(CAN_MTU) && !fd_frame) ||
      raw.len > (fd_frame ? CANFD_MAX_DLEN : CAN_MAX_DLEN))
    return false;
  f = hal::CanFrame{};
  hal::unpack_can_id(raw.can_id, f);
  f.fd = fd_frame;
  f.fd_flags = fd_frame ? uint8_t(raw.flags & (CANFD_BRS | CANFD_ESI)) : 0;
  f.len = raw.len;
  std::memcpy(f.data, raw.data, raw.len);
  return true;
}

}  // namespace

Wait Bus::wait_of(Step s) {
  switch (s) {
    case Step::timeout: return Wait::timeout;
    case Step::shutdown: return Wait::shutdown;
    case Step::read:
    case Step::again:
    case Step::failed: break;
  }
  return Wait::failed;
}

const char* to_string(LinkState s) {
  switch (s) {
    case LinkState::up: return "up";
    case LinkState::down: return "down";
    case LinkState::gone: return "gone";
  }
  return "unknown";
}

Bus::Bus(const Options& opt) : opt_(opt) {}

Bus::~Bus() {
  close_socket();
  if (efd_ >= 0) close(efd_);
}

std::unique_ptr<Bus> Bus::open(const Options& opt, std::string& error) {
  if (opt.interface.empty() || opt.interface.size() >= IFNAMSIZ) {
    error = "interface name '" + opt.interface + "' must have 1 to " +
            std::to_string(IFNAMSIZ - 1) + " characters";
    return nullptr;
  }
  std::unique_ptr<Bus> b(new Bus(opt));
  b->efd_ = eventfd(0, EFD_CLOEXEC | EFD_NONBLOCK);
  if (b->efd_ < 0) {
    error = std::string("eventfd: ") + strerror(errno);
    return nullptr;
  }
  if (!b->open_socket(&error)) return nullptr;
  return b;
}

bool Bus::open_socket(std::string* error) {
  const std::string& name = opt_.interface;
  auto bad = [&](const std::string& what, int err) {
    if (error) *error = name + ": " + what + ": " + strerror(err);
    if (fd_ >= 0) {
      ::close(fd_);
      fd_ = -1;
    }
    return false;
  };
  fd_ = socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd_ < 0) {
    const int e = errno;
    if (e == EAFNOSUPPORT)
      return bad(
          "socket(PF_CAN, SOCK_RAW, CAN_RAW) (this kernel has no CAN support: load can and "
          "can-raw, or run inside tools/vcan/vcan-run)",
          e);
    return bad("socket(PF_CAN, SOCK_RAW, CAN_RAW)", e);
  }
  std::vector<can_filter> filters;
  filters.reserve(opt_.consume.size());
  for (const hal::FrameId& id : opt_.consume) filters.push_back(filter_for(id));
  // An empty list (nullptr, 0) receives nothing: the send-only socket of the hygiene list.
  if (setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_FILTER, filters.empty() ? nullptr : filters.data(),
                 socklen_t(filters.size() * sizeof(can_filter))) != 0)
    return bad("setsockopt(CAN_RAW_FILTER)", errno);
  const can_err_mask_t err_mask = opt_.error_frames ? CAN_ERR_MASK : 0;
  if (setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof err_mask) != 0)
    return bad("setsockopt(CAN_RAW_ERR_FILTER)", errno);
  if (opt_.fd) {
    const int on = 1;
    if (setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &on, sizeof on) != 0)
      return bad("setsockopt(CAN_RAW_FD_FRAMES)", errno);
  }
  const int on = 1;
  if (setsockopt(fd_, SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof on) != 0)
    return bad("setsockopt(SO_TIMESTAMPNS)", errno);
  if (setsockopt(fd_, SOL_SOCKET, SO_RXQ_OVFL, &on, sizeof on) != 0)
    return bad("setsockopt(SO_RXQ_OVFL)", errno);
  if (opt_.rcvbuf_bytes > 0) {
    const int sz = opt_.rcvbuf_bytes;
    rcvbuf_forced_ = setsockopt(fd_, SOL_SOCKET, SO_RCVBUFFORCE, &sz, sizeof sz) == 0;
    if (!rcvbuf_forced_ && setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &sz, sizeof sz) != 0)
      return bad("setsockopt(SO_RCVBUF)", errno);
  }
  socklen_t got_len = sizeof rcvbuf_got_;
  if (getsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &rcvbuf_got_, &got_len) != 0) rcvbuf_got_ = 0;
  const unsigned idx = if_nametoindex(name.c_str());
  if (idx == 0) {
    const int e = errno;
    return bad(e == ENODEV ? "no such interface (if_nametoindex)" : "if_nametoindex", e);
  }
  if (opt_.fd) {
    // CAN_RAW_FD_FRAMES is accepted on any interface, but an FD frame written to one whose MTU
    // is CAN_MTU fails with EINVAL at the first send: refuse it here, naming the fix.
    ifreq ifr{};
    memcpy(ifr.ifr_name, name.c_str(), name.size() + 1);
    if (ioctl(fd_, SIOCGIFMTU, &ifr) != 0) return bad("ioctl(SIOCGIFMTU)", errno);
    if (ifr.ifr_mtu != int(CANFD_MTU)) {
      if (error)
        *error = name + ": MTU " + std::to_string(ifr.ifr_mtu) + " is not CAN FD's " +
                 std::to_string(CANFD_MTU) + " (a channel needs CAN FD frames: ip link set " +
                 name + " mtu 72)";
      ::close(fd_);
      fd_ = -1;
      return false;
    }
  }
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = int(idx);
  if (bind(fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0)
    return bad("bind(ifindex " + std::to_string(idx) + ")", errno);
  last_ovfl_ = 0;  // a new socket's drop counter starts at 0
  return true;
}

void Bus::close_socket() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

void Bus::fail(const char* what, int err) {
  snprintf(last_error_, sizeof last_error_, "%s: %s: %s", opt_.interface.c_str(), what,
           strerror(err));
}

void Bus::set_state(LinkState s, int err) {
  if (s == state_) return;
  char msg[256];
  const char* name = opt_.interface.c_str();
  switch (s) {
    case LinkState::down:
      ++c_.link_down;
      snprintf(msg, sizeof msg, "%s: link down (%s); socket kept, waiting for the link", name,
               strerror(err ? err : ENETDOWN));
      break;
    case LinkState::gone:
      ++c_.gone;
      snprintf(msg, sizeof msg, "%s: interface gone (%s); looking for it every %d ms", name,
               strerror(err ? err : ENODEV), opt_.reopen_interval_ms);
      break;
    case LinkState::up:
      if (state_ == LinkState::gone) {
        ++c_.reopened;
        snprintf(msg, sizeof msg, "%s: interface back (ifindex %u): new socket bound", name,
                 if_nametoindex(name));
      } else {
        ++c_.link_up;
        snprintf(msg, sizeof msg, "%s: link up again", name);
      }
      break;
  }
  state_ = s;
  next_link_poll_ns_ = monotonic_ns() + int64_t(opt_.reopen_interval_ms) * 1000000;
  if (sink_) sink_(sink_ctx_, msg);
}

bool Bus::link_is_up() const {
  if (fd_ < 0) return false;
  ifreq ifr{};
  std::memcpy(ifr.ifr_name, opt_.interface.c_str(), opt_.interface.size() + 1);
  return ioctl(fd_, SIOCGIFFLAGS, &ifr) == 0 && (ifr.ifr_flags & IFF_UP) != 0;
}

void Bus::poll_link() {
  const int64_t now = monotonic_ns();
  if (now < next_link_poll_ns_) return;
  next_link_poll_ns_ = now + int64_t(opt_.reopen_interval_ms) * 1000000;
  if (state_ == LinkState::gone) {
    if (fd_ >= 0) return;  // the old socket's queue is still being read dry
    if (if_nametoindex(opt_.interface.c_str()) == 0) return;
    std::string err;  // not per-frame: only while the interface is missing
    if (open_socket(&err)) { set_state(LinkState::up, 0); }
    return;
  }
  if (state_ == LinkState::down && link_is_up()) set_state(LinkState::up, 0);
}

bool Bus::is_own_output(const hal::CanFrame& f) const {
  if (f.error) return false;
  for (const hal::FrameId& id : opt_.own_outputs)
    if (id.id == f.id && id.extended == f.extended) return true;
  return false;
}

void Bus::wake() {
  stop_.store(true, std::memory_order_relaxed);  // lock-free: allowed in a signal handler
  const uint64_t one = 1;
  // Async-signal-safe; a full counter (EAGAIN) still leaves the eventfd readable.
  [[maybe_unused]] const ssize_t n = ::write(efd_, &one, sizeof one);
}

void Bus::interrupt() {
  interrupt_.store(true, std::memory_order_relaxed);
  const uint64_t one = 1;
  [[maybe_unused]] const ssize_t n = ::write(efd_, &one, sizeof one);
}

bool Bus::set_filters(const std::vector<hal::FrameId>& consume,
                      const std::vector<hal::FrameId>& own_outputs, std::string& error) {
  if (fd_ >= 0) {
    std::vector<can_filter> filters;
    filters.reserve(consume.size());
    for (const hal::FrameId& id : consume) filters.push_back(filter_for(id));
    if (setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_FILTER, filters.empty() ? nullptr : filters.data(),
                   socklen_t(filters.size() * sizeof(can_filter))) != 0) {
      error = opt_.interface + ": setsockopt(CAN_RAW_FILTER): " + strerror(errno);
      return false;
    }
  }
  opt_.consume = consume;
  opt_.own_outputs = own_outputs;
  return true;
}

Wait Bus::receive(Received& out, int timeout_ms) { return read_frame(out, timeout_ms, false); }

Wait Bus::receive_queued(Received& out) { return read_frame(out, 0, true); }

Wait Bus::read_frame(Received& out, int timeout_ms, bool queued_only) {
  // Fast path first: when frames are queued, read one without poll() or a clock read (each is a
  // system call, and under user-mode Linux every system call is a ptrace round trip). Only an
  // empty queue costs the clock and the poll.
  bool try_read = fd_ >= 0 && state_ == LinkState::up;
  int64_t deadline = INT64_MIN;  // computed when first needed
  receiving_ = true;
  for (;;) {
    if (queued_only) {
      if (fd_ < 0) return Wait::timeout;
      try_read = true;
    } else if (stop_.load(std::memory_order_relaxed)) {
      return Wait::shutdown;
    } else if (interrupt_.exchange(false, std::memory_order_relaxed)) {
      return Wait::interrupted;  // its eventfd count, if still there, is read by the next poll
    }
    if (!try_read) {
      const Step s = wait_readable(timeout_ms, deadline);
      if (s == Step::again) continue;
      if (s != Step::read) return wait_of(s);
    }
    try_read = false;  // after this read, wait (poll) before reading again unless it got a frame
    canfd_frame raw{};
    Control ctl;
    const ssize_t got = receive_one(fd_, raw, ctl);
    if (got < 0) {
      const Step s = after_receive_error(errno, queued_only);
      if (s == Step::again) continue;
      return wait_of(s);
    }
    if (state_ == LinkState::down) set_state(LinkState::up, 0);  // frames flow: the link is back
    try_read = true;  // a frame came: the next one may be queued too
    if (ctl.have_overflow) count_overflow(ctl.overflow);
    if (!to_can_frame(raw, got, out.frame)) {
      ++c_.rx_bad_size;
      continue;
    }
    out.kernel_ns = ctl.kernel_ns;
    if (count_received(out.frame)) return Wait::frame;
  }
}

Bus::Step Bus::wait_readable(int timeout_ms, int64_t& deadline) {
  if (state_ == LinkState::gone && fd_ >= 0) return Step::read;  // read the old queue dry first
  if (state_ != LinkState::up) poll_link();
  const int64_t now = monotonic_ns();
  if (deadline == INT64_MIN) deadline = timeout_ms < 0 ? -1 : now + int64_t(timeout_ms) * 1000000;
  int wait_ms = -1;
  if (deadline >= 0) wait_ms = now >= deadline ? 0 : int((deadline - now + 999999) / 1000000);
  if (state_ != LinkState::up) {  // wake up in time for the next interface check
    const int64_t to_poll = next_link_poll_ns_ - now;
    const int poll_ms = to_poll <= 0 ? 0 : int((to_poll + 999999) / 1000000);
    if (wait_ms < 0 || poll_ms < wait_ms) wait_ms = poll_ms;
  }
  pollfd p[2] = {{efd_, POLLIN, 0}, {fd_, POLLIN, 0}};
  const nfds_t n = fd_ >= 0 ? 2 : 1;
  const int r = ::poll(p, n, wait_ms);
  if (r < 0) {
    if (errno == EINTR) return Step::again;  // a signal: its handler calls wake() if it means stop
    fail("poll", errno);
    return Step::failed;
  }
  if ((p[0].revents & POLLIN) != 0) {
    // wake(): stop_ was set before the eventfd was written; its count stays, so every later
    // poll() sees it too. Otherwise interrupt(): consume the count (read_frame() sees
    // interrupt_); should this read take a wake()'s count, that wake() has set stop_ already.
    if (stop_.load(std::memory_order_relaxed)) return Step::shutdown;
    uint64_t count = 0;
    [[maybe_unused]] const ssize_t c = ::read(efd_, &count, sizeof count);
    return Step::again;
  }
  if (r == 0 || n < 2 || p[1].revents == 0) {
    if (deadline >= 0 && monotonic_ns() >= deadline) return Step::timeout;
    return Step::again;
  }
  return Step::read;
}

Bus::Step Bus::after_receive_error(int err, bool queued_only) {
  if (err == EAGAIN && state_ == LinkState::gone) {  // the old socket is read dry: now close it
    close_socket();
    return queued_only ? Step::timeout : Step::again;
  }
  if (err == EAGAIN && queued_only) return Step::timeout;  // the queue is dry
  if (err == EAGAIN || err == EINTR) return Step::again;   // nothing queued: poll
  if (err == ENETDOWN) {
    set_state(LinkState::down, err);
    return queued_only ? Step::timeout : Step::again;
  }
  if (err == ENODEV) {
    // The kernel reports the deletion once (sk_err) and keeps what it had already queued: the
    // socket stays open until those frames are read (wait_readable), so a node that lags behind
    // its bus loses none of them with the interface. A second ENODEV means nothing is left.
    if (state_ == LinkState::gone) close_socket();
    set_state(LinkState::gone, err);
    return Step::again;
  }
  fail("recvmsg", err);
  return Step::failed;
}

void Bus::count_overflow(uint32_t kernel_count) {
  c_.rx_overflow += uint32_t(kernel_count - last_ovfl_);  // the kernel's counter wraps at 2^32
  last_ovfl_ = kernel_count;
}

bool Bus::count_received(const hal::CanFrame& f) {
  if (f.error) {
    ++c_.rx_error_frames;
    for (uint8_t b = 0; b < hal::error_class_count; ++b)
      if ((f.id & hal::error_classes[b].bit) != 0) ++c_.error_class[b];
    return true;
  }
  if (is_own_output(f)) {
    ++c_.rx_own;
    return false;
  }
  ++c_.rx_frames;
  return true;
}

bool Bus::send(const hal::CanFrame& f) {
  if (state_ == LinkState::gone || fd_ < 0) {
    if (fd_ >= 0 && !receiving_) close_socket();  // send-only: nothing queued to read dry
    poll_link();
    if (state_ == LinkState::gone || fd_ < 0) {
      ++c_.tx_dropped_nodev;
      return false;
    }
  }
  canfd_frame raw{};
  raw.can_id = hal::pack_can_id(f);
  const bool as_fd = f.fd && opt_.fd;
  if (f.fd && !opt_.fd) {  // an FD frame on a classical-only socket: refuse, do not truncate
    ++c_.tx_dropped_other;
    return false;
  }
  const uint8_t max = as_fd ? CANFD_MAX_DLEN : CAN_MAX_DLEN;
  raw.len = f.len > max ? max : f.len;
  if (as_fd) raw.flags = uint8_t(f.fd_flags & (CANFD_BRS | CANFD_ESI));
  std::memcpy(raw.data, f.data, raw.len);
  const size_t mtu = as_fd ? CANFD_MTU : CAN_MTU;  // struct can_frame is the first CAN_MTU bytes

  int pause = opt_.enobufs_pause_us;
  for (int attempt = 0;; ++attempt) {
    // EINTR: nothing was written; write again at once. Not a retry and not an attempt: a
    // `continue` of this loop would run ++attempt and so spend the ENOBUFS/EAGAIN retries.
    ssize_t n;
    do n = ::write(fd_, &raw, mtu);
    while (n < 0 && errno == EINTR);
    if (n == ssize_t(mtu)) {
      ++c_.tx_frames;
      if (state_ == LinkState::down) set_state(LinkState::up, 0);
      return true;
    }
    if (n >= 0) {  // a short write cannot happen on CAN_RAW; count it if it ever does
      ++c_.tx_dropped_other;
      return false;
    }
    const int e = errno;
    if ((e == ENOBUFS || e == EAGAIN) && attempt < opt_.enobufs_retries) {
      ++c_.tx_retries;
      sleep_us(pause);
      pause = pause < (1 << 20) ? pause * 2
                                : pause;  // capped near 1 s: no int overflow for any retry count
      continue;
    }
    if (e == ENOBUFS || e == EAGAIN) {
      ++c_.tx_dropped_nobufs;
      return false;
    }
    if (e == ENETDOWN) {
      // The kernel reports a link-down event once to every socket, as a pending error that the
      // next call returns even if the link is already up again: retry once if it is.
      if (attempt == 0 && link_is_up()) continue;
      set_state(LinkState::down, e);
      ++c_.tx_dropped_down;
      return false;
    }
    if (e == ENODEV || e == ENXIO) {
      if (!receiving_) close_socket();  // else receive() reads the queue dry, then closes it
      set_state(LinkState::gone, e);
      ++c_.tx_dropped_nodev;
      return false;
    }
    fail("write", e);
    ++c_.tx_dropped_other;
    return false;
  }
}

}  // namespace qsmf::hal::socketcan
