// qsmf-node's logic: routing, counting, status frames, stale outputs. See node.hpp.
#include "node.hpp"

#include <stdio.h>

#include "channel_config.hpp"
#include "qsmf/hal/encode.hpp"
#include "qsmf/hal/frame_id_text.hpp"
#include "qsmf/q.hpp"

namespace qsmf::node {

struct ChannelHolder {
  virtual ~ChannelHolder() = default;
  virtual hal::ChannelInterface& get() = 0;
  virtual const char* setup_error() const = 0;
  virtual double value() const = 0;  // the concrete Channel's (not virtual in hal: see channel.hpp)
  virtual double derivative() const = 0;
};

namespace {

template <class C> struct HolderOf final : ChannelHolder {
  C ch;
  explicit HolderOf(const typename C::Config& c) : ch(c) {}
  hal::ChannelInterface& get() override { return ch; }
  const char* setup_error() const override { return ch.setup_error(); }
  double value() const override { return ch.value(); }
  double derivative() const override { return ch.derivative(); }
};

template <class V> std::unique_ptr<ChannelHolder> make_encoder(const ChannelConfig& c) {
  return std::make_unique<HolderOf<hal::Channel<hal::EncoderCodec<V>>>>(encoder_config<V>(c));
}

template <class V> std::unique_ptr<ChannelHolder> make_ultrasonic(const ChannelConfig& c) {
  return std::make_unique<HolderOf<hal::Channel<hal::UltrasonicCodec<V>>>>(ultrasonic_config<V>(c));
}

template <class V> std::unique_ptr<ChannelHolder> make_dbc(const ChannelConfig& c) {
  return std::make_unique<HolderOf<hal::DbcChannel<V>>>(dbc_config<V>(c));
}

// One channel of sensor kind c.sensor computing in V. A new sensor kind is a make_<kind>() above
// and a case here.
template <class V> std::unique_ptr<ChannelHolder> make_for_sensor(const ChannelConfig& c) {
  switch (c.sensor) {
    case Sensor::encoder: return make_encoder<V>(c);
    case Sensor::ultrasonic: return make_ultrasonic<V>(c);
    case Sensor::dbc: return make_dbc<V>(c);
  }
  return nullptr;
}

std::unique_ptr<ChannelHolder> make_channel(const ChannelConfig& c) {
  switch (c.policy) {
    case Policy::f32: return make_for_sensor<float>(c);
    case Policy::f64: return make_for_sensor<double>(c);
    case Policy::fixed: return make_for_sensor<q16_16>(c);
  }
  return nullptr;
}

// Identifier clashes, on the identifiers the channels resolved (an output without output_id is
// the protocol's default for the sensor and mode): inputs unique and not the status id; an
// output on no input (on one vcan every socket hears every other: it would loop back), not the
// status id and not another channel's output. The first clash is reported at the line of the
// later channel; an output the config did not set asks for output_id.
bool check_identifiers(const NodeConfig& cfg, const std::vector<hal::FrameId>& outputs,
                       const std::string& filename, std::string& error) {
  auto id = [](hal::FrameId f) { return std::string(hal::frame_id_text(f).c_str()); };
  for (size_t i = 0; i < cfg.channels.size(); ++i) {
    const ChannelConfig& c = cfg.channels[i];
    const hal::FrameId out = outputs[i];
    const bool out_set = c.output != hal::FrameId{};
    auto clash = [&](const std::string& what) {
      error = filename + ":" + std::to_string(c.line) + ": [channel " + c.name + "]: " + what;
      return false;
    };
    // An output the config set is named by its key; a defaulted one asks for output_id.
    auto out_clash = [&](const std::string& if_set, const std::string& if_default) {
      return clash(out_set ? "output_id " + id(out) + " " + if_set
                           : "output " + id(out) + " " + if_default + " (set output_id)");
    };
    if (c.input == cfg.status_id)
      return clash("input_id " + id(c.input) + " is the node's status_id");
    for (size_t j = 0; j < i; ++j)
      if (cfg.channels[j].input == c.input &&
          !(c.sensor == Sensor::dbc && cfg.channels[j].sensor == Sensor::dbc))
        return clash("input_id " + id(c.input) + " is already channel '" + cfg.channels[j].name +
                     "''s input");
    for (size_t j = 0; j < cfg.channels.size(); ++j) {
      const std::string input_j = "is channel '" + cfg.channels[j].name + "''s input_id";
      if (cfg.channels[j].input == out)
        return out_clash(input_j + " (it would loop back)", input_j);
    }
    if (out == cfg.status_id)
      return out_clash("is the node's status_id", "is the node's status_id");
    for (size_t j = 0; j < i; ++j)
      if (outputs[j] == out)
        return out_clash("is already channel '" + cfg.channels[j].name + "''s output",
                         "is also channel '" + cfg.channels[j].name + "''s output");
  }
  return true;
}

void appendf(std::string& s, const char* fmt, auto... args) {
  char b[512];
  const int n = snprintf(b, sizeof b, fmt, args...);
  if (n > 0) s.append(b, size_t(n) < sizeof b ? size_t(n) : sizeof b - 1);
}

}  // namespace

Node::Node(const NodeConfig& cfg) : cfg_(cfg) {}
Node::~Node() = default;

std::unique_ptr<Node> Node::create(const NodeConfig& cfg, const std::string& filename,
                                   std::string& error) {
  std::unique_ptr<Node> n(new Node(cfg));
  n->owners_.reserve(cfg.channels.size());
  n->ch_.reserve(cfg.channels.size());
  for (const ChannelConfig& c : cfg.channels) {
    auto h = make_channel(c);
    if (const char* e = h->setup_error()) {
      error = filename + ":" + std::to_string(c.line) + ": [channel " + c.name + "]: " + e;
      return nullptr;
    }
    Slot s;
    s.ch = &h->get();
    s.input = c.input;
    s.stale_ns = int64_t(c.stale_timeout_ms) * 1000000;
    n->ch_.push_back(s);
    n->owners_.push_back(std::move(h));
  }
  std::vector<hal::FrameId> outputs;
  for (const Slot& s : n->ch_) outputs.push_back(s.ch->output_id());
  if (!check_identifiers(cfg, outputs, filename, error)) return nullptr;
  return n;
}

std::vector<hal::FrameId> Node::input_ids() const {
  std::vector<hal::FrameId> v;
  for (const Slot& s : ch_) v.push_back(s.input);
  return v;
}

std::vector<hal::FrameId> Node::output_ids() const {
  std::vector<hal::FrameId> v;
  for (const Slot& s : ch_) v.push_back(s.ch->output_id());
  if (cfg_.status_period_ms > 0) v.push_back(cfg_.status_id);
  return v;
}

void Node::start(int64_t now_ns) {
  start_ns_ = now_ns;
  next_status_ns_ =
      cfg_.status_period_ms > 0 ? now_ns + int64_t(cfg_.status_period_ms) * 1000000 : INT64_MAX;
  for (Slot& s : ch_) {
    s.last_valid_ns = now_ns;
    s.next_stale_ns = s.stale_ns > 0 ? now_ns + s.stale_ns : INT64_MAX;
  }
}

void Node::on_frame(const hal::CanFrame& f, int64_t t_ns, Sink& out) {
  if (f.error) {  // its id holds error classes, not an identifier: never routed to a channel
    ++c_.bus_errors;
    return;
  }
  // Every channel on the frame's identifier takes it (DBC channels may share a message: one per
  // signal); with none, a channel on the same number in the other format rejects it (its decoder
  // says wrong_format).
  bool routed = false;
  for (Slot& s : ch_)
    if (s.input.id == f.id && s.input.extended == f.extended) {
      deliver(s, f, t_ns, out);
      routed = true;
    }
  if (routed) return;
  for (Slot& s : ch_)
    if (s.input.id == f.id) {
      deliver(s, f, t_ns, out);
      return;
    }
  ++c_.in;
  ++c_.rejected[int(hal::Reject::wrong_id)];
}

void Node::deliver(Slot& slot, const hal::CanFrame& f, int64_t t_ns, Sink& out) {
  ++c_.in;
  hal::CanFrame o;
  // Receive time in us for TimeSource::receive channels (kernel SO_TIMESTAMPNS live, the log's
  // time in replay); others ignore it.
  const hal::ChannelEvent ev = slot.ch->on_frame(f, uint64_t(t_ns < 0 ? 0 : t_ns / 1000), o);
  c_.lost += ev.lost;
  if (ev.reject != hal::Reject::none) {
    ++c_.rejected[int(ev.reject)];
    return;
  }
  switch (ev.kind) {
    case hal::SampleKind::none: ++c_.primed; break;
    case hal::SampleKind::hold: ++c_.held; break;
    case hal::SampleKind::sample:
      ++c_.filtered;
      if (ev.filter_rejected) ++c_.filter_refused;
      break;
  }
  slot.last_valid_ns = t_ns;
  if (slot.stale_ns > 0) slot.next_stale_ns = t_ns + slot.stale_ns;
  if (ev.published) {
    ++c_.outputs;
    out.emit(o, t_ns);
  }
}

int64_t Node::next_deadline_ns() const {
  int64_t d = next_status_ns_;
  for (const Slot& s : ch_)
    if (s.next_stale_ns < d) d = s.next_stale_ns;
  return d;
}

void Node::on_tick(int64_t now_ns, Sink& out) {
  for (Slot& s : ch_) {
    if (s.stale_ns <= 0 || now_ns < s.next_stale_ns) continue;
    hal::CanFrame o;
    s.ch->stale(o);
    ++c_.stale;
    ++c_.outputs;
    out.emit(o, now_ns);
    // Once per timeout while it lasts; after a long pause, not one per missed period.
    s.next_stale_ns += s.stale_ns;
    if (s.next_stale_ns <= now_ns) s.next_stale_ns = now_ns + s.stale_ns;
  }
  if (now_ns >= next_status_ns_) {
    send_status(now_ns, out);
    next_status_ns_ += int64_t(cfg_.status_period_ms) * 1000000;
    if (next_status_ns_ <= now_ns)
      next_status_ns_ = now_ns + int64_t(cfg_.status_period_ms) * 1000000;
  }
}

CounterTable Node::counter_table() const {
  using T = CounterTable;
  CounterTable t;
  t.set(T::in, "in", c_.in);
  t.set(T::filtered, "filtered", c_.filtered);
  t.set(T::primed, "primed", c_.primed);
  t.set(T::held, "held", c_.held);
  t.set(T::rejected, "rejected", c_.rejected_total());
  for (const hal::RejectReason& r : hal::reject_reasons)  // "rejected_crc": the status counter
    t.set(T::rejected_row(r.value), hal::to_string(r.counter), c_.rejected[uint8_t(r.value)]);
  t.set(T::filter_refused, "filter_refused", c_.filter_refused);
  t.set(T::lost, "lost", c_.lost);
  t.set(T::bus_errors, "bus_errors", c_.bus_errors);
  t.set(T::outputs, "outputs", c_.outputs);
  t.set(T::stale, "stale", c_.stale);
  t.set(T::status, "status", c_.status);
  t.set(T::rx_overflow, "rx_overflow", ext_ ? ext_->rx_overflow : 0);
  t.set(T::tx_dropped, "tx_dropped", ext_ ? ext_->tx_dropped : 0);
  t.set(T::reloads, "reloads", c_.reloads);
  t.set(T::reload_refused, "reload_refused", c_.reload_refused);
  t.set(T::balanced, "balanced", c_.balanced() ? 1 : 0);
  return t;
}

uint32_t Node::status_value(hal::StatusCounter k, const CounterTable& t, int64_t now_ns) const {
  using K = hal::StatusCounter;
  using T = CounterTable;
  uint64_t v = 0;
  switch (k) {
    case K::frames_in: v = t[T::in]; break;
    case K::frames_out: v = t[T::outputs]; break;
    case K::rejected_id:
    case K::rejected_format:
    case K::rejected_length:
    case K::rejected_crc:
    case K::rejected_repeated:
    case K::rejected_range: v = t[T::rejected_row(hal::reject_counted_by(k))]; break;
    case K::lost: v = t[T::lost]; break;
    case K::bus_errors: v = t[T::bus_errors]; break;
    case K::rx_overflow: v = t[T::rx_overflow]; break;
    case K::tx_dropped: v = t[T::tx_dropped]; break;
    case K::filter_rejected: v = t[T::held] + t[T::filter_refused]; break;
    case K::saturated:
      for (const Slot& s : ch_) v += s.ch->counters().saturated;
      break;
    case K::stale: v = t[T::stale]; break;
    case K::uptime_s: v = uint64_t((now_ns - start_ns_) / 1000000000); break;
  }
  return uint32_t(v & 0xFFFFFFFFu);  // the wire value wraps; consumers take differences
}

void Node::send_status(int64_t now_ns, Sink& out) {
  const CounterTable t = counter_table();  // the counts as they were when the burst began
  for (uint8_t i = 0; i < hal::status_counter_count; ++i) {
    hal::StatusMsg m;
    m.counter = hal::StatusCounter(i);
    m.channel = hal::status_channel_node;
    m.value = status_value(m.counter, t, now_ns);
    m.alive = status_alive_++;
    out.emit(hal::encode(cfg_.status_id, m), now_ns);
    ++c_.status;
  }
}

std::string Node::summary() const {
  using T = CounterTable;
  using ull = unsigned long long;
  const CounterTable t = counter_table();
  std::string s;
  appendf(s, "frames in %llu = filtered %llu + primed %llu + held %llu + rejected %llu%s\n",
          ull(t[T::in]), ull(t[T::filtered]), ull(t[T::primed]), ull(t[T::held]),
          ull(t[T::rejected]), t[T::balanced] ? "" : "  (UNBALANCED: a bug)");
  s += "rejected by reason:";
  for (const hal::RejectReason& r : hal::reject_reasons)
    appendf(s, " %s %llu", r.key, ull(t[T::rejected_row(r.value)]));
  s += "\n";
  appendf(s, "lost (alive-counter gaps) %llu, kernel drops (SO_RXQ_OVFL) %llu, bus errors %llu\n",
          ull(t[T::lost]), ull(t[T::rx_overflow]), ull(t[T::bus_errors]));
  appendf(
      s,
      "frames out: outputs %llu (stale %llu), status %llu, tx dropped %llu; filter refused %llu\n",
      ull(t[T::outputs]), ull(t[T::stale]), ull(t[T::status]), ull(t[T::tx_dropped]),
      ull(t[T::filter_refused]));
  if (t[T::reloads] != 0 || t[T::reload_refused] != 0)
    appendf(s, "config reloads (SIGHUP) %llu, refused %llu\n", ull(t[T::reloads]),
            ull(t[T::reload_refused]));
  for (size_t i = 0; i < ch_.size(); ++i) {
    const hal::ChannelCounters k = ch_[i].ch->counters();
    appendf(s,
            "channel %s (%s -> %s): accepted %u, rejected %u, lost %u, out %u, value %.6g, "
            "derivative %.6g\n",
            cfg_.channels[i].name.c_str(), hal::frame_id_text(ch_[i].input).c_str(),
            hal::frame_id_text(ch_[i].ch->output_id()).c_str(), k.decode.accepted,
            k.decode.rejected_total(), k.decode.lost, k.frames_out, owners_[i]->value(),
            owners_[i]->derivative());
  }
  return s;
}

void Node::continue_from(const Node& before, int64_t now_ns) {
  c_ = before.c_;
  ++c_.reloads;
  start_ns_ = before.start_ns_;
  status_alive_ = before.status_alive_;
  next_status_ns_ =
      cfg_.status_period_ms > 0 ? now_ns + int64_t(cfg_.status_period_ms) * 1000000 : INT64_MAX;
}

void Node::status_line(char* out, size_t size) const {
  using T = CounterTable;
  using ull = unsigned long long;
  const CounterTable t = counter_table();
  snprintf(out, size,
           "in %llu filtered %llu primed %llu held %llu rejected %llu lost %llu drops %llu "
           "out %llu tx_dropped %llu bus_errors %llu reloads %llu refused %llu",
           ull(t[T::in]), ull(t[T::filtered]), ull(t[T::primed]), ull(t[T::held]),
           ull(t[T::rejected]), ull(t[T::lost]), ull(t[T::rx_overflow]), ull(t[T::outputs]),
           ull(t[T::tx_dropped]), ull(t[T::bus_errors]), ull(t[T::reloads]),
           ull(t[T::reload_refused]));
}

std::string Node::stats() const {
  std::string s;
  for (const CounterTable::Entry& e : counter_table().rows)
    appendf(s, "%s %llu\n", e.key, (unsigned long long)e.value);
  return s;
}

}  // namespace qsmf::node
