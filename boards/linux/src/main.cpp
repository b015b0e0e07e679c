// qsmf-node: filters sensor frames read from SocketCAN and publishes filtered frames (live), or
// does the same from a candump log into a candump log (replay). See --help.
#include <errno.h>
#include <signal.h>
#include <stdio.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include <climits>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>

#include "config.hpp"
#include "emit_dbc.hpp"
#include "learned_config.hpp"
#include "node.hpp"
#include "program.hpp"
#include "qsmf/hal/error_class.hpp"
#include "qsmf/hal/frame_id_text.hpp"
#include "qsmf/hal/host/candump_log.hpp"
#include "qsmf/hal/linux/socketcan.hpp"
#include "service.hpp"

namespace {

using qsmf::hal::CanFrame;
using qsmf::hal::frame_id_text;
using qsmf::hal::LogWriter;
namespace sc = qsmf::hal::socketcan;

const char* const usage_text =
    R"(usage: qsmf-node --config FILE [--interface IF] [--log FILE] [options]
       qsmf-node --config FILE --replay IN.log --write OUT.log [options]
       qsmf-node --config FILE --emit-dbc OUT.dbc

Filters encoder and ultrasonic sensor frames, or any signal a DBC file describes (sensor = dbc,
docs/dbc.md), with the quadratic sliding mode filter and publishes the filtered value and
derivative (qsmf wire protocol, hal/PROTOCOL.md, hal/qsmf.dbc, or a message of the DBC).

Live (default): reads the channels' input identifiers from a SocketCAN interface (kernel filters,
error frames, SO_TIMESTAMPNS, SO_RXQ_OVFL), publishes output frames and a periodic node status
frame, and survives the link going down and the interface being deleted and re-created.
SIGINT or SIGTERM stop it; it reads the frames already queued for it (bounded), then prints
its counters:
  frames_in = filtered + primed + held + rejected (by reason)
plus lost frames (alive-counter gaps), kernel drops (rx_overflow) and bus_errors; each count
has one name, in the summary, --stats, STATUS= and the status frames (docs/node.md).
SIGHUP re-reads the config: a valid one replaces the channels (the socket, its queued frames and
the node's counters carry on; "reloads" counts it); an invalid one is refused with its
"file:line: key" message and the node keeps the channels it has ("reload_refused").

As a service (systemd Type=notify; boards/linux/systemd/qsmf-node@.service): with
$NOTIFY_SOCKET set it sends READY=1 once the socket is bound, WATCHDOG=1 every half of
$WATCHDOG_USEC, STATUS= with the frame counters, RELOADING=1/READY=1 around a reload and
STOPPING=1 at a stop. It needs no privilege: CAN_RAW sockets need no capability; only --rcvbuf
beyond net.core.rmem_max needs CAP_NET_ADMIN (SO_RCVBUFFORCE).

Replay: reads a candump -l log (the format canplayer reads) instead of a bus and writes the frames
the node would have sent as a candump log, time-stamped with the input frames' times.

  --config FILE      channel configuration (see boards/linux/qsmf-node.example.conf)
  --interface IF     SocketCAN interface (default: [node] interface in the config, else vcan0)
  --log FILE         live: also write every frame sent to FILE as a candump log
  --replay IN.log    replay mode: read frames from a candump log
  --write OUT.log    replay mode: write the output frames here ("-" = standard output)
  --emit-dbc OUT     write the DBC of everything the node publishes (each channel's output
                     message, the status frame) to OUT ("-" = standard output) and exit
  --no-status        send no node status frames (overrides [node] status_period_ms)
  --stats FILE       at exit, write the counters as "key value" lines to FILE (and for each
                     F = auto channel NAME: channel.NAME.F, .alpha and .switches)
  --write-config OUT at exit and at each SIGHUP (before the config is read again), write the
                     config file to OUT with each F = auto channel's learned F and alpha in
                     place of `F = auto` and its alpha, its F_min and F_max commented out
  --ready FILE       live: write the process id to FILE once the socket is bound
  --rcvbuf BYTES     live: socket receive buffer (SO_RCVBUFFORCE with CAP_NET_ADMIN, else
                     SO_RCVBUF, capped at net.core.rmem_max; the node says which it got)
  --quiet            no start-up lines and no counters at exit (errors are still printed)
  --help             this text
  --version          the version (and the git revision it was built from); the node also
                     writes it at start-up and leads its STATUS= with it
Exit status: 0 after SIGINT/SIGTERM or at the end of a replay, 1 on errors, 2 on usage errors.
)";

volatile sig_atomic_t g_signal = 0;
volatile sig_atomic_t g_reload = 0;  // SIGHUP: re-read the config
sc::Bus* g_bus = nullptr;

extern "C" void on_signal(int sig) {
  g_signal = sig;
  if (g_bus != nullptr) g_bus->wake();  // eventfd write: async-signal-safe
}

extern "C" void on_reload_signal(int) {
  g_reload = 1;
  if (g_bus != nullptr) g_bus->interrupt();  // eventfd write: async-signal-safe
}

int64_t realtime_ns() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return int64_t(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}

struct Args {
  std::string config, interface, log, replay, write, stats, ready, emit_dbc, write_config;
  int rcvbuf = 0;
  bool no_status = false, quiet = false;
};

// One line, ending with the pointer to --help that the shared messages (qsmf::program) carry.
int usage_error(const std::string& msg) {
  const char* const hint = " (see --help)";
  fprintf(stderr, "qsmf-node: %s%s\n", msg.c_str(), msg.ends_with(hint) ? "" : hint);
  return 2;
}

// Writes the frames the node sends to the log with the send time (live) or the input's (replay).
void write_log(LogWriter& w, std::string_view iface, const CanFrame& f, int64_t t_ns) {
  uint64_t s = 0;
  uint32_t us = 0;
  LogWriter::split_ns(uint64_t(t_ns), s, us);
  w.write(s, us, iface, f);
}

struct LiveSink final : qsmf::node::Sink {
  sc::Bus& bus;
  LogWriter* log;
  std::string_view iface;
  LiveSink(sc::Bus& b, LogWriter* l, std::string_view i) : bus(b), log(l), iface(i) {}
  void emit(const CanFrame& f, int64_t) override {
    const bool sent = bus.send(f);
    if (sent && log != nullptr) write_log(*log, iface, f, realtime_ns());
  }
};

struct ReplaySink final : qsmf::node::Sink {
  LogWriter& out;
  std::string_view iface;
  explicit ReplaySink(LogWriter& o) : out(o) {}
  void emit(const CanFrame& f, int64_t t_ns) override { write_log(out, iface, f, t_ns); }
};

// --write-config: the config file as it is now, with what the running node's F = auto channels
// learned (learned_config.hpp); written whole to OUT.tmp, then renamed over OUT.
bool write_learned_config(const Args& a, const qsmf::node::Node& node) {
  if (a.write_config.empty()) return true;
  std::ifstream in(a.config, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  const std::string tmp = a.write_config + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary);
    f << qsmf::node::with_learned_tuning(text.str(), node);
    if (!in || !f) {
      fprintf(stderr, "qsmf-node: --write-config %s: cannot write it from %s: %s\n",
              a.write_config.c_str(), a.config.c_str(), strerror(errno));
      return false;
    }
  }
  if (rename(tmp.c_str(), a.write_config.c_str()) != 0) {
    fprintf(stderr, "qsmf-node: --write-config %s: %s\n", a.write_config.c_str(), strerror(errno));
    return false;
  }
  return true;
}

bool write_stats(const std::string& path, const std::string& text) {
  if (path.empty()) return true;
  std::ofstream f(path);
  f << text;
  if (!f) {
    fprintf(stderr, "qsmf-node: cannot write --stats file %s: %s\n", path.c_str(), strerror(errno));
    return false;
  }
  return true;
}

void print_start(const qsmf::node::Node& n, const std::string& where) {
  fprintf(stderr, "qsmf-node: %s: %zu channel(s)", where.c_str(), n.channel_count());
  for (size_t i = 0; i < n.channel_count(); ++i)
    fprintf(stderr, "%s %s %s->%s", i ? "," : ":", n.channel_name(i).c_str(),
            frame_id_text(n.channel(i).input_id()).c_str(),
            frame_id_text(n.channel(i).output_id()).c_str());
  if (n.config().status_period_ms > 0)
    fprintf(stderr, "; status %s every %d ms", frame_id_text(n.config().status_id).c_str(),
            n.config().status_period_ms);
  fprintf(stderr, "\n");
}

int emit_dbc(const Args& a, const qsmf::node::Node& node) {
  std::string text, err;
  if (!qsmf::node::node_dbc(node, text, err)) {
    fprintf(stderr, "qsmf-node: --emit-dbc: %s\n", err.c_str());
    return 1;
  }
  FILE* f = a.emit_dbc == "-" ? stdout : fopen(a.emit_dbc.c_str(), "wb");
  if (f == nullptr) {
    fprintf(stderr, "qsmf-node: --emit-dbc %s: cannot create: %s\n", a.emit_dbc.c_str(),
            strerror(errno));
    return 1;
  }
  const bool ok = fwrite(text.data(), 1, text.size(), f) == text.size() && fflush(f) == 0 &&
                  !ferror(f) && (f == stdout || fclose(f) == 0);
  if (!ok) {
    fprintf(stderr, "qsmf-node: --emit-dbc %s: write failed: %s\n", a.emit_dbc.c_str(),
            strerror(errno));
    return 1;
  }
  return 0;
}

int run_replay(const Args& a, qsmf::node::Node& node) {
  std::ifstream in(a.replay, std::ios::binary);
  if (!in) {
    fprintf(stderr, "qsmf-node: --replay %s: cannot open: %s\n", a.replay.c_str(), strerror(errno));
    return 1;
  }
  std::ofstream out_file;
  std::ostream* out = &std::cout;
  if (a.write != "-") {
    out_file.open(a.write, std::ios::binary | std::ios::trunc);
    if (!out_file) {
      fprintf(stderr, "qsmf-node: --write %s: cannot create: %s\n", a.write.c_str(),
              strerror(errno));
      return 1;
    }
    out = &out_file;
  }
  LogWriter w(*out);
  ReplaySink sink(w);
  qsmf::hal::LogReader r(in);
  qsmf::hal::LogRecord rec;
  bool started = false;
  if (!a.quiet) print_start(node, "replay " + a.replay);
  while (r.next(rec)) {
    const int64_t t = int64_t(rec.seconds) * 1000000000 + int64_t(rec.micros) * 1000;
    if (!started) {
      node.start(t);
      started = true;
    }
    sink.iface = rec.interface;
    node.on_tick(t, sink);
    node.on_frame(rec.frame, t, sink);
  }
  if (!r.error().ok()) {
    fprintf(stderr, "qsmf-node: %s: %s\n", a.replay.c_str(), r.describe_error().c_str());
    return 1;
  }
  out->flush();
  if (!*out) {
    fprintf(stderr, "qsmf-node: --write %s: write failed: %s\n", a.write.c_str(), strerror(errno));
    return 1;
  }
  if (!a.quiet)
    fprintf(stderr, "qsmf-node: end of %s\n%s", a.replay.c_str(), node.summary().c_str());
  const bool wrote = write_learned_config(a, node);
  return write_stats(a.stats, node.stats()) && wrote ? 0 : 1;
}

// The bus's counts, each by its one name: its --stats key and its word in the summary's bus line.
// The error classes (bus_error_class_<name>) follow bus_rx_error_frames.
struct BusCount {
  const char* key;
  uint64_t sc::Counters::*count;
};
constexpr BusCount bus_counts[] = {
    {"bus_rx_frames", &sc::Counters::rx_frames},
    {"bus_rx_error_frames", &sc::Counters::rx_error_frames},
    {"bus_rx_bad_size", &sc::Counters::rx_bad_size},
    {"bus_rx_own", &sc::Counters::rx_own},
    {"bus_tx_frames", &sc::Counters::tx_frames},
    {"bus_tx_retries", &sc::Counters::tx_retries},
    {"bus_tx_dropped_nobufs", &sc::Counters::tx_dropped_nobufs},
    {"bus_tx_dropped_down", &sc::Counters::tx_dropped_down},
    {"bus_tx_dropped_nodev", &sc::Counters::tx_dropped_nodev},
    {"bus_tx_dropped_other", &sc::Counters::tx_dropped_other},
    {"bus_link_down", &sc::Counters::link_down},
    {"bus_link_up", &sc::Counters::link_up},
    {"bus_gone", &sc::Counters::gone},
    {"bus_reopened", &sc::Counters::reopened},
};
std::string error_class_key(uint8_t b) {
  return std::string("bus_error_class_") + qsmf::hal::error_classes[b].name;
}

std::string bus_stats(const sc::Counters& c) {
  std::string s;
  auto kv = [&](const std::string& k, uint64_t v) { s += k + " " + std::to_string(v) + "\n"; };
  for (const BusCount& b : bus_counts) {
    kv(b.key, c.*b.count);
    if (b.count == &sc::Counters::rx_error_frames)
      for (uint8_t e = 0; e < qsmf::hal::error_class_count; ++e)
        kv(error_class_key(e), c.error_class[e]);
  }
  return s;
}

// The bus's line of the report at exit: error frames (by class, those seen), link events, sends.
void print_bus_summary(const sc::Counters& c) {
  const auto kv = [&](uint64_t sc::Counters::*count) {
    for (const BusCount& b : bus_counts)
      if (b.count == count) return std::string(b.key) + " " + std::to_string(c.*count);
    return std::string();
  };
  std::string classes;
  for (uint8_t e = 0; e < qsmf::hal::error_class_count; ++e)
    if (c.error_class[e])
      classes += (classes.empty() ? " (" : ", ") + error_class_key(e) + " " +
                 std::to_string(c.error_class[e]);
  fprintf(stderr, "%s%s; %s, %s, %s, %s; %s (%s)\n", kv(&sc::Counters::rx_error_frames).c_str(),
          classes.empty() ? "" : (classes + ")").c_str(), kv(&sc::Counters::link_down).c_str(),
          kv(&sc::Counters::link_up).c_str(), kv(&sc::Counters::gone).c_str(),
          kv(&sc::Counters::reopened).c_str(), kv(&sc::Counters::tx_frames).c_str(),
          kv(&sc::Counters::tx_retries).c_str());
}

void print_event(void*, const char* msg) { fprintf(stderr, "qsmf-node: %s\n", msg); }

// The config read, --no-status applied and the node built: the start-up's sequence and every
// SIGHUP's, so that a reload reads the file exactly as a start does. A reload passes the
// interface the node runs on (nullptr at start-up): a config that names another is refused
// before a node is built, since the bus cannot move.
std::unique_ptr<qsmf::node::Node> load_node(const Args& a, const std::string* running_on,
                                            std::string& err) {
  qsmf::node::NodeConfig cfg;
  if (!qsmf::node::load_config(a.config, cfg, err)) return nullptr;
  if (a.no_status) cfg.status_period_ms = 0;
  if (running_on != nullptr && a.interface.empty() && !cfg.interface.empty() &&
      cfg.interface != *running_on) {
    err = a.config + ": [node] interface " + cfg.interface + ": the node runs on " + *running_on +
          "; a reload cannot move it (restart it)";
    return nullptr;
  }
  return qsmf::node::Node::create(cfg, a.config, err);
}

// Live: --interface, else the config's [node] interface, else vcan0.
std::string live_interface(const Args& a, const qsmf::node::NodeConfig& cfg) {
  return !a.interface.empty() ? a.interface : !cfg.interface.empty() ? cfg.interface : "vcan0";
}

// ---- live: the steps of run_live ---------------------------------------------------------------

std::unique_ptr<sc::Bus> open_bus(const Args& a, const qsmf::node::Node& node,
                                  const std::string& iface) {
  sc::Options o;
  o.interface = iface;
  o.consume = node.input_ids();
  o.own_outputs = node.output_ids();
  o.rcvbuf_bytes = a.rcvbuf;
  o.fd = qsmf::node::needs_can_fd(node.config());
  std::string err;
  std::unique_ptr<sc::Bus> bus = sc::Bus::open(o, err);
  if (!bus) {
    fprintf(stderr, "qsmf-node: %s\n", err.c_str());
    return nullptr;
  }
  bus->set_event_sink(print_event, nullptr);
  return bus;
}

// SIGINT and SIGTERM wake the bus: the loop sees Wait::shutdown. SIGHUP interrupts its wait:
// the loop re-reads the config. Installed before the bus is opened, so that a SIGHUP at start-up
// is a reload asked for, not the default action (the end of the process).
void handle_signals() {
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;  // no SA_RESTART: poll() returns EINTR, and the eventfd is readable anyway
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  struct sigaction hup {};
  hup.sa_handler = on_reload_signal;
  sigemptyset(&hup.sa_mask);
  hup.sa_flags = 0;
  sigaction(SIGHUP, &hup, nullptr);
}

// --log FILE: every frame the node sends, as a candump log.
struct SentLog {
  std::ofstream file;
  std::unique_ptr<LogWriter> writer;  // null without --log
  bool open(const std::string& path) {
    if (path.empty()) return true;
    file.open(path, std::ios::binary | std::ios::trunc);
    if (!file) {
      fprintf(stderr, "qsmf-node: --log %s: cannot create: %s\n", path.c_str(), strerror(errno));
      return false;
    }
    writer = std::make_unique<LogWriter>(file);
    return true;
  }
};

void write_ready_file(const std::string& path) {
  if (path.empty()) return;
  std::ofstream r(path);
  r << getpid() << "\n";
}

// The node with its bus: what the loop, the reload, the drain and the report share.
struct Live {
  const Args& args;
  const std::string& iface;
  sc::Bus& bus;
  std::unique_ptr<qsmf::node::Node> node;  // replaced by a reload
  qsmf::node::Sink& sink;
  qsmf::node::Service& service;
  qsmf::node::ExternalCounters ext{};  // the bus's counters the node reports
  int64_t t0 = 0;                      // when the loop started (CLOCK_REALTIME)
  // Leads every STATUS=: `systemctl status` then names the build that runs, not only the one
  // installed (they differ after an upgrade until the restart).
  std::string status_prefix = qsmf::program::version_summary() + ": ";

  // The bus's counters that the node reports in its status frames and summary.
  void refresh_ext() {
    ext.rx_overflow = bus.counters().rx_overflow;
    ext.tx_dropped = bus.counters().tx_dropped();
  }
  // STATUS= for the service manager: the version and the node's counts on one line (formatted
  // into the caller's buffer: nothing allocates on the loop).
  void status(char* out, size_t size) const {
    const int n = snprintf(out, size, "%s", status_prefix.c_str());
    if (n >= 0 && size_t(n) < size) node->status_line(out + n, size - size_t(n));
  }
};

// How long to wait for a frame: until the deadline (INT64_MAX: none, -1 = forever), in whole ms
// rounded up. now is the latest time known; it is refreshed from the clock when the deadline
// looks due by it.
int wait_ms_until(int64_t deadline, int64_t& now) {
  if (deadline == INT64_MAX) return -1;
  if (deadline <= now) now = realtime_ns();  // due by the last known time: check the clock
  const int64_t ms = deadline <= now ? 0 : (deadline - now + 999999) / 1000000;
  return ms > INT_MAX ? INT_MAX : int(ms);
}

// The wait above, shortened to the service manager's next ping (monotonic clock).
int wait_ms_for_service(int wait_ms, const qsmf::node::Service& svc) {
  const int64_t due = svc.next_due_ns();
  if (due == INT64_MAX) return wait_ms;
  const int64_t now = qsmf::node::monotonic_coarse_ns();
  const int64_t ms = due <= now ? 0 : (due - now + 999999) / 1000000;
  return wait_ms < 0 || ms < wait_ms ? int(ms > INT_MAX ? INT_MAX : ms) : wait_ms;
}

// SIGHUP: the config file read again. A config that does not load, builds no node, would move
// the node to another interface or whose filters the kernel refuses is refused with its reason;
// the running node then goes on unchanged. Otherwise the new node takes over: the bus keeps its
// socket (and the frames queued in it), with the new filter list.
void reload(Live& l, int64_t now) {
  l.service.reloading();
  write_learned_config(l.args, *l.node);  // what the running channels learned, before they go
  std::string err;
  std::unique_ptr<qsmf::node::Node> next = load_node(l.args, &l.iface, err);
  if (next && !l.bus.set_filters(next->input_ids(), next->output_ids(), err)) next.reset();
  char status[512];
  if (!next) {
    l.node->count_refused_reload();
    fprintf(stderr, "qsmf-node: SIGHUP: refused the new config: %s (kept the running one)\n",
            err.c_str());
    l.status(status, sizeof status);
    l.service.ready(status);
    return;
  }
  next->set_external(&l.ext);
  next->continue_from(*l.node, now);
  l.node = std::move(next);
  if (!l.args.quiet) print_start(*l.node, l.iface + ": SIGHUP: reloaded " + l.args.config);
  l.status(status, sizeof status);
  l.service.ready(status);
}

// Frames and deadlines until a signal stops it (0) or the bus fails (1).
int run_loop(Live& l) {
  int64_t now = l.t0;  // the latest time known: a frame's kernel receive time, or the clock
  sc::Received rx;
  char status[512];
  for (;;) {
    if (g_reload != 0) {
      g_reload = 0;
      reload(l, realtime_ns());
    }
    const int64_t due = l.node->next_deadline_ns();
    const int wait_ms = wait_ms_for_service(wait_ms_until(due, now), l.service);
    const sc::Wait w = l.bus.receive(rx, wait_ms);
    l.refresh_ext();
    if (w == sc::Wait::shutdown) return 0;
    if (w == sc::Wait::failed) {
      fprintf(stderr, "qsmf-node: %s\n", l.bus.last_error());
      return 1;
    }
    // A frame carries its kernel time (SO_TIMESTAMPNS, CLOCK_REALTIME): no clock read per frame.
    // The timeout may undershoot by the time the frame spent queued; then the loop checks the
    // clock before waiting.
    if (w == sc::Wait::frame) {
      now = rx.kernel_ns != 0 ? rx.kernel_ns : realtime_ns();
      l.node->on_frame(rx.frame, now, l.sink);
    } else {
      now = realtime_ns();
    }
    if (now >= due) l.node->on_tick(now, l.sink);
    // The watchdog and STATUS=, from the loop itself: a loop that hangs stops the pings.
    if (l.service.enabled()) {
      const int64_t mono = qsmf::node::monotonic_coarse_ns();
      if (l.service.due(mono)) {
        l.status(status, sizeof status);
        l.service.tick(mono, status);
      }
    }
  }
}

// Stopped by a signal: the frames the kernel already queued for us are read and filtered, not
// dropped unseen (they would be in no counter). Bounded, in case the bus keeps them coming.
// Returns how many were read.
uint64_t drain_queue(Live& l) {
  constexpr uint64_t max_drain = 1u << 20;  // more than any receive buffer holds
  uint64_t drained = 0;
  sc::Received rx;
  while (drained < max_drain && l.bus.receive_queued(rx) == sc::Wait::frame) {
    l.node->on_frame(rx.frame, rx.kernel_ns != 0 ? rx.kernel_ns : realtime_ns(), l.sink);
    ++drained;
  }
  l.refresh_ext();
  return drained;
}

void print_live_summary(const Live& l, const std::string& iface, uint64_t drained) {
  const double secs = double(realtime_ns() - l.t0) * 1e-9;
  const char* why = g_signal == SIGINT ? "SIGINT" : g_signal == SIGTERM ? "SIGTERM" : "an error";
  fprintf(
      stderr,
      "qsmf-node: stopped by %s after %.3f s on %s; %llu frames still queued then were read\n%s",
      why, secs, iface.c_str(), (unsigned long long)drained, l.node->summary().c_str());
  print_bus_summary(l.bus.counters());
}

// --rcvbuf: what the kernel gave, when it is less than asked (no CAP_NET_ADMIN).
void report_rcvbuf(const Args& a, const sc::Bus& bus) {
  if (a.rcvbuf <= 0 || bus.rcvbuf_forced()) return;
  fprintf(stderr,
          "qsmf-node: --rcvbuf %d: SO_RCVBUFFORCE refused (it needs CAP_NET_ADMIN); SO_RCVBUF "
          "gives %d bytes (the kernel doubles the request, capped at net.core.rmem_max)\n",
          a.rcvbuf, bus.rcvbuf_bytes());
}

int run_live(const Args& a, std::unique_ptr<qsmf::node::Node> node, const std::string& iface) {
  qsmf::node::Service service;
  std::string err;
  if (!service.open_from_environment(err)) {
    fprintf(stderr, "qsmf-node: %s\n", err.c_str());
    return 1;
  }
  handle_signals();
  std::unique_ptr<sc::Bus> bus = open_bus(a, *node, iface);
  if (!bus) return 1;
  g_bus = bus.get();
  if (g_reload != 0) bus->interrupt();  // a SIGHUP during start-up
  report_rcvbuf(a, *bus);
  SentLog log;
  if (!log.open(a.log)) return 1;
  LiveSink sink(*bus, log.writer.get(), iface);
  Live l{a, iface, *bus, std::move(node), sink, service};
  l.node->set_external(&l.ext);
  if (!a.quiet) print_start(*l.node, iface);
  write_ready_file(a.ready);
  l.t0 = realtime_ns();
  l.node->start(l.t0);
  char status[512];
  l.status(status, sizeof status);
  service.ready(status);
  int rc = run_loop(l);
  if (rc == 0) service.stopping();
  const uint64_t drained = rc == 0 ? drain_queue(l) : 0;
  g_bus = nullptr;
  if (log.writer) log.file.flush();
  if (!a.quiet) print_live_summary(l, iface, drained);
  if (!write_learned_config(a, *l.node)) rc = 1;
  if (!write_stats(a.stats, l.node->stats() + bus_stats(bus->counters()) + "drained_at_stop " +
                                std::to_string(drained) + "\n"))
    rc = 1;
  return rc;
}

}  // namespace

int main(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    auto value = [&](std::string& dst) -> bool {
      if (i + 1 >= argc) return false;
      dst = argv[++i];
      return true;
    };
    auto missing = [&] { return usage_error(qsmf::program::missing_value(k)); };
    if (k == "--help" || k == "-h") {
      fputs(usage_text, stdout);
      return 0;
    } else if (k == "--version") {
      return qsmf::program::print_version("qsmf-node");
    } else if (k == "--config") {
      if (!value(a.config)) return missing();
    } else if (k == "--interface") {
      if (!value(a.interface)) return missing();
    } else if (k == "--log") {
      if (!value(a.log)) return missing();
    } else if (k == "--replay") {
      if (!value(a.replay)) return missing();
    } else if (k == "--emit-dbc") {
      if (!value(a.emit_dbc)) return missing();
    } else if (k == "--write") {
      if (!value(a.write)) return missing();
    } else if (k == "--stats") {
      if (!value(a.stats)) return missing();
    } else if (k == "--write-config") {
      if (!value(a.write_config)) return missing();
    } else if (k == "--ready") {
      if (!value(a.ready)) return missing();
    } else if (k == "--rcvbuf") {
      std::string v;
      if (!value(v)) return missing();
      char* end = nullptr;
      const long n = strtol(v.c_str(), &end, 10);
      if (end == v.c_str() || *end != '\0' || n <= 0 || n > INT_MAX)
        return usage_error("--rcvbuf: expected a positive size in bytes, got '" + v + "'");
      a.rcvbuf = int(n);
    } else if (k == "--no-status")
      a.no_status = true;
    else if (k == "--quiet")
      a.quiet = true;
    else
      return usage_error(qsmf::program::unknown_option(k));
  }
  if (a.config.empty()) return usage_error("--config FILE is required");
  if (!a.emit_dbc.empty() &&
      (!a.replay.empty() || !a.write.empty() || !a.log.empty() || !a.ready.empty() ||
       !a.stats.empty() || !a.interface.empty() || !a.write_config.empty()))
    return usage_error(
        "--emit-dbc writes the DBC and exits: only --config and --no-status go with it");
  if (!a.replay.empty() && a.write.empty()) return usage_error("--replay needs --write OUT.log");
  if (a.replay.empty() && !a.write.empty())
    return usage_error("--write is for --replay; live, use --log");
  if (!a.replay.empty() &&
      (!a.log.empty() || !a.ready.empty() || a.rcvbuf != 0 || !a.interface.empty()))
    return usage_error(
        "--interface, --log, --ready and --rcvbuf are for the live mode, not --replay");

  std::string err;
  std::unique_ptr<qsmf::node::Node> node = load_node(a, nullptr, err);
  if (!node) {
    fprintf(stderr, "qsmf-node: %s\n", err.c_str());
    return 1;
  }
  if (!a.emit_dbc.empty()) return emit_dbc(a, *node);
  // Which build runs, first in its log (a journal outlives the program that wrote it).
  if (!a.quiet) fprintf(stderr, "qsmf-node: %s\n", qsmf::program::version_summary().c_str());
  if (!a.replay.empty()) return run_replay(a, *node);
  const std::string iface = live_interface(a, node->config());
  return run_live(a, std::move(node), iface);
}
