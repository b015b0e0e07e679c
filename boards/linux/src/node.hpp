#pragma once
// qsmf::node::Node: the node's logic without any I/O, so that the live bus, the replay of a
// candump log and the tests drive the same code. Frames go in through on_frame(), output and
// status frames come out through a Sink; time is whatever clock the caller's timestamps use
// (kernel CLOCK_REALTIME receive times live, the log's timestamps in replay).
//
// Counting, per data frame read (error frames are counted apart, as bus errors), and per channel
// it feeds (DBC channels on signals of one message each take the frame: it counts once each):
//   frames_in = filtered + primed + held + rejected (by reason)
//   filtered: a sample stepped a filter; primed: an accepted frame that yields no sample yet (an
//   encoder's first frame in velocity mode); held: an accepted frame with no sample ("no echo"
//   configured as no-sample, or no sensor time elapsed) - the filter holds and says so. Frames
//   that never arrived are counted as lost (alive-counter gaps) and, live, as kernel drops
//   (SO_RXQ_OVFL).
// After create(), on_frame() and on_tick() allocate nothing.
#include <stdint.h>

#include <memory>
#include <string>
#include <vector>

#include "config.hpp"
#include "qsmf/hal/can_frame.hpp"
#include "qsmf/hal/channel.hpp"
#include "qsmf/hal/decode.hpp"

namespace qsmf::node {

struct ChannelHolder;  // owns one concrete hal::Channel<Codec> (node.cpp)

// A channel's live tuning: for F = auto the F and alpha its AutoFilter has chosen and how often
// it switched; is_auto false for a channel with a fixed F.
struct ChannelTuning {
  bool is_auto = false;
  double F = 0, alpha = 0;
  uint32_t switches = 0;
};

class Sink {
 public:
  virtual void emit(const hal::CanFrame& f, int64_t t_ns) = 0;

 protected:
  ~Sink() = default;
};

struct NodeCounters {
  uint64_t frames_in = 0;  // data frames read
  uint64_t filtered = 0;   // samples that stepped a filter
  uint64_t primed = 0;
  uint64_t held = 0;
  uint64_t rejected[hal::reject_reason_count] = {};  // by hal::Reject; [0] unused
  uint64_t filter_refused = 0;  // of filtered: samples the filter itself refused (output held)
  uint64_t lost = 0;            // alive-counter gaps
  uint64_t bus_errors = 0;      // error frames
  uint64_t frames_out = 0;      // output frames emitted (including stale)
  uint64_t stale = 0;
  uint64_t status = 0;          // status frames emitted
  uint64_t reloads = 0;         // SIGHUP: configs that replaced the channels
  uint64_t reload_refused = 0;  // SIGHUP: configs refused (the node kept the one it had)
  uint64_t rejected_total() const {
    uint64_t s = 0;
    for (int i = 1; i < hal::reject_reason_count; ++i) s += rejected[i];
    return s;
  }
  bool balanced() const { return frames_in == filtered + primed + held + rejected_total(); }
};

// Counters the node reports but does not keep (the bus backend keeps them).
struct ExternalCounters {
  uint64_t rx_overflow = 0;
  uint64_t tx_dropped = 0;
};

// Every count the node reports, one row each, in the order --stats writes them as "key value"
// lines. A count has one name, its row's key(): the --stats key, the word before its value in
// the summary and in STATUS=, and for the 16 counts the status frames carry, the status counter's
// own name (hal::status_counter_names; hal/qsmf.dbc spells it CamelCase). Node::counter_table()
// fills the values once; --stats, the summary, STATUS= and the status frames all read them.
struct CounterTable {
  enum Row : uint8_t {
    frames_in,  // status counter frames_in
    filtered,
    primed,
    held,
    rejected,
    rejected_first,  // one row per hal::Reject reason from here, in the reasons' order:
                     // rejected_<reason>, each its status counter
    filter_refused = rejected_first + hal::reject_reason_count - 1,
    filter_rejected,  // held + filter_refused: status counter filter_rejected
    lost,             // status counter lost, and so on for the rows below that have one
    bus_errors,
    frames_out,
    stale,
    saturated,  // the channels' outputs with the Saturated bit
    status,
    rx_overflow,
    tx_dropped,
    reloads,
    reload_refused,
    uptime_s,
    balanced,  // 1 when frames_in = filtered + primed + held + rejected
    row_count
  };
  uint64_t values[row_count] = {};

  static const char* key(Row r);
  static Row row_of(hal::StatusCounter c);  // the row a status frame sends
  static constexpr Row rejected_row(hal::Reject r) { return Row(rejected_first + uint8_t(r) - 1); }
  uint64_t operator[](Row r) const { return values[r]; }
};

class Node {
 public:
  // Builds the channels and checks their identifiers as resolved (outputs defaulted from the
  // protocol included). Errors name the config file and the channel's line.
  static std::unique_ptr<Node> create(const NodeConfig& cfg, const std::string& filename,
                                      std::string& error);
  ~Node();
  Node(const Node&) = delete;
  Node& operator=(const Node&) = delete;

  void on_frame(const hal::CanFrame& f, int64_t t_ns, Sink& out);
  // Status frames and stale outputs that are due at now_ns.
  void on_tick(int64_t now_ns, Sink& out);
  // When on_tick next has something to do (INT64_MAX: never).
  int64_t next_deadline_ns() const;
  void start(int64_t now_ns);  // the clock's origin (uptime, first status, stale timers)
  // A reload (SIGHUP): this node, built from the new config, takes over from `before` at now_ns.
  // The node's counts go on from before's (frames_in stays the count of every frame read), one
  // reload more; the uptime and the status frames' alive counter continue; the channels, their
  // filters and their counters are the new config's, from their first frame.
  void continue_from(const Node& before, int64_t now_ns);
  void count_refused_reload() { ++c_.reload_refused; }

  void set_external(const ExternalCounters* ext) { ext_ = ext; }
  const NodeCounters& counters() const { return c_; }
  // The counts as of the latest time the node was given (a frame's, a tick's): uptime_s from it.
  CounterTable counter_table() const { return counter_table(latest_ns_); }
  const NodeConfig& config() const { return cfg_; }
  size_t channel_count() const { return ch_.size(); }
  const hal::ChannelInterface& channel(size_t i) const { return *ch_[i].ch; }
  const std::string& channel_name(size_t i) const { return cfg_.channels[i].name; }
  ChannelTuning tuning(size_t i) const;
  std::vector<hal::FrameId> input_ids() const;
  std::vector<hal::FrameId> output_ids() const;  // channel outputs and the status id

  // The multi-line summary printed at exit: the identity, rejections by reason, per channel.
  std::string summary() const;
  // "key value" lines for scripts and tests (counts; and for each F = auto channel NAME,
  // channel.NAME.F, .alpha and .switches).
  std::string stats() const;
  // One line of the main counts for a service manager's status (sd_notify STATUS=), written
  // into out (no allocation); then "; NAME F x alpha y switches n" per F = auto channel.
  void status_line(char* out, size_t size) const;

 private:
  struct Slot {
    hal::ChannelInterface* ch = nullptr;
    hal::FrameId input{};
    int64_t stale_ns = 0;
    int64_t last_valid_ns = 0;
    int64_t next_stale_ns = INT64_MAX;
  };
  explicit Node(const NodeConfig& cfg);
  void deliver(Slot& slot, const hal::CanFrame& f, int64_t t_ns, Sink& out);
  void send_status(int64_t now_ns, Sink& out);
  CounterTable counter_table(int64_t now_ns) const;

  NodeConfig cfg_;
  std::vector<std::unique_ptr<ChannelHolder>> owners_;
  std::vector<Slot> ch_;
  NodeCounters c_{};
  const ExternalCounters* ext_ = nullptr;
  int64_t start_ns_ = 0;
  int64_t latest_ns_ = 0;  // the latest time on_frame or on_tick was given
  int64_t next_status_ns_ = INT64_MAX;
  uint8_t status_alive_ = 0;
};

}  // namespace qsmf::node
