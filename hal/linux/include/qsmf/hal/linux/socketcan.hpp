#pragma once
// qsmf::hal::socketcan::Bus: one CAN_RAW socket on one SocketCAN interface, with the SocketCAN
// hygiene of the kernel docs and can-utils built in, so the node's loop only sees frames, timeouts
// and a shutdown request:
//   - CAN_RAW_FILTER holds exactly the consumed identifiers (mask includes CAN_EFF_FLAG and
//     CAN_RTR_FLAG, so an 11-bit filter never matches a 29-bit frame or a remote frame); an empty
//     list makes a send-only socket.
//   - CAN_RAW_ERR_FILTER enables error frames; their classes (bit flags, several at once) are
//     counted, and the frame is handed up with CanFrame::error set.
//   - reads go into a canfd_frame and must be exactly CAN_MTU or CANFD_MTU bytes; writes are
//     exactly CAN_MTU (or CANFD_MTU for FD frames) bytes.
//   - recvmsg with SO_TIMESTAMPNS (kernel receive time) and SO_RXQ_OVFL (the socket's cumulative
//     32-bit drop counter, turned into a 64-bit count of deltas).
//   - poll with a timeout on the socket and an eventfd: wake() (async-signal-safe) ends receive()
//     with Wait::shutdown, and keeps doing so; EINTR restarts the wait with the time left.
//     receive_queued() then reads what is still queued, without waiting.
//   - send: ENOBUFS/EAGAIN are back-pressure: bounded retries with a growing pause, then the
//     frame is dropped and counted.
//   - ENETDOWN: the link went down; the socket stays bound and frames flow again when the link
//     is up (checked with SIOCGIFFLAGS while down, and by the next frame).
//   - ENODEV (or ENXIO on send): the interface was deleted; the frames the kernel had already
//     queued are still read (a node that lags behind its bus loses none of them), then the
//     socket is closed, and every reopen_interval the interface is looked up by name
//     (if_nametoindex) and, once it is back, a new socket is made and bound with the same
//     options.
//   - frames on our own output identifiers (another socket on the same vcan, or a filter list
//     that let them through) are dropped and counted, never handed up.
// Nothing on the per-frame path (receive, send) allocates.
#include <stdint.h>

#include <atomic>
#include <memory>
#include <string>
#include <vector>

#include "qsmf/hal/can_frame.hpp"
#include "qsmf/hal/error_class.hpp"
#include "qsmf/hal/protocol.hpp"

// The namespace follows the include path qsmf/hal/linux/ except for its last word: `linux` is a
// predefined macro in GNU C++ modes (-std=gnu++20), where qsmf::hal::linux would not compile.
namespace qsmf::hal::socketcan {

struct Options {
  std::string interface = "vcan0";
  std::vector<hal::FrameId> consume;      // kernel filter list; empty: send-only socket
  std::vector<hal::FrameId> own_outputs;  // never handed up if received (loopback hygiene)
  bool error_frames = true;               // CAN_RAW_ERR_FILTER = CAN_ERR_MASK
  bool fd = false;                        // CAN_RAW_FD_FRAMES: also receive and send CAN FD
  int rcvbuf_bytes = 0;                   // > 0: SO_RCVBUFFORCE (root) or SO_RCVBUF
  int enobufs_retries = 8;                // send retries after ENOBUFS/EAGAIN before dropping
  int enobufs_pause_us = 50;              // first pause, doubled each retry (50 us .. 6.4 ms)
  int reopen_interval_ms = 20;            // how often to look for a deleted interface (one
                                          // if_nametoindex: cheap, and a short outage window)
};

struct Counters {
  uint64_t rx_frames = 0;                             // data frames handed up
  uint64_t rx_error_frames = 0;                       // error frames handed up
  uint64_t error_class[hal::error_class_count] = {};  // per class bit (hal/error_class.hpp)
  uint64_t rx_overflow = 0;        // frames the kernel dropped for this socket (SO_RXQ_OVFL)
  uint64_t rx_bad_size = 0;        // reads of neither CAN_MTU nor CANFD_MTU bytes, or bad length
  uint64_t rx_own = 0;             // frames on our own output identifiers, dropped
  uint64_t tx_frames = 0;          // frames written in full
  uint64_t tx_retries = 0;         // ENOBUFS/EAGAIN retries
  uint64_t tx_dropped_nobufs = 0;  // dropped after the bounded retries
  uint64_t tx_dropped_down = 0;    // dropped: link down (ENETDOWN)
  uint64_t tx_dropped_nodev = 0;   // dropped: interface gone (no socket)
  uint64_t tx_dropped_other = 0;   // dropped: short write or another error
  uint64_t link_down = 0;          // times the link was seen going down
  uint64_t link_up = 0;            // times it was seen coming back
  uint64_t gone = 0;               // times the interface disappeared (ENODEV)
  uint64_t reopened = 0;           // times a new socket was bound after that
  uint64_t tx_dropped() const {
    return tx_dropped_nobufs + tx_dropped_down + tx_dropped_nodev + tx_dropped_other;
  }
};

enum class LinkState : uint8_t { up, down, gone };
const char* to_string(LinkState s);

struct Received {
  hal::CanFrame frame{};
  int64_t kernel_ns = 0;  // SO_TIMESTAMPNS, CLOCK_REALTIME nanoseconds; 0 if the kernel gave none
};

enum class Wait : uint8_t {
  frame,        // out holds a frame (data or error frame)
  timeout,      // nothing within the timeout
  shutdown,     // wake() was called (sticky)
  failed,       // an unexpected socket error: last_error() says which; the caller should stop
  interrupted,  // interrupt() was called (once per call): the caller has something to do
};

// State changes (link down/up, interface gone/back) are reported through this, once each, with
// a message that names the interface and the errno text. It may allocate: it is not per-frame.
using EventSink = void (*)(void* ctx, const char* message);

class Bus {
 public:
  // Opens and binds. On failure returns nullptr and error names the interface and the call that
  // failed with strerror ("vcan0: no such interface", "socket(PF_CAN): Address family not
  // supported by protocol: this kernel has no CAN support").
  static std::unique_ptr<Bus> open(const Options& opt, std::string& error);
  ~Bus();
  Bus(const Bus&) = delete;
  Bus& operator=(const Bus&) = delete;

  void set_event_sink(EventSink sink, void* ctx) {
    sink_ = sink;
    sink_ctx_ = ctx;
  }

  // Waits up to timeout_ms (< 0: forever) for the next frame.
  Wait receive(Received& out, int timeout_ms);
  // After a shutdown: one frame already in the socket's queue (Wait::frame), or Wait::timeout
  // when it is empty; never waits, and ignores wake(). A node reads its queue dry before it
  // exits, so that frames the kernel has accepted are counted, not lost unseen.
  Wait receive_queued(Received& out);
  // Writes one frame. false: it was dropped (counted by reason in counters()).
  bool send(const hal::CanFrame& f);
  // Async-signal-safe: makes the current and every later receive() return Wait::shutdown.
  void wake();
  // Async-signal-safe: makes the current (or next) receive() return Wait::interrupted, once
  // (a SIGHUP asks the node to reload; the socket and its queue stay as they are).
  void interrupt();
  // Replaces the kernel filter list and the own-output identifiers on the open socket (and for
  // every socket made after ENODEV). Frames already queued stay queued: the kernel filters
  // frames as they arrive. false with error naming the call if the kernel refused the list (the
  // socket then keeps the list it had).
  bool set_filters(const std::vector<hal::FrameId>& consume,
                   const std::vector<hal::FrameId>& own_outputs, std::string& error);
  // The receive buffer the kernel gave (SO_RCVBUF read back, bytes) and whether SO_RCVBUFFORCE
  // was allowed (it needs CAP_NET_ADMIN; without it SO_RCVBUF is capped at net.core.rmem_max).
  int rcvbuf_bytes() const { return rcvbuf_got_; }
  bool rcvbuf_forced() const { return rcvbuf_forced_; }

  LinkState state() const { return state_; }
  const Counters& counters() const { return c_; }
  const char* last_error() const { return last_error_; }
  const Options& options() const { return opt_; }

 private:
  // The steps of read_frame(): wait until the socket is readable, read one frame, make sense of
  // a failed read, count what was read.
  enum class Step : uint8_t {
    read,      // the socket has something: read it
    again,     // nothing yet (EINTR, a link check, nothing queued): go round again
    timeout,   // the caller's timeout passed, or the queue is dry (receive_queued)
    shutdown,  // wake() was called
    failed,    // last_error() says why
  };
  static Wait wait_of(Step s);  // for timeout, shutdown and failed

  explicit Bus(const Options& opt);
  Wait read_frame(Received& out, int timeout_ms, bool queued_only);
  Step wait_readable(int timeout_ms, int64_t& deadline);  // deadline: INT64_MIN until first set
  Step after_receive_error(int err, bool queued_only);    // recvmsg failed with err
  void count_overflow(uint32_t kernel_count);             // SO_RXQ_OVFL: deltas, 64 bits
  bool count_received(const hal::CanFrame& f);            // false: our own output, dropped
  bool open_socket(std::string* error);                   // creates, configures, binds fd_
  void close_socket();
  void set_state(LinkState s, int err);
  void poll_link();         // while down: IFF_UP? while gone: back?
  bool link_is_up() const;  // SIOCGIFFLAGS has IFF_UP
  bool is_own_output(const hal::CanFrame& f) const;
  void fail(const char* what, int err);

  Options opt_;
  int fd_ = -1;
  int efd_ = -1;
  LinkState state_ = LinkState::up;
  uint32_t last_ovfl_ = 0;
  int64_t next_link_poll_ns_ = 0;
  bool receiving_ = false;  // receive() was called: a deleted interface's queue is read dry first
  Counters c_{};
  EventSink sink_ = nullptr;
  void* sink_ctx_ = nullptr;
  char last_error_[192] = {};
  int rcvbuf_got_ = 0;
  bool rcvbuf_forced_ = false;
  std::atomic<bool> stop_{false};       // set by wake(); the eventfd wakes a poll() in progress
  std::atomic<bool> interrupt_{false};  // set by interrupt(); the same eventfd wakes the poll
  static_assert(std::atomic<bool>::is_always_lock_free, "wake() must be async-signal-safe");
};

}  // namespace qsmf::hal::socketcan
